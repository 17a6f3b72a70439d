//! Pins A, b and G with analytic identities over random configurations within the joint limits:
//! A symmetric positive definite; RNEA = A q̈ + b + G (CRBA vs RNEA); A equal to the sum of the links'
//! COM-Jacobian energies; G = ∂V/∂q; b equal to the Christoffel form of A's derivatives (which also gives
//! the power identity q̇ᵀ(Ȧ − 2C)q̇ = 0); rotor inertia added to the diagonal exactly.

mod common;

use common::{Rng, dual_test, max_abs};
use nalgebra::SymmetricEigen;
use nalgebra::{Matrix3, Matrix3x6};
use puma_core::model::dynamics::{
    Gravity, coriolis_and_gravity, coriolis_torque, gravity_torque, inverse_dynamics, mass_matrix,
    mass_matrix_with_rotors, potential_energy,
};
use puma_core::model::puma560::{COM, INERTIA, MASS, ROTOR_INERTIA};
use puma_core::{Joints, Kinematics, MassMatrix, Vec3};

const SAMPLES: usize = 200;

#[dual_test]
fn mass_matrix_is_symmetric_positive_definite() {
    let mut rng = Rng::new(1);
    let mut worst_min_eig = f64::INFINITY;
    for _ in 0..SAMPLES {
        let q = rng.q();
        let a = mass_matrix(&Kinematics::new(&q));
        let asym = max_abs((a - a.transpose()).iter().copied());
        assert!(asym == 0.0, "A not exactly symmetric at {q:?}: {asym:e}");
        let min_eig = SymmetricEigen::new(a).eigenvalues.min();
        worst_min_eig = worst_min_eig.min(min_eig);
        assert!(min_eig > 0.0, "A not positive definite at {q:?}: smallest eigenvalue {min_eig:e}");
        assert!(a.cholesky().is_some(), "Cholesky of A failed at {q:?}");
    }
    assert!(worst_min_eig > 1e-5, "smallest eigenvalue of A over {SAMPLES} samples: {worst_min_eig:e}");
}

#[dual_test]
fn rnea_equals_crba_plus_b_plus_g() {
    let mut rng = Rng::new(2);
    let mut worst = 0.0f64;
    for _ in 0..SAMPLES {
        let (q, qd, qdd) = (rng.q(), rng.joints(3.0), rng.joints(10.0));
        let kin = Kinematics::new(&q);
        let rnea = inverse_dynamics(&kin, &qd, &qdd, Gravity::On);
        let composed = mass_matrix(&kin) * qdd + coriolis_torque(&kin, &qd) + gravity_torque(&kin);
        let err = max_abs((rnea - composed).iter().copied());
        worst = worst.max(err);
        assert!(err < 1e-10, "RNEA vs A q̈ + b + G at q={q:?}: error {err:e} N·m");
        let one_pass = coriolis_and_gravity(&kin, &qd);
        let two_pass = coriolis_torque(&kin, &qd) + gravity_torque(&kin);
        assert!(max_abs((one_pass - two_pass).iter().copied()) < 1e-12, "b+G in one pass differs");
    }
    eprintln!("RNEA vs A q̈ + b + G over {SAMPLES} samples: worst {worst:.2e} N·m");
    assert!(worst < 1e-10, "worst RNEA/CRBA error {worst:e}");
}

/// The per-link COM Jacobian (linear 3×6, angular 3×6), computed from scratch.
fn com_jacobians(kin: &Kinematics, link: usize) -> (Matrix3x6<f64>, Matrix3x6<f64>) {
    let c = kin.base_from_link[link].apply(&Vec3::from(COM[link]));
    let mut jv = Matrix3x6::zeros();
    let mut jw = Matrix3x6::zeros();
    for i in 0..=link {
        let z = kin.z_in_base(i);
        jv.set_column(i, &z.cross(&(c - kin.origin_in_base(i))));
        jw.set_column(i, &z);
    }
    (jv, jw)
}

/// A = Σ m Jvᵀ Jv + Jωᵀ R I Rᵀ Jω: the textbook form, independent of the CRBA recursion.
fn mass_matrix_from_energy(kin: &Kinematics) -> MassMatrix {
    let mut a = MassMatrix::zeros();
    for link in 0..6 {
        let (jv, jw) = com_jacobians(kin, link);
        let r = kin.base_from_link[link].rotation;
        let inertia = r * Matrix3::from_diagonal(&Vec3::from(INERTIA[link])) * r.transpose();
        a += MASS[link] * jv.transpose() * jv + jw.transpose() * inertia * jw;
    }
    a
}

