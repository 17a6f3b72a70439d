//! The status strip over the 3D view: mode, time, the three locks and the peak torque ratio, so that the
//! verdict stays in sight while the panel is scrolled to the settings.

use super::{Panel, append, element};
use puma_core::lab::Lab;
use web_sys::Element;

impl Panel {
    /// The status strip over the view (in `.stage`, when the page has one).
    pub(super) fn build_hud(&mut self) {
        let d = self.document.clone();
        let Ok(Some(stage)) = d.query_selector(".stage") else { return };
        let hud = element(&d, "div", "hud", "");
        hud.set_id("hud");
        hud.set_attribute("aria-hidden", "true").ok(); // the panel says the same to screen readers
        let line = element(&d, "div", "hud-line", "");
        append(&hud, &line);
        let chips: Vec<Element> = ["head", "elbow", "wrist"]
            .iter()
            .map(|name| {
                let chip = element(&d, "span", "chip", name);
                chip.set_attribute("data-lock", name).ok();
                chip.set_attribute("data-active", "false").ok();
                append(&hud, &chip);
                chip
            })
            .collect();
        let torque = element(&d, "div", "hud-torque", "");
        torque.set_attribute("data-over", "false").ok();
        append(&hud, &torque);
        stage.append_child(&hud).ok();
        self.hud = Some((line, chips, torque));
    }

    /// Writes the status strip.
    pub(super) fn write_hud(&self, lab: &Lab) {
        let Some((line, chips, torque)) = &self.hud else { return };
        let s = lab.state();
        line.set_text_content(Some(&format!(
            "{} · t {:.2} s{}",
            s.mode.name(),
            s.time,
            if self.paused { " · paused" } else { "" }
        )));
        let locks = [s.singularities.head, s.singularities.elbow, s.singularities.wrist];
        for (chip, on) in chips.iter().zip(locks) {
            chip.set_attribute("data-active", if on { "true" } else { "false" }).ok();
        }
        let over = s.torque_ratio_peak > 1.0;
        let limited = lab.settings().torque_limit;
        torque.set_attribute("data-over", if over && !limited { "true" } else { "false" }).ok();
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
