//! Singularity detection (the handout's `gv.singularities`): which locks the controller considers itself
//! in, from the three singularity functions against `singularityBound` with hysteresis, and how strongly
//! each lock's treatment is blended in.

use crate::model::singularity_functions::SingularityFunctions;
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

/// Continuous weights in [0, 1] of the three locks, from the singularity measures (C¹ smoothstep).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Weights {
    pub head: f64,
    pub elbow: f64,
    pub wrist: f64,
}

fn weight(value: f64, bound: f64, band: f64) -> f64 {
    let t = ((1.0 + band) * bound - value.abs()) / (band * bound);
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl Weights {
    /// The weights at the functions `f`, with the blend band `band` (relative to each bound).
    pub fn new(f: &SingularityFunctions, bound: &SingularityBound, band: f64) -> Self {
        Self {
            head: weight(f.head, bound.head, band),
            elbow: weight(f.elbow, bound.elbow, band),
            wrist: weight(f.wrist, bound.wrist, band),
        }
    }
}

/// What detection found at one tick: the flags (with hysteresis) and the blend weights.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Detection {
    pub locks: Locks,
    pub weights: Weights,
}
