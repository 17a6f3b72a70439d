//! The Goal section (the operational-space modes' goal, typed): the wrist-centre position \[m\] and the
//! orientation as roll, pitch and yaw \[°\] (R = Rz(yaw) Ry(pitch) Rx(roll)), each beside the pose the
//! arm has now.

use super::{Events, Intent, append, element, section};
use nalgebra::UnitQuaternion;
use puma_core::control::Pose;
use puma_core::lab::Lab;
use puma_core::math::Vec3;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlInputElement};

/// The six entries: the name in `data-goal-input`, the label and the unit shown.
const AXES: [(&str, &str, &str); 6] = [
    ("x", "x", "m"),
    ("y", "y", "m"),
    ("z", "z", "m"),
    ("roll", "roll", "°"),
    ("pitch", "pitch", "°"),
    ("yaw", "yaw", "°"),
];

/// A pose as the six entries: position \[m\] and roll, pitch, yaw \[°\].
pub(super) fn entries(pose: &Pose) -> [f64; 6] {
    let p = pose.position;
    let (roll, pitch, yaw) = pose.orientation.euler_angles();
    [p.x, p.y, p.z, roll.to_degrees(), pitch.to_degrees(), yaw.to_degrees()]
}

/// The pose of six entries (position \[m\], roll, pitch, yaw \[°\]).
pub(super) fn pose_of(e: [f64; 6]) -> Pose {
    Pose {
        position: Vec3::new(e[0], e[1], e[2]),
        orientation: UnitQuaternion::from_euler_angles(
            e[3].to_radians(),
            e[4].to_radians(),
            e[5].to_radians(),
        ),
    }
}

/// The six fields, the pose cells beside them, the reason line, and the goal they last showed.
pub(super) struct GoalForm {
    inputs: Vec<HtmlInputElement>,
    now: Vec<Element>,
    reason: Element,
    shown: Option<Pose>,
}

impl GoalForm {
    pub(super) fn new(d: &Document, root: &Element, events: &mut Events) -> Self {
        let goal = section(d, root, "Goal (goto, track)");
        let header = element(d, "div", "goal-row header", "");
        for text in ["", "goal", "", "now"] {
            append(&header, &element(d, "span", "", text));
        }
        append(&goal, &header);
        let (mut inputs, mut now) = (Vec::new(), Vec::new());
        for (i, (name, label, unit)) in AXES.into_iter().enumerate() {
            let row = element(d, "label", "goal-row", "");
            append(&row, &element(d, "span", "name", label));
            let input: HtmlInputElement =
                d.create_element("input").expect("input").dyn_into().expect("input");
            input.set_type("number");
            input.set_attribute("step", if unit == "m" { "0.01" } else { "1" }).ok();
            input.set_attribute("data-goal-input", name).ok();
            input.set_attribute("aria-label", &format!("goal {label} [{unit}]")).ok();
            append(&row, &input);
            append(&row, &element(d, "span", "unit", unit));
            let cell = element(d, "span", "num now", "");
            cell.set_attribute("data-goal-now", name).ok();
            append(&row, &cell);
            append(&goal, &row);
            events.listen(&input, "change", move |e| {
                let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
                Some(Intent::Goal(i, input.value()))
            });
            // Enter on an emptied field fires no `change` (a number field's value stays "" either way), so
            // that Enter is taken too: the empty field is refused with a message rather than left blank.
            events.listen(&input, "keydown", move |e| {
                let key: &web_sys::KeyboardEvent = e.dyn_ref()?;
                let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
                (key.key() == "Enter" && input.value().trim().is_empty())
                    .then(|| Intent::Goal(i, String::new()))
            });
            inputs.push(input);
            now.push(cell);
        }
        let reason = element(d, "div", "reason", "");
        reason.set_attribute("data-reason", "goal").ok();
        reason.set_attribute("role", "alert").ok();
        append(&goal, &reason);
        append(
            &goal,
            &element(
                d,
                "div",
                "measures",
                "Wrist-centre position in the base frame; R06 = Rz(yaw) Ry(pitch) Rx(roll).",
            ),
        );
        Self { inputs, now, reason, shown: None }
    }

    /// Shows the lab's goal in the fields (when it changed; a field being typed in is left alone) and the
    /// pose the arm has now beside them.
    pub(super) fn show(&mut self, document: &Document, lab: &Lab) {
        let goal = *lab.goal();
        if self.shown != Some(goal) {
            let focused = document.active_element();
            for (input, value) in self.inputs.iter().zip(entries(&goal)) {
                if focused.as_ref() != Some(input.unchecked_ref::<Element>()) {
                    input.set_value(&format_entry(value));
                }
            }
            self.shown = Some(goal);
        }
        for (cell, value) in self.now.iter().zip(entries(&lab.state().pose)) {
            cell.set_text_content(Some(&format_entry(value)));
        }
    }

    /// Shows why a typed goal was refused (cleared when accepted); after a refusal every field, the one
    /// typed in too, shows the goal the lab `kept` again (the reason stays shown).
    pub(super) fn applied(&mut self, result: Result<(), String>, kept: &Pose) {
        self.reason.set_text_content(Some(result.as_ref().err().map_or("", String::as_str)));
        if result.is_err() {
            for (input, value) in self.inputs.iter().zip(entries(kept)) {
                input.set_value(&format_entry(value));
            }
            self.shown = Some(*kept);
        }
    }
}

/// One entry as short text, to three decimals (1 mm, or a thousandth of a degree).
fn format_entry(x: f64) -> String {
    let r = (x * 1000.0).round() / 1000.0;
    if r == 0.0 { "0".into() } else { format!("{r}") }
}

/// The name of entry `i` (x, y, z, roll, pitch, yaw), as a refusal names it.
pub(super) fn name(i: usize) -> &'static str {
    AXES.get(i).map_or("goal", |a| a.1)
}
