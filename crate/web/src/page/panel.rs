//! The lab panel (the course GUI): one widget per section (run controls, modes, singularities, state,
//! plots, joint goal, scenarios, settings), the status strip and the keyboard. This module alone owns the
//! panel's DOM. Its listeners only queue `Intent`s; the frame loop turns each into a command for the
//! `Session` (`Panel::command`), and each frame the panel reads the session back (`Panel::update`). The
//! panel never changes the lab itself.

use super::plots::Plots;
use puma_core::control::modes::Mode;
use puma_core::decimal::parse_f64;
use puma_core::math::Joints;
use puma_core::session::{Command, Session};
use puma_core::settings::{Access, Field, Settings};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{Document, Element};

mod banner;
mod goal;
mod guide;
mod hud;
mod joint_goal;
mod keys;
mod legend;
mod locks;
mod method;
mod modes;
mod readouts;
mod run;
mod scenarios;
mod settings_form;
mod tabs;
mod written;

/// What a panel control (or key) asked for, as the DOM event gave it.
#[derive(Clone, Debug)]
pub enum Intent {
    Mode(Mode),
    /// A numeric setting (one joint's entry of a six-vector, or all of it), as typed.
    Number(&'static Field, Option<usize>, String),
    /// A boolean setting.
    Flag(&'static Field, bool),
    Preset(&'static str),
    /// One joint of the joint goal \[rad\].
    JointGoal(usize, f64),
    /// One entry of the typed goal (x, y, z \[m\], roll, pitch, yaw \[°\], by index), as typed.
    Goal(usize, String),
    Reset,
    TogglePause,
    Step,
    Speed(f64),
    ResetView,
    /// Show (true), hide (false) or toggle (None) the keyboard help.
    Help(Option<bool>),
    /// Switch the A/B comparison arm on (true), off (false) or over (None).
    Compare(Option<bool>),
    /// Collapse or expand the panel (the view takes the whole width).
    TogglePanel,
    /// Show tab i of `tabs::TABS` (and move the focus to its button when true).
    Tab(usize, bool),
    /// Clear the lab steps' ticks.
    GuideStartOver,
    /// Hide the first-visit hint for good.
    DismissHint,
    /// Load the scenario the lab was last loaded from again (the home pose when none).
    Restart,
    /// Pause and make a link to the moment on screen.
    ShareMoment,
}

/// What the panel asks of the page, for one intent.
#[derive(Clone, Debug)]
pub enum Emitted {
    /// A command for the session.
    Session(Command),
    /// New settings from a settings control; the page applies them and hands the outcome back with
    /// `Panel::settings_applied`. `reason` names the control whose reason line shows a refusal.
    Settings { settings: Box<Settings>, reason: Option<&'static str> },
    /// A typed goal; the page sets it and hands the outcome back with `Panel::goal_applied`.
    Goal(puma_core::control::Pose),
    /// Put the camera back where it started.
    ResetView,
    /// Pause, and hand the page's link to this moment back with `Panel::moment_shared`.
    ShareMoment,
}

/// The panel's event listeners and the intents they queue.
pub(super) struct Events {
    intents: Rc<RefCell<Vec<Intent>>>,
    listeners: Vec<Closure<dyn FnMut(web_sys::Event)>>,
}

impl Events {
    /// Listens for `event` on `target`, queueing the intent `make` reads from it (if any).
    fn listen(
        &mut self,
        target: &Element,
        event: &str,
        make: impl Fn(&web_sys::Event) -> Option<Intent> + 'static,
    ) {
        let intents = Rc::clone(&self.intents);
        let listener = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
            if let Some(intent) = make(&e) {
                intents.borrow_mut().push(intent);
            }
        });
        target.add_event_listener_with_callback(event, listener.as_ref().unchecked_ref()).expect("listen");
        self.listeners.push(listener);
    }
}

/// The panel: one widget per section, and the listeners that keep them alive.
pub struct Panel {
    document: Document,
    events: Events,
    run: run::RunControls,
    modes: modes::ModeButtons,
    locks: locks::Singularities,
    readouts: readouts::Readouts,
    /// The live plots, when the page can draw 2D canvases.
    plots: Option<Plots>,
    joint_goal: joint_goal::JointGoal,
    goal: goal::GoalForm,
    scenarios: scenarios::Scenarios,
    settings: settings_form::SettingsForm,
    keys: keys::Keyboard,
    tabs: tabs::Tabs,
    guide: guide::Guide,
    method: method::Method,
    /// The status strip over the 3D view, when the page has a `.stage`.
    hud: Option<hud::Hud>,
    /// The banner over the view while the lab has stopped, when the page has a `.stage`.
    banner: Option<banner::Banner>,
    /// Each joint's peak torque demand since the bars were last written, and which part of the readouts
    /// the next frame writes (0 to `READOUT_EVERY` − 1).
    pending_peak: Joints,
    frames_since_readout: u32,
    /// Whether this frame's `draw_plots` redraws the plots (set by `update` in their turn).
    plots_due: bool,
    /// Readout refreshes since the panel was built (the Method tab's terms are written every
    /// `METHOD_EVERY` of them).
    method_frames: u32,
}

/// The Method tab's terms are rewritten every this many readout refreshes (about four times a second):
/// often enough to follow the arm, slowly enough to read, and marked while they change.
const METHOD_EVERY: u32 = 4;

/// The numeric readouts, the bars (with the status strip), the plots and the A/B line are each rewritten
/// every this many frames (about 15 times a second, as fast as numbers can be read), one of them per frame;
/// the lights and the mode buttons follow every frame. Text written every frame made the page re-lay-out
/// and re-raster the panel each frame, which on a software rasteriser was a third of the frame's
/// main-thread time.
const READOUT_EVERY: u32 = 4;

impl core::fmt::Debug for Panel {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Panel").finish_non_exhaustive()
    }
}

fn element(document: &Document, tag: &str, class: &str, text: &str) -> Element {
    let e = document.create_element(tag).expect("create element");
    if !class.is_empty() {
        e.set_class_name(class);
    }
    if !text.is_empty() {
        e.set_text_content(Some(text));
    }
    e
}

fn append(parent: &Element, child: &Element) {
    parent.append_child(child).expect("append");
}

/// A titled section appended to `root`.
fn section(document: &Document, root: &Element, title: &str) -> Element {
    let section = element(document, "section", "", "");
    append(&section, &element(document, "h2", "", title));
    append(root, &section);
    section
}

/// A labelled number input with its unit and range shown, and a place for a refusal's reason.
fn number_input(
    d: &Document,
    name: &str,
    label: &str,
    unit: &str,
    (min, max): (f64, f64),
    value: f64,
) -> (Element, Element) {
    let row = element(d, "label", "number", "");
    append(&row, &element(d, "span", "name", label));
    let input = d.create_element("input").expect("input");
    input.set_attribute("type", "number").ok();
    input.set_attribute("step", "any").ok();
    input.set_attribute("min", &min.to_string()).ok();
    input.set_attribute("max", &max.to_string()).ok();
    input.set_attribute("value", &value.to_string()).ok();
    input.set_attribute("aria-label", &format!("{label} [{unit}], {min} to {max}")).ok();
    input.set_id(&format!("setting-{name}"));
    append(&row, &input);
    append(&row, &element(d, "span", "unit", &format!("{unit} ({min} – {max})")));
    let reason = element(d, "span", "reason", "");
    reason.set_attribute("data-reason", name).ok();
    reason.set_attribute("role", "alert").ok();
    append(&row, &reason);
    (row, input)
}

/// The law an arm runs, as the A/B line and the status strip name it: "handling on" or "handling off".
fn arm_law(lab: &puma_core::lab::Lab) -> &'static str {
    if lab.settings().singularity_handling { "handling on" } else { "handling off" }
}

