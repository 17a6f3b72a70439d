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

    /// Writes the measures line.
    pub(super) fn show_measures(&self, lab: &Lab) {
        let s = lab.state();
        let f = SingularityFunctions::new(&s.q);
        let b = lab.settings().singularity_bound;
        self.measures.set_text_content(Some(&format!(
            "n′ = {} · head {:+.3} m (bound {}) · elbow {:+.3} m (bound {}) · wrist {:+.3} (bound {})",
            6 - s.singularities.count(),
            f.head,
            b.head,
            f.elbow,
            b.elbow,
            f.wrist,
            b.wrist
        )));
    }
}
