//! The Run section: pause (pressed while paused), single step, reset and the speed field.

use super::{Events, Intent, append, element, flag, number_input, section};
use puma_core::session::SPEED_RANGE;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlInputElement};

/// The run controls and what they last showed.
pub(super) struct RunControls {
    pause_button: Element,
    speed_input: Option<HtmlInputElement>,
    shown: Option<(bool, f64)>,
}

impl RunControls {
    pub(super) fn new(d: &Document, root: &Element, events: &mut Events) -> Self {
        let run = section(d, root, "Run");
        let row = element(d, "div", "row", "");
        let mut pause_button = None;
        for (label, action, title) in [
            ("Pause", "pause", "Pause or run the simulation"),
            ("Step", "step", "Advance one servo tick"),
            ("Reset", "reset", "Back to the home pose"),
        ] {
            let b = element(d, "button", "", label);
            b.set_attribute("data-action", action).ok();
            b.set_attribute("title", title).ok();
            b.set_attribute("type", "button").ok();
            append(&row, &b);
            if action == "pause" {
                b.set_attribute("aria-pressed", "false").ok();
                pause_button = Some(b.clone());
            }
            events.listen(&b, "click", move |_| match action {
                "pause" => Some(Intent::TogglePause),
                "step" => Some(Intent::Step),
                _ => Some(Intent::Reset),
            });
        }
        append(&run, &row);
        let (speed_row, speed) = number_input(d, "speed", "Speed", "×", SPEED_RANGE, 1.0);
        append(&run, &speed_row);
        events.listen(&speed, "change", |e| {
            let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
            let (min, max) = SPEED_RANGE;
            input.value().parse::<f64>().ok().filter(|x| (min..=max).contains(x)).map(Intent::Speed)
        });
        Self {
            pause_button: pause_button.expect("pause button"),
            speed_input: speed.dyn_into().ok(),
            shown: None,
        }
    }

    /// Shows whether the simulation is paused and its speed (each only when it changed).
    pub(super) fn show(&mut self, paused: bool, speed: f64) {
        let (was_paused, was_speed) = self.shown.unzip();
        if was_paused != Some(paused) {
            self.pause_button.set_attribute("aria-pressed", flag(paused)).ok();
            self.pause_button.set_text_content(Some(if paused { "Run" } else { "Pause" }));
        }
        if was_speed != Some(speed)
            && self.shown.is_some()
            && let Some(input) = &self.speed_input
        {
            input.set_value(&speed.to_string());
        }
        self.shown = Some((paused, speed));
    }
}
