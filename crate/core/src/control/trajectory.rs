//! `track`'s trajectory: a straight line in position and a slerp in orientation, both timed by one
//! quintic (rest to rest, zero acceleration at both ends), so velocity and acceleration are smooth.

use crate::math::Vec3;
use nalgebra::{UnitQuaternion, Vector6};

/// The peak of the quintic's speed relative to the average speed (s' max = 15/8 at the midpoint).
const PEAK_OVER_AVERAGE: f64 = 1.875;
/// The shortest trajectory duration [s].
const MIN_DURATION: f64 = 0.2;

/// A rest-to-rest move from one pose to another over `duration`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trajectory {
    start_position: Vec3,
    end_position: Vec3,
    start_orientation: UnitQuaternion<f64>,
    /// Rotation axis (base frame) and angle from start to end, the short way.
    axis: Vec3,
    angle: f64,
    duration: f64,
}

/// The desired pose, twist and acceleration at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectorySample {
    pub position: Vec3,
    pub orientation: UnitQuaternion<f64>,
    /// [v; ω] [m/s, rad/s].
    pub velocity: Vector6<f64>,
    /// [a; α] [m/s², rad/s²].
    pub acceleration: Vector6<f64>,
}

/// The quintic time scaling s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its first two derivatives with respect to τ.
fn quintic(tau: f64) -> (f64, f64, f64) {
    let t = tau.clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    (
        10.0 * t3 - 15.0 * t3 * t + 6.0 * t3 * t2,
        30.0 * t2 - 60.0 * t3 + 30.0 * t2 * t2,
        60.0 * t - 180.0 * t2 + 120.0 * t3,
    )
}

impl Trajectory {
    /// Plans a move whose peak speeds are `v_max` [m/s] and `w_max` [rad/s] at most.
    pub fn plan(
        start_position: Vec3,
        start_orientation: UnitQuaternion<f64>,
        end_position: Vec3,
        end_orientation: UnitQuaternion<f64>,
        v_max: f64,
        w_max: f64,
    ) -> Self {
        let rotation = super::orientation::orientation_error(&end_orientation, &start_orientation);
        let angle = rotation.norm();
        let axis = if angle > 0.0 { rotation / angle } else { Vec3::z() };
        let distance = (end_position - start_position).norm();
        let duration =
            (PEAK_OVER_AVERAGE * distance / v_max).max(PEAK_OVER_AVERAGE * angle / w_max).max(MIN_DURATION);
        Self { start_position, end_position, start_orientation, axis, angle, duration }
    }

    /// How long the move takes \[s\].
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The desired state `t` seconds after the start (held at the end after `duration`).
    pub fn sample(&self, t: f64) -> TrajectorySample {
        let (s, ds, dds) = quintic(t / self.duration);
        let (ds, dds) = (ds / self.duration, dds / (self.duration * self.duration));
        let delta = self.end_position - self.start_position;
        let turn = UnitQuaternion::from_scaled_axis(self.axis * (self.angle * s));
        let (v, a) = (delta * ds, delta * dds);
        let (w, alpha) = (self.axis * (self.angle * ds), self.axis * (self.angle * dds));
        TrajectorySample {
            position: self.start_position + delta * s,
            orientation: turn * self.start_orientation,
            velocity: Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z),
            acceleration: Vector6::new(a.x, a.y, a.z, alpha.x, alpha.y, alpha.z),
        }
    }
}
