//! What the lab's own solution computes at the next tick, term by term: the singularity functions
//! against their bounds, the locks, n′, S, J_r, Λ_r, Γ0, f′ and τ (the page's Method tab shows them live).
//!
//! Nothing is derived again here: a copy of the lab runs one tick with a handler that delegates to
//! `LabSolution` and notes what it was given and what the handout's functions returned, so the τ shown is
//! the τ the lab commands.

use super::detection::{Locks, Weights};
use super::get_nonsingular_selection::Selection;
use super::handler::{
    CustomHandler, HandlerError, LabSolution, SingularityHandler, TickContext, TickInput, switching_law,
};
use super::modes::Mode;
use super::op_dynamics::{ReducedDynamics, reduced_dynamics};
use crate::lab::Lab;
use crate::math::Joints;
use crate::model::kinematics::Kinematics;
use crate::model::singularity_functions::SingularityFunctions;
use crate::settings::SingularityBound;
use nalgebra::Vector6;
use std::cell::RefCell;
use std::rc::Rc;

/// The OpDynamics terms of one tick, for the locks set at that tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpTerms {
    /// The mode's desired wrist acceleration f′ [m/s²; rad/s²], rows [v; ω].
    pub f_prime: Vector6<f64>,
    /// S for the set locks (n′ rows; the identity with none set).
    pub selection: Selection,
    /// J_r = S J and Λ_r = (J_r A⁻¹ J_rᵀ)⁻¹ for that S.
    pub reduced: ReducedDynamics,
    /// Γ0 [N·m], before the null-space projection (zero with no lock set).
    pub gamma_0: Joints,
    /// τ [N·m] of the handout's switching law at this tick (the plain law with handling off or no lock set).
    pub tau_switching: Joints,
}

/// The lab's next tick, explained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Explanation {
    /// Simulated time at the tick \[s\].
    pub time: f64,
    pub mode: Mode,
    /// The three singularity functions [m, m, 1] and their bounds.
    pub functions: SingularityFunctions,
    pub bound: SingularityBound,
    /// The lock flags the tick uses (with hysteresis) and the blend weights.
    pub locks: Locks,
    pub weights: Weights,
    /// n′ = 6 − the number of set locks.
    pub n_prime: usize,
    /// The OpDynamics terms; `None` in the modes that do not go through OpDynamics.
    pub op: Option<OpTerms>,
    /// τ [N·m] the lab's own solution commands at the tick; `None` when the tick stops the lab.
    pub tau: Option<Joints>,
    /// Whether the lab runs student code (then `tau` is what the lab's own solution would command).
    pub student_code: bool,
}

/// The lab's own solution, noting the OpDynamics terms of the tick it runs.
#[derive(Clone, Debug, Default)]
struct Recorder {
    own: LabSolution,
    noted: Rc<RefCell<Option<OpTerms>>>,
}

impl SingularityHandler for Recorder {
    fn selection(&mut self, input: &TickInput<'_>, locks: &Locks) -> Result<Selection, HandlerError> {
        self.own.selection(input, locks)
    }

    fn escape_torque(
        &mut self,
        input: &TickInput<'_>,
        f_prime: &Vector6<f64>,
        locks: &Locks,
    ) -> Result<Joints, HandlerError> {
        self.own.escape_torque(input, f_prime, locks)
    }

    fn op_dynamics(&mut self, input: &TickInput<'_>, f_prime: &Vector6<f64>) -> Result<Joints, HandlerError> {
        let locks = input.detection.locks;
        let selection = self.own.selection(input, &locks)?;
        let gamma_0 = if locks.count() == 0 {
            Joints::zeros()
        } else {
            self.own.escape_torque(input, f_prime, &locks)?
        };
        let tau_switching = switching_law(&mut self.own, input, f_prime)?;
        *self.noted.borrow_mut() = Some(OpTerms {
            f_prime: *f_prime,
            selection,
            reduced: reduced_dynamics(input.d, &selection),
            gamma_0,
            tau_switching,
        });
        self.own.op_dynamics(input, f_prime)
    }
}

impl CustomHandler for Recorder {
    fn begin_tick(&mut self, context: &TickContext<'_>) {
        self.own.begin_tick(context.goal);
    }

    fn clone_box(&self) -> Box<dyn CustomHandler> {
        Box::new(self.clone())
    }
}

/// Explains the tick `lab` runs next (the lab itself is not changed).
pub fn explain(lab: &Lab) -> Explanation {
    let settings = lab.settings();
    let q = lab.sim_state().q;
    let functions = SingularityFunctions::of(&Kinematics::new(&q));
    let bound = settings.singularity_bound;
    let mut next = lab.clone();
    let noted = Rc::new(RefCell::new(None));
    next.set_handler(Some(Box::new(Recorder { own: LabSolution::default(), noted: Rc::clone(&noted) })));
    let ran = !lab.state().diverged && matches!(next.step(1), Ok(1));
    // A tick that ran keeps its locks; one that stopped did not, so they are found as the tick would.
    let locks = if ran { next.locks() } else { lab.locks().update(&functions, &bound) };
    let op = if lab.mode().uses_op_dynamics() { *noted.borrow() } else { None };
    Explanation {
        time: lab.sim_state().time,
        mode: lab.mode(),
        functions,
        bound,
        locks,
        weights: lab.singularity_weights(),
        n_prime: 6 - locks.count(),
        op,
        tau: ran.then(|| *next.tau_commanded()),
        student_code: lab.handler().is_some(),
    }
}
