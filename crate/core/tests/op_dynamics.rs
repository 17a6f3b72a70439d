//! Pins OpDynamics directly, by forward dynamics of the torque it returns: off singularities the closed
//! loop is exactly ẍ = f′; the singular law with no locks is the plain law; inside any set of locks the
//! controlled directions obey S ẍ = S f′ exactly, whatever the escape torque does in the null space; and
//! the lab's handler is the plain law with handling off and outside every band.

mod common;

use common::{Rng, dual_test, max_abs};
use nalgebra::Vector6;
use puma_core::control::detection::{Detection, Locks, Weights};
use puma_core::control::gains::Gains;
use puma_core::control::get_escape_torque::get_escape_torque;
use puma_core::control::get_nonsingular_selection::{Selection, get_nonsingular_selection};
use puma_core::control::handler::{LabSolution, SingularityHandler, TickInput};
use puma_core::control::op_dynamics::{op_dynamics_plain, op_dynamics_singular};
use puma_core::model::puma560::{Q_MAX, Q_MIN, elbow_straight_angle};
use puma_core::model::tick::Dynamics;
use puma_core::presets::head_lock_q2;
use puma_core::{Joints, Settings, SingularityFunctions};

/// The wrist centre's acceleration ẍ = J q̈ + J̇ q̇ that τ produces, with q̈ = A⁻¹(τ − b − G).
fn acceleration(d: &Dynamics, tau: &Joints) -> Vector6<f64> {
    d.j * d.solve_a(&(tau - d.b_plus_g)) + d.kin.bias_acceleration(&d.dq)
}

fn random_f_prime(rng: &mut Rng) -> Vector6<f64> {
    Vector6::from_fn(|i, _| rng.range(-1.0, 1.0) * if i < 3 { 2.0 } else { 5.0 })
}

/// A configuration within the limits whose three functions all lie well outside the default bands.
fn regular_q(rng: &mut Rng) -> Joints {
    let bound = Settings::default().singularity_bound;
    loop {
        let q = rng.q();
        let f = SingularityFunctions::new(&q);
        if f.head.abs() > 2.0 * bound.head
            && f.elbow.abs() > 2.0 * bound.elbow
            && f.wrist.abs() > 2.0 * bound.wrist
        {
            return q;
        }
    }
}

#[dual_test]
fn off_singularities_the_closed_loop_is_exactly_f_prime() {
    let mut rng = Rng::new(11);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let d = Dynamics::new(&regular_q(&mut rng), &rng.joints(1.0), true);
        let f_prime = random_f_prime(&mut rng);
        let tau = op_dynamics_plain(&d, &f_prime, &d.kin.bias_acceleration(&d.dq));
        let err = max_abs((acceleration(&d, &tau) - f_prime).iter().copied());
        worst = worst.max(err / f_prime.amax());
    }
    assert!(worst < 1e-9, "ẍ − f′ relative error {worst:e} off singularities");
}

#[dual_test]
fn the_singular_law_with_no_locks_is_the_plain_law() {
    let mut rng = Rng::new(12);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let d = Dynamics::new(&regular_q(&mut rng), &rng.joints(1.0), true);
        let f_prime = random_f_prime(&mut rng);
        let bias = d.kin.bias_acceleration(&d.dq);
        let selection = get_nonsingular_selection(&d.kin, &Locks::default());
        assert_eq!(selection.rows, 6, "no locks keeps all six rows");
        // Any Γ0 vanishes in the null space of a full-rank task.
        let gamma_0 = rng.joints(50.0);
        let plain = op_dynamics_plain(&d, &f_prime, &bias);
        let singular = op_dynamics_singular(&d, &f_prime, &bias, &selection, &gamma_0);
        worst = worst.max(max_abs((plain - singular).iter().copied()) / plain.amax().max(1.0));
    }
    assert!(worst < 1e-9, "singular law with S = I differs from the plain law by {worst:e} (relative)");
}

/// A configuration a little inside the given locks (not exactly on them, where J loses rank exactly).
fn inside(locks: &Locks, rng: &mut Rng) -> Joints {
    let jitter = |rng: &mut Rng| rng.range(-0.01, 0.01);
    let q3 = if locks.elbow { elbow_straight_angle() + jitter(rng) } else { 0.9 };
    let q2 = if locks.head { head_lock_q2(q3) + jitter(rng) } else { -0.6 };
    let q5 = if locks.wrist { jitter(rng) } else { 0.8 };
    let q = Joints::new(rng.range(-1.0, 1.0), q2, q3, rng.range(-1.0, 1.0), q5, rng.range(-1.0, 1.0));
    Joints::from_fn(|i, _| q[i].clamp(Q_MIN[i], Q_MAX[i]))
}

