//! The joint-space and operational-space laws every mode and the escape torque share: PD, velocity
//! saturation and trajectory tracking, each an acceleration (joint [rad/s²] or operational f′).

use super::Pose;
use super::gains::{JointGains, OpGains};
use super::orientation::orientation_error;
use super::trajectory::TrajectorySample;
use crate::math::{Joints, Vec3};
use nalgebra::{Matrix6, Vector6};

/// Joint PD acceleration −kp(q − q_d) − kv q̇ [rad/s²].
pub fn joint_pd(q: &Joints, dq: &Joints, q_goal: &Joints, gains: &JointGains) -> Joints {
    -gains.kp.component_mul(&(q - q_goal)) - gains.kv.component_mul(dq)
}

/// Velocity-saturated joint command −kv(q̇ − q̇_d) toward a joint displacement `delta` = q_d − q, with
/// q̇_d = (kp/kv) delta clipped per joint to dqMax (zero command when kv = 0) [rad/s²].
pub fn joint_velocity_saturated(dq: &Joints, delta: &Joints, gains: &JointGains) -> Joints {
    Joints::from(core::array::from_fn(|i| {
        let (kv, limit) = (gains.kv[i], gains.dq_max[i]);
        if kv > 0.0 {
            -kv * (dq[i] - finite_rate(gains.rate(i) * delta[i]).clamp(-limit, limit))
        } else {
            0.0
        }
    }))
}

/// A desired rate (kp/kv) · error that stays usable when kv is tiny: kp/kv may overflow to ∞, and ∞ · 0
/// at zero error is NaN, which means no motion is wanted (0); ±∞ is then clipped to the limit.
fn finite_rate(rate: f64) -> f64 {
    if rate.is_nan() { 0.0 } else { rate }
}

/// The joint goto command: velocity-saturated toward the joint goal.
pub fn joint_goto(q: &Joints, dq: &Joints, q_goal: &Joints, gains: &JointGains) -> Joints {
    joint_velocity_saturated(dq, &(q_goal - q), gains)
}

fn split(v: &Vector6<f64>) -> (Vec3, Vec3) {
    (v.fixed_rows::<3>(0).into_owned(), v.fixed_rows::<3>(3).into_owned())
}

fn join(a: Vec3, b: Vec3) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// The pose error [x_d − x; δφ] of `goal` relative to `current` [m; rad].
pub fn pose_error(current: &Pose, goal: &Pose) -> Vector6<f64> {
    join(goal.position - current.position, orientation_error(&goal.orientation, &current.orientation))
}

/// Operational-space PD f′ = kp e − kv ẋ, with e the pose error (position, then orientation).
pub fn op_pd(error: &Vector6<f64>, twist: &Vector6<f64>, gains: &OpGains) -> Vector6<f64> {
    gains.kp.component_mul(error) - gains.kv.component_mul(twist)
}

/// Clips a vector's length to `limit`; one with infinite entries (from a tiny kv) points along them, and
/// one whose finite entries overflow the norm (1e300 each) is scaled down before its direction is taken.
fn clip_norm(v: Vec3, limit: f64) -> Vec3 {
    let n = v.norm();
    if n.is_infinite() {
        let largest = v.amax();
        let along = if largest.is_infinite() {
            v.map(|x| if x.is_infinite() { x.signum() } else { 0.0 })
        } else {
            v / largest
        };
        return along.normalize() * limit;
    }
    if n > limit { v * (limit / n) } else { v }
}

/// The unclipped desired twist (kp/kv) e of the velocity-saturated goto (zero where kv = 0).
fn desired_twist(error: &Vector6<f64>, gains: &OpGains) -> Vector6<f64> {
    Vector6::from(core::array::from_fn(|i| finite_rate(gains.rate(i) * error[i])))
}

/// −kv(ẋ − ẋ_d) with ẋ_d's linear part clipped to vMax and its angular part to wMax.
fn saturated(desired: &Vector6<f64>, twist: &Vector6<f64>, gains: &OpGains) -> Vector6<f64> {
    let (v_desired, w_desired) = split(desired);
    let desired = join(clip_norm(v_desired, gains.v_max), clip_norm(w_desired, gains.w_max));
    -gains.kv.component_mul(&(twist - desired))
}

/// Velocity-saturated operational-space command f′ = −kv(ẋ − ẋ_d): ẋ_d = (kp/kv) e with its linear part
/// clipped to vMax and its angular part to wMax.
pub fn op_goto(error: &Vector6<f64>, twist: &Vector6<f64>, gains: &OpGains) -> Vector6<f64> {
    saturated(&desired_twist(error, gains), twist, gains)
}

/// The goto command inside locks: the desired twist is first restricted to the directions the selection
/// matrix `s` keeps (SᵀS ẋ_d, S's rows orthonormal), then clipped. Clipping before the selection would
/// let an unreachable component along a removed direction use up vMax or wMax and slow the directions the
/// arm can move in.
pub fn op_goto_selected(
    error: &Vector6<f64>,
    twist: &Vector6<f64>,
    gains: &OpGains,
    s: &Matrix6<f64>,
) -> Vector6<f64> {
    saturated(&(s.transpose() * (s * desired_twist(error, gains))), twist, gains)
}

/// Trajectory tracking f′ = ẍ_d + kp e + kv (ẋ_d − ẋ), e the error to the trajectory's current pose.
pub fn op_track(
    current: &Pose,
    twist: &Vector6<f64>,
    sample: &TrajectorySample,
    gains: &OpGains,
) -> Vector6<f64> {
    let goal = Pose { position: sample.position, orientation: sample.orientation };
    sample.acceleration
        + gains.kp.component_mul(&pose_error(current, &goal))
        + gains.kv.component_mul(&(sample.velocity - twist))
}
