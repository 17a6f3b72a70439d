//! Pins the scene builder: every link solid ends where the next begins, and the drawn flange is where
//! forward kinematics puts it.

mod common;

use common::{Rng, dual_test};
use puma_core::Kinematics;
use puma_core::scene::{ArmSolids, frame_axes};

#[dual_test]
fn links_connect_and_the_flange_is_at_forward_kinematics() {
    let mut rng = Rng::new(12);
    for _ in 0..100 {
        let q = rng.q();
        let kin = Kinematics::new(&q);
        let arm = ArmSolids::new(&kin);
        let chain = [arm.pedestal, arm.waist];
        assert!((chain[0].end() - chain[1].start()).norm() < 1e-12, "pedestal/waist gap");
        let links = [arm.upper_arm, arm.forearm, arm.flange];
        for pair in links.windows(2) {
            let gap = (pair[0].end() - pair[1].start()).norm();
            assert!(gap < 1e-12, "gap {gap:e} m between consecutive links at {q:?}");
        }
        assert!((arm.upper_arm.end() - kin.origin_in_base(2)).norm() < 1e-12, "upper arm misses the elbow");
        assert!((arm.forearm.end() - kin.p_wrist_in_base()).norm() < 1e-12, "forearm misses the wrist");
        let flange = kin.base_from_flange();
        assert!((arm.flange.end() - flange.translation).norm() < 1e-12, "drawn flange not at FK");
        let axes = frame_axes(&flange, 0.1);
        for (i, axis) in axes.iter().enumerate() {
            let drawn = (axis.to - axis.from) / 0.1;
            assert!((drawn - flange.axis(i)).norm() < 1e-12, "flange axis {i} not R06's column");
        }
        for solid in arm.all() {
            let r = solid.base_from_solid.rotation;
            let orthonormality = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
            assert!(orthonormality < 1e-12 && solid.length > 0.0, "degenerate solid {solid:?}");
        }
    }
}

#[dual_test]
fn camera_projects_the_target_to_the_centre_and_up_is_up() {
    let camera = puma_core::camera::OrbitCamera::default();
    let [x, y] = camera.project(&camera.target, 800.0, 600.0).expect("target in front");
    assert!((x - 400.0).abs() < 1e-9 && (y - 300.0).abs() < 1e-9, "target projects to ({x}, {y})");
    let above = camera.target + puma_core::Vec3::new(0.0, 0.0, 0.3);
    let [_, y_above] = camera.project(&above, 800.0, 600.0).expect("in front");
    assert!(y_above < 300.0, "a point above the target is drawn lower on screen: y = {y_above}");
    let behind = camera.eye() + (camera.eye() - camera.target);
    assert!(camera.project(&behind, 800.0, 600.0).is_none(), "a point behind the eye projects");
}