/// "true" or "false", for `aria-pressed`, `data-active` and the like.
fn flag(on: bool) -> &'static str {
    if on { "true" } else { "false" }
}

impl Panel {
    /// Builds the panel inside the element `#panel`; `None` when the page has none.
    pub fn new(document: &Document) -> Option<Self> {
        let root = document.get_element_by_id("panel")?;
        let d = document;
        let mut events = Events { intents: Rc::new(RefCell::new(Vec::new())), listeners: Vec::new() };
        let tabs = tabs::Tabs::new(d, &root, &mut events);
        // The Run tab keeps the experiment together: the steps, the scenarios, the switches, the lights and
        // the torque plot first (in view without scrolling), then the run controls, modes, state and goals.
        let run_tab = tabs.panel("run");
        let guide = guide::Guide::new(d, run_tab, &mut events);
        let scenarios = scenarios::Scenarios::new(d, run_tab, &mut events);
        let switches = element(d, "div", "switches", "");
        switches.set_attribute("data-switches", "").ok();
        append(run_tab, &switches);
        let locks = locks::Singularities::new(d, run_tab);
        let plots = Plots::new(d, &section(d, run_tab, "Plots (last 10 s)"));
        let run = run::RunControls::new(d, run_tab, &mut events);
        let modes = modes::ModeButtons::new(d, run_tab, &mut events);
        let readouts = readouts::Readouts::new(d, run_tab);
        let joint_goal = joint_goal::JointGoal::new(d, run_tab, &mut events);
        let goal = goal::GoalForm::new(d, run_tab, &mut events);
        legend::legend(d, run_tab);
        let settings = settings_form::SettingsForm::new(d, tabs.panel("settings"), &switches, &mut events);
        let code_tab = tabs.panel("code");
        let code = element(d, "div", "", "");
        code.set_id("code-tab");
        append(
            &code,
            &element(
                d,
                "p",
                "measures",
                "Here you will write the handout's three functions (GetNonsingularSelection, GetEscapeTorque, \
                 OpDynamics) in JavaScript, run them on the arm and see how they grade.",
            ),
        );
        append(code_tab, &code);
        let method = method::Method::new(d, tabs.panel("method"));
        let keys = keys::Keyboard::new(d, &mut events);
        let hud = hud::Hud::new(d);
        let banner = banner::Banner::new(d, &mut events);
        Some(Panel {
            document: document.clone(),
            events,
            run,
            modes,
            locks,
            readouts,
            plots,
            joint_goal,
            goal,
            scenarios,
            settings,
            keys,
            tabs,
            guide,
            method,
            hud,
            banner,
            pending_peak: Joints::zeros(),
            frames_since_readout: 0,
            plots_due: false,
            method_frames: 0,
        })
    }

