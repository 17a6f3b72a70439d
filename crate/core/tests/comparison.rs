//! Pins the A/B comparison: B starts from A's state with handling off, follows A's goals, mode and settings,
//! and on a singular preset fails the handout's basic test where A passes it. (That B restarts with each of
//! A's resets is the session's job: tests/session.rs.)

mod common;

use common::dual_test;
use puma_core::comparison::Comparison;
use puma_core::control::modes::Mode;
use puma_core::{Lab, Settings, Vec3};

/// Runs A and B for `seconds` in frames of 16 ticks, as the page does.
fn run(a: &mut Lab, b: &mut Comparison, seconds: f64) {
    for _ in 0..(seconds * 1000.0 / 16.0).round() as u32 {
        b.follow(a);
        let ran = a.step(16).unwrap();
        b.step(ran);
    }
}

#[dual_test]
fn b_runs_the_same_preset_with_handling_off_and_fails_where_a_passes() {
    let mut a = Lab::new(Settings::default()).unwrap();
    a.load_preset("ready-all-three").unwrap();
    let mut b = Comparison::new(&a);
    assert!(!b.lab().settings().singularity_handling);
    assert_eq!(b.lab().sim_state().q, a.sim_state().q, "same start");
    run(&mut a, &mut b, 4.0);
    assert_eq!(b.lab().sim_state().time, a.sim_state().time, "in step");
    let (pa, pb) = (a.state().torque_ratio_peak, b.lab().state().torque_ratio_peak);
    assert!(pa < 1.0, "A (handling on) within the limits: {pa}");
    assert!(pb > 1.0, "B (handling off) exceeds a limit: {pb}");
    let reached = (a.state().pose.position - a.goal().position).norm();
    assert!(reached < 0.01, "A reached its goal: {reached} m");
}

#[dual_test]
fn b_follows_a_goal_mode_and_settings() {
    let mut a = Lab::new(Settings::default()).unwrap();
    a.set_mode(Mode::Goto);
    let mut b = Comparison::new(&a);
    let goal = a.state().pose.position + Vec3::new(0.05, 0.1, -0.1);
    a.set_goal(goal, None).unwrap();
    let mut s = *a.settings();
    s.kp_op.fill(300.0);
    a.set_settings(s).unwrap();
    run(&mut a, &mut b, 0.5);
    assert_eq!(b.lab().goal(), a.goal());
    assert_eq!(b.lab().settings().kp_op, s.kp_op);
    assert!(!b.lab().settings().singularity_handling, "B keeps handling off");
    a.set_mode(Mode::Track);
    run(&mut a, &mut b, 0.1);
    assert_eq!(b.lab().mode(), Mode::Track);
    // A restart from A's state (what the session does on a reset) puts B where A is.
    a.load_preset("elbow-lock-near").unwrap();
    let b = Comparison::new(&a);
    assert_eq!(b.lab().sim_state().q, a.sim_state().q);
    assert_eq!(b.lab().sim_state().time, 0.0);
    assert_eq!(b.lab().preset(), a.preset());
}
