//! The lab's controller modes, one small function each, following the course's definitions (handout
//! equations (4)–(8)). Each returns a joint torque command τ [N·m] from the tick's `Dynamics`.

use super::Pose;
use super::op_dynamics::op_dynamics;
use super::orientation::orientation_error;
use super::singularity::{Locks, Weights};
use super::trajectory::Sample;
use crate::math::{Joints, Vec3};
use crate::settings::Settings;
use crate::sim::Dynamics;
use nalgebra::Vector6;

/// The modes, by the lab's names ("n" = no dynamic decoupling).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// τ = G: the arm floats, gravity compensated.
    Float,
    /// Joint PD on the pose captured at the switch, without decoupling: τ = −kp(q − q_d) − kv q̇ + G.
    NjHold,
    /// Joint PD on the captured pose, decoupled: τ = A(−kp(q − q_d) − kv q̇) + b + G.
    JHold,
    /// Operational-space PD on the captured pose, without decoupling: τ = Jᵀ f′ + G.
    NHold,
    /// Operational-space PD on the captured pose through OpDynamics.
    Hold,
    /// Velocity-saturated joint goto, without decoupling.
    NjGoto,
    /// Velocity-saturated joint goto, decoupled.
    JGoto,
    /// Velocity-saturated operational-space goto, without decoupling: τ = Jᵀ f′ + G.
    NGoto,
    /// Velocity-saturated operational-space goto through OpDynamics.
    Goto,
    /// The operational-space goal along a smooth quintic trajectory, through OpDynamics.
    Track,
}

impl Mode {
    /// Every mode, in the panel's order.
    pub const ALL: [Mode; 10] = [
        Mode::Float,
        Mode::NjHold,
        Mode::JHold,
        Mode::NHold,
        Mode::Hold,
        Mode::NjGoto,
        Mode::JGoto,
        Mode::NGoto,
        Mode::Goto,
        Mode::Track,
    ];

    /// The lab's name of the mode.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Float => "float",
            Mode::NjHold => "njhold",
            Mode::JHold => "jhold",
            Mode::NHold => "nhold",
            Mode::Hold => "hold",
            Mode::NjGoto => "njgoto",
            Mode::JGoto => "jgoto",
            Mode::NGoto => "ngoto",
            Mode::Goto => "goto",
            Mode::Track => "track",
        }
    }

    /// The mode called `name`, if any.
    pub fn from_name(name: &str) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether the mode controls the joints directly (the holds and gotos of joint space).
    pub fn is_joint_space(self) -> bool {
        matches!(self, Mode::NjHold | Mode::JHold | Mode::NjGoto | Mode::JGoto)
    }

    /// Whether the mode drives the arm to the joint goal (`njgoto`, `jgoto`).
    pub fn seeks_joint_goal(self) -> bool {
        matches!(self, Mode::NjGoto | Mode::JGoto)
    }

    /// Whether the mode drives the wrist to the operational-space goal (`ngoto`, `goto`, `track`).
    pub fn seeks_goal(self) -> bool {
        matches!(self, Mode::NGoto | Mode::Goto | Mode::Track)
    }

    /// All names, comma-separated, for error messages.
    pub fn names() -> String {
        Mode::ALL.map(Mode::name).join(", ")
    }
}

/// Joint PD acceleration −kp(q − q_d) − kv q̇ [rad/s²].
pub fn joint_pd(d: &Dynamics, q_goal: &Joints, s: &Settings) -> Joints {
    -s.kp_joint.component_mul(&(d.q - q_goal)) - s.kv_joint.component_mul(&d.dq)
}

/// Velocity-saturated joint command −kv(q̇ − q̇_d) toward a joint displacement `delta` = q_d − q, with
/// q̇_d = (kp/kv) delta clipped per joint to dqMax (zero command when kv = 0) [rad/s²].
pub fn joint_velocity_saturated(dq: &Joints, delta: &Joints, s: &Settings) -> Joints {
    Joints::from_fn(|i, _| {
        let (kp, kv, limit) = (s.kp_joint[i], s.kv_joint[i], s.dq_max[i]);
        if kv > 0.0 { -kv * (dq[i] - (kp / kv * delta[i]).clamp(-limit, limit)) } else { 0.0 }
    })
}