#[dual_test]
fn inside_the_locks_the_controlled_directions_obey_s_xdd_equals_s_f_prime() {
    let mut rng = Rng::new(13);
    let gains = Gains::from(&Settings::default());
    for bits in 1..8u8 {
        let locks = Locks { head: bits & 1 != 0, elbow: bits & 2 != 0, wrist: bits & 4 != 0 };
        let mut worst: f64 = 0.0;
        let mut largest_escape: f64 = 0.0;
        for _ in 0..50 {
            let d = Dynamics::new(&inside(&locks, &mut rng), &rng.joints(0.3), true);
            let f_prime = random_f_prime(&mut rng);
            let bias = d.kin.bias_acceleration(&d.dq);
            let Selection { s, rows } = get_nonsingular_selection(&d.kin, &locks);
            assert_eq!(rows, 6 - locks.count(), "n′ for {locks:?}");
            // An escape that really acts: a pose error with parts along every singular direction.
            let dx = Vector6::from_fn(|_, _| rng.range(-0.2, 0.2));
            let gamma_0 = get_escape_torque(&d, &dx, &locks, &gains.joint, None);
            largest_escape = largest_escape.max(gamma_0.amax());
            let selection = Selection { s, rows };
            let tau = op_dynamics_singular(&d, &f_prime, &bias, &selection, &gamma_0);
            let err = s * (acceleration(&d, &tau) - f_prime);
            worst = worst.max(max_abs(err.iter().copied()) / f_prime.amax());
        }
        assert!(worst < 1e-8, "{locks:?}: S(ẍ − f′) relative error {worst:e}");
        assert!(largest_escape > 1e-3, "{locks:?}: the escape torque never acted ({largest_escape:e} N·m)");
    }
}

#[dual_test]
fn the_lab_solution_is_the_plain_law_with_handling_off_and_outside_every_band() {
    let mut rng = Rng::new(14);
    for handling in [false, true] {
        let settings = Settings { singularity_handling: handling, ..Settings::default() };
        let gains = Gains::from(&settings);
        for _ in 0..50 {
            let d = Dynamics::new(&regular_q(&mut rng), &rng.joints(1.0), true);
            let f = SingularityFunctions::of(&d.kin);
            let detection = Detection {
                locks: Locks::detect(&f, &settings.singularity_bound),
                weights: Weights::new(&f, &settings.singularity_bound, settings.singularity_blend_band),
            };
            let (f_prime, dx) = (random_f_prime(&mut rng), Vector6::from_fn(|_, _| rng.range(-0.2, 0.2)));
            let twist = d.twist();
            let input = TickInput {
                d: &d,
                dx: &dx,
                twist: &twist,
                detection: &detection,
                gains: &gains,
                velocity_saturated: false,
            };
            let tau =
                LabSolution::default().op_dynamics(&input, &f_prime).expect("the lab's solution never fails");
            let plain = op_dynamics_plain(&d, &f_prime, &d.kin.bias_acceleration(&d.dq));
            assert_eq!(
                tau, plain,
                "handling {handling}: the lab's law must be the plain one bit for bit here"
            );
        }
    }
}

#[dual_test]
fn the_shared_singular_law_matches_the_reference_form_inside_every_set_of_locks() {
    let mut rng = Rng::new(15);
    let gains = Gains::from(&Settings::default());
    for bits in 1..8u8 {
        let locks = Locks { head: bits & 1 != 0, elbow: bits & 2 != 0, wrist: bits & 4 != 0 };
        let mut worst: f64 = 0.0;
        for sample in 0..50 {
            // Inside the locks, and with all three (every fifth sample) exactly on them, at the ready pose.
            // (A subset of the locks exactly on all three leaves M singular, where any two roundings of
            // the least-squares fallback may differ.)
            let q = if bits == 7 && sample % 5 == 0 {
                puma_core::model::puma560::ready_pose()
            } else {
                inside(&locks, &mut rng)
            };
            let (dq, rotors) = (rng.joints(0.3), sample % 2 == 0);
            let (d, reference) = (Dynamics::new(&q, &dq, rotors), Dynamics::new_reference(&q, &dq, rotors));
            let f_prime = random_f_prime(&mut rng);
            let dx = Vector6::from_fn(|_, _| rng.range(-0.2, 0.2));
            let selection = get_nonsingular_selection(&d.kin, &locks);
            let gamma_0 = get_escape_torque(&reference, &dx, &locks, &gains.joint, None);
            let bias = d.kin.bias_acceleration(&d.dq);
            let tau = op_dynamics_singular(&d, &f_prime, &bias, &selection, &gamma_0);
            let expected = op_dynamics_singular(&reference, &f_prime, &bias, &selection, &gamma_0);
            let error = max_abs((tau - expected).iter().copied()) / expected.amax().max(1.0);
            assert!(error < 1e-9, "{locks:?} at {q:?}: shared law differs from the reference by {error:e}");
            worst = worst.max(error);
            // A student's S need not keep its rows linear or angular: rows that mix both halves.
            let (s, rows) = (selection.s, selection.rows);
            let mut mixed = s;
            for a in 0..rows {
                let next = s.row((a + 1) % rows) * 0.3;
                mixed.set_row(a, &(s.row(a) + next));
            }
            let mixed = Selection { s: mixed, rows };
            let tau = op_dynamics_singular(&d, &f_prime, &bias, &mixed, &gamma_0);
            let expected = op_dynamics_singular(&reference, &f_prime, &bias, &mixed, &gamma_0);
            let error = max_abs((tau - expected).iter().copied()) / expected.amax().max(1.0);
            assert!(
                error < 1e-9,
                "{locks:?} at {q:?}, mixed S: shared law differs from the reference by {error:e}"
            );
        }
        assert!(worst > 0.0, "{locks:?}: the two forms agree bit for bit: is the reference form still run?");
    }
}
