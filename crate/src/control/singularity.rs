//! Singularity detection (the handout's `gv.singularities`): which locks the controller considers itself
//! in, from the three singularity functions against `singularityBound`, with hysteresis.

use crate::model::singularity::SingularityFunctions;
use crate::settings::{HYSTERESIS, SingularityBound};

/// The three lock flags.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Locks {
    pub head: bool,
    pub elbow: bool,
    pub wrist: bool,
}

fn flag(was: bool, value: f64, bound: f64) -> bool {
    if was { value.abs() <= bound * (1.0 + HYSTERESIS) } else { value.abs() < bound }
}

impl Locks {
    /// The flags after one tick: a lock turns on below its bound and off only above the hysteresis band.
    pub fn update(&self, f: &SingularityFunctions, bound: &SingularityBound) -> Self {
        Self {
            head: flag(self.head, f.head, bound.head),
            elbow: flag(self.elbow, f.elbow, bound.elbow),
            wrist: flag(self.wrist, f.wrist, bound.wrist),
        }
    }

    /// The flags from scratch (no history), as after a reset.
    pub fn detect(f: &SingularityFunctions, bound: &SingularityBound) -> Self {
        Self::default().update(f, bound)
    }

    /// The number of active locks (6 − n′).
    pub fn count(&self) -> usize {
        usize::from(self.head) + usize::from(self.elbow) + usize::from(self.wrist)
    }
}
