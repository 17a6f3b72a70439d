//! Pins the singularity functions: det J equals the factorised formula a2 · head · elbow · s5, and at each
//! exact singularity the left null vector of J is the singular direction the model document states.

mod common;

use common::{Rng, dual_test};
use nalgebra::{SVD, Vector6};
use puma_core::model::puma560::{elbow_straight_angle, ready_pose};
use puma_core::model::singularity_functions::{
    elbow_direction, head_direction, head_lock_q2, wrist_direction,
};
use puma_core::{Joints, Kinematics, SingularityFunctions};

#[dual_test]
fn determinant_equals_factorised_formula() {
    let mut rng = Rng::new(8);
    let mut worst = 0.0f64;
    for _ in 0..500 {
        let q = rng.q();
        let det = Kinematics::new(&q).jacobian().determinant();
        let formula = SingularityFunctions::new(&q).det_jacobian();
        let err = (det - formula).abs();
        worst = worst.max(err);
        assert!(err < 1e-14 + 1e-10 * det.abs(), "det J {det:e} vs formula {formula:e} at {q:?}");
    }
    eprintln!("det J vs a2 · head · elbow · s5 over 500 samples: worst {worst:.2e}");
}

/// |uᵀ J| / |u| for a candidate left null vector u.
fn residual(kin: &Kinematics, u: &Vector6<f64>) -> f64 {
    (kin.jacobian().transpose() * u).norm() / u.norm()
}

fn smallest_singular_values(kin: &Kinematics) -> Vec<f64> {
    let mut s: Vec<f64> = SVD::new(kin.jacobian(), false, false).singular_values.iter().copied().collect();
    s.sort_by(f64::total_cmp);
    s
}

#[dual_test]
fn head_lock_direction_is_y1() {
    let mut rng = Rng::new(9);
    for _ in 0..50 {
        let q3 = rng.range(-0.5, 2.5);
        let q = Joints::new(rng.range(-2.0, 2.0), head_lock_q2(q3), q3, rng.range(-1.0, 1.0), 0.6, 0.3);
        let kin = Kinematics::new(&q);
        assert!(SingularityFunctions::new(&q).head.abs() < 1e-12, "not in head lock at {q:?}");
        let p = kin.p_wrist_in_base();
        assert!(p.xy().norm() - 0.1501 < 1e-9, "wrist centre not over the base: {p:?}");
        let y1 = head_direction(&q);
        let frame_axis = puma_core::model::singularity_functions::SingularDirections::new(&kin).head;
        assert!((y1 - frame_axis).norm() < 1e-15, "y1 from q1 and frame 1's y axis differ");
        let u = Vector6::new(y1.x, y1.y, y1.z, 0.0, 0.0, 0.0);
        assert!(residual(&kin, &u) < 1e-12, "y1ᵀJ = {:e} at {q:?}", residual(&kin, &u));
    }
}

#[dual_test]
fn elbow_lock_direction_is_toward_the_base() {
    let q3 = elbow_straight_angle();
    assert!((q3 - 1.61763343990814).abs() < 1e-13, "atan2(d4, a3) = {q3}");
    let mut rng = Rng::new(10);
    for _ in 0..50 {
        let q = Joints::new(rng.range(-2.0, 2.0), rng.range(-2.5, 0.5), q3, rng.range(-1.0, 1.0), 0.6, 0.3);
        let kin = Kinematics::new(&q);
        assert!(SingularityFunctions::new(&q).elbow.abs() < 1e-15, "not in elbow lock at {q:?}");
        let r = elbow_direction(&kin);
        let u = Vector6::new(r.x, r.y, r.z, 0.0, 0.0, 0.0);
        assert!(residual(&kin, &u) < 1e-12, "(p/|p|)ᵀJ = {:e} at {q:?}", residual(&kin, &u));
    }
}

#[dual_test]
fn wrist_lock_direction_is_rotation_about_x4() {
    let mut rng = Rng::new(11);
    for _ in 0..50 {
        let q = Joints::new(rng.range(-2.0, 2.0), -0.6, 1.0, rng.range(-1.5, 2.5), 0.0, rng.range(-3.0, 3.0));
        let kin = Kinematics::new(&q);
        let svd = SVD::new(kin.jacobian(), true, false);
        let (k, sigma) = svd.singular_values.argmin();
        assert!(sigma < 1e-12, "J not singular at q5 = 0: smallest singular value {sigma:e}");
        let u = svd.u.expect("U").column(k).into_owned();
        let angular = u.fixed_rows::<3>(3).into_owned();
        let x4 = wrist_direction(&kin);
        assert!(angular.norm() > 1e-3, "left null vector has no angular part: {u:?}");
        let alignment = angular.normalize().dot(&x4).abs();
        assert!(alignment > 1.0 - 1e-12, "angular part of the null vector not along x4: cos = {alignment}");
    }
}

#[dual_test]
fn rank_losses_of_combined_singularities() {
    let q3 = elbow_straight_angle();
    // Elbow + head (with a bent wrist): two ranks lost.
    let q = Joints::new(0.4, head_lock_q2(q3), q3, 0.3, 0.7, 0.0);
    let s = smallest_singular_values(&Kinematics::new(&q));
    assert!(s[0] < 1e-12 && s[1] < 1e-12 && s[2] > 1e-3, "elbow + head singular values {s:?}");
    // Wrist + elbow: one rank of J lost (the model document).
    let q = Joints::new(0.4, -0.5, q3, 0.3, 0.0, 0.0);
    let s = smallest_singular_values(&Kinematics::new(&q));
    assert!(s[0] < 1e-12 && s[1] > 1e-4, "wrist + elbow singular values {s:?}");
    // The ready pose: wrist lock exactly, close to elbow lock and head lock.
    let f = SingularityFunctions::new(&ready_pose());
    assert!(f.wrist == 0.0 && f.elbow.abs() < 0.021 && f.head.abs() < 0.021, "ready pose functions {f:?}");
}

#[dual_test]
fn functions_from_the_kinematics_equal_the_direct_ones() {
    use puma_core::model::puma560::{ALPHA, COS_ALPHA, SIN_ALPHA};
    for i in 0..6 {
        assert!(
            (ALPHA[i].sin() - SIN_ALPHA[i]).abs() < 1e-15 && (ALPHA[i].cos() - COS_ALPHA[i]).abs() < 1e-15
        );
    }
    let mut rng = Rng::new(14);
    for _ in 0..200 {
        let q = rng.q();
        let (a, b) = (SingularityFunctions::new(&q), SingularityFunctions::of(&Kinematics::new(&q)));
        let err = (a.head - b.head).abs().max((a.elbow - b.elbow).abs()).max((a.wrist - b.wrist).abs());
        assert!(err < 1e-15, "functions differ by {err:e} at {q:?}");
    }
}
