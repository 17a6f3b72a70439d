//! `GetEscapeTorque` (handout): the joint torque Γ0 that moves the arm out of its locks, toward the goal's
//! own configuration, where the goal's component along each singular direction is reached. The caller
//! projects it into the null space of the task (OpDynamics), so it never disturbs the n′ directions.

use super::Pose;
use super::detection::Locks;
use super::gains::JointGains;
use super::laws::joint_velocity_saturated;
use crate::math::{Joints, Mat3, Vec3};
use crate::model::inverse_kinematics::{SolutionCache, nearest};
use crate::model::kinematics::Kinematics;
use crate::model::puma560::{A2, A3, D4, Q_MAX, Q_MIN, elbow_straight_angle};
use crate::model::singularity_functions::SingularDirections;
use crate::model::tick::Dynamics;
use crate::model::workspace::nearest_reachable;
use nalgebra::{Rotation3, Vector6};

/// A displacement [m] beyond which an escape is driven at full strength (the handout's scaling of Δq by
/// how far Δx points along the singular direction, saturated so that units do not matter).
const LINEAR_SCALE: f64 = 0.05;
/// The same for rotations [rad].
const ANGULAR_SCALE: f64 = 0.2;
/// Margin kept from a joint limit when choosing which way to turn [rad] (5°).
const LIMIT_MARGIN: f64 = 5.0 * core::f64::consts::PI / 180.0;

/// Joint rates above this count as "already turning" when choosing a turn's direction [rad/s].
const TURNING: f64 = 0.05;

/// The turn φ0 + kπ (k = −2..2) that joint `i` should make: aligning an axis with either ±a direction
/// works, so the shortest turn is taken, except that a joint already turning (|q̇| > TURNING) keeps its
/// direction (otherwise a goal near ±90° flips the choice back and forth and the joint chatters), and a
/// turn that would cross the joint's limit is replaced by the next one, going the long way round.
fn turn_within_limits(q: f64, dq: f64, phi0: f64, i: usize) -> f64 {
    use core::f64::consts::PI;
    let base = phi0 - PI * (phi0 / PI).round(); // in [−π/2, π/2]
    let mut candidates = [base, base - PI, base + PI, base - 2.0 * PI, base + 2.0 * PI];
    candidates.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    let keeps_direction =
        |turn: &f64| dq.abs() <= TURNING || turn.abs() < 1e-9 || turn.signum() == dq.signum();
    let within = |turn: &f64| (Q_MIN[i] + LIMIT_MARGIN..=Q_MAX[i] - LIMIT_MARGIN).contains(&(q + turn));
    candidates
        .iter()
        .copied()
        .find(|t| within(t) && keeps_direction(t) && t.abs() <= PI)
        .or_else(|| candidates.iter().copied().find(within))
        .unwrap_or(0.0)
}

/// Δq for each lock (handout, "Finding a joint torque to escape the singularity"), from Δx ≈ f′/kp: the
/// fallback of `get_escape_torque` for goals that no configuration within the limits reaches.
pub fn escape_displacement(
    kin: &Kinematics,
    q: &Joints,
    dq_now: &Joints,
    dx: &Vector6<f64>,
    locks: &Locks,
) -> Joints {
    let dirs = SingularDirections::new(kin);
    let dx_linear = dx.fixed_rows::<3>(0).into_owned();
    let dx_angular = dx.fixed_rows::<3>(3).into_owned();
    let mut dq = Joints::zeros();
    if locks.elbow {
        // Radial displacement: positive when the goal is farther from the base than the wrist.
        let radial = dx_linear.dot(&dirs.elbow);
        let strength = (radial.abs() / LINEAR_SCALE).min(1.0);
        let straight = elbow_straight_angle();
        let bend = q[2] - straight;
        let dq3 = if radial > 0.0 {
            // Straighten: bring q3 toward atan2(d4, a3), in proportion.
            -bend * strength
        } else {
            // Bend: keep an existing bend's side, or the side it is already bending toward; from rest at
            // the straight elbow, bend the way that moves q2 (which turns opposite to q3) away from its
            // nearest limit, with a dead band where both limits are about as far (at q2 = −π/2 they are
            // exactly as far, and the choice would flip with every micro-motion).
            let (to_max, to_min) = (Q_MAX[1] - q[1], q[1] - Q_MIN[1]);
            let side = if bend.abs() > 0.5f64.to_radians() {
                bend.signum()
            } else if dq_now[2].abs() > TURNING {
                dq_now[2].signum()
            } else if (to_max - to_min).abs() < 10f64.to_radians() || to_max < to_min {
                1.0
            } else {
                -1.0
            };
            side * 0.5 * strength
        };
        // The handout's Δq2 = −Δq3 has the right sign; the exact null motion of a straight elbow turns the
        // shoulder by the forearm's share of the arm's length, which spends no torque on joint 2 (with its
        // 4.75 kg·m² rotor) that the projection would throw away.
        let forearm = A3.hypot(D4);
        dq[2] += dq3;
        dq[1] -= dq3 * forearm / (A2 + forearm);
    }
    if locks.head {
        // Turn q1 so that Δx's horizontal projection lies along ±x1 (perpendicular to y1).
        let x1 = kin.base_from_link[0].axis(0);
        let (along, across) = (dx_linear.dot(&x1), dx_linear.dot(&dirs.head));
        let magnitude = along.hypot(across);
        if magnitude > 1e-9 {
            let turn = turn_within_limits(q[0], dq_now[0], across.atan2(along), 0);
            dq[0] += turn * (across.abs() / LINEAR_SCALE).min(1.0);
        }
    }
    if locks.wrist {
        // Turn q4 (and q6 the other way) so that the rotation axis's projection on (x4, y4) lies along ±y4.
        let frame4 = &kin.base_from_link[3];
        let (a, b) = (dx_angular.dot(&frame4.axis(0)), dx_angular.dot(&frame4.axis(1)));
        if a.hypot(b) > 1e-9 {
            let turn = turn_within_limits(q[3], dq_now[3], (-a).atan2(b), 3);
            let dq4 = turn * (a.abs() / ANGULAR_SCALE).min(1.0);
            dq[3] += dq4;
            dq[5] -= dq4;
        }
    }
    dq
}

