//! Pins the closed forms of `model/closed_form.rs` (A, b + G, G) and the unrolled Cholesky factor (its
//! solve and J A⁻¹ Jᵀ) against the general algorithms they replace (CRBA, RNEA, nalgebra's Cholesky) on
//! random configurations and rates within the joint limits, to 1e-12 relative to each quantity's scale;
//! and the tick's `Dynamics` against `Dynamics::new_reference`, rotors on and off.

mod common;

use common::{Rng, dual_test, max_abs};
use puma_core::model::cholesky::Cholesky6;
use puma_core::model::closed_form;
use puma_core::model::dynamics::{coriolis_and_gravity, gravity_torque, mass_matrix};
use puma_core::model::tick::Dynamics;
use puma_core::{Joints, Kinematics};

const SAMPLES: usize = 1000;
/// Relative agreement required of a closed form with its reference.
const TOLERANCE: f64 = 1e-12;

/// The largest entry of `closed − reference` relative to the largest entry of `reference`.
fn relative<'a>(
    closed: impl IntoIterator<Item = &'a f64>,
    reference: impl IntoIterator<Item = &'a f64> + Clone,
) -> f64 {
    let scale = max_abs(reference.clone().into_iter().copied()).max(f64::MIN_POSITIVE);
    max_abs(closed.into_iter().zip(reference).map(|(a, b)| a - b)) / scale
}

#[dual_test]
fn closed_form_mass_matrix_matches_crba() {
    let mut rng = Rng::new(161);
    let mut worst = 0.0f64;
    for _ in 0..SAMPLES {
        let q = rng.q();
        let kin = Kinematics::new(&q);
        let (closed, reference) = (closed_form::mass_matrix(&kin.sin_q, &kin.cos_q), mass_matrix(&kin));
        let error = relative(closed.iter(), reference.iter());
        assert!(error <= TOLERANCE, "A at {q:?}: relative error {error:e} > {TOLERANCE:e}");
        assert!(closed == closed.transpose(), "closed-form A not exactly symmetric at {q:?}");
        worst = worst.max(error);
    }
    assert!(worst > 0.0 || SAMPLES == 0, "the two algorithms agree bit for bit everywhere: worst {worst:e}");
}

#[dual_test]
fn closed_form_coriolis_and_gravity_match_rnea() {
    let mut rng = Rng::new(162);
    for sample in 0..SAMPLES {
        let q = rng.q();
        // Rates from rest to well past the PUMA's own ~4 rad/s, so that b dominates G in some samples.
        let qd = rng.joints([0.0, 0.1, 1.0, 4.0, 10.0][sample % 5]);
        let kin = Kinematics::new(&q);
        let closed = closed_form::coriolis_and_gravity(&kin.sin_q, &kin.cos_q, &qd);
        let reference = coriolis_and_gravity(&kin, &qd);
        let error = relative(closed.iter(), reference.iter());
        assert!(
            error <= TOLERANCE,
            "b + G at q = {q:?}, q̇ = {qd:?}: relative error {error:e} > {TOLERANCE:e}"
        );
        let (g, g_reference) = (closed_form::gravity_torque(&kin.sin_q, &kin.cos_q), gravity_torque(&kin));
        let error = relative(g.iter(), g_reference.iter());
        assert!(error <= TOLERANCE, "G at q = {q:?}: relative error {error:e} > {TOLERANCE:e}");
    }
}

#[dual_test]
fn unrolled_cholesky_solves_like_nalgebra() {
    let mut rng = Rng::new(163);
    for _ in 0..SAMPLES {
        let q = rng.q();
        let a = mass_matrix(&Kinematics::new(&q));
        let x = rng.joints(50.0);
        let factor = Cholesky6::new(&a).expect("A is positive definite");
        let (ours, theirs) = (factor.solve(&x), a.cholesky().expect("A is positive definite").solve(&x));
        let error = relative(ours.iter(), theirs.iter());
        // A's condition number reaches about 1e5 without rotors: the two solves agree to its rounding.
        assert!(error <= 1e-10, "A⁻¹x at {q:?}: relative difference {error:e} from nalgebra's");
        let residual = max_abs((a * ours - x).iter().copied()) / max_abs(x.iter().copied());
        assert!(residual <= 1e-13, "A (A⁻¹x) − x at {q:?}: {residual:e}");
        // J A⁻¹ Jᵀ by the half solves on J's zero block, against nalgebra's full solves.
        let j = Kinematics::new(&q).jacobian();
        let expected = j * a.cholesky().expect("A is positive definite").solve(&j.transpose());
        let error = relative(factor.j_a_inv_j_t(&j).iter(), expected.iter());
        assert!(error <= 1e-10, "J A⁻¹ Jᵀ at {q:?}: relative difference {error:e} from nalgebra's");
    }
    let mut not_definite = mass_matrix(&Kinematics::new(&Joints::zeros()));
    not_definite[(3, 3)] = -1.0;
    assert!(Cholesky6::new(&not_definite).is_none(), "a matrix with a negative diagonal entry was factored");
    not_definite[(3, 3)] = f64::NAN;
    assert!(Cholesky6::new(&not_definite).is_none(), "a matrix with NaN was factored");
}

#[dual_test]
fn tick_dynamics_match_the_reference_with_and_without_rotors() {
    let mut rng = Rng::new(164);
    for sample in 0..SAMPLES / 4 {
        let (q, qd, rotors) = (rng.q(), rng.joints(3.0), sample % 2 == 0);
        let (d, r) = (Dynamics::new(&q, &qd, rotors), Dynamics::new_reference(&q, &qd, rotors));
        let cases = [
            ("A", relative(d.a.iter(), r.a.iter())),
            ("b + G", relative(d.b_plus_g.iter(), r.b_plus_g.iter())),
            ("G", relative(d.gravity().iter(), r.gravity().iter())),
            ("J", relative(d.j.iter(), r.j.iter())),
        ];
        for (what, error) in cases {
            assert!(error <= TOLERANCE, "{what} at q = {q:?} (rotors {rotors}): relative error {error:e}");
        }
        let x = rng.joints(20.0);
        let error = relative(d.solve_a(&x).iter(), r.solve_a(&x).iter());
        assert!(error <= 1e-10, "A⁻¹x at q = {q:?} (rotors {rotors}): relative difference {error:e}");
    }
}
