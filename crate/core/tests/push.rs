//! Pins the push spring: its joint torques are J_p(p)ᵀ F for the grabbed point (checked against finite
//! differences of the point's position), a grabbed arm in float moves towards the target, a held arm
//! resists, and bad pushes are refused.

mod common;

use common::{Rng, dual_test};
use puma_core::control::modes::Mode;
use puma_core::push::Push;
use puma_core::{Kinematics, Lab, Settings, Vec3};

#[dual_test]
fn the_spring_torque_is_the_transposed_point_jacobian_times_the_force() {
    let mut rng = Rng::new(77);
    let mut worst = 0.0f64;
    let mut worst_v = 0.0f64;
    for _ in 0..100 {
        let q = rng.q();
        let link = 1 + (rng.next_u64() % 6) as usize;
        let push = Push {
            link,
            point: Vec3::new(rng.range(-0.1, 0.1), rng.range(-0.1, 0.1), rng.range(-0.1, 0.1)),
            target: Vec3::new(0.3, 0.2, 0.4),
        };
        let kin = Kinematics::new(&q);
        let qd = rng.joints(1.0);
        let f = push.force(&kin, &qd, 800.0);
        let tau = push.torque(&kin, &qd, 800.0);
        // τ_j = F · ∂p/∂q_j, by central differences.
        let h = 1e-6;
        for j in 0..6 {
            let mut qp = q;
            let mut qm = q;
            qp[j] += h;
            qm[j] -= h;
            let dp = (push.point_in_base(&Kinematics::new(&qp)) - push.point_in_base(&Kinematics::new(&qm)))
                / (2.0 * h);
            worst = worst.max((tau[j] - f.dot(&dp)).abs());
            if j >= link {
                assert_eq!(tau[j], 0.0, "joint {} beyond link {link}", j + 1);
            }
        }
        // ṗ = J_p q̇, against the point's motion along q̇.
        let h = 1e-6;
        let ahead = push.point_in_base(&Kinematics::new(&(q + qd * h)));
        let behind = push.point_in_base(&Kinematics::new(&(q - qd * h)));
        worst_v = worst_v.max((push.point_velocity(&kin, &qd) - (ahead - behind) / (2.0 * h)).norm());
    }
    assert!(worst < 1e-5, "J_pᵀF vs finite differences: {worst:e} N·m");
    assert!(worst_v < 1e-7, "ṗ vs finite differences: {worst_v:e} m/s");
}

#[dual_test]
fn a_floating_arm_follows_the_spring_and_a_held_arm_resists_it() {
    let distance = |mode: Mode| {
        let mut lab = Lab::new(Settings::default()).unwrap();
        lab.set_mode(mode);
        let kin = Kinematics::new(&lab.sim_state().q);
        // Grab the forearm (link 3) halfway along and pull it 0.15 m along x (across joints 2 and 3).
        let point =
            kin.base_from_link[2].inverse_apply(&((kin.origin_in_base(2) + kin.p_wrist_in_base()) * 0.5));
        let push = Push { link: 3, point, target: Vec3::zeros() };
        let start = push.point_in_base(&kin);
        let push = Push { target: start + Vec3::new(0.15, 0.0, 0.0), ..push };
        lab.set_push(Some(push));
        lab.step(1500).unwrap();
        assert!(!lab.state().diverged);
        let reached = (push.point_in_base(&Kinematics::new(&lab.sim_state().q)) - push.target).norm();
        (reached, lab.state().tau)
    };
    let (floating, _) = distance(Mode::Float);
    let (held, tau) = distance(Mode::JHold);
    assert!(
        floating < 0.1,
        "in float the grabbed point came within {floating} m of the target (0.15 m at first)"
    );
    assert!(held > floating + 0.02, "jhold resists: {held} m left vs {floating} m in float");
    assert!(tau.norm() > 10.0, "the held arm's motors push back: τ = {tau:?}");
}

#[dual_test]
fn bad_pushes_are_refused_and_letting_go_or_resetting_ends_the_push() {
    let t = Vec3::new(0.2, 0.1, 0.3);
    for (link, point, target) in [
        (0.0, Vec3::zeros(), t),
        (7.0, Vec3::zeros(), t),
        (2.5, Vec3::zeros(), t),
        (f64::NAN, Vec3::zeros(), t),
        (3.0, Vec3::new(0.0, 5.0, 0.0), t),
        (3.0, Vec3::zeros(), Vec3::new(0.0, 0.0, f64::INFINITY)),
    ] {
        assert!(Push::new(link, point, target).is_err(), "link {link}, point {point:?}, target {target:?}");
    }
    let mut lab = Lab::new(Settings::default()).unwrap();
    lab.set_push(Some(Push::new(3.0, Vec3::zeros(), t).unwrap()));
    lab.reset(None).unwrap();
    assert!(lab.push().is_none(), "a reset lets go");
    // Without a push (or with zero stiffness) the held arm stays put.
    let mut lab = Lab::new(Settings { push_stiffness: 0.0, ..Settings::default() }).unwrap();
    lab.set_push(Some(Push::new(3.0, Vec3::zeros(), t).unwrap()));
    let q0 = lab.sim_state().q;
    lab.step(500).unwrap();
    assert!((lab.sim_state().q - q0).norm() < 1e-9, "zero stiffness pushes nothing");
}
