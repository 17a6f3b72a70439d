//! The handout's three functions behind one trait: `GetNonsingularSelection`, `GetEscapeTorque` and
//! `OpDynamics`. The lab's own solution (`LabSolution`) implements it; a student's code plugs in through
//! the same trait, so both run through one code path.

use super::Pose;
use super::detection::{Detection, Locks};
use super::gains::Gains;
use super::get_escape_torque::{GoalCache, escape_acceleration, goal_configuration, goal_configuration_of};
use super::get_nonsingular_selection::{Selection, get_nonsingular_selection};
use super::laws::op_goto_selected;
use super::op_dynamics::{TaskInertia, blend, op_dynamics_plain, op_dynamics_singular_shared};
use crate::math::Joints;
use crate::model::tick::{Algorithms, Dynamics};
use crate::settings::Settings;
use core::any::Any;
use core::fmt;
use nalgebra::Vector6;

/// What the handout's functions may read at one tick of an OpDynamics mode.
#[derive(Clone, Copy, Debug)]
pub struct TickInput<'a> {
    /// The model at this tick's state (q, q̇, kinematics, J, A, b + G).
    pub d: &'a Dynamics,
    /// The pose error to the mode's goal [m; rad] (what the handout's f′/kp stands for).
    pub dx: &'a Vector6<f64>,
    /// The wrist centre's twist ẋ = J q̇ at this tick (`Dynamics::twist`, computed once per tick).
    pub twist: &'a Vector6<f64>,
    /// The lock flags and blend weights of this tick.
    pub detection: &'a Detection,
    /// The gains and switches the controllers read.
    pub gains: &'a Gains,
    /// Whether f′ is the velocity-saturated goto's (then the singular law clips the desired twist after
    /// the selection, `laws::op_goto_selected`).
    pub velocity_saturated: bool,
}

/// A handler function that failed (student code that threw or returned something unusable): the lab
/// stops as on a divergence, with this in its message.
#[derive(Clone, Debug, PartialEq)]
pub struct HandlerError {
    /// The handout's name of the function that failed.
    pub function: &'static str,
    /// What was wrong.
    pub reason: String,
}

impl fmt::Display for HandlerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.function, self.reason)
    }
}

impl std::error::Error for HandlerError {}

/// The handout's three functions. `op_dynamics` has a default: the handout's switching law built from
/// this handler's S and Γ0.
pub trait SingularityHandler {
    /// `GetNonsingularSelection`: S for the active `locks` (n′ = 6 − their number rows).
    fn selection(&mut self, input: &TickInput<'_>, locks: &Locks) -> Result<Selection, HandlerError>;

    /// `GetEscapeTorque`: Γ0 [N·m] for the active `locks`, before the null-space projection.
    fn escape_torque(
        &mut self,
        input: &TickInput<'_>,
        f_prime: &Vector6<f64>,
        locks: &Locks,
    ) -> Result<Joints, HandlerError>;

    /// A⁻¹ Γ0 [rad/s²] for the Γ0 the last `escape_torque` call returned, where the handler has it without
    /// a solve (the lab's own Γ0 is A times a joint acceleration); by default `None`, and the singular law
    /// solves for it.
    fn escape_acceleration(&self) -> Option<Joints> {
        None
    }

    /// `OpDynamics`: the torque [N·m] for the desired wrist acceleration f′ [m/s²; rad/s²]. By default:
    /// the plain law with handling off or no flag set, else the singular law for the set flags.
    fn op_dynamics(&mut self, input: &TickInput<'_>, f_prime: &Vector6<f64>) -> Result<Joints, HandlerError> {
        switching_law(self, input, f_prime)
    }
}

/// What a lab knows at the start of a tick beyond `TickInput`: the time, the pose the mode steers to and
/// the settings (student code reads them as the course's globals).
#[derive(Clone, Copy, Debug)]
pub struct TickContext<'a> {
    /// Simulated time at this tick \[s\].
    pub time: f64,
    /// The servo tick's index since the last reset (0 at the first tick).
    pub tick: u64,
    /// The pose the OpDynamics modes steer to: the goal in `goto` and `track`, the captured pose in `hold`
    /// and `nhold`; the goal in the other modes.
    pub goal: &'a Pose,
    pub settings: &'a Settings,
}

