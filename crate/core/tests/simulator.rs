//! Pins the simulator: energy is conserved in free motion (τ = G) within the documented bound, joint stops
//! keep q within its range plus the documented margin, the torque clamp clamps while `torqueRatioPeak`
//! reports the unclamped demand, and divergence stops the lab with a message and the last good state.

mod common;

use common::dual_test;

use puma_core::control::modes::Mode;
use puma_core::model::dynamics::{gravity_torque, mass_matrix_with_rotors};
use puma_core::model::puma560::{Q_MAX, Q_MIN};
use puma_core::model::tick::Dynamics;
use puma_core::sim::{STOP_MARGIN, State, integrate};
use puma_core::{Joints, Kinematics, Lab, Settings};

fn kinetic_energy(state: &State) -> f64 {
    let a = mass_matrix_with_rotors(&Kinematics::new(&state.q));
    0.5 * state.dq.dot(&(a * state.dq))
}

/// Relative energy drift of 10 s of free motion with gravity compensated (τ = G), at `rate` Hz.
fn energy_drift(rate: f64, qd0: Joints) -> (f64, f64) {
    let mut state = State { q: Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2), dq: qd0, time: 0.0 };
    let e0 = kinetic_energy(&state);
    let (mut worst, dt) = (0.0f64, 1.0 / rate);
    for _ in 0..(10.0 * rate) as usize {
        let d = Dynamics::new(&state.q, &state.dq, true);
        let tau = gravity_torque(&d.kin);
        state = integrate(&state, &d, &tau, dt).expect("free motion does not diverge");
        worst = worst.max((kinetic_energy(&state) - e0).abs() / e0);
    }
    ((kinetic_energy(&state) - e0) / e0, worst)
}

#[dual_test]
fn free_motion_conserves_energy() {
    // Slow enough that no joint reaches a stop in 10 s.
    let qd0 = Joints::new(0.05, -0.04, 0.03, -0.1, 0.12, -0.1);
    let (end, worst) = energy_drift(1000.0, qd0);
    assert!(worst < 1e-5, "10 s at 1 kHz: energy drift at the end {end:.2e}, worst {worst:.2e} (bound 1e-5)");
}

#[dual_test]
fn joint_stops_hold_a_goal_outside_the_limits() {
    for (mode, torque_limit) in [(Mode::NjGoto, false), (Mode::JGoto, false), (Mode::NjGoto, true)] {
        let mut lab =
            Lab::new(Settings { torque_limit, dq_max: Joints::repeat(2.0), ..Settings::default() }).unwrap();
        lab.reset(Some(Joints::new(2.5, -0.8, 1.2, 2.7, -1.4, 4.3))).unwrap();
        lab.set_mode(mode);
        // Every joint's goal is beyond a limit.
        let goal = Joints::from_fn(|i, _| if i % 2 == 0 { Q_MAX[i] + 0.8 } else { Q_MIN[i] - 0.8 });
        lab.set_joint_goal(goal.map(|x| x.clamp(-6.2, 6.2))).unwrap();
        let mut worst = 0.0f64;
        for _ in 0..500 {
            lab.step(10).unwrap();
            let q = lab.state().q;
            for i in 0..6 {
                worst = worst.max(q[i] - Q_MAX[i]).max(Q_MIN[i] - q[i]);
            }
        }
        let s = lab.state();
        assert!(!s.diverged, "{}: {}", mode.name(), s.message);
        assert!(s.q.iter().all(|x| x.is_finite()), "{}: q became non-finite", mode.name());
        assert!(
            worst <= STOP_MARGIN + 1e-12,
            "{} (torque limit {torque_limit}): q left its range by {:.3}° (margin {:.1}°)",
            mode.name(),
            worst.to_degrees(),
            STOP_MARGIN.to_degrees()
        );
    }
}

#[dual_test]
fn torque_clamp_clamps_and_the_peak_reports_the_demand() {
    let limits = Joints::new(97.6, 20.0, 89.4, 24.2, 20.1, 21.3);
    let mut lab =
        Lab::new(Settings { torque_limit: true, torque_limits: limits, ..Settings::default() }).unwrap();
    lab.reset(Some(Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2))).unwrap();
    lab.set_mode(Mode::JHold);
    lab.step(1).unwrap();
    let s = lab.state();
    // Holding this pose needs |G2| ≈ 29.7 N·m > 20 N·m: the applied torque is clamped, the demand is not.
    assert!((s.tau[1].abs() - 20.0).abs() < 1e-12, "applied τ2 = {} with a 20 N·m limit", s.tau[1]);
    assert!(s.tau_commanded[1].abs() > 29.0, "commanded τ2 = {}", s.tau_commanded[1]);
    assert!(
        s.torque_ratio_peak > 1.45,
        "torqueRatioPeak {} should report the unclamped demand",
        s.torque_ratio_peak
    );
    for i in 0..6 {
        assert!(
            s.tau[i].abs() <= limits[i] + 1e-12,
            "τ{} = {} beyond its limit {}",
            i + 1,
            s.tau[i],
            limits[i]
        );
    }
    // The arm sags under the clamp: joint 2 cannot hold the upper arm.
    lab.step(500).unwrap();
    assert!((lab.state().q[1] - (-0.8)).abs() > 0.01, "the clamped arm did not sag");
}

#[dual_test]
fn divergence_stops_with_a_message_and_keeps_the_last_good_state() {
    // The plain law (handling off) at the edge of a wrist lock, asked to turn about the singular axis:
    // J⁻¹ explodes, the commanded torques are absurd, and the guard must stop the lab cleanly.
    let mut lab = Lab::new(Settings { singularity_handling: false, ..Settings::default() }).unwrap();
    lab.reset(Some(Joints::new(0.2, -1.2, 1.0, 0.3, 1e-7, 0.4))).unwrap();
    lab.set_mode(Mode::Goto);
    let s0 = lab.state();
    let x4 = Kinematics::new(&s0.q).base_from_link[3].axis(0);
    let turn = nalgebra::UnitQuaternion::from_scaled_axis(x4 * 1.0) * s0.pose.orientation;
    let q = turn.quaternion();
    lab.set_goal(s0.pose.position, Some([q.w, q.i, q.j, q.k])).unwrap();
    let ran = lab.step(5000).unwrap();
    let s = lab.state();
    assert!(
        s.diverged,
        "the plain law at a wrist lock did not diverge in {ran} ticks (peak ratio {})",
        s.torque_ratio_peak
    );
    assert!(ran < 5000 && s.message.contains("diverged"), "ran {ran} ticks; message '{}'", s.message);
    assert!(s.q.iter().chain(s.dq.iter()).all(|x| x.is_finite()), "the kept state is not finite");
    assert!(s.dq.abs().max() <= puma_core::sim::MAX_RATE, "the kept state is the bad one");
    assert_eq!(lab.step(10).unwrap(), 0, "a diverged lab must not step");
    lab.reset(None).unwrap();
    assert!(!lab.state().diverged && lab.state().message.is_empty(), "reset clears divergence");
}
