//! The status strip over the 3D view: mode, time, the three locks and the peak torque ratio of each arm
//! (the red A/B arm too, while it runs), so that the verdict stays in sight while the panel is scrolled to
//! the settings.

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

    /// Writes the status strip: the verdict for the solid arm (`lab`) and, while A/B runs, for the red arm
    /// (`comparison`), each named by the law it runs.
    pub(super) fn show(&self, lab: &Lab, comparison: Option<&Lab>, paused: bool) {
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
        let (text, failing) = match comparison {
            None => {
                let a = verdict(lab, false);
                (a.text, a.failing)
            }
            // One line per arm, shorter, so that the strip stays small over the view.
            Some(b) => {
                let (a, b) = (verdict(lab, true), verdict(b, true));
                (format!("solid, {}\nred, {}", a.text, b.text), a.failing || b.failing)
            }
        };
        torque.set_attribute("data-over", flag(failing)).ok();
        torque.set_text_content(Some(&text));
    }
}

/// One arm's torque verdict: its line and whether it fails the basic test (over the limit unclamped).
struct Verdict {
    text: String,
    failing: bool,
}

/// The torque verdict for `lab`: the law it runs, its peak |τ|/limit and whether that fails the basic
/// test (over the limit with the limit switch off) or was clamped; a stopped lab says so. `short` for the
/// two lines of A/B.
fn verdict(lab: &Lab, short: bool) -> Verdict {
    let s = lab.state();
    let over = s.torque_ratio_peak > 1.0;
    let limited = lab.settings().torque_limit;
    let judged = match (over, limited, short) {
        (true, false, false) => " · over the limit: the basic test fails",
        (true, false, true) => " · over the limit",
        (true, true, false) => " · clamped by the torque limit",
        (true, true, true) => " · clamped",
        _ => "",
    };
    Verdict {
        text: format!(
            "{}: {}|τ|/limit {:.2}{judged}{}",
            super::arm_law(lab),
            if short { "" } else { "peak " },
            s.torque_ratio_peak,
            if s.diverged { " · stopped" } else { "" }
        ),
        failing: over && !limited,
    }
}
