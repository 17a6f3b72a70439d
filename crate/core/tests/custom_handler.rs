//! A lab runs a custom handler (the hook student code plugs into) through the same code path as its own
//! solution: one that delegates to `LabSolution` (telling it each tick's goal) reproduces the lab bit for
//! bit, it is told each tick, `reset` and clones keep it, and a failing function stops the lab with the
//! last good state kept.

mod common;

use common::dual_test;
use nalgebra::Vector6;
use puma_core::control::detection::{Locks, Weights};
use puma_core::control::get_nonsingular_selection::Selection;
use puma_core::control::handler::{
    CustomHandler, HandlerError, LabSolution, SingularityHandler, TickContext, TickInput,
};
use puma_core::lab::LabState;
use puma_core::{Joints, Lab, Settings};

/// The lab's own solution behind the custom hook, counting ticks; fails at `fail_at` if set.
#[derive(Clone, Debug, Default)]
struct Delegate {
    own: LabSolution,
    ticks_seen: Vec<u64>,
    fail_at: Option<u64>,
}

impl SingularityHandler for Delegate {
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
        if self.fail_at == self.ticks_seen.last().copied() {
            return Err(HandlerError { function: "opDynamics", reason: "threw: test".into() });
        }
        self.own.op_dynamics(input, f_prime)
    }
}

impl CustomHandler for Delegate {
    fn begin_tick(&mut self, context: &TickContext<'_>) {
        self.own.begin_tick(context.goal);
        self.ticks_seen.push(context.tick);
    }

    fn clone_box(&self) -> Box<dyn CustomHandler> {
        Box::new(Delegate { fail_at: self.fail_at, ..Delegate::default() })
    }
}

#[dual_test]
fn a_delegating_handler_reproduces_the_lab_bit_for_bit() {
    for preset in ["ready-all-three", "head-lock", "approach-across-wrist"] {
        let mut own = Lab::new(Settings::default()).unwrap();
        own.load_preset(preset).unwrap();
        let mut custom = own.clone();
        custom.set_handler(Some(Box::new(Delegate::default())));
        assert_eq!(own.step(1500).unwrap(), 1500);
        assert_eq!(custom.step(1500).unwrap(), 1500);
        // Everything but the reported blend weights, which are the switching law's with a custom handler
        // (student code switches at the flags; this one happens to blend).
        let without_weights = |lab: &Lab| LabState { singularity_weights: Weights::default(), ..lab.state() };
        assert_eq!(without_weights(&own), without_weights(&custom), "{preset}");
        assert_eq!(custom.ticks(), 1500);
    }
}

#[dual_test]
fn the_handler_is_told_every_tick_and_kept_by_reset_and_clone() {
    let mut lab = Lab::new(Settings::default()).unwrap();
    lab.set_handler(Some(Box::new(Delegate::default())));
    lab.step(3).unwrap();
    lab.reset(None).unwrap();
    lab.step(2).unwrap();
    assert!(lab.handler().is_some(), "reset keeps the handler");
    let seen = format!("{:?}", lab.handler().unwrap());
    assert!(seen.contains("ticks_seen: [0, 1, 2, 0, 1]"), "{seen}");
    assert!(lab.clone().handler().is_some(), "a clone runs the same code");
    lab.set_handler(None);
    assert!(lab.handler().is_none());
}

#[dual_test]
fn a_failing_function_stops_the_lab_and_keeps_the_last_good_state() {
    let mut lab = Lab::new(Settings::default()).unwrap();
    lab.load_preset("wrist-lock").unwrap();
    lab.set_handler(Some(Box::new(Delegate { fail_at: Some(10), ..Delegate::default() })));
    assert_eq!(lab.step(100).unwrap(), 10, "ticks 0 to 9 ran, tick 10 failed");
    let state = lab.state();
    assert!(state.diverged);
    assert!(state.message.contains("opDynamics threw: test"), "{}", state.message);
    assert_eq!(lab.ticks(), 10);
    assert!(state.q.iter().all(|q| q.is_finite()));
    assert_eq!(lab.step(5).unwrap(), 0, "a stopped lab stays stopped until reset");
    lab.reset(None).unwrap();
    assert!(!lab.state().diverged);
}
