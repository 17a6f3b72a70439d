//! The lab panel (the course GUI): mode buttons, settings, singularity indicators, readouts, presets and
//! the run controls. This module alone owns the panel's DOM. Its listeners only queue `Command`s, which the
//! frame loop applies to the lab; each frame the panel then reads the lab's state back (one-way).

use puma_core::control::modes::Mode;
use puma_core::lab::Lab;
use puma_core::model::puma560::{Q_MAX, Q_MIN};
use puma_core::model::singularity_functions::SingularityFunctions;
use puma_core::settings::{Field, Settings};
use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{Document, Element, HtmlElement, HtmlInputElement};

mod hud;
mod keys;
mod settings_form;

/// What a panel control asks for.
#[derive(Clone, Debug)]
pub enum Command {
    Mode(Mode),
    /// A numeric setting (one joint's entry of a six-vector, or all of it), as typed.
    Number(&'static Field, Option<usize>, String),
    /// A boolean setting.
    Flag(&'static Field, bool),
    Preset(&'static str),
    /// One joint of the joint goal [rad].
    JointGoal(usize, f64),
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
}

/// The panel: its elements and the listeners that keep them alive.
pub struct Panel {
    document: Document,
    commands: Rc<RefCell<Vec<Command>>>,
    listeners: Vec<Closure<dyn FnMut(web_sys::Event)>>,
    readout: Element,
    bars: Vec<(HtmlElement, Element)>,
    /// The keyboard help overlay, the speed field and the speed the keys step from.
    help: Option<Element>,
    speed_input: Option<HtmlInputElement>,
    speed: Rc<std::cell::Cell<f64>>,
    /// The status strip over the 3D view (mode, time, lock chips, peak torque ratio), so that what matters
    /// stays in sight while the panel is scrolled to the settings.
    hud: Option<(Element, Vec<Element>, Element)>,
    /// The A/B checkbox and the line that compares B with A.
    compare: Option<(HtmlInputElement, Element)>,
    /// The pause button (pressed while paused).
    pause_button: Option<Element>,
    /// The settings the controls last showed.
    shown_settings: Option<Settings>,
    /// Each joint's q and q̇ cells.
    joint_readouts: Vec<(Element, Element)>,
    /// The mode buttons, the three lock lights and the measures line, kept so that a frame touches the DOM
    /// only where something changed.
    mode_buttons: Vec<(Mode, Element)>,
    lights: Vec<Element>,
    measures: Option<Element>,
    shown: (Option<Mode>, [bool; 3]),
    /// The joint-goal sliders and their value labels, and the goal they last showed.
    joint_goal: Vec<(HtmlInputElement, Element)>,
    shown_joint_goal: Option<puma_core::math::Joints>,
    /// Readout refreshes each bar stays red after its joint's demand exceeded the limit (a peak hold, so
    /// that a one-tick spike is seen).
    red_hold: [u32; 6],
    /// Each joint's peak torque demand since the bars were last written, and which part of the readouts
    /// the next frame writes (0 to `READOUT_EVERY` − 1).
    pending_peak: puma_core::math::Joints,
    frames_since_readout: u32,
    /// The live plots, when the page can draw 2D canvases.
    plots: Option<super::plots::Plots>,
    paused: bool,
}

/// How many readout refreshes a bar stays red after an exceedance (about a second).
const RED_HOLD_REFRESHES: u32 = 8;
/// The numeric readouts, the bars (with the status strip), the plots and the A/B line are each rewritten
/// every this many frames (about 15 times a second, as fast as numbers can be read), one of them per frame;
/// the lights and the mode buttons follow every frame. Text written every frame made the page re-lay-out
/// and re-raster the panel each frame, which on a software rasteriser was a third of the frame's
/// main-thread time.
const READOUT_EVERY: u32 = 4;

impl core::fmt::Debug for Panel {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Panel").field("paused", &self.paused).finish_non_exhaustive()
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

impl Panel {
    /// Builds the panel inside the element `#panel`; `None` when the page has none.
    pub fn new(document: &Document) -> Option<Self> {
        let root = document.get_element_by_id("panel")?;
        let mut panel = Panel {
            document: document.clone(),
            commands: Rc::new(RefCell::new(Vec::new())),
            listeners: Vec::new(),
            readout: element(document, "div", "readout", ""),
            bars: Vec::new(),
            joint_readouts: Vec::new(),
            shown_settings: None,
            help: None,
            speed_input: None,
            speed: Rc::new(std::cell::Cell::new(1.0)),
            pause_button: None,
            compare: None,
            hud: None,
            mode_buttons: Vec::new(),
            lights: Vec::new(),
            measures: None,
            shown: (None, [false; 3]),
            joint_goal: Vec::new(),
            shown_joint_goal: None,
            red_hold: [0; 6],
            pending_peak: puma_core::math::Joints::zeros(),
            frames_since_readout: 0,
            plots: None,
            paused: false,
        };
        panel.build(&root);
        panel.build_keyboard();
        panel.build_hud();
        Some(panel)
    }

    fn listen(
        &mut self,
        target: &Element,
        event: &str,
        make: impl Fn(&web_sys::Event) -> Option<Command> + 'static,
    ) {
        let commands = Rc::clone(&self.commands);
        let listener = Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
            if let Some(command) = make(&e) {
                commands.borrow_mut().push(command);
            }
        });
        target.add_event_listener_with_callback(event, listener.as_ref().unchecked_ref()).expect("listen");
        self.listeners.push(listener);
    }

    fn section(&self, root: &Element, title: &str) -> Element {
        let section = element(&self.document, "section", "", "");
        append(&section, &element(&self.document, "h2", "", title));
        append(root, &section);
        section
    }

    fn build(&mut self, root: &Element) {
        let d = self.document.clone();
        // Run controls.
        let run = self.section(root, "Run");
        let row = element(&d, "div", "row", "");
        for (label, action, title) in [
            ("Pause", "pause", "Pause or run the simulation"),
            ("Step", "step", "Advance one servo tick"),
            ("Reset", "reset", "Back to the home pose"),
        ] {
            let b = element(&d, "button", "", label);
            b.set_attribute("data-action", action).ok();
            b.set_attribute("title", title).ok();
            b.set_attribute("type", "button").ok();
            append(&row, &b);
            if action == "pause" {
                b.set_attribute("aria-pressed", "false").ok();
                self.pause_button = Some(b.clone());
            }
            self.listen(&b, "click", move |_| match action {
                "pause" => Some(Command::TogglePause),
                "step" => Some(Command::Step),
                _ => Some(Command::Reset),
            });
        }
        append(&run, &row);
        let speed = self.number_input("speed", "Speed", "×", (0.1, 4.0), 1.0);
        append(&run, &speed.0);
        self.speed_input = speed.1.clone().dyn_into().ok();
        self.listen(&speed.1, "change", |e| {
            let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
            input.value().parse::<f64>().ok().filter(|x| (0.1..=4.0).contains(x)).map(Command::Speed)
        });

        // Modes.
        let modes = self.section(root, "Controller mode");
        let grid = element(&d, "div", "grid", "");
        for mode in Mode::ALL {
            let b = element(&d, "button", "mode", mode.name());
            b.set_attribute("data-mode", mode.name()).ok();
            b.set_attribute("type", "button").ok();
            b.set_attribute("aria-pressed", "false").ok();
            append(&grid, &b);
            self.listen(&b, "click", move |_| Some(Command::Mode(mode)));
            self.mode_buttons.push((mode, b));
        }
        append(&modes, &grid);

        // Singularities.
        let sing = self.section(root, "Singularities");
        for (name, label) in [("head", "HEAD LOCK"), ("elbow", "ELBOW LOCK"), ("wrist", "WRIST LOCK")] {
            let light = element(&d, "div", "light", label);
            light.set_attribute("data-singularity", name).ok();
            light.set_attribute("data-active", "false").ok();
            light.set_attribute("role", "status").ok();
            append(&sing, &light);
            self.lights.push(light);
        }
        let measures = element(&d, "div", "measures", "");
        measures.set_id("singularity-measures");
        append(&sing, &measures);
        self.measures = Some(measures);

        // Readouts: a line of time and pose, then one row per joint with q, q̇ and the torque bar.
        let state = self.section(root, "State");
        append(&state, &self.readout);
        let header = element(&d, "div", "bar-row header", "");
        for text in ["", "q [°]", "q̇ [°/s]", "|τ| / limit", "τ [N·m]"] {
            append(&header, &element(&d, "span", "", text));
        }
        append(&state, &header);
        for i in 0..6 {
            let row = element(&d, "div", "bar-row", "");
            append(&row, &element(&d, "span", "bar-label", &format!("{}", i + 1)));
            let q = element(&d, "span", "num", "");
            let dq = element(&d, "span", "num", "");
            append(&row, &q);
            append(&row, &dq);
            let track = element(&d, "div", "bar-track", "");
            let bar: HtmlElement = element(&d, "div", "bar", "").dyn_into().expect("div");
            bar.set_attribute("data-torque-bar", &(i + 1).to_string()).ok();
            bar.set_attribute("role", "meter").ok();
            bar.set_attribute("aria-label", &format!("joint {} torque demand over its limit", i + 1)).ok();
            append(&track, &bar);
            append(&row, &track);
            let value = element(&d, "span", "bar-value num", "");
            append(&row, &value);
            append(&state, &row);
            self.bars.push((bar, value));
            self.joint_readouts.push((q, dq));
        }

        // Live plots.
        let plots = self.section(root, "Plots (last 10 s)");
        self.plots = super::plots::Plots::new(&d, &plots);

        // Joint goal (the joint-space modes' goal), one slider per joint over its range.
        let goal = self.section(root, "Joint goal");
        for i in 0..6 {
            let row = element(&d, "label", "slider", "");
            append(&row, &element(&d, "span", "name", &format!("q{}", i + 1)));
            let input: HtmlInputElement =
                d.create_element("input").expect("input").dyn_into().expect("input");
            input.set_type("range");
            input.set_attribute("min", &Q_MIN[i].to_string()).ok();
            input.set_attribute("max", &Q_MAX[i].to_string()).ok();
            // Continuous: a fixed step would snap values to the range's minimum plus multiples of it.
            input.set_attribute("step", "any").ok();
            input.set_attribute("data-joint-goal", &i.to_string()).ok();
            input.set_attribute("aria-label", &format!("joint {} goal [rad]", i + 1)).ok();
            append(&row, &input);
            let value = element(&d, "span", "unit", "");
            append(&row, &value);
            append(&goal, &row);
            self.listen(&input, "input", move |e| {
                let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
                input.value().parse::<f64>().ok().map(|x| Command::JointGoal(i, x))
            });
            self.joint_goal.push((input, value));
        }

        // Presets.
        let presets = self.section(root, "Scenarios");
        let grid = element(&d, "div", "grid", "");
        for preset in puma_core::presets::presets() {
            let b = element(&d, "button", "preset", preset.name);
            b.set_attribute("data-preset", preset.name).ok();
            b.set_attribute("title", preset.description).ok();
            b.set_attribute("type", "button").ok();
            append(&grid, &b);
            let name = preset.name;
            self.listen(&b, "click", move |_| Some(Command::Preset(name)));
        }
        append(&presets, &grid);
        let wrapper = element(&d, "label", "flag", "");
        let compare: HtmlInputElement = d.create_element("input").expect("input").dyn_into().expect("input");
        compare.set_type("checkbox");
        compare.set_attribute("data-compare", "").ok();
        append(&wrapper, &compare);
        append(
            &wrapper,
            &element(&d, "span", "", "A/B: also run a translucent red arm with singularity handling off"),
        );
        append(&presets, &wrapper);
        self.listen(&compare, "change", |e| {
            let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
            Some(Command::Compare(Some(input.checked())))
        });
        let readout = element(&d, "div", "measures", "");
        readout.set_id("comparison-readout");
        append(&presets, &readout);
        self.compare = Some((compare, readout));

        self.build_settings(root);
    }

    /// Shows whether the A/B comparison is on (the key and the checkbox both switch it).
    pub fn set_comparing(&self, on: bool) {
        if let Some((input, readout)) = &self.compare {
            input.set_checked(on);
            if !on {
                readout.set_text_content(None);
            }
        }
    }

    /// The line comparing B (handling off) with A: peak torque ratio and distance to the goal.
    fn write_comparison(&self, a: &Lab, b: Option<&Lab>) {
        let (Some((_, readout)), Some(b)) = (&self.compare, b) else { return };
        let distance = |lab: &Lab| (lab.state().pose.position - lab.goal().position).norm();
        readout.set_text_content(Some(&format!(
            "handling on (solid): peak torque ratio {:.2}, {:.3} m from the goal · handling off (red): {:.2}, {:.3} m{}",
            a.state().torque_ratio_peak,
            distance(a),
            b.state().torque_ratio_peak,
            distance(b),
            if b.state().diverged { " (diverged)" } else { "" },
        )));
    }

    /// Records the simulation speed (for the + and − keys and the speed field).
    pub fn set_speed(&self, speed: f64) {
        self.speed.set(speed);
        if let Some(input) = &self.speed_input {
            input.set_value(&speed.to_string());
        }
    }

    /// A labelled number input with its unit and range shown, and a place for a refusal's reason.
    fn number_input(
        &self,
        name: &str,
        label: &str,
        unit: &str,
        (min, max): (f64, f64),
        value: f64,
    ) -> (Element, Element) {
        let d = &self.document;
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

    /// The commands queued since the last frame.
    pub fn take_commands(&mut self) -> Vec<Command> {
        std::mem::take(&mut *self.commands.borrow_mut())
    }

    /// Shows the lab's state: every frame the mode buttons and the lock lights (each only when it changed);
    /// every `READOUT_EVERY` frames the joint-goal sliders, the measures, the readouts and the torque bars.
    /// The bars show each joint's peak demand over the frames since they were last written, red when it
    /// exceeds the limit with the limit switch off (the handout's basic test failing, visibly).
    pub fn update(
        &mut self,
        lab: &Lab,
        frame_peak: &puma_core::math::Joints,
        real_time_factor: f64,
        comparison: Option<&Lab>,
    ) {
        let mode = lab.mode();
        let locks = lab.locks();
        let locks = [locks.head, locks.elbow, locks.wrist];
        if self.shown.0 != Some(mode) {
            for (m, button) in &self.mode_buttons {
                button.set_attribute("aria-pressed", if *m == mode { "true" } else { "false" }).ok();
            }
            self.shown.0 = Some(mode);
        }
        if self.shown.1 != locks {
            for (light, active) in self.lights.iter().zip(locks) {
                light.set_attribute("data-active", if active { "true" } else { "false" }).ok();
            }
            self.shown.1 = locks;
        }
        self.pending_peak =
            self.pending_peak.zip_map(frame_peak, |p, t| if t.abs() > p.abs() { t } else { p });
        if let Some(plots) = self.plots.as_mut() {
            plots.push(puma_core::plots::PlotSample::of(lab, frame_peak));
        }
        // One part of the slower readouts per frame, so that no frame pays for all of them.
        match self.frames_since_readout {
            0 => self.write_readouts(lab, real_time_factor),
            1 => {
                let peak = std::mem::replace(&mut self.pending_peak, puma_core::math::Joints::zeros());
                self.write_bars(lab, &peak);
                self.write_hud(lab);
            }
            2 => {
                if let Some(plots) = self.plots.as_mut() {
                    plots.draw();
                }
            }
            _ => self.write_comparison(lab, comparison),
        }
        self.frames_since_readout = (self.frames_since_readout + 1) % READOUT_EVERY;
    }

    /// Writes the numeric readouts: the settings controls (when the settings changed), the joint-goal
    /// sliders, the measures, the state line and each joint's q and q̇.
    fn write_readouts(&mut self, lab: &Lab, real_time_factor: f64) {
        if self.shown_settings != Some(*lab.settings()) {
            self.show_settings(lab.settings());
        }
        let s = lab.state();
        let settings = lab.settings();
        if self.shown_joint_goal != Some(s.joint_goal) {
            for (i, (input, value)) in self.joint_goal.iter().enumerate() {
                input.set_value(&s.joint_goal[i].to_string());
                value.set_text_content(Some(&format!("{:.1}°", s.joint_goal[i].to_degrees())));
            }
            self.shown_joint_goal = Some(s.joint_goal);
        }
        let f = SingularityFunctions::new(&s.q);
        let b = settings.singularity_bound;
        if let Some(m) = &self.measures {
            m.set_text_content(Some(&format!(
                "n′ = {} · head {:+.3} m (bound {}) · elbow {:+.3} m (bound {}) · wrist {:+.3} (bound {})",
                6 - s.singularities.count(),
                f.head,
                b.head,
                f.elbow,
                b.elbow,
                f.wrist,
                b.wrist
            )));
        }
        let p = s.pose.position;
        let o = s.pose.orientation;
        self.readout.set_text_content(Some(&format!(
            "t {:.3} s   ×{:.2} real time{}\nwrist [m]  ({:+.4}, {:+.4}, {:+.4})\nR06 [w x y z] ({:+.3}, {:+.3}, {:+.3}, {:+.3})\npeak torque ratio since reset {:.2}{}",
            s.time,
            real_time_factor,
            if self.paused { "   (paused)" } else { "" },
            p.x,
            p.y,
            p.z,
            o.w,
            o.i,
            o.j,
            o.k,
            s.torque_ratio_peak,
            if s.diverged { format!("\n{}", s.message) } else { String::new() }
        )));
        for (i, (q, dq)) in self.joint_readouts.iter().enumerate() {
            q.set_text_content(Some(&format!("{:.1}", s.q[i].to_degrees())));
            dq.set_text_content(Some(&format!("{:.1}", s.dq[i].to_degrees())));
        }
    }

    /// Writes the torque bars: each joint's peak demand since they were last written, red (held for about a
    /// second) when it exceeded the limit with the limit switch off.
    fn write_bars(&mut self, lab: &Lab, peak: &puma_core::math::Joints) {
        let settings = lab.settings();
        for (i, (bar, value)) in self.bars.iter().enumerate() {
            let ratio = peak[i].abs() / settings.torque_limits[i];
            // A transform, not a width: it changes no layout.
            bar.style().set_property("transform", &format!("scaleX({:.3})", ratio.min(1.0))).ok();
            let hold = &mut self.red_hold[i];
            *hold = if ratio > 1.0 && !settings.torque_limit {
                RED_HOLD_REFRESHES
            } else {
                hold.saturating_sub(1)
            };
            bar.set_attribute("data-over", if *hold > 0 { "true" } else { "false" }).ok();
            value.set_text_content(Some(&format!("{:+.1}", peak[i])));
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

    /// The plots' history, when there are plots.
    pub fn history(&self) -> Option<&puma_core::plots::History> {
        self.plots.as_ref().map(super::plots::Plots::history)
    }

    /// Records whether the simulation is paused (for the readout).
    pub fn set_paused(&mut self, paused: bool) {
        self.paused = paused;
        if let Some(b) = &self.pause_button {
            b.set_attribute("aria-pressed", if paused { "true" } else { "false" }).ok();
            b.set_text_content(Some(if paused { "Run" } else { "Pause" }));
        }
    }
}