/// A handler a lab runs instead of its own solution (student code): the handout's three functions, told
/// when each tick starts, and copied with the lab (an A/B comparison or a restored link runs the same code).
pub trait CustomHandler: SingularityHandler + fmt::Debug {
    /// Called once at the start of every tick of every mode, before any of the three functions.
    fn begin_tick(&mut self, context: &TickContext<'_>);

    /// A copy for another lab: the same functions, with fresh per-tick state.
    fn clone_box(&self) -> Box<dyn CustomHandler>;

    /// Told when the lab is reset (`Lab::reset`, and so `load_preset`): what it records per run starts
    /// again. By default nothing.
    fn reset(&mut self) {}

    /// The handler as `Any`, for an owner that knows its concrete type and reads what it recorded (the JS
    /// API reads the student code's call counts). By default `None`.
    fn as_any(&self) -> Option<&dyn Any> {
        None
    }
}

impl Clone for Box<dyn CustomHandler> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// The handout's OpDynamics: the plain law with handling off or no flag set, else the singular law for
/// the set flags, with `handler`'s S and Γ0.
pub fn switching_law<H: SingularityHandler + ?Sized>(
    handler: &mut H,
    input: &TickInput<'_>,
    f_prime: &Vector6<f64>,
) -> Result<Joints, HandlerError> {
    // J̇ q̇ once per tick, however many laws run.
    let bias = input.d.kin.bias_acceleration(&input.d.dq);
    let locks = input.detection.locks;
    if !input.gains.handling.enabled || locks.count() == 0 {
        return Ok(op_dynamics_plain(input.d, f_prime, &bias));
    }
    singular_law(handler, input, f_prime, &bias, &locks, &mut None)
}

/// The singular law for `locks` with `handler`'s S and Γ0; a goto's f′ is saturated after the selection.
fn singular_law<H: SingularityHandler + ?Sized>(
    handler: &mut H,
    input: &TickInput<'_>,
    f_prime: &Vector6<f64>,
    bias: &Vector6<f64>,
    locks: &Locks,
    task_inertia: &mut Option<TaskInertia>,
) -> Result<Joints, HandlerError> {
    // Read where it was returned (moving it out of the `Result` is a `memory.copy` in wasm).
    let selection = handler.selection(input, locks);
    let selection = match &selection {
        Ok(selection) => selection,
        Err(error) => return Err(error.clone()),
    };
    let gamma_0 = handler.escape_torque(input, f_prime, locks)?;
    let a_inv_gamma_0 = handler.escape_acceleration();
    let f_prime = if input.velocity_saturated {
        op_goto_selected(input.dx, input.twist, &input.gains.op, &selection.s)
    } else {
        *f_prime
    };
    let d = input.d;
    Ok(match d.algorithms {
        Algorithms::ClosedForm => {
            let task_inertia = task_inertia.get_or_insert_with(|| TaskInertia::new(d));
            if let Some(a_inv_gamma_0) = &a_inv_gamma_0 {
                task_inertia.know_escape(d, &gamma_0, a_inv_gamma_0);
            }
            op_dynamics_singular_shared(d, task_inertia, &f_prime, bias, selection, &gamma_0)
        }
        #[cfg(feature = "reference")]
        Algorithms::Reference => {
            super::op_dynamics::op_dynamics_singular(d, &f_prime, bias, selection, &gamma_0)
        }
    })
}

/// The lab's own solution of the handout's three functions.
///
/// - `singularityHandling` off: the plain law, everywhere.
/// - On, `singularityBlend` off: the handout's switching law (the trait's default).
/// - On, blend on (the default): the laws of every subset of locks, blended by each lock's weight.
///
/// One value serves one tick: it solves for the goal's configuration, and the escape torque toward it,
/// once, however many laws blend (toward a goal configuration Γ0 does not depend on the locks). Told the
/// goal at the start of each tick (`begin_tick`), it keeps the goal's inverse-kinematics solutions from
/// tick to tick while the goal stays the same; without it, the goal is the pose the error points to.
#[derive(Clone, Copy, Debug, Default)]
pub struct LabSolution {
    /// Γ0 toward the goal's own configuration and A⁻¹ Γ0, once solved for this tick; `Some(None)` when no
    /// configuration within the limits reaches the goal (then Γ0 is the per-lock fallback).
    toward_goal: Option<Option<(Joints, Joints)>>,
    /// A⁻¹ Γ0 of the last Γ0 returned (`escape_acceleration`).
    last_escape: Option<Joints>,
    /// The pose the mode steers to at this tick, when told (`begin_tick`).
    goal: Option<Pose>,
    /// The goal's point, R06 and solutions, kept across ticks.
    solutions: GoalCache,
}

impl LabSolution {
    /// Starts a tick that steers to `goal` (`TickContext::goal`): what was solved for the last tick is
    /// dropped, the goal's kept solutions stay.
    pub fn begin_tick(&mut self, goal: &Pose) {
        self.toward_goal = None;
        self.last_escape = None;
        self.goal = Some(*goal);
    }
}

impl SingularityHandler for LabSolution {
    fn selection(&mut self, input: &TickInput<'_>, locks: &Locks) -> Result<Selection, HandlerError> {
        Ok(get_nonsingular_selection(&input.d.kin, locks))
    }

    /// The escape servos toward the goal's own configuration (see `get_escape_torque`).
    fn escape_torque(
        &mut self,
        input: &TickInput<'_>,
        _f_prime: &Vector6<f64>,
        locks: &Locks,
    ) -> Result<Joints, HandlerError> {
        let (d, dx, gains) = (input.d, input.dx, &input.gains.joint);
        let (goal, solutions) = (&self.goal, &mut self.solutions);
        // `get_escape_torque`, with A⁻¹ Γ0 kept.
        let escape = |goal: Option<&Joints>| {
            let acceleration = escape_acceleration(d, dx, locks, gains, goal);
            (d.a * acceleration, acceleration)
        };
        let toward_goal = *self.toward_goal.get_or_insert_with(|| {
            match goal {
                Some(goal) => goal_configuration_of(&d.q, goal, solutions),
                None => goal_configuration(&d.kin, &d.q, dx),
            }
            .map(|goal| escape(Some(&goal)))
        });
        let (gamma_0, acceleration) = toward_goal.unwrap_or_else(|| escape(None));
        self.last_escape = Some(acceleration);
        Ok(gamma_0)
    }

    fn escape_acceleration(&self) -> Option<Joints> {
        self.last_escape
    }

    fn op_dynamics(&mut self, input: &TickInput<'_>, f_prime: &Vector6<f64>) -> Result<Joints, HandlerError> {
        let handling = input.gains.handling;
        if !(handling.enabled && handling.blend) {
            // The trait's default: plain, or the handout's switching law.
            return switching_law(self, input, f_prime);
        }
        let bias = input.d.kin.bias_acceleration(&input.d.dq);
        // Λ⁻¹ once for every singular law of the blend.
        let mut task_inertia = None;
        blend(&input.detection.weights, |subset| {
            if subset.count() == 0 {
                Ok(op_dynamics_plain(input.d, f_prime, &bias))
            } else {
                singular_law(self, input, f_prime, &bias, subset, &mut task_inertia)
            }
        })
    }
}
