//! The Scenarios section: a button per preset, the A/B switch and the line that compares B (handling off)
//! with A.

use super::{Events, Intent, append, element, section};
use puma_core::lab::Lab;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlInputElement};

/// The A/B checkbox, the comparison line and whether the checkbox last showed the comparison on.
pub(super) struct Scenarios {
    compare: HtmlInputElement,
    readout: Element,
    shown: bool,
}

impl Scenarios {
    pub(super) fn new(d: &Document, root: &Element, events: &mut Events) -> Self {
        let presets = section(d, root, "Scenarios");
        let grid = element(d, "div", "grid", "");
        for preset in puma_core::presets::presets() {
            let b = element(d, "button", "preset", preset.name);
            b.set_attribute("data-preset", preset.name).ok();
            b.set_attribute("title", preset.description).ok();
            b.set_attribute("type", "button").ok();
            append(&grid, &b);
            let name = preset.name;
            events.listen(&b, "click", move |_| Some(Intent::Preset(name)));
        }
        append(&presets, &grid);
        let wrapper = element(d, "label", "flag", "");
        let compare: HtmlInputElement = d.create_element("input").expect("input").dyn_into().expect("input");
        compare.set_type("checkbox");
        compare.set_attribute("data-compare", "").ok();
        append(&wrapper, &compare);
        append(
            &wrapper,
            &element(d, "span", "", "A/B: also run a translucent red arm with singularity handling off"),
        );
        append(&presets, &wrapper);
        events.listen(&compare, "change", |e| {
            let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
            Some(Intent::Compare(Some(input.checked())))
        });
        let readout = element(d, "div", "measures", "");
        readout.set_id("comparison-readout");
        append(&presets, &readout);
        Self { compare, readout, shown: false }
    }

    /// Shows whether the A/B comparison is on (the key and the checkbox both switch it), when it changed.
    pub(super) fn show_comparing(&mut self, on: bool) {
        if self.shown != on {
            self.compare.set_checked(on);
            if !on {
                self.readout.set_text_content(None);
            }
            self.shown = on;
        }
    }

    /// The line comparing B (handling off) with A: peak torque ratio and distance to the goal.
    pub(super) fn show_comparison(&self, a: &Lab, b: Option<&Lab>) {
        let Some(b) = b else { return };
        let distance = |lab: &Lab| (lab.state().pose.position - lab.goal().position).norm();
        self.readout.set_text_content(Some(&format!(
            "handling on (solid): peak torque ratio {:.2}, {:.3} m from the goal · handling off (red): {:.2}, {:.3} m{}",
            a.state().torque_ratio_peak,
            distance(a),
            b.state().torque_ratio_peak,
            distance(b),
            if b.state().diverged { " (diverged)" } else { "" },
        )));
    }
}