    /// The intents queued since the last frame, oldest first.
    pub fn take_intents(&mut self) -> Vec<Intent> {
        std::mem::take(&mut *self.events.intents.borrow_mut())
    }

    /// What `intent` asks of the page, read against the session as it is now (after the intents before
    /// it). The panel's own intents (the help, collapsing the panel) and a number that does not parse
    /// are handled here and ask nothing.
    pub fn command(&mut self, intent: Intent, session: &Session) -> Option<Emitted> {
        let lab = session.lab();
        Some(match intent {
            Intent::Mode(mode) => Emitted::Session(Command::SetMode(mode)),
            Intent::Number(f, index, text) => {
                let mut next = *lab.settings();
                match parse_f64(text.trim()) {
                    Some(x) if x.is_finite() => {
                        if !f.set_number(&mut next, index, x) {
                            return None;
                        }
                        Emitted::Settings { settings: Box::new(next), reason: Some(f.name) }
                    }
                    _ => {
                        self.settings_applied(
                            Some(f.name),
                            Err(format!("'{text}' is not a number")),
                            lab.settings(),
                        );
                        return None;
                    }
                }
            }
            Intent::Flag(f, value) => {
                let Access::Flag(_, set) = f.access else { return None };
                let mut next = *lab.settings();
                *set(&mut next) = value;
                Emitted::Settings { settings: Box::new(next), reason: None }
            }
            Intent::JointGoal(i, value) => {
                let mut goal = *lab.joint_goal();
                goal[i] = value;
                Emitted::Session(Command::SetJointGoal(goal))
            }
            Intent::Goal(i, text) => match parse_f64(text.trim()) {
                Some(x) if x.is_finite() => {
                    let mut entries = goal::entries(lab.goal());
                    entries[i] = x;
                    Emitted::Goal(goal::pose_of(entries))
                }
                _ => {
                    let reason = if text.trim().is_empty() {
                        format!("{} is empty: type a number", goal::name(i))
                    } else {
                        format!("'{text}' is not a number")
                    };
                    self.goal.applied(Err(reason), lab.goal());
                    return None;
                }
            },
            Intent::Preset(name) => Emitted::Session(Command::LoadPreset(name)),
            Intent::Reset => Emitted::Session(Command::Reset(None)),
            Intent::Restart => match lab.preset() {
                Some(name) => Emitted::Session(Command::LoadPreset(name)),
                None => Emitted::Session(Command::Reset(None)),
            },
            Intent::TogglePause => Emitted::Session(Command::Pause(None)),
            Intent::Step => Emitted::Session(Command::Step),
            Intent::Speed(speed) => Emitted::Session(Command::SetSpeed(speed)),
            Intent::Compare(on) => Emitted::Session(Command::Compare(on)),
            Intent::ResetView => Emitted::ResetView,
            Intent::ShareMoment => Emitted::ShareMoment,
            Intent::Help(show) => {
                self.keys.help(show);
                return None;
            }
            Intent::TogglePanel => {
                self.keys.toggle_panel(&self.document);
                return None;
            }
            Intent::Tab(i, focus) => {
                self.tabs.select(i, focus);
                return None;
            }
            Intent::GuideStartOver => {
                self.guide.start_over();
                return None;
            }
            Intent::DismissHint => {
                self.guide.dismiss_hint();
                return None;
            }
        })
    }

