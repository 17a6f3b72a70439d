//! The Scenarios section: a button per preset, the A/B switch and the line that compares B (handling off)
//! with A.

use super::{Events, Intent, append, element, section};
use puma_core::lab::Lab;
use wasm_bindgen::JsCast;
use web_sys::{Document, Element, HtmlInputElement};

/// The preset buttons, the A/B checkbox, the comparison line, whether the checkbox last showed the
/// comparison on and which preset the buttons last showed loaded (`None` before the first frame).
pub(super) struct Scenarios {
    buttons: Vec<(&'static str, Element)>,
    compare: HtmlInputElement,
    readout: Element,
    shown: bool,
    loaded: Option<Option<&'static str>>,
}

impl Scenarios {
    pub(super) fn new(d: &Document, root: &Element, events: &mut Events) -> Self {
        let presets = section(d, root, "Scenarios");
        let grid = element(d, "div", "grid", "");
        let mut buttons = Vec::new();
        for preset in puma_core::presets::presets() {
            let b = element(d, "button", "preset", preset.name);
            b.set_attribute("data-preset", preset.name).ok();
            b.set_attribute("title", preset.description).ok();
            b.set_attribute("type", "button").ok();
            b.set_attribute("aria-pressed", "false").ok();
            append(&grid, &b);
            let name = preset.name;
            events.listen(&b, "click", move |_| Some(Intent::Preset(name)));
            buttons.push((name, b));
        }
        append(&presets, &grid);
        let wrapper = element(d, "label", "flag", "");
        wrapper
            .set_attribute(
                "title",
                "Run a second, translucent red arm from the same start with singularity handling off (key B)",
            )
            .ok();
        let compare: HtmlInputElement = d.create_element("input").expect("input").dyn_into().expect("input");
        compare.set_type("checkbox");
        compare.set_attribute("data-compare", "").ok();
        append(&wrapper, &compare);
        append(&wrapper, &element(d, "span", "", "A/B: also run a red arm with handling off"));
        append(&presets, &wrapper);
        events.listen(&compare, "change", |e| {
            let input: HtmlInputElement = e.target()?.dyn_into().ok()?;
            Some(Intent::Compare(Some(input.checked())))
        });
        let readout = element(d, "div", "measures", "");
        readout.set_id("comparison-readout");
        append(&presets, &readout);
        Self { buttons, compare, readout, shown: false, loaded: None }
    }

    /// Marks the button of the preset the lab was last loaded from (`aria-pressed`; none after a reset),
    /// when it changed.
    pub(super) fn show_loaded(&mut self, preset: Option<&'static str>) {
        if self.loaded != Some(preset) {
            for (name, button) in &self.buttons {
                button.set_attribute("aria-pressed", super::flag(Some(*name) == preset)).ok();
            }
            self.loaded = Some(preset);
        }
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

    /// The line comparing the red arm (B, always handling off) with the solid one (A, handling as its
    /// settings say): for each the law it runs, its peak torque ratio and distance to the goal, and
    /// whether it stopped. With handling unticked both arms run the same law, and the line says so.
    pub(super) fn show_comparison(&self, a: &Lab, b: Option<&Lab>) {
        let Some(b) = b else { return };
        let arm = |lab: &Lab| {
            let s = lab.state();
            format!(
                "{}: peak torque ratio {:.2}, {:.3} m from the goal{}",
                super::arm_law(lab),
                s.torque_ratio_peak,
                (s.pose.position - lab.goal().position).norm(),
                if s.diverged { " (stopped: diverged)" } else { "" },
            )
        };
        let same = a.settings().singularity_handling == b.settings().singularity_handling;
        self.readout.set_text_content(Some(&format!(
            "solid arm, {} · red arm, {}{}",
            arm(a),
            arm(b),
            if same {
                " · both arms run without handling: tick Singularity handling to compare the two laws"
            } else {
                ""
            },
        )));
        self.readout.set_attribute("data-same-law", super::flag(same)).ok();
    }
}
