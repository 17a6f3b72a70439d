//! The status strip over the 3D view: mode, time, the three locks and the peak torque ratio, so that the
//! verdict stays in sight while the panel is scrolled to the settings.

use super::{append, element, flag};
use puma_core::lab::Lab;
use web_sys::{Document, Element};

/// The strip's line (mode, time), its lock chips and its torque verdict.
pub(super) struct Hud {
    line: Element,
    chips: Vec<Element>,
    torque: Element,
}

impl Hud {
    /// The status strip over the view (in `.stage`; `None` when the page has none).
    pub(super) fn new(d: &Document) -> Option<Self> {
        let Ok(Some(stage)) = d.query_selector(".stage") else { return None };
        let hud = element(d, "div", "hud", "");
        hud.set_id("hud");
        hud.set_attribute("aria-hidden", "true").ok(); // the panel says the same to screen readers
        let line = element(d, "div", "hud-line", "");
        append(&hud, &line);
        let chips: Vec<Element> = ["head", "elbow", "wrist"]
            .iter()
            .map(|name| {
                let chip = element(d, "span", "chip", name);
                chip.set_attribute("data-lock", name).ok();
                chip.set_attribute("data-active", "false").ok();
                append(&hud, &chip);
                chip
            })
            .collect();
        let torque = element(d, "div", "hud-torque", "");
        torque.set_attribute("data-over", "false").ok();
        append(&hud, &torque);
        stage.append_child(&hud).ok();
        Some(Self { line, chips, torque })
    }

    /// Writes the status strip.
    pub(super) fn show(&self, lab: &Lab, paused: bool) {
        let Self { line, chips, torque } = self;
        let s = lab.state();
        line.set_text_content(Some(&format!(
            "{} · t {:.2} s{}",
            s.mode.name(),
            s.time,
            if paused { " · paused" } else { "" }
        )));
        let locks = [s.singularities.head, s.singularities.elbow, s.singularities.wrist];
        for (chip, on) in chips.iter().zip(locks) {
            chip.set_attribute("data-active", flag(on)).ok();
        }
        let over = s.torque_ratio_peak > 1.0;
        let limited = lab.settings().torque_limit;
        torque.set_attribute("data-over", flag(over && !limited)).ok();
        torque.set_text_content(Some(&format!(
            "peak |τ|/limit {:.2}{}",
            s.torque_ratio_peak,
            match (over, limited) {
                (true, false) => " · over the limit: the basic test fails",
                (true, true) => " · clamped by the torque limit",
                _ => "",
            }
        )));
    }
}
