//! The status strip over the 3D view: mode, time, the three locks and the peak torque ratio of each arm
//! (the red A/B arm too, while it runs), so that the verdict stays in sight while the panel is scrolled to
//! the settings.

use super::written::{Attribute, Text};
use super::{append, element, flag};
use puma_core::lab::Lab;
use puma_core::session::{LawsRun, Session};
use web_sys::{Document, Element};

/// The strip's line (mode, time, scenario), its lock chips and its torque verdict: one line per arm, each
/// coloured by its own verdict (the red arm's only while A/B runs).
pub(super) struct Hud {
    line: Text,
    /// Each chip's `data-active`.
    chips: Vec<Attribute>,
    /// The verdict block's `data-over`.
    torque: Attribute,
    /// Each arm's line and its `data-over`.
    arms: [(Text, Attribute); 2],
    /// Between the two arms' lines: a line break while A/B runs, empty otherwise.
    between: Text,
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
        let arms = ["solid", "red"].map(|arm| {
            let e = element(d, "span", "hud-arm", "");
            e.set_attribute("data-arm", arm).ok();
            e.set_attribute("data-over", "false").ok();
            e
        });
        let between = element(d, "span", "", "");
        append(&torque, &arms[0]);
        append(&torque, &between);
        append(&torque, &arms[1]);
        append(&hud, &torque);
        stage.append_child(&hud).ok();
        Some(Self {
            line: Text::new(line),
            chips: chips.into_iter().map(|chip| Attribute::new(chip, "data-active")).collect(),
            torque: Attribute::new(torque, "data-over"),
            arms: arms.map(|arm| (Text::new(arm.clone()), Attribute::new(arm, "data-over"))),
            between: Text::new(between),
        })
    }

    /// Writes the status strip: the scenario loaded, the verdict for the solid arm (named by the law(s) its
    /// peak since the reset came from) and, while A/B runs, for the red arm, each line coloured by its own
    /// verdict (`data-over`; the block's `data-over` says whether either fails).
    pub(super) fn show(&mut self, session: &Session) {
        let Self { line, chips, torque, arms, between } = self;
        let lab = session.lab();
        let s = lab.state();
        line.set(&format!(
            "{} · t {:.2} s{}{}",
            s.mode.name(),
            s.time,
            lab.preset().map(|p| format!(" · scenario {p}")).unwrap_or_default(),
            if session.paused() { " · paused" } else { "" }
        ));
        let locks = [s.singularities.head, s.singularities.elbow, s.singularities.wrist];
        for (chip, on) in chips.iter_mut().zip(locks) {
            chip.set(flag(on));
        }
        let laws = session.laws_run();
        let verdicts = match session.comparison() {
            None => [Some(verdict(lab, laws, None)), None],
            // One line per arm, shorter, so that the strip stays small over the view. The red arm always
            // runs handling off, whatever the switch says, so its own law names it.
            Some(b) => {
                [Some(verdict(lab, laws, Some("solid"))), Some(verdict(b, LawsRun::default(), Some("red")))]
            }
        };
        let mut failing = false;
        for ((arm, arm_over), v) in arms.iter_mut().zip(&verdicts) {
            let (text, over) = v.as_ref().map_or(("", false), |v| (v.text.as_str(), v.failing));
            arm.set(text);
            arm_over.set(flag(over));
            failing |= over;
        }
        between.set(if verdicts[1].is_some() { "\n" } else { "" });
        torque.set(flag(failing));
    }
}

/// One arm's torque verdict: its line and whether it fails the basic test (over the limit unclamped).
struct Verdict {
    text: String,
    failing: bool,
}

/// The law(s) `lab`'s peak since the reset came from (`laws`, those it ran ticks under): the law it runs
/// now while that is the only one it ran (or it ran none yet); otherwise those it ran, as "since reset,
/// under handling on and off" or, for one law other than the switches' now, "since reset, under handling
/// off (now handling on)".
fn peak_law(lab: &Lab, laws: LawsRun) -> String {
    const BLENDED: &str = "handling on";
    const UNBLENDED: &str = "handling on without the blend";
    const OFF: &str = "handling off";
    let settings = lab.settings();
    let (now, only_now) = match (settings.singularity_handling, settings.singularity_blend) {
        (false, _) => (OFF, LawsRun { no_handling: true, ..LawsRun::default() }),
        (true, true) => (BLENDED, LawsRun { handling_blended: true, ..LawsRun::default() }),
        (true, false) => (UNBLENDED, LawsRun { handling_unblended: true, ..LawsRun::default() }),
    };
    if laws.none() || laws == only_now {
        return super::arm_law(lab).into();
    }
    if laws == (LawsRun { handling_blended: true, no_handling: true, handling_unblended: false }) {
        return "since reset, under handling on and off".into();
    }
    let ran: Vec<&str> =
        [(laws.handling_blended, BLENDED), (laws.handling_unblended, UNBLENDED), (laws.no_handling, OFF)]
            .into_iter()
            .filter_map(|(ran, name)| ran.then_some(name))
            .collect();
    if laws.mixed() {
        format!("since reset, under {}", ran.join(" and "))
    } else {
        format!("since reset, under {} (now {now})", ran.join(""))
    }
}

/// The torque verdict for `lab`: the law(s) its peak came from (`laws`, those it ran since the reset),
/// its peak |τ|/limit and whether that fails the basic test (over the limit with the limit switch off) or
/// was clamped; a stopped lab says so. `arm` names the arm in the shorter lines of A/B.
fn verdict(lab: &Lab, laws: LawsRun, arm: Option<&str>) -> Verdict {
    let s = lab.state();
    let over = s.torque_ratio_peak > 1.0;
    let limited = lab.settings().torque_limit;
    let short = arm.is_some();
    let judged = match (over, limited, short) {
        (true, false, false) => " · over the limit: the basic test fails",
        (true, false, true) => " · over the limit",
        (true, true, false) => " · clamped by the torque limit",
        (true, true, true) => " · clamped",
        (false, false, false) if lab.preset().is_some() => " · within the limits so far",
        _ => "",
    };
    Verdict {
        text: format!(
            "{}{}: {}|τ|/limit {:.2}{judged}{}",
            arm.map(|a| format!("{a}, ")).unwrap_or_default(),
            peak_law(lab, laws),
            if short { "" } else { "peak " },
            s.torque_ratio_peak,
            if s.diverged { " · stopped" } else { "" }
        ),
        failing: over && !limited,
    }
}
