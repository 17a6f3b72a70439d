//! Pins the controller modes from non-singular starts: every goto reaches its goal within a stated time and
//! tolerance (and, with the defaults, within the torque limits: the handout's basic test), holds hold,
//! float keeps a resting arm at rest, and switching modes never makes the arm jump.

mod common;

use common::dual_test;

use puma_core::control::modes::Mode;
use puma_core::control::orientation::orientation_error;
use puma_core::{Joints, Kinematics, Lab, Settings, Vec3};

/// A configuration well away from every singularity (the model document's sample).
fn start() -> Joints {
    Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2)
}

/// A second non-singular configuration, 0.3–0.4 rad away on every joint.
fn target() -> Joints {
    Joints::new(0.65, -0.45, 0.85, 0.15, -1.05, 0.55)
}

fn lab_at(q: Joints) -> Lab {
    let mut lab = Lab::new(Settings::default()).expect("default settings are valid");
    lab.reset(Some(q)).expect("start within limits");
    lab
}

/// Position [m] and orientation [rad] errors of the wrist to the lab's operational-space goal.
fn pose_errors(lab: &Lab) -> (f64, f64) {
    let s = lab.state();
    (
        (s.goal.position - s.pose.position).norm(),
        orientation_error(&s.goal.orientation, &s.pose.orientation).norm(),
    )
}

#[dual_test]
fn joint_gotos_reach_their_goal() {
    for mode in [Mode::JGoto, Mode::NjGoto] {
        let mut lab = lab_at(start());
        lab.set_mode(mode);
        lab.set_joint_goal(target()).unwrap();
        lab.step(4000).unwrap();
        let s = lab.state();
        let err = (s.q - target()).abs().max();
        let name = mode.name();
        assert!(err < 2e-3, "{name}: joint error {err:.2e} rad after 4 s (tolerance 2e-3)");
        assert!(s.dq.abs().max() < 1e-2, "{name}: still moving at {:.2e} rad/s", s.dq.abs().max());
        if mode == Mode::JGoto {
            assert!(err < 1e-5, "jgoto: joint error {err:.2e} rad after 4 s (tolerance 1e-5)");
            assert!(s.torque_ratio_peak <= 1.0, "jgoto: torque ratio peak {:.3} > 1", s.torque_ratio_peak);
        }
    }
}

#[dual_test]
fn operational_gotos_reach_their_goal() {
    let goal = puma_core::control::Pose::of(&Kinematics::new(&target()));
    for (mode, seconds, tol_p, tol_r) in
        [(Mode::Goto, 4.0, 1e-4, 1e-3), (Mode::Track, 4.0, 1e-4, 1e-3), (Mode::NGoto, 6.0, 5e-3, 5e-2)]
    {
        let mut lab = lab_at(start());
        lab.set_mode(mode);
        let q = goal.orientation.quaternion();
        lab.set_goal(goal.position, Some([q.w, q.i, q.j, q.k])).unwrap();
        lab.step((seconds * 1000.0) as u32).unwrap();
        let (ep, er) = pose_errors(&lab);
        let s = lab.state();
        let name = mode.name();
        assert!(!s.diverged, "{name}: {}", s.message);
        assert!(
            ep < tol_p && er < tol_r,
            "{name}: errors {ep:.2e} m, {er:.2e} rad after {seconds} s (tolerances {tol_p:e} m, {tol_r:e} rad)"
        );
        if mode != Mode::NGoto {
            assert!(s.torque_ratio_peak <= 1.0, "{name}: torque ratio peak {:.3} > 1", s.torque_ratio_peak);
        }
    }
}

#[dual_test]
fn holds_hold_after_a_moving_switch() {
    // (mode, seconds, tolerance [m]): the decoupled holds are exact; njhold converges within seconds;
    // nhold (Jᵀ f′ with the same gains as forces, no Λ) is lightly damped against ~20 kg of effective
    // mass and still rings after 10 s, which is the point the course makes with it.
    for (mode, seconds, tol) in
        [(Mode::JHold, 2, 1e-9), (Mode::Hold, 2, 1e-9), (Mode::NjHold, 3, 1e-4), (Mode::NHold, 10, 1.5e-2)]
    {
        let mut lab = lab_at(start());
        lab.set_mode(Mode::JGoto);
        lab.set_joint_goal(target()).unwrap();
        lab.step(400).unwrap(); // moving at the joint velocity limit
        lab.set_mode(mode);
        let captured = lab.state().pose.position;
        let mut worst = 0.0f64;
        for _ in 0..seconds * 10 {
            lab.step(100).unwrap();
            worst = worst.max((lab.state().pose.position - captured).norm());
        }
        let drift = (lab.state().pose.position - captured).norm();
        let name = mode.name();
        assert!(
            drift < tol,
            "{name}: wrist {drift:.2e} m from the captured pose after {seconds} s (tolerance {tol:e})"
        );
        assert!(worst < 0.05, "{name}: wandered {worst:.2e} m from the captured pose");
    }
}

