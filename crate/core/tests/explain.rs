//! The Method tab's terms (`control::explain`) are the lab's own: τ is the τ the lab commands at the next
//! tick (switching and blended, handling on and off), S has n′ = 6 − locks rows, J_r = S J, Λ_r inverts
//! J_r A⁻¹ J_rᵀ on its n′ block, and explaining changes nothing in the lab.

mod common;

use common::dual_test;
use puma_core::control::explain::explain;
use puma_core::control::modes::Mode;
use puma_core::model::tick::Dynamics;
use puma_core::{Lab, Settings};

/// A lab loaded from `preset` with `blend` and `handling` set, run `ticks` ticks.
fn lab_at(preset: &str, handling: bool, blend: bool, ticks: u32) -> Lab {
    let mut lab = Lab::new(Settings::default()).unwrap();
    lab.load_preset(preset).unwrap();
    let mut settings = *lab.settings();
    settings.singularity_handling = handling;
    settings.singularity_blend = blend;
    lab.set_settings(settings).unwrap();
    lab.step(ticks).unwrap();
    lab
}

#[dual_test]
fn tau_is_what_the_lab_commands_at_the_next_tick() {
    for preset in ["head-lock", "wrist-lock", "ready-all-three", "elbow-lock-near", "approach-across-wrist"] {
        for (handling, blend) in [(true, false), (true, true), (false, false)] {
            for ticks in [0, 1, 40, 300] {
                let mut lab = lab_at(preset, handling, blend, ticks);
                let before = lab.state();
                let e = explain(&lab);
                assert_eq!(lab.state(), before, "{preset}: explaining changed the lab");
                lab.step(1).unwrap();
                let tau = e.tau.expect("the tick runs");
                assert_eq!(
                    tau,
                    lab.state().tau_commanded,
                    "{preset} handling {handling} blend {blend} tick {ticks}: τ {tau:?}"
                );
                assert_eq!(e.locks, lab.locks(), "{preset} tick {ticks}: the tick's locks");
                let op = e.op.expect("goto goes through OpDynamics");
                if !(handling && blend) {
                    assert_eq!(op.tau_switching, tau, "{preset}: without the blend τ is the switching law's");
                }
            }
        }
    }
}

#[dual_test]
fn the_terms_agree_with_the_handout_equations() {
    let mut locked = 0;
    for preset in ["head-lock", "wrist-lock", "ready-all-three", "head-elbow", "elbow-wrist"] {
        let lab = lab_at(preset, true, false, 5);
        let e = explain(&lab);
        let op = e.op.expect("goto");
        let count = [e.locks.head, e.locks.elbow, e.locks.wrist].iter().filter(|x| **x).count();
        locked += count;
        assert_eq!(e.n_prime, 6 - count, "{preset}");
        assert_eq!(op.selection.rows, e.n_prime, "{preset}: S has n′ rows");
        let q = lab.sim_state();
        let d = Dynamics::new(&q.q, &q.dq, lab.settings().rotor_inertia);
        let j_r = op.selection.s * d.j;
        assert!((j_r - op.reduced.j_r).norm() < 1e-12, "{preset}: J_r = S J");
        let m = j_r * d.solve_a_matrix(&j_r.transpose());
        let n = e.n_prime;
        let product = m.view((0, 0), (n, n)) * op.reduced.lambda_r.view((0, 0), (n, n));
        let off = (product - nalgebra::DMatrix::<f64>::identity(n, n)).norm();
        assert!(off < 1e-8, "{preset}: Λ_r (J_r A⁻¹ J_rᵀ) is I to {off:e}");
        if count == 0 {
            assert_eq!(op.gamma_0, puma_core::Joints::zeros(), "{preset}: no lock, no escape torque");
        } else {
            assert!(op.gamma_0.norm() > 0.0, "{preset}: a lock set, an escape torque");
        }
    }
    assert!(locked >= 5, "the scenarios start in their locks ({locked} set)");
}

#[dual_test]
fn modes_outside_op_dynamics_explain_only_tau() {
    let mut lab = lab_at("head-lock", true, true, 10);
    lab.set_mode(Mode::JGoto);
    let e = explain(&lab);
    assert!(e.op.is_none(), "jgoto does not go through OpDynamics");
    lab.step(1).unwrap();
    assert_eq!(e.tau.unwrap(), lab.state().tau_commanded);
}
