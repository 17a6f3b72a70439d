//! Pins the scene builder: every link solid ends where the next begins, and the drawn flange is where
//! forward kinematics puts it.

mod common;

use common::Rng;
use puma_lab::Kinematics;
use puma_lab::scene::{ArmSolids, frame_axes};
use wasm_bindgen_test::wasm_bindgen_test;

#[wasm_bindgen_test(unsupported = test)]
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

#[wasm_bindgen_test(unsupported = test)]
fn camera_projects_the_target_to_the_centre_and_up_is_up() {
    let camera = puma_lab::camera::OrbitCamera::default();
    let [x, y] = camera.project(&camera.target, 800.0, 600.0).expect("target in front");
    assert!((x - 400.0).abs() < 1e-9 && (y - 300.0).abs() < 1e-9, "target projects to ({x}, {y})");
    let above = camera.target + puma_lab::Vec3::new(0.0, 0.0, 0.3);
    let [_, y_above] = camera.project(&above, 800.0, 600.0).expect("in front");
    assert!(y_above < 300.0, "a point above the target is drawn lower on screen: y = {y_above}");
    let behind = camera.eye() + (camera.eye() - camera.target);
    assert!(camera.project(&behind, 800.0, 600.0).is_none(), "a point behind the eye projects");
}

#[wasm_bindgen_test(unsupported = test)]
fn overlays_draw_the_gizmo_at_the_goal_the_ghost_and_one_marker_per_lock() {
    use puma_lab::control::Pose;
    use puma_lab::control::singularity::Locks;
    use puma_lab::gizmo::Gizmo;
    use puma_lab::scene::{GizmoView, HEAD_COLOR, Overlays, Scene, WRIST_COLOR};
    let q = puma_lab::model::puma560::ready_pose();
    let kin = Kinematics::new(&q);
    let goal = Pose::of(&Kinematics::new(&puma_lab::Joints::new(0.3, -0.8, 0.9, 0.5, -0.7, 0.2)));
    let gizmo = Gizmo::new(goal.position, puma_lab::Vec3::new(2.0, 1.0, 1.0));
    let trail = [kin.p_wrist_in_base(), goal.position];
    let mut scene = Scene::default();
    scene.build_with(
        &kin,
        &Overlays {
            gizmo: Some(GizmoView { goal, gizmo, hovered: None, reachable: true }),
            ghost: Some(q),
            comparison: Some(puma_lab::Joints::zeros()),
            locks: Locks { head: true, elbow: false, wrist: true },
            trail: &trail,
        },
    );
    assert_eq!(scene.ghost.len(), 16, "the ghost and the comparison arm are whole arms");
    assert!(scene.ghost[8..].iter().all(|c| c.color == puma_lab::scene::COMPARISON_COLOR));
    let centre =
        scene.overlay.iter().filter(|c| ((c.start() + c.end()) * 0.5 - goal.position).norm() < 1e-9).count();
    assert!(centre >= 1, "no gizmo centre at the goal");
    assert!(scene.overlay.iter().any(|c| c.color == HEAD_COLOR), "no head-lock marker");
    assert!(scene.overlay_lines.iter().any(|l| l.color == WRIST_COLOR), "no wrist-lock ring");
    assert!(
        !scene.overlay.iter().any(|c| c.color == puma_lab::scene::ELBOW_COLOR),
        "an elbow marker without the lock"
    );
    assert!(scene.lines.iter().any(|l| l.from == trail[0] && l.to == trail[1]), "the trail is not drawn");
    let before = (scene.solids.capacity(), scene.overlay.capacity(), scene.lines.capacity());
    scene.build(&kin);
    assert_eq!(scene.overlay.len(), 0, "overlays survived a rebuild without them");
    assert_eq!(
        before,
        (scene.solids.capacity(), scene.overlay.capacity(), scene.lines.capacity()),
        "rebuilding reallocated"
    );
}