/// How far inside the reachable workspace an unreachable goal is pulled before its configuration is
/// solved for [m]: off the boundary, where the inverse kinematics would be exactly singular.
const WORKSPACE_MARGIN: f64 = 0.002;

/// The goal pose the pose error `dx` [m; rad] points to from the pose at `kin`: p + Δp, and the rotation
/// exp(δφ) R06 (the orientation error is the exact rotation vector, see `orientation_error`).
fn goal_of(kin: &Kinematics, dx: &Vector6<f64>) -> (Vec3, Mat3) {
    let p = kin.p_wrist_in_base() + dx.fixed_rows::<3>(0);
    let turn = Rotation3::new(dx.fixed_rows::<3>(3).into_owned());
    (p, turn.matrix() * kin.base_from_wrist_rotation())
}

/// The goal's own joint coordinates: of the configurations within the joint limits that reach the goal
/// pose `dx` points to (pulled into the workspace when it lies outside), the one nearest q
/// (`inverse_kinematics::nearest`). `None` when no configuration within the limits reaches it.
pub fn goal_configuration(kin: &Kinematics, q: &Joints, dx: &Vector6<f64>) -> Option<Joints> {
    let (p, r) = goal_of(kin, dx);
    let q1 = kin.sin_q[0].atan2(kin.cos_q[0]);
    nearest(q, &nearest_reachable(&p, q1, WORKSPACE_MARGIN), &r)
}

/// What `goal_configuration_of` keeps from tick to tick while the goal stays the same.
#[derive(Clone, Copy, Debug, Default)]
pub struct GoalCache {
    /// The goal's bits (position, then the quaternion's coordinates), the point solved for (the goal's
    /// position pulled into the workspace) and R06; `None` before the first goal, and for a goal on the
    /// waist axis, whose point depends on the current waist angle.
    pulled: Option<([u64; 7], Vec3, Mat3)>,
    /// The goal's solutions.
    solutions: SolutionCache,
}

/// `goal_configuration` for the goal pose `goal` itself (the pose `dx` points to, without the rounding of
/// going through the current pose and back), with the goal's point, R06 and solutions kept in `cache`
/// while the goal's bits stay the same: per tick only the nearest is picked.
pub fn goal_configuration_of(q: &Joints, goal: &Pose, cache: &mut GoalCache) -> Option<Joints> {
    let mut key = [0u64; 7];
    for (k, x) in goal.position.as_slice().iter().enumerate() {
        key[k] = x.to_bits();
    }
    for (k, x) in goal.orientation.coords.as_slice().iter().enumerate() {
        key[3 + k] = x.to_bits();
    }
    let GoalCache { pulled, solutions } = cache;
    let fresh;
    let (p, r) = match pulled {
        Some((kept, p, r)) if *kept == key => (&*p, &*r),
        _ => {
            // The waist angle itself (within ±161°, so the atan2 of its sine and cosine would only round
            // it), read only for a goal on the waist axis (`nearest_reachable`).
            fresh = (
                nearest_reachable(&goal.position, q[0], WORKSPACE_MARGIN),
                *goal.orientation.to_rotation_matrix().matrix(),
            );
            *pulled = (goal.position.xy().norm() > 1e-9).then_some((key, fresh.0, fresh.1));
            (&fresh.0, &fresh.1)
        }
    };
    solutions.nearest(q, p, r)
}

/// `get_escape_torque` (handout): Γ0 = A(−kv(q̇ − q̇_d)), q̇_d = (kp/kv) Δq clipped to dqMax.
///
/// Δq is the difference from q to the goal's own configuration (`goal_configuration`): the goal's elbow
/// bend, waist angle and wrist angles, the branch nearest q within the limits. Projected into the task's
/// null space, it moves the arm only in the directions the locks removed, and always toward a fixed
/// target, so the arm neither stalls nor limit-cycles on goals inside a band; a branch that would take q2
/// past its stop is never chosen, since it lies outside the limits. Where no configuration within the
/// limits reaches the goal, Δq falls back to the handout's per-lock heuristic (`escape_displacement`),
/// with the pose error standing for f′/kp (under velocity saturation f′ ≈ 0 once moving, and its sign
/// along a singular direction is noise).
pub fn get_escape_torque(
    d: &Dynamics,
    dx: &Vector6<f64>,
    locks: &Locks,
    gains: &JointGains,
    goal: Option<&Joints>,
) -> Joints {
    d.a * escape_acceleration(d, dx, locks, gains, goal)
}

/// The joint acceleration −kv(q̇ − q̇_d) [rad/s²] that `get_escape_torque` multiplies by A: A⁻¹ Γ0 without
/// a solve (the singular law needs J A⁻¹ Γ0).
pub fn escape_acceleration(
    d: &Dynamics,
    dx: &Vector6<f64>,
    locks: &Locks,
    gains: &JointGains,
    goal: Option<&Joints>,
) -> Joints {
    let delta = match goal {
        Some(q_goal) => q_goal - d.q,
        None => escape_displacement(&d.kin, &d.q, &d.dq, dx, locks),
    };
    joint_velocity_saturated(&d.dq, &delta, gains)
}
