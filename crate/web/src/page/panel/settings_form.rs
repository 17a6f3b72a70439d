//! The Settings section, built from the settings table (`settings::FIELDS`): a checkbox per switch, a
//! number field per number, and for a six-vector one field for all six plus one per joint (or axis);
//! applying what is typed, refusing bad values visibly, and showing settings changed from anywhere.

use super::{Events, Intent, append, element, number_input, section};
use puma_core::settings::{Access, FIELDS, Field, Settings};
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlInputElement};

/// How the per-entry fields of a six-vector setting are named: per joint, or per operational-space axis.
const JOINTS: (&str, [&str; 6]) = ("joint", ["1", "2", "3", "4", "5", "6"]);
const OP_AXES: (&str, [&str; 6]) = ("axis", ["x", "y", "z", "rx", "ry", "rz"]);

/// The switches the experiment turns on and off: on the Run tab, beside the scenarios, not under Settings.
const RUN_FLAGS: [&str; 3] = ["singularityHandling", "singularityBlend", "torqueLimit"];

/// What each setting does, with its unit, for the control's tooltip (and accessible description).
fn help(name: &str) -> &'static str {
    match name {
        "torqueLimit" => {
            "Clamp each motor's torque to its limit (τ limits, N·m). Off: the arm gets whatever the law asks, \
             and the bars turn red where that is more than the motor has (the basic test fails)."
        }
        "singularityHandling" => {
            "Treat the locks in OpDynamics (hold, goto, track): inside a bound, control only the n′ directions \
             still available (S, J_r, Λ_r) and add the escape torque Γ0. Off: the plain law everywhere."
        }
        "singularityBlend" => {
            "Blend the laws smoothly from 1.5× a bound to the bound, so τ never jumps. Off: the handout's \
             hard switching at the flags (τ steps when a lock switches)."
        }
        "rotorInertia" => "Add the motors' rotor inertia to the mass matrix A (the real PUMA's; N·m·s²).",
        "servoRate" => "Servo ticks per simulated second [Hz]: the controller runs once per tick.",
        "kpJoint" => {
            "Joint stiffness of the j modes (jhold, jgoto) [1/s²]; in njhold and njgoto it is N·m/rad."
        }
        "kvJoint" => "Joint damping of the j modes [1/s]; in njhold and njgoto it is N·m·s/rad.",
        "kpOp" => "Operational-space stiffness of hold, goto, track [1/s²] per axis x, y, z, rx, ry, rz.",
        "kvOp" => "Operational-space damping of hold, goto, track [1/s] per axis.",
        "dqMax" => "The joint gotos' speed limit per joint [rad/s].",
        "vMax" => "goto's and track's wrist speed limit [m/s].",
        "wMax" => "goto's and track's angular speed limit [rad/s].",
        "torqueLimits" => "Each motor's torque limit [N·m]: what the bars compare against.",
        "singularityBound.head" => "Head lock is set while the head function is inside this [m].",
        "singularityBound.elbow" => "Elbow lock is set while the elbow function is inside this [m].",
        "singularityBound.wrist" => "Wrist lock is set while |sin q5| is inside this [1].",
        "singularityBlendBand" => {
            "How far beyond a bound the blend starts, as a fraction of the bound (0.5: from 1.5× the bound)."
        }
        "pushStiffness" => "The spring's stiffness when you drag a link of the arm to push it [N/m].",
        _ => "",
    }
}

/// The settings controls (found by their `data-setting` name), the note under the switches, and the
/// settings they last showed.
pub(super) struct SettingsForm {
    shown: Option<Settings>,
    blend_note: Element,
}

