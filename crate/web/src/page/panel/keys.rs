//! The keyboard: the shortcuts (one table, also shown in the help overlay), the help overlay with the
//! lab's steps, and collapsing the panel.

use super::{Events, Intent, append, element};
use puma_core::control::modes::Mode;
use std::cell::Cell;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element};

/// The keyboard shortcuts as the help lists them: the key and what it does (`command_for_key` maps the
/// keys).
const SHORTCUTS: [(&str, &str); 16] = [
    ("Space", "pause / run"),
    (".", "step one servo tick (while paused)"),
    ("R", "restart the loaded scenario (the home pose when none is loaded)"),
    ("F", "float mode"),
    ("H", "hold mode (hold the current pose)"),
    ("J", "jgoto mode (joint goal)"),
    ("G", "goto mode (operational-space goal)"),
    ("T", "track mode (trajectory to the goal)"),
    ("1 – 9, 0", "load scenario 1 – 10 (in the order of the buttons)"),
    ("Shift + 1 – 3", "load scenario 11 – 13"),
    ("B", "A/B: a translucent second arm with singularity handling off"),
    ("V", "reset the camera"),
    ("P", "collapse or expand the panel"),
    ("+ / −", "speed up / slow down the simulation"),
    ("?", "show or hide this help"),
    ("Esc", "close this help"),
];

/// The lab in a few steps, for the help overlay.
const LAB_STEPS: [&str; 6] = [
    "Pick a scenario (a button under Scenarios, or 1 – 9, 0 and Shift + 1 – 3): the arm starts a few degrees inside a lock (or, \
     for the approach scenarios, outside one) in goto mode.",
    "Watch it with singularity handling on: the lock lights, the escape, the torque bars staying green.",
    "A light comes on at its bound and n′ counts the directions still controlled (6 minus the lit locks). \
     With blending on the law starts acting at 1.5× the bound, before the light: the percentage beside each \
     light is how much of that lock's treatment the law applies now.",
    "Untick Singularity handling and load it again: with the torque limit off, the bars and the status \
     strip turn red when the plain law asks for more torque than the motors have.",
    "Tick A/B to run both at once: the red translucent arm is the one without handling.",
    "Change gains, bounds or velocity limits under Settings; the address bar keeps a link to what you see.",
];

/// The speeds the + and − keys step through (simulated seconds per real second).
const SPEEDS: [f64; 7] = [0.1, 0.25, 0.5, 1.0, 2.0, 3.0, 4.0];

/// The scenario a digit key loads: `code` is the key's position ("Digit1" … "Digit0"), whatever the
/// keyboard layout prints there; 1 – 9 and 0 load scenarios 1 – 10, and with Shift 1 – 3 load 11 – 13.
fn scenario_for_key(code: &str, shift: bool) -> Option<&'static str> {
    let digit: usize = code.strip_prefix("Digit")?.parse().ok()?;
    let n = match (digit, shift) {
        (0, false) => 10,
        (d, false) => d,
        (d @ 1..=9, true) => 10 + d,
        _ => return None,
    };
    Some(puma_core::presets::presets().get(n - 1)?.name)
}

/// What key `key` (at position `code`, Shift held or not) asks for, with the speed now `speed`.
fn command_for_key(key: &str, code: &str, shift: bool, speed: f64) -> Option<Intent> {
    if let Some(name) = scenario_for_key(code, shift) {
        return Some(Intent::Preset(name));
    }
    let step = |up: bool| {
        let next = if up {
            SPEEDS.iter().copied().find(|s| *s > speed + 1e-9).unwrap_or(speed)
        } else {
            SPEEDS.iter().rev().copied().find(|s| *s < speed - 1e-9).unwrap_or(speed)
        };
        Intent::Speed(next)
    };
    Some(match key {
        " " => Intent::TogglePause,
        "." => Intent::Step,
        "r" | "R" => Intent::Restart,
        "f" | "F" => Intent::Mode(Mode::Float),
        "h" | "H" => Intent::Mode(Mode::Hold),
        "j" | "J" => Intent::Mode(Mode::JGoto),
        "g" | "G" => Intent::Mode(Mode::Goto),
        "t" | "T" => Intent::Mode(Mode::Track),
        "v" | "V" => Intent::ResetView,
        "b" | "B" => Intent::Compare(None),
        "p" | "P" => Intent::TogglePanel,
        "+" | "=" => step(true),
        "-" => step(false),
        "?" => Intent::Help(None),
        "Escape" => Intent::Help(Some(false)),
        _ => return None,
    })
}

