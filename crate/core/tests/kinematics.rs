//! Pins the kinematics: the q = 0 pose and the joint conventions of the model document, and both
//! Jacobians equal to central finite differences of forward kinematics.

mod common;

use common::{Rng, assert_close, dual_test, max_abs};
use puma_core::math::Mat3;
use puma_core::model::puma560::{FLANGE_OFFSET, Q_MAX, Q_MIN, TORQUE_LIMITS};
use puma_core::{Jacobian, Joints, Kinematics, Transform, Vec3};

#[dual_test]
fn zero_pose_is_as_documented() {
    let kin = Kinematics::new(&Joints::zeros());
    let p = kin.p_wrist_in_base();
    for (i, expected) in [0.4115, 0.1501, 0.4331].into_iter().enumerate() {
        assert_close(p[i], expected, 1e-12, &format!("wrist[{i}] at q = 0"));
    }
    let r = kin.base_from_wrist_rotation();
    assert!(max_abs((r - Mat3::identity()).iter().copied()) < 1e-15, "R06 at q = 0 is {r}");
    // Upper arm horizontal along +x0 (shoulder frame to elbow), forearm straight up, offset along +y0.
    let upper = kin.origin_in_base(2) - kin.origin_in_base(1);
    assert!(upper.x > 0.43 && upper.z.abs() < 1e-12, "upper arm at q = 0: {upper:?}");
    let forearm = p - kin.origin_in_base(2);
    assert!(forearm.z > 0.43 && forearm.x.abs() < 0.021, "forearm at q = 0: {forearm:?}");
    assert_close(kin.origin_in_base(2).y, 0.1501, 1e-12, "shoulder offset d2 + d3 along y0");
    // Frames 4–6 share the wrist centre; z6 = z4 with a straight wrist.
    for i in 3..6 {
        assert!((kin.origin_in_base(i) - p).norm() < 1e-15, "frame {} origin off the wrist centre", i + 1);
    }
    assert!((kin.z_in_base(5) - kin.z_in_base(3)).norm() < 1e-15, "z6 ≠ z4 at q5 = 0");
    let flange = kin.base_from_flange().translation;
    assert_close((flange - p).norm(), FLANGE_OFFSET, 1e-15, "flange offset");
    assert_close(flange.z - p.z, FLANGE_OFFSET, 1e-15, "flange along +z at q = 0");
}

#[dual_test]
fn joint_directions_are_as_documented() {
    let h = 1e-3;
    let at = |q: Joints| Kinematics::new(&q);
    // q1 turns about +z0, counter-clockwise seen from above.
    let p0 = at(Joints::zeros()).p_wrist_in_base();
    let p1 = at(Joints::new(h, 0.0, 0.0, 0.0, 0.0, 0.0)).p_wrist_in_base();
    assert!(p0.cross(&p1).z > 0.0, "positive q1 is not counter-clockwise");
    // Positive q2 lowers the upper arm; q2 = −π/2 points it up.
    let elbow = |q2: f64| at(Joints::new(0.0, q2, 0.0, 0.0, 0.0, 0.0)).origin_in_base(2);
    assert!(elbow(h).z < 0.0, "positive q2 does not lower the upper arm");
    let up = elbow(-core::f64::consts::FRAC_PI_2) - at(Joints::zeros()).origin_in_base(1);
    assert!(up.z > 0.4318 - 1e-9 && up.x.abs() < 1e-9, "q2 = −π/2 upper arm: {up:?}");
    // z4 points from the elbow to the wrist.
    let kin = at(Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2));
    let along = (kin.p_wrist_in_base() - kin.origin_in_base(2)).dot(&kin.z_in_base(3));
    assert_close(along, 0.4331, 1e-12, "elbow-to-wrist distance along z4");
}

#[dual_test]
fn limits_are_as_documented() {
    let deg = |r: f64| r.to_degrees();
    let min = [-160.0, -225.0, -45.0, -110.0, -100.0, -266.0];
    let max = [160.0, 45.0, 225.0, 170.0, 100.0, 266.0];
    for i in 0..6 {
        assert_close(deg(Q_MIN[i]), min[i], 1e-9, &format!("q_min[{i}] [deg]"));
        assert_close(deg(Q_MAX[i]), max[i], 1e-9, &format!("q_max[{i}] [deg]"));
    }
    assert_eq!(TORQUE_LIMITS, [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]);
}