impl SettingsForm {
    /// Builds the Settings section in `root`, with the experiment's switches (`RUN_FLAGS`) in `switches`.
    pub(super) fn new(d: &Document, root: &Element, switches: &Element, events: &mut Events) -> Self {
        let d = d.clone();
        // Settings, from the settings table: a checkbox per switch, a number field per number, and for a
        // six-vector one field that sets all six plus, folded away, one per joint (or axis).
        let settings = section(&d, root, "Settings");
        settings.set_attribute("data-setting-section", "").ok();
        let defaults = Settings::default();
        for f in &FIELDS {
            match f.access {
                Access::Flag(get, _) => {
                    let parent = if RUN_FLAGS.contains(&f.name) { switches } else { &settings };
                    let wrapper = element(&d, "label", "flag", "");
                    let input: HtmlInputElement =
                        d.create_element("input").expect("input").dyn_into().expect("input");
                    input.set_type("checkbox");
                    input.set_checked(get(&defaults));
                    input.set_attribute("data-setting", f.name).ok();
                    append(&wrapper, &input);
                    append(&wrapper, &element(&d, "span", "", f.label));
                    input.set_attribute("title", help(f.name)).ok();
                    wrapper.set_attribute("title", help(f.name)).ok();
                    append(parent, &wrapper);
                    events.listen(&input, "change", move |e| {
                        let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
                        Some(Intent::Flag(f, input.checked()))
                    });
                }
                Access::Number(get, _) => {
                    let (row, input) = number_input(&d, f.name, f.label, f.unit, f.range, get(&defaults));
                    input.set_attribute("data-setting", f.name).ok();
                    input.set_attribute("title", help(f.name)).ok();
                    append(&settings, &row);
                    listen_number(events, &input, f, None);
                }
                Access::Six(get, _) => {
                    let (row, input) = number_input(&d, f.name, f.label, f.unit, f.range, get(&defaults)[0]);
                    input
                        .set_attribute(
                            "title",
                            &format!("{} Sets all six; open “per joint” to set one.", help(f.name)),
                        )
                        .ok();
                    input.set_attribute("data-setting", f.name).ok();
                    append(&settings, &row);
                    listen_number(events, &input, f, None);
                    let details = element(&d, "details", "per-joint", "");
                    let axes = if f.name.ends_with("Op") { OP_AXES } else { JOINTS };
                    append(&details, &element(&d, "summary", "", &format!("{} per {}", f.label, axes.0)));
                    let grid = element(&d, "div", "six", "");
                    for (i, axis) in axes.1.iter().enumerate() {
                        let cell = element(&d, "label", "", "");
                        append(&cell, &element(&d, "span", "unit", axis));
                        let input = d.create_element("input").expect("input");
                        input.set_attribute("type", "number").ok();
                        input.set_attribute("step", "any").ok();
                        input.set_attribute("min", &f.range.0.to_string()).ok();
                        input.set_attribute("max", &f.range.1.to_string()).ok();
                        input.set_attribute("value", &get(&defaults)[i].to_string()).ok();
                        let name = format!("{}.{}", f.name, i + 1);
                        input.set_attribute("data-setting", &name).ok();
                        input
                            .set_attribute(
                                "aria-label",
                                &format!(
                                    "{}, {} {axis} [{}], {} to {}",
                                    f.label, axes.0, f.unit, f.range.0, f.range.1
                                ),
                            )
                            .ok();
                        append(&cell, &input);
                        append(&grid, &cell);
                        listen_number(events, &input, f, Some(i));
                    }
                    append(&details, &grid);
                    append(&settings, &details);
                }
            }
        }
        let blend_note = element(&d, "p", "blend-note", "");
        blend_note.set_attribute("data-blend-note", "").ok();
        blend_note.set_attribute("hidden", "").ok();
        append(switches, &blend_note);
        Self { shown: None, blend_note }
    }

    /// The line under the switches with blending off and handling on: the failure that may follow is the
    /// handout's hard switching.
    pub(super) fn show_blend_note(&self, settings: &Settings) {
        let on = settings.singularity_handling && !settings.singularity_blend;
        if on == self.blend_note.has_attribute("hidden") {
            if on {
                self.blend_note.set_text_content(Some(
                    "Blend off: the handout's hard switching. τ steps at each lock switch and can pass the limit (head-lock \
                     1.84×), so the basic test can fail with handling on.",
                ));
                self.blend_note.remove_attribute("hidden").ok();
            } else {
                self.blend_note.set_attribute("hidden", "").ok();
            }
        }
    }

    /// Shows the reason a setting was refused in `name`'s reason line (empty when accepted).
    pub(super) fn reason(&self, document: &Document, name: &str, text: &str) {
        if let Ok(Some(e)) = document.query_selector(&format!("[data-reason=\"{name}\"]")) {
            e.set_text_content(Some(text));
        }
    }

    /// Shows `settings` when they differ from what the controls last showed (changed by a script or a
    /// link).
    pub(super) fn follow(&mut self, document: &Document, settings: &Settings) {
        if self.shown != Some(*settings) {
            self.show(document, settings);
        }
    }

    /// Puts `settings` into every settings control (after a change from the panel, a script or a link).
    pub(super) fn show(&mut self, document: &Document, settings: &Settings) {
        self.shown = Some(*settings);
        let input = |name: &str| -> Option<HtmlInputElement> {
            document.query_selector(&format!("[data-setting=\"{name}\"]")).ok()??.dyn_into().ok()
        };
        for f in &FIELDS {
            match f.access {
                Access::Flag(get, _) => {
                    if let Some(i) = input(f.name) {
                        i.set_checked(get(settings));
                    }
                }
                Access::Number(get, _) => {
                    if let Some(i) = input(f.name) {
                        i.set_value(&get(settings).to_string());
                    }
                }
                Access::Six(get, _) => {
                    let v = get(settings);
                    if let Some(i) = input(f.name) {
                        // One value when all six agree; empty (with a hint) when they differ.
                        let same = v.iter().all(|x| *x == v[0]);
                        i.set_value(&if same { v[0].to_string() } else { String::new() });
                        i.set_placeholder(if same { "" } else { "per joint" });
                    }
                    for (k, x) in v.iter().enumerate() {
                        if let Some(i) = input(&format!("{}.{}", f.name, k + 1)) {
                            i.set_value(&x.to_string());
                        }
                    }
                }
            }
        }
    }
}

fn listen_number(events: &mut Events, input: &Element, f: &'static Field, index: Option<usize>) {
    events.listen(input, "change", move |e| {
        let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
        Some(Intent::Number(f, index, input.value()))
    });
}
