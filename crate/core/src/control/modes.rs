//! The lab's controller modes, one small function each, following the course's definitions (handout
//! equations (4)–(8)). Each returns a joint torque command τ [N·m] from the tick's `Dynamics`; the
//! laws themselves are in `laws.rs`, OpDynamics behind the `SingularityHandler`.

use super::Pose;
use super::detection::Detection;
use super::gains::{Gains, JointGains, OpGains};
use super::handler::{HandlerError, SingularityHandler, TickInput};
use super::laws::{joint_goto, joint_pd, op_goto, op_pd, op_track, pose_error};
use super::stability::{joint_inertias, stable_gains, stable_op_gains};
use super::trajectory::TrajectorySample;
use crate::math::Joints;
use crate::model::tick::Dynamics;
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

    /// Whether the mode's torque goes through OpDynamics (`hold`, `goto`, `track`), where singularity
    /// handling applies.
    pub fn uses_op_dynamics(self) -> bool {
        matches!(self, Mode::Hold | Mode::Goto | Mode::Track)
    }

    /// All names, comma-separated, for error messages.
    pub fn names() -> String {
        Mode::ALL.map(Mode::name).join(", ")
    }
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
    Trajectory(&'a TrajectorySample, &'a Pose),
}

/// The torque command of `mode` this tick; the OpDynamics modes go through `handler` (an error only
/// from a handler that failed, such as student code).
pub fn command(
    mode: Mode,
    d: &Dynamics,
    target: Target<'_>,
    gains: &Gains,
    detection: &Detection,
    handler: &mut dyn SingularityHandler,
) -> Result<Joints, HandlerError> {
    let current = || Pose::of(&d.kin);
    let (joint, op) = (&gains.joint, &gains.op);
    // The undecoupled modes apply the gains to the arm's own inertia: scaled where that loop would be
    // unstable at the servo rate (`stability.rs`), unchanged elsewhere.
    let stable_joint = || {
        let (kp, kv) = stable_gains(&joint.kp, &joint.kv, &joint_inertias(d), gains.dt);
        JointGains::new(kp, kv, joint.dq_max)
    };
    let stable_op = || {
        let (kp, kv) = stable_op_gains(d, &op.kp, &op.kv, gains.dt);
        OpGains::new(kp, kv, op.v_max, op.w_max)
    };
    let mut op_dynamics = |f_prime: &Vector6<f64>, dx: &Vector6<f64>, twist: &Vector6<f64>| {
        let velocity_saturated = mode == Mode::Goto;
        handler.op_dynamics(&TickInput { d, dx, twist, detection, gains, velocity_saturated }, f_prime)
    };
    Ok(match (mode, target) {
        (Mode::Float, _) => d.gravity(),
        (Mode::NjHold, Target::Joints(q)) => joint_pd(&d.q, &d.dq, q, &stable_joint()) + d.gravity(),
        (Mode::NjGoto, Target::Joints(q)) => joint_goto(&d.q, &d.dq, q, &stable_joint()) + d.gravity(),
        (Mode::JHold, Target::Joints(q)) => d.a * joint_pd(&d.q, &d.dq, q, joint) + d.b_plus_g,
        (Mode::JGoto, Target::Joints(q)) => d.a * joint_goto(&d.q, &d.dq, q, joint) + d.b_plus_g,
        (Mode::NHold, Target::Pose(goal)) => {
            d.j.transpose() * op_pd(&pose_error(&current(), goal), &d.twist(), &stable_op()) + d.gravity()
        }
        (Mode::NGoto, Target::Pose(goal)) => {
            d.j.transpose() * op_goto(&pose_error(&current(), goal), &d.twist(), &stable_op()) + d.gravity()
        }
        (Mode::Hold, Target::Pose(goal)) => {
            let (error, twist) = (pose_error(&current(), goal), d.twist());
            op_dynamics(&op_pd(&error, &twist, op), &error, &twist)?
        }
        (Mode::Goto, Target::Pose(goal)) => {
            let (error, twist) = (pose_error(&current(), goal), d.twist());
            op_dynamics(&op_goto(&error, &twist, op), &error, &twist)?
        }
        (Mode::Track, Target::Trajectory(sample, goal)) => {
            let (here, twist) = (current(), d.twist());
            op_dynamics(&op_track(&here, &twist, sample, op), &pose_error(&here, goal), &twist)?
        }
        // A mode given the wrong kind of target is a bug in the caller (Lab pairs them).
        (mode, _) => panic!("mode {} cannot use this kind of target", mode.name()),
    })
}