/// Angular velocity ω from R(q + h e_i) R(q − h e_i)ᵀ ≈ I + 2h [ω]×.
fn angular_difference(plus: &Transform, minus: &Transform, h: f64) -> Vec3 {
    let d = plus.rotation * minus.rotation.transpose();
    Vec3::new(d[(2, 1)] - d[(1, 2)], d[(0, 2)] - d[(2, 0)], d[(1, 0)] - d[(0, 1)]) / (4.0 * h)
}

fn finite_difference_jacobian(q: &Joints, frame: impl Fn(&Kinematics) -> Transform) -> Jacobian {
    let h = 1e-6;
    let mut j = Jacobian::zeros();
    for i in 0..6 {
        let mut qp = *q;
        let mut qm = *q;
        qp[i] += h;
        qm[i] -= h;
        let (tp, tm) = (frame(&Kinematics::new(&qp)), frame(&Kinematics::new(&qm)));
        j.fixed_view_mut::<3, 1>(0, i).copy_from(&((tp.translation - tm.translation) / (2.0 * h)));
        j.fixed_view_mut::<3, 1>(3, i).copy_from(&angular_difference(&tp, &tm, h));
    }
    j
}

#[dual_test]
fn jacobians_equal_finite_differences_of_forward_kinematics() {
    let mut rng = Rng::new(7);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let q = rng.q();
        let kin = Kinematics::new(&q);
        let wrist = finite_difference_jacobian(&q, |k| k.base_from_link[5]);
        let flange = finite_difference_jacobian(&q, |k| k.base_from_flange());
        let err_wrist = max_abs((kin.jacobian() - wrist).iter().copied());
        let err_flange = max_abs((kin.flange_jacobian() - flange).iter().copied());
        worst = worst.max(err_wrist).max(err_flange);
        assert!(err_wrist < 1e-8, "wrist J vs finite differences at {q:?}: {err_wrist:e}");
        assert!(err_flange < 1e-8, "flange J vs finite differences at {q:?}: {err_flange:e}");
        assert!(kin.jacobian().fixed_view::<3, 3>(0, 3).iter().all(|&x| x == 0.0), "upper-right block");
    }
    eprintln!("J (wrist and flange) vs finite differences: worst {worst:.2e}");
    assert!(worst < 1e-8, "worst Jacobian error {worst:e}");
}

#[dual_test]
fn bias_acceleration_equals_finite_difference_of_j_times_qd() {
    let mut rng = Rng::new(13);
    for _ in 0..200 {
        let (q, qd) = (rng.q(), rng.joints(2.0));
        let h = 1e-6;
        let j_plus = Kinematics::new(&(q + qd * h)).jacobian();
        let j_minus = Kinematics::new(&(q - qd * h)).jacobian();
        let expected = (j_plus - j_minus) / (2.0 * h) * qd;
        let got = Kinematics::new(&q).bias_acceleration(&qd);
        let err = max_abs((got - expected).iter().copied());
        assert!(err < 1e-7, "J̇q̇ vs finite differences at q={q:?} qd={qd:?}: error {err:e}");
    }
}

#[dual_test]
fn structured_rotations_equal_the_matrices() {
    let mut rng = Rng::new(16);
    for _ in 0..100 {
        let kin = Kinematics::new(&rng.q());
        let v = rng.joints(1.0).fixed_rows::<3>(0).into_owned();
        for i in 0..6 {
            let r = kin.parent_from_link(i).rotation;
            assert!((kin.to_parent(i, &v) - r * v).norm() < 1e-15, "to_parent({i})");
            assert!((kin.to_link(i, &v) - r.transpose() * v).norm() < 1e-15, "to_link({i})");
            let chained = if i == 0 {
                kin.parent_from_link(0)
            } else {
                kin.base_from_link[i - 1].then(&kin.parent_from_link(i))
            };
            assert!(
                (chained.rotation - kin.base_from_link[i].rotation).norm() < 1e-14,
                "base_from_link[{i}] rotation"
            );
        }
    }
}