#[dual_test]
fn crba_equals_com_jacobian_energy_form() {
    let mut rng = Rng::new(3);
    let mut worst = 0.0f64;
    for _ in 0..SAMPLES {
        let q = rng.q();
        let kin = Kinematics::new(&q);
        let err = max_abs((mass_matrix(&kin) - mass_matrix_from_energy(&kin)).iter().copied());
        worst = worst.max(err);
        assert!(err < 1e-12, "CRBA vs energy form at {q:?}: error {err:e} kg·m²");
    }
    eprintln!("CRBA vs Σ m JvᵀJv + JωᵀIJω: worst {worst:.2e} kg·m²");
}

#[dual_test]
fn gravity_is_gradient_of_potential_energy() {
    let mut rng = Rng::new(4);
    let h = 1e-6;
    let mut worst = 0.0f64;
    for _ in 0..SAMPLES {
        let q = rng.q();
        let g = gravity_torque(&Kinematics::new(&q));
        for i in 0..6 {
            let mut qp = q;
            let mut qm = q;
            qp[i] += h;
            qm[i] -= h;
            let dv = (potential_energy(&Kinematics::new(&qp)) - potential_energy(&Kinematics::new(&qm)))
                / (2.0 * h);
            let err = (g[i] - dv).abs();
            worst = worst.max(err);
            assert!(err < 1e-6, "G[{i}] = {} vs ∂V/∂q = {dv} at {q:?}: error {err:e}", g[i]);
        }
    }
    eprintln!("G vs ∂V/∂q: worst {worst:.2e} N·m");
    assert!(worst < 1e-6, "worst |G − ∂V/∂q| {worst:e} N·m");
}

/// ∂A/∂q_k by central differences.
fn d_mass_matrix(q: &Joints, k: usize, h: f64) -> MassMatrix {
    let mut qp = *q;
    let mut qm = *q;
    qp[k] += h;
    qm[k] -= h;
    (mass_matrix(&Kinematics::new(&qp)) - mass_matrix(&Kinematics::new(&qm))) / (2.0 * h)
}

#[dual_test]
fn coriolis_equals_christoffel_form_and_power_identity_holds() {
    let mut rng = Rng::new(5);
    let h = 1e-6;
    let mut worst_b = 0.0f64;
    let mut worst_power = 0.0f64;
    for _ in 0..SAMPLES {
        let (q, qd) = (rng.q(), rng.joints(2.0));
        let b = coriolis_torque(&Kinematics::new(&q), &qd);
        let da: [MassMatrix; 6] = core::array::from_fn(|k| d_mass_matrix(&q, k, h));
        // b_i = Σ_jk (∂A_ij/∂q_k − ½ ∂A_jk/∂q_i) q̇_j q̇_k
        let christoffel = Joints::from_fn(|i, _| {
            let mut sum = 0.0;
            for j in 0..6 {
                for k in 0..6 {
                    sum += (da[k][(i, j)] - 0.5 * da[i][(j, k)]) * qd[j] * qd[k];
                }
            }
            sum
        });
        let err = max_abs((b - christoffel).iter().copied());
        worst_b = worst_b.max(err);
        assert!(err < 1e-6, "b vs Christoffel form at q={q:?} qd={qd:?}: error {err:e} N·m");
        // Ȧ = Σ_k ∂A/∂q_k q̇_k; q̇ᵀ b = ½ q̇ᵀ Ȧ q̇ is q̇ᵀ(Ȧ − 2C)q̇ = 0.
        let a_dot = (0..6).fold(MassMatrix::zeros(), |acc, k| acc + da[k] * qd[k]);
        let power = qd.dot(&b) - 0.5 * qd.dot(&(a_dot * qd));
        worst_power = worst_power.max(power.abs());
        assert!(power.abs() < 1e-6, "q̇ᵀb − ½q̇ᵀȦq̇ = {power:e} W at q={q:?}");
    }
    eprintln!("b vs Christoffel form: worst {worst_b:.2e} N·m; power identity: worst {worst_power:.2e} W");
    assert!(worst_b < 1e-6 && worst_power < 1e-6, "worst b {worst_b:e}, worst power {worst_power:e}");
}

#[dual_test]
fn rotor_inertia_adds_to_the_diagonal_exactly() {
    let table = [1.140764, 4.754246, 0.862426, 0.202354, 0.181052, 0.205826];
    for i in 0..6 {
        common::assert_close(ROTOR_INERTIA[i], table[i], 5.1e-7, &format!("G²·Jm[{i}]"));
    }
    let mut rng = Rng::new(6);
    for _ in 0..20 {
        let kin = Kinematics::new(&rng.q());
        let expected = mass_matrix(&kin) + MassMatrix::from_diagonal(&Joints::from(ROTOR_INERTIA));
        assert_eq!(mass_matrix_with_rotors(&kin), expected);
    }
}