    /// Shows how settings from a control fared: the refusal's reason in `reason`'s line (cleared when
    /// accepted), and what the lab now has in every control (the old value after a refusal; all six after
    /// a per-joint change).
    pub fn settings_applied(
        &mut self,
        reason: Option<&'static str>,
        result: Result<(), String>,
        now: &Settings,
    ) {
        if let Some(name) = reason {
            self.settings.reason(&self.document, name, result.as_ref().err().map_or("", String::as_str));
        }
        self.settings.show(&self.document, now);
    }

    /// Shows the link to the moment just shared.
    pub fn moment_shared(&self, url: &str) {
        self.run.show_share(url);
    }

    /// Shows how a typed goal fared: the refusal's reason under the fields (cleared when accepted), and
    /// after a refusal the goal the lab `kept` back in the fields.
    pub fn goal_applied(&mut self, result: Result<(), String>, kept: &puma_core::control::Pose) {
        self.goal.applied(result, kept);
    }

    /// Shows the session's state: every frame the mode buttons, the lock lights and the run controls (each
    /// only when it changed); every `READOUT_EVERY` frames the readouts, the torque bars, the plots (drawn
    /// by `draw_plots` right after) and the A/B line, one of them per frame. The bars show each joint's peak demand over the frames since they
    /// were last written, red when it exceeds the limit with the limit switch off (the handout's basic
    /// test failing, visibly).
    pub fn update(&mut self, session: &Session) {
        let lab = session.lab();
        self.modes.show(lab.mode());
        let locks = lab.locks();
        self.locks.show_lights([locks.head, locks.elbow, locks.wrist], lab.ticks());
        self.run.show(session.paused(), session.speed());
        self.keys.set_speed(session.speed());
        self.scenarios.show_comparing(session.comparison().is_some());
        self.scenarios.show_loaded(lab.preset());
        let frame_peak = session.peak();
        self.pending_peak =
            self.pending_peak.zip_map(frame_peak, |p, t| if t.abs() > p.abs() { t } else { p });
        match self.frames_since_readout {
            0 => {
                self.settings.follow(&self.document, lab.settings());
                self.joint_goal.show(lab.joint_goal());
                self.goal.show(&self.document, lab);
                if let Some(banner) = self.banner.as_mut() {
                    banner.show(lab);
                }
                self.locks.show_measures(lab);
                self.readouts.show(lab, session.real_time_factor(), session.paused());
                self.guide.follow(session);
                self.settings.show_blend_note(lab.settings());
            }
            1 => {
                let peak = std::mem::replace(&mut self.pending_peak, Joints::zeros());
                self.readouts.show_bars(lab, &peak);
                if let Some(hud) = self.hud.as_mut() {
                    hud.show(session);
                }
            }
            2 => self.plots_due = true,
            _ => {
                self.scenarios.show_comparison(lab, session.comparison());
                // The Method tab's terms, a few times a second while it shows.
                self.method_frames += 1;
                if self.tabs.showing("method") && self.method_frames.is_multiple_of(METHOD_EVERY) {
                    self.method.show(lab);
                }
            }
        }
        self.frames_since_readout = (self.frames_since_readout + 1) % READOUT_EVERY;
    }

    /// Redraws the plots from the session's history when `update` made this frame theirs.
    pub fn draw_plots(&mut self, session: &Session) {
        if std::mem::take(&mut self.plots_due)
            && let Some(plots) = self.plots.as_mut()
        {
            plots.draw(session.history());
        }
    }

    /// Shows what a shared link held that could not be used (as text, never as HTML), or hides the notice
    /// when nothing was dropped.
    pub fn notice(&self, problems: &[String]) {
        let Some(box_) = self.document.get_element_by_id("notice") else { return };
        if let Some(text) = self.document.get_element_by_id("notice-text") {
            let shown: Vec<&str> = problems.iter().take(6).map(String::as_str).collect();
            let more = problems.len().saturating_sub(shown.len());
            text.set_text_content(Some(&format!(
                "Part of the link was not used, and the defaults were kept for it: {}{}",
                shown.join("; "),
                if more > 0 { format!("; and {more} more") } else { String::new() }
            )));
        }
        if problems.is_empty() {
            box_.set_attribute("hidden", "").ok();
        } else {
            box_.remove_attribute("hidden").ok();
        }
    }

    /// Reads the sizes the panel needs (call at the start of a frame, before any DOM write).
    pub fn measure(&mut self) {
        if let Some(plots) = self.plots.as_mut() {
            plots.measure();
        }
    }
}
