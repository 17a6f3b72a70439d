//! The Joint goal section (the joint-space modes' goal): one slider per joint over its range.

use super::{Events, Intent, append, element, section};
use puma_core::math::Joints;
use puma_core::model::puma560::{Q_MAX, Q_MIN};
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlInputElement};

/// The sliders with their value labels, and the goal they last showed.
pub(super) struct JointGoal {
    sliders: Vec<(HtmlInputElement, Element)>,
    shown: Option<Joints>,
}

impl JointGoal {
    pub(super) fn new(d: &Document, root: &Element, events: &mut Events) -> Self {
        let goal = section(d, root, "Joint goal");
        let mut sliders = Vec::new();
        for i in 0..6 {
            let row = element(d, "label", "slider", "");
            append(&row, &element(d, "span", "name", &format!("q{}", i + 1)));
            let input: HtmlInputElement =
                d.create_element("input").expect("input").dyn_into().expect("input");
            input.set_type("range");
            input.set_attribute("min", &Q_MIN[i].to_string()).ok();
            input.set_attribute("max", &Q_MAX[i].to_string()).ok();
            // Continuous: a fixed step would snap values to the range's minimum plus multiples of it.
            input.set_attribute("step", "any").ok();
            input.set_attribute("data-joint-goal", &i.to_string()).ok();
            input.set_attribute("aria-label", &format!("joint {} goal [°]", i + 1)).ok();
            append(&row, &input);
            let value = element(d, "span", "unit", "");
            append(&row, &value);
            append(&goal, &row);
            events.listen(&input, "input", move |e| {
                let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
                puma_core::decimal::parse_f64(&input.value()).map(|x| Intent::JointGoal(i, x))
            });
            sliders.push((input, value));
        }
        Self { sliders, shown: None }
    }

    /// Shows `goal` on the sliders (when it changed).
    pub(super) fn show(&mut self, goal: &Joints) {
        if self.shown != Some(*goal) {
            for (i, (input, value)) in self.sliders.iter().enumerate() {
                input.set_value(&goal[i].to_string());
                let degrees = format!("{:.1}°", goal[i].to_degrees());
                input.set_attribute("aria-valuetext", &degrees).ok();
                value.set_text_content(Some(&degrees));
            }
            self.shown = Some(*goal);
        }
    }
}
