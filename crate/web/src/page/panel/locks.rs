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
}

impl Singularities {
    pub(super) fn new(d: &Document, root: &Element) -> Self {
        let sing = section(d, root, "Singularities");
        let mut lights = Vec::new();
        for (name, label) in [("head", "HEAD LOCK"), ("elbow", "ELBOW LOCK"), ("wrist", "WRIST LOCK")] {
            let light = element(d, "div", "light", label);
            light.set_attribute("data-singularity", name).ok();
            light.set_attribute("data-active", "false").ok();
            light.set_attribute("role", "status").ok();
            append(&sing, &light);
            lights.push(light);
        }
        let measures = element(d, "div", "measures", "");
        measures.set_id("singularity-measures");
        append(&sing, &measures);
        Self { lights, measures, shown: Some([false; 3]) }
    }

    /// Lights the locks that are on: head, elbow, wrist (when they changed).
    pub(super) fn show_lights(&mut self, locks: [bool; 3]) {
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
                    &format!("the law applies {} of this lock's treatment", percent(weight)),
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