/// Whether `target` keeps its keys: a field that takes text (a text or number input, a text area, a
/// select, an editable element). A checkbox, a slider or a button does not: after a click the shortcuts
/// still work.
fn is_text_field(target: Option<web_sys::EventTarget>) -> bool {
    let Some(element) = target.and_then(|t| t.dyn_into::<Element>().ok()) else { return false };
    match element.tag_name().as_str() {
        "INPUT" => {
            let kind = element.get_attribute("type").unwrap_or_default().to_ascii_lowercase();
            !matches!(
                kind.as_str(),
                "checkbox" | "radio" | "range" | "button" | "submit" | "reset" | "color" | "file" | "image"
            )
        }
        "TEXTAREA" | "SELECT" => true,
        _ => {
            element.has_attribute("contenteditable")
                || element.closest("[contenteditable]").ok().flatten().is_some()
        }
    }
}

/// The help overlay and the speed the + and − keys step from.
pub(super) struct Keyboard {
    help: Option<Element>,
    speed: Rc<Cell<f64>>,
}

impl Keyboard {
    /// The keyboard shortcuts (on the document, ignored while typing in a text field or with a modifier held)
    /// and the help overlay that lists them.
    pub(super) fn new(d: &Document, events: &mut Events) -> Self {
        let speed = Rc::new(Cell::new(1.0));
        let Some(body) = d.body() else { return Self { help: None, speed } };
        let help = element(d, "div", "help", "");
        help.set_id("help");
        help.set_attribute("role", "dialog").ok();
        help.set_attribute("aria-modal", "false").ok();
        help.set_attribute("aria-labelledby", "help-title").ok();
        help.set_attribute("hidden", "").ok();
        let title = element(d, "h2", "", "Keyboard shortcuts");
        title.set_id("help-title");
        append(&help, &title);
        let table = element(d, "table", "", "");
        for (key, what) in SHORTCUTS {
            let row = element(d, "tr", "", "");
            let k = element(d, "td", "", "");
            append(&k, &element(d, "kbd", "", key));
            append(&row, &k);
            append(&row, &element(d, "td", "", what));
            append(&table, &row);
        }
        append(&help, &table);
        append(&help, &element(d, "h2", "", "Doing the lab"));
        let steps = element(d, "ol", "steps", "");
        for step in LAB_STEPS {
            append(&steps, &element(d, "li", "", step));
        }
        append(&help, &steps);
        let close = element(d, "button", "", "Close");
        close.set_attribute("type", "button").ok();
        close.set_attribute("data-action", "close-help").ok();
        let footer = element(d, "div", "help-close", "");
        append(&footer, &close);
        append(&help, &footer);
        events.listen(&close, "click", |_| Some(Intent::Help(Some(false))));
        body.append_child(&help).ok();
        if let Some(button) = d.get_element_by_id("help-button") {
            events.listen(&button, "click", |_| Some(Intent::Help(None)));
        }
        if let Some(button) = d.get_element_by_id("panel-toggle") {
            events.listen(&button, "click", |_| Some(Intent::TogglePanel));
        }
        let key_speed = Rc::clone(&speed);
        let document: Element = d.document_element().expect("document element");
        events.listen(&document, "keydown", move |e| {
            let e: &web_sys::KeyboardEvent = e.dyn_ref()?;
            if e.ctrl_key() || e.meta_key() || e.alt_key() || (e.repeat() && e.key() != ".") {
                return None;
            }
            if is_text_field(e.target()) {
                return None;
            }
            let command = command_for_key(&e.key(), &e.code(), e.shift_key(), key_speed.get())?;
            e.prevent_default();
            Some(command)
        });
        // Space on a focused checkbox or button would tick or press it on key-up, on top of pausing.
        events.listen(&document, "keyup", |e| {
            let e: &web_sys::KeyboardEvent = e.dyn_ref()?;
            if e.key() == " " && !is_text_field(e.target()) {
                e.prevent_default();
            }
            None
        });
        Self { help: Some(help), speed }
    }

    /// Records the simulation speed (for the + and − keys).
    pub(super) fn set_speed(&self, speed: f64) {
        self.speed.set(speed);
    }

    /// Collapses the panel (the view takes the whole width) or expands it again.
    pub(super) fn toggle_panel(&self, document: &Document) {
        let Some(body) = document.body() else { return };
        let collapsed = body.get_attribute("data-panel").as_deref() == Some("collapsed");
        body.set_attribute("data-panel", if collapsed { "open" } else { "collapsed" }).ok();
        if let Some(button) = document.get_element_by_id("panel-toggle") {
            button.set_attribute("aria-expanded", if collapsed { "true" } else { "false" }).ok();
            button.set_text_content(Some(if collapsed { "Hide panel" } else { "Show panel" }));
        }
    }

    /// Shows, hides or toggles the keyboard help.
    pub(super) fn help(&self, show: Option<bool>) {
        if let Some(help) = &self.help {
            let show = show.unwrap_or_else(|| help.has_attribute("hidden"));
            if show {
                help.remove_attribute("hidden").ok()
            } else {
                help.set_attribute("hidden", "").ok()
            };
        }
    }
}