#[dual_test]
fn float_keeps_a_resting_arm_at_rest() {
    let mut lab = lab_at(start());
    lab.set_mode(Mode::Float);
    lab.step(5000).unwrap();
    let s = lab.state();
    let moved = (s.q - start()).abs().max();
    assert!(moved < 1e-9, "float moved a resting arm by {moved:.2e} rad in 5 s");
}

#[dual_test]
fn mode_switches_never_jump() {
    let modes = Mode::ALL;
    let mut worst = 0.0f64;
    for &mode in &modes {
        let mut lab = lab_at(start());
        lab.set_mode(Mode::Goto);
        let goal = Kinematics::new(&target()).p_wrist_in_base();
        lab.set_goal(goal, None).unwrap();
        lab.step(500).unwrap(); // mid-motion
        let before = lab.state().dq;
        lab.set_mode(mode);
        lab.step(1).unwrap();
        let qdd = (lab.state().dq - before).abs().max() * 1000.0;
        // Decoupled modes command at most kv · (|q̇| + dqMax) ≈ 40 · 0.8 rad/s² per joint. Without
        // decoupling the same kv acts as a torque on the 0.2 kg·m² wrist joints, so up to about
        // 40 · 0.8 / 0.2 = 160 rad/s². A switch that captured a stale pose would command far more.
        let bound = if matches!(mode, Mode::NjHold | Mode::NjGoto | Mode::NHold | Mode::NGoto) {
            200.0
        } else {
            60.0
        };
        worst = worst.max(qdd / bound);
        assert!(
            qdd < bound,
            "switch goto → {}: |q̈| = {qdd:.1} rad/s² on the first tick (bound {bound})",
            mode.name()
        );
    }
    assert!(worst < 1.0, "worst |q̈| at a switch {:.0} % of its bound", worst * 100.0);
}

#[dual_test]
fn a_tiny_derivative_gain_gives_no_nan() {
    // kv = 1e-310 is inside the range [0, 200]; kp/kv overflows to ∞, and ∞ · 0 at zero error is NaN.
    // The gotos must treat that as "no motion wanted" (and ±∞ as the speed limit), never as NaN torque.
    for (mode, settings) in [
        ("jgoto", Settings { kv_joint: Joints::repeat(1e-310), ..Settings::default() }),
        ("njgoto", Settings { kv_joint: Joints::repeat(1e-310), ..Settings::default() }),
        ("goto", Settings { kv_op: nalgebra::Vector6::repeat(1e-310), ..Settings::default() }),
        ("ngoto", Settings { kv_op: nalgebra::Vector6::repeat(1e-310), ..Settings::default() }),
    ] {
        let mut lab = Lab::new(settings).unwrap();
        lab.reset(Some(Joints::new(0.3, -0.8, 0.9, 0.5, -0.7, 0.2))).unwrap();
        lab.set_mode(Mode::from_name(mode).unwrap());
        lab.step(10).unwrap();
        let s = lab.state();
        assert!(!s.diverged, "{mode} at zero error with kv = 1e-310: {}", s.message);
        assert!(s.tau_commanded.iter().all(|t| t.is_finite()), "{mode}: τ = {:?}", s.tau_commanded);
        // And with an error to go: the desired speed is the limit, still finite.
        let goal = s.pose.position + Vec3::new(0.05, 0.0, 0.0);
        lab.set_goal(goal, None).unwrap();
        lab.set_joint_goal(s.q + Joints::repeat(0.1)).unwrap();
        lab.step(10).unwrap();
        let s = lab.state();
        assert!(
            s.tau_commanded.iter().all(|t| t.is_finite()),
            "{mode} with an error: τ = {:?}",
            s.tau_commanded
        );
    }
}