#[dual_test]
fn overlays_draw_the_gizmo_at_the_goal_the_ghost_and_one_marker_per_lock() {
    use puma_core::control::Pose;
    use puma_core::control::detection::Locks;
    use puma_core::gizmo::Gizmo;
    use puma_core::scene::{GizmoView, HEAD_COLOR, Overlays, Scene, WRIST_COLOR};
    let q = puma_core::model::puma560::ready_pose();
    let kin = Kinematics::new(&q);
    let goal = Pose::of(&Kinematics::new(&puma_core::Joints::new(0.3, -0.8, 0.9, 0.5, -0.7, 0.2)));
    let gizmo = Gizmo::new(goal.position, puma_core::Vec3::new(2.0, 1.0, 1.0));
    let trail = [kin.p_wrist_in_base(), goal.position];
    let mut scene = Scene::default();
    scene.build_with(
        &kin,
        &Overlays {
            gizmo: Some(GizmoView { goal, gizmo, hovered: None, reachable: true }),
            ghost: Some(q),
            comparison: Some(puma_core::Joints::zeros()),
            push: Some((goal.position, goal.position + puma_core::Vec3::x())),
            locks: Locks { head: true, elbow: false, wrist: true },
            trail: &trail,
        },
    );
    assert_eq!(scene.ghost.len(), 16, "the ghost and the comparison arm are whole arms");
    assert!(scene.ghost[8..].iter().all(|c| c.color == puma_core::scene::COMPARISON_COLOR));
    let centre =
        scene.overlay.iter().filter(|c| ((c.start() + c.end()) * 0.5 - goal.position).norm() < 1e-9).count();
    assert!(centre >= 1, "no gizmo centre at the goal");
    assert!(scene.overlay.iter().any(|c| c.color == HEAD_COLOR), "no head-lock marker");
    assert!(scene.overlay_lines.iter().any(|l| l.color == WRIST_COLOR), "no wrist-lock ring");
    assert!(
        !scene.overlay.iter().any(|c| c.color == puma_core::scene::ELBOW_COLOR),
        "an elbow marker without the lock"
    );
    assert!(scene.lines.iter().any(|l| l.from == trail[0] && l.to == trail[1]), "the trail is not drawn");
    assert!(scene.overlay_lines.iter().any(|l| l.color == puma_core::scene::SPRING_COLOR), "no push spring");
    let before = (scene.solids.capacity(), scene.overlay.capacity(), scene.lines.capacity());
    scene.build(&kin);
    assert_eq!(scene.overlay.len(), 0, "overlays survived a rebuild without them");
    assert_eq!(
        before,
        (scene.solids.capacity(), scene.overlay.capacity(), scene.lines.capacity()),
        "rebuilding reallocated"
    );
}

#[dual_test]
fn rays_hit_cylinders_at_their_surface_and_pick_the_nearest_link() {
    use puma_core::Vec3;
    use puma_core::camera::Ray;
    use puma_core::scene::Cylinder;
    let c = Cylinder::between(Vec3::zeros(), Vec3::new(0.0, 0.0, 2.0), 0.5, [1.0; 3]);
    let side = Ray { origin: Vec3::new(3.0, 0.0, 1.0), direction: -Vec3::x() };
    assert!((c.intersect(&side).unwrap() - 2.5).abs() < 1e-12, "side");
    let cap = Ray { origin: Vec3::new(0.1, 0.2, 5.0), direction: -Vec3::z() };
    assert!((c.intersect(&cap).unwrap() - 3.0).abs() < 1e-12, "cap");
    let miss = Ray { origin: Vec3::new(3.0, 0.0, 2.5), direction: -Vec3::x() };
    assert_eq!(c.intersect(&miss), None, "above the top");
    let behind = Ray { origin: Vec3::new(3.0, 0.0, 1.0), direction: Vec3::x() };
    assert_eq!(c.intersect(&behind), None, "behind the origin");

    // A ray from a camera through the forearm's middle picks link 3 at the forearm's surface.
    let q = puma_core::Joints::new(0.3, -0.8, 0.9, 0.5, -0.7, 0.2);
    let kin = Kinematics::new(&q);
    let arm = ArmSolids::new(&kin);
    let mid = (arm.forearm.start() + arm.forearm.end()) * 0.5;
    let eye = mid + Vec3::new(1.5, -1.0, 0.4);
    let ray = Ray { origin: eye, direction: (mid - eye).normalize() };
    let (link, hit, t) = arm.pick(&ray).expect("the forearm is hit");
    assert_eq!(link, 3);
    assert!((ray.at(t) - hit).norm() < 1e-12);
    let axis = (arm.forearm.end() - arm.forearm.start()).normalize();
    let off_axis = (hit - arm.forearm.start()).cross(&axis).norm();
    assert!((off_axis - arm.forearm.radius).abs() < 1e-9, "the hit lies on the surface: {off_axis}");
    // A ray past the arm picks nothing, and the fixed pedestal is not grabbable.
    let away = Ray { origin: eye, direction: (mid - eye + Vec3::new(0.0, 0.0, 3.0)).normalize() };
    assert_eq!(arm.pick(&away), None);
    let pedestal = Ray { origin: Vec3::new(2.0, 0.0, -0.5), direction: -Vec3::x() };
    assert_eq!(arm.pick(&pedestal), None);
}