/// The joint goto command: velocity-saturated toward the joint goal.
pub fn joint_goto(d: &Dynamics, q_goal: &Joints, s: &Settings) -> Joints {
    joint_velocity_saturated(&d.dq, &(q_goal - d.q), s)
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
pub fn op_pd(error: &Vector6<f64>, twist: &Vector6<f64>, s: &Settings) -> Vector6<f64> {
    s.kp_op.component_mul(error) - s.kv_op.component_mul(twist)
}

/// Clips a vector's length to `limit`.
fn clip_norm(v: Vec3, limit: f64) -> Vec3 {
    let n = v.norm();
    if n > limit { v * (limit / n) } else { v }
}

/// Velocity-saturated operational-space command f′ = −kv(ẋ − ẋ_d): ẋ_d = (kp/kv) e with its linear part
/// clipped to vMax and its angular part to wMax.
pub fn op_goto(error: &Vector6<f64>, twist: &Vector6<f64>, s: &Settings) -> Vector6<f64> {
    let ratio = Vector6::from_fn(|i, _| if s.kv_op[i] > 0.0 { s.kp_op[i] / s.kv_op[i] } else { 0.0 });
    let (v_desired, w_desired) = split(&ratio.component_mul(error));
    let desired = join(clip_norm(v_desired, s.v_max), clip_norm(w_desired, s.w_max));
    -s.kv_op.component_mul(&(twist - desired))
}

/// Trajectory tracking f′ = ẍ_d + kp e + kv (ẋ_d − ẋ), e the error to the trajectory's current pose.
pub fn op_track(current: &Pose, twist: &Vector6<f64>, sample: &Sample, s: &Settings) -> Vector6<f64> {
    let goal = Pose { position: sample.position, orientation: sample.orientation };
    sample.acceleration
        + s.kp_op.component_mul(&pose_error(current, &goal))
        + s.kv_op.component_mul(&(sample.velocity - twist))
}

/// What a mode aims at during one tick.
#[derive(Clone, Copy, Debug)]
pub enum Target<'a> {
    /// No target (float).
    None,
    /// A joint configuration \[rad\].
    Joints(&'a Joints),
    /// A wrist-centre pose.
    Pose(&'a Pose),
    /// A trajectory sample, and the trajectory's final goal.
    Trajectory(&'a Sample, &'a Pose),
}

/// The torque command of `mode` this tick.
pub fn command(
    mode: Mode,
    d: &Dynamics,
    target: Target<'_>,
    s: &Settings,
    locks: &Locks,
    weights: &Weights,
) -> Joints {
    let current = || Pose::of(&d.kin);
    match (mode, target) {
        (Mode::Float, _) => d.gravity(),
        (Mode::NjHold, Target::Joints(q)) => joint_pd(d, q, s) + d.gravity(),
        (Mode::NjGoto, Target::Joints(q)) => joint_goto(d, q, s) + d.gravity(),
        (Mode::JHold, Target::Joints(q)) => d.a * joint_pd(d, q, s) + d.b_plus_g,
        (Mode::JGoto, Target::Joints(q)) => d.a * joint_goto(d, q, s) + d.b_plus_g,
        (Mode::NHold, Target::Pose(goal)) => {
            d.j.transpose() * op_pd(&pose_error(&current(), goal), &d.twist(), s) + d.gravity()
        }
        (Mode::NGoto, Target::Pose(goal)) => {
            d.j.transpose() * op_goto(&pose_error(&current(), goal), &d.twist(), s) + d.gravity()
        }
        (Mode::Hold, Target::Pose(goal)) => {
            let error = pose_error(&current(), goal);
            op_dynamics(d, &op_pd(&error, &d.twist(), s), &error, s, locks, weights)
        }
        (Mode::Goto, Target::Pose(goal)) => {
            let error = pose_error(&current(), goal);
            op_dynamics(d, &op_goto(&error, &d.twist(), s), &error, s, locks, weights)
        }
        (Mode::Track, Target::Trajectory(sample, goal)) => {
            let here = current();
            op_dynamics(
                d,
                &op_track(&here, &d.twist(), sample, s),
                &pose_error(&here, goal),
                s,
                locks,
                weights,
            )
        }
        // A mode given the wrong kind of target is a bug in the caller (Lab pairs them).
        (mode, target) => panic!("mode {} cannot use target {target:?}", mode.name()),
    }
}
