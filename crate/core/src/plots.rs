//! The live plots' data: a rolling window of samples (one per drawn frame) of what a student watches at a
//! singularity: each joint's torque demand against its limit, the distance to the goal, and the smallest
//! singular value of J with the periods in which each lock was on. Pure: the page draws it, tests read it.

use crate::control::Pose;
use crate::control::orientation::orientation_error;
use crate::lab::Lab;
use crate::math::Joints;
use crate::model::kinematics::Kinematics;
use std::collections::VecDeque;

/// The plots' time window \[s\].
pub const WINDOW: f64 = 10.0;
/// At most this many samples are kept (a 10 s window at 240 frames/s).
pub const CAPACITY: usize = 2400;

/// One sample of the plotted quantities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotSample {
    /// Simulated time \[s\].
    pub time: f64,
    /// |τ commanded| / τ limit per joint (the peak over the ticks the sample covers).
    pub torque_ratio: [f64; 6],
    /// Distance from the wrist centre to the goal \[m\] and the rotation angle between them \[rad\]. The goal is
    /// the operational-space goal, or the pose of the joint goal in the joint-space modes.
    pub position_error: f64,
    pub orientation_error: f64,
    /// The smallest singular value of J at the wrist centre (mixed units; 0 exactly at a singularity).
    pub sigma_min: f64,
    /// Whether the controller considered each lock on: head, elbow, wrist.
    pub locks: [bool; 3],
}

/// The smallest singular value of J at `kin`.
pub fn sigma_min(kin: &Kinematics) -> f64 {
    crate::control::pseudo_inverse::singular_values(&kin.jacobian()).min()
}

impl PlotSample {
    /// The sample of `lab` now, with `peak` the torque demand to plot (e.g. the peak over a frame's ticks).
    pub fn of(lab: &Lab, peak: &Joints) -> Self {
        let state = lab.sim_state();
        let kin = Kinematics::new(&state.q);
        let goal = if lab.mode().is_joint_space() {
            Pose::of(&Kinematics::new(lab.joint_goal()))
        } else {
            *lab.goal()
        };
        let here = Pose::of(&kin);
        let limits = &lab.settings().torque_limits;
        let locks = lab.locks();
        Self {
            time: state.time,
            torque_ratio: core::array::from_fn(|i| peak[i].abs() / limits[i]),
            position_error: (goal.position - here.position).norm(),
            orientation_error: orientation_error(&goal.orientation, &here.orientation).norm(),
            sigma_min: sigma_min(&kin),
            locks: [locks.head, locks.elbow, locks.wrist],
        }
    }
}

/// The last `WINDOW` seconds of samples, oldest first.
#[derive(Clone, Debug)]
pub struct History {
    samples: VecDeque<PlotSample>,
}

impl Default for History {
    fn default() -> Self {
        Self { samples: VecDeque::with_capacity(CAPACITY) }
    }
}

impl History {
    /// Adds a sample. One at the same time as the last (paused) replaces it. Samples older than the window
    /// are dropped. A reset is not guessed from time going back: whoever resets the lab calls `clear`
    /// (`Session` does).
    pub fn push(&mut self, sample: PlotSample) {
        if self.samples.back().is_some_and(|last| sample.time == last.time) {
            self.samples.pop_back();
        }
        if self.samples.len() == CAPACITY {
            self.samples.pop_front();
        }
        self.samples.push_back(sample);
        while self.samples.front().is_some_and(|s| s.time < sample.time - WINDOW) {
            self.samples.pop_front();
        }
    }

    /// Forgets every sample (the lab was reset).
    pub fn clear(&mut self) {
        self.samples.clear();
    }

    /// The samples, oldest first.
    pub fn samples(&self) -> impl ExactSizeIterator<Item = &PlotSample> + Clone {
        self.samples.iter()
    }

    /// The newest sample.
    pub fn last(&self) -> Option<&PlotSample> {
        self.samples.back()
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// The time spans `[start, end]` in which lock `k` (0 head, 1 elbow, 2 wrist) was on, oldest first;
    /// a span still open ends at the newest sample.
    pub fn lock_spans(&self, k: usize) -> impl Iterator<Item = (f64, f64)> + '_ {
        let mut start = None;
        let mut samples = self.samples.iter().peekable();
        core::iter::from_fn(move || {
            while let Some(s) = samples.next() {
                match (start, s.locks[k]) {
                    (None, true) => start = Some(s.time),
                    (Some(t0), false) => {
                        start = None;
                        return Some((t0, s.time));
                    }
                    _ => {}
                }
                if samples.peek().is_none()
                    && let Some(t0) = start.take()
                {
                    return Some((t0, s.time));
                }
            }
            None
        })
    }
}
