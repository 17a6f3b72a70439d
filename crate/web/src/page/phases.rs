//! Where a frame's main-thread time goes: each phase's time over the last frames, for `frameBreakdown`.

use std::collections::VecDeque;

/// The frame's phases, in the order they run, as `frameBreakdown` names them: `input` (the link, pointer
/// input and the panel's intents), `sim` (the servo ticks), `panel` (its DOM writes, the status strip
/// included), `plots` (the plots' 2D canvas), `scene` (the draw list), `render` (wgpu's prepare, encode,
/// submit and present).
pub(super) const PHASES: [&str; 6] = ["input", "sim", "panel", "plots", "scene", "render"];
/// Frames the breakdown covers (as `frameStats`).
const PHASE_FRAMES: usize = 240;

/// Main-thread time of each phase over the last `PHASE_FRAMES` frames [ms].
#[derive(Debug, Default)]
pub(super) struct Phases {
    frames: VecDeque<[f64; PHASES.len()]>,
}

impl Phases {
    /// Records one frame's phase times [ms], from the times `marks` [ms] taken at the frame's start and
    /// at the end of each phase.
    pub(super) fn push(&mut self, marks: [f64; PHASES.len() + 1]) {
        if self.frames.len() == PHASE_FRAMES {
            self.frames.pop_front();
        }
        self.frames.push_back(core::array::from_fn(|k| marks[k + 1] - marks[k]));
    }

    /// Phase `k`'s median and 95th percentile [ms].
    pub(super) fn percentiles(&self, k: usize) -> (f64, f64) {
        let mut v: Vec<f64> = self.frames.iter().map(|t| t[k]).collect();
        v.sort_by(f64::total_cmp);
        let at = |p: f64| v.get(((p * v.len() as f64) as usize).min(v.len().saturating_sub(1))).copied();
        (at(0.5).unwrap_or(0.0), at(0.95).unwrap_or(0.0))
    }
}
