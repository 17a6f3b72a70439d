//! The Singularities section: the three lock lights and the measures line (n′, each singularity
//! function against its bound).

use super::{append, element, flag, section};
use puma_core::SingularityFunctions;
use puma_core::lab::Lab;
use web_sys::{Document, Element};

/// The lights, the measures line and the locks the lights last showed.
pub(super) struct Singularities {
    lights: Vec<Element>,
    measures: Element,
    shown: Option<[bool; 3]>,
    /// Which locks were lit since the lab's tick count last went back (a reset or a scenario), and that
    /// count: a dim latch, so that a lock lit for half a second is still seen afterwards.
    was_lit: [bool; 3],
    ticks: u64,
}

impl Singularities {
    pub(super) fn new(d: &Document, root: &Element) -> Self {
        let sing = section(d, root, "Singularities");
        let mut lights = Vec::new();
        for (name, label) in [("head", "HEAD LOCK"), ("elbow", "ELBOW LOCK"), ("wrist", "WRIST LOCK")] {
            let light = element(d, "div", "light", label);
            light.set_attribute("data-singularity", name).ok();
            light.set_attribute("data-active", "false").ok();
            light.set_attribute("data-was-lit", "false").ok();
            light.set_attribute("role", "status").ok();
            light.set_attribute(
                "title",
                "Lit while this lock's flag is set; a dim outline afterwards: it was lit since the last reset",
            )
            .ok();
            append(&sing, &light);
            lights.push(light);
        }
        let measures = element(d, "div", "measures", "");
        measures.set_id("singularity-measures");
        append(&sing, &measures);
        Self { lights, measures, shown: Some([false; 3]), was_lit: [false; 3], ticks: 0 }
    }

    /// Lights the locks that are on: head, elbow, wrist (when they changed), and latches each lit one
    /// (`data-was-lit`) until the lab's tick count `ticks` goes back.
    pub(super) fn show_lights(&mut self, locks: [bool; 3], ticks: u64) {
        let restarted = ticks < self.ticks;
        self.ticks = ticks;
        let was_lit = if restarted { locks } else { std::array::from_fn(|k| self.was_lit[k] || locks[k]) };
        if was_lit != self.was_lit {
            for (light, lit) in self.lights.iter().zip(was_lit) {
                light.set_attribute("data-was-lit", flag(lit)).ok();
            }
            self.was_lit = was_lit;
        }
        if self.shown != Some(locks) {
            for (light, active) in self.lights.iter().zip(locks) {
                light.set_attribute("data-active", flag(active)).ok();
            }
            self.shown = Some(locks);
        }
    }

    /// Writes the measures line and each light's law weight (how much of the lock's treatment OpDynamics
    /// applies now: with blending it starts at 1.5× the bound, before the light comes on).
    pub(super) fn show_measures(&self, lab: &Lab) {
        let s = lab.state();
        let f = SingularityFunctions::new(&s.q);
        let b = lab.settings().singularity_bound;
        let w = s.singularity_weights;
        let percent = |x: f64| format!("{:.0} %", 100.0 * x);
        for (light, weight) in self.lights.iter().zip([w.head, w.elbow, w.wrist]) {
            light.set_attribute("data-weight", &format!("{weight:.3}")).ok();
            light
                .set_attribute(
                    "title",
                    &format!(
                        "the law applies {} of this lock's treatment; lit while the flag is set, a dim \
                         outline afterwards: lit since the last reset",
                        percent(weight)
                    ),
                )
                .ok();
        }
        self.measures.set_text_content(Some(&format!(
            "n′ = {} · head {:+.3} m (bound {}, law {}) · elbow {:+.3} m (bound {}, law {}) · wrist {:+.3} (bound {}, law {})",
            6 - s.singularities.count(),
            f.head,
            b.head,
            percent(w.head),
            f.elbow,
            b.elbow,
            percent(w.elbow),
            f.wrist,
            b.wrist,
            percent(w.wrist)
        )));
    }
}
