//! Pins the view's pure parts: camera rays invert projection, orbiting moves the eye but not the target;
//! a ray through each gizmo handle picks it and a ray elsewhere picks nothing; dragging an axis moves the
//! goal along that axis only and a ring turns it without moving it; the reachability test.

mod common;

use common::{Rng, dual_test};
use puma_core::camera::{OrbitCamera, Ray};
use puma_core::control::Pose;
use puma_core::control::orientation::orientation_error;
use puma_core::gizmo::{Drag, Gizmo, Handle};
use puma_core::model::workspace::reachable;
use puma_core::{Kinematics, Vec3};

const W: f64 = 1200.0;
const H: f64 = 760.0;

fn ray_through(camera: &OrbitCamera, p: &Vec3) -> Ray {
    let [x, y] = camera.project(p, W, H).expect("in front of the camera");
    camera.ray(x, y, W, H)
}

fn handles() -> [Handle; 9] {
    [0, 1, 2]
        .map(Handle::Axis)
        .into_iter()
        .chain([0, 1, 2].map(Handle::Plane))
        .chain([0, 1, 2].map(Handle::Ring))
        .collect::<Vec<_>>()
        .try_into()
        .unwrap()
}

#[dual_test]
fn camera_rays_invert_the_projection_and_orbit_keeps_the_target() {
    let mut camera = OrbitCamera::default();
    let mut rng = Rng::new(31);
    for _ in 0..50 {
        let p = Vec3::new(rng.range(-0.6, 0.6), rng.range(-0.6, 0.6), rng.range(-0.5, 0.9));
        let ray = ray_through(&camera, &p);
        let miss = (p - ray.origin).cross(&ray.direction).norm();
        assert!(miss < 1e-9, "the ray through p's pixel misses p by {miss:e} m");
    }
    let (target, eye) = (camera.target, camera.eye());
    camera.orbit(120.0, -40.0);
    assert_eq!(camera.target, target, "orbiting moved the target");
    assert!((camera.eye() - eye).norm() > 0.3, "orbiting did not move the eye");
    camera.zoom(1e9);
    assert!(camera.distance <= 20.0, "zoom out is bounded: {}", camera.distance);
    camera.pan(100.0, 0.0, H);
    assert!((camera.target - target).norm() > 0.05, "panning did not move the target");
}

#[dual_test]
fn each_handle_is_picked_by_a_ray_through_it_and_nothing_elsewhere() {
    let camera = OrbitCamera::default();
    let goal = Kinematics::new(&puma_core::Joints::new(0.3, -0.8, 0.9, 0.5, -0.7, 0.2)).p_wrist_in_base();
    let gizmo = Gizmo::new(goal, camera.eye());
    for handle in handles() {
        let picked = gizmo.pick(&ray_through(&camera, &gizmo.grab_point(handle)));
        assert_eq!(picked, Some(handle), "a ray through {handle:?}'s grab point picked {picked:?}");
    }
    for offset in [Vec3::new(0.0, 0.0, 3.0), Vec3::new(2.0, -2.0, 0.0), Vec3::new(-0.7, 0.7, -1.5)] {
        let elsewhere = gizmo.center + offset * gizmo.size;
        let picked = gizmo.pick(&ray_through(&camera, &elsewhere));
        assert_eq!(picked, None, "a ray {offset:?} gizmo sizes away picked {picked:?}");
    }
}

#[dual_test]
fn dragging_an_axis_moves_along_it_only_and_a_ring_only_turns() {
    let camera = OrbitCamera::default();
    let kin = Kinematics::new(&puma_core::Joints::new(0.3, -0.8, 0.9, 0.5, -0.7, 0.2));
    let goal = Pose::of(&kin);
    let gizmo = Gizmo::new(goal.position, camera.eye());
    for i in 0..3 {
        let grab = gizmo.grab_point(Handle::Axis(i));
        let drag = Drag::begin(Handle::Axis(i), goal, &ray_through(&camera, &grab)).expect("a drag");
        // Move the pointer to where a point 0.1 m further along a slanted direction projects.
        let moved = drag
            .update(&ray_through(&camera, &(grab + Vec3::ith(i, 0.1) + Vec3::new(0.02, -0.03, 0.01))))
            .unwrap();
        let delta = moved.position - goal.position;
        for k in 0..3 {
            if k == i {
                assert!(delta[k].abs() > 0.05, "axis {i}: moved only {:.3} m along it", delta[k]);
            } else {
                assert_eq!(delta[k], 0.0, "axis {i}: moved {:e} m along axis {k}", delta[k]);
            }
        }
        assert_eq!(moved.orientation, goal.orientation, "a translate drag turned the goal");
    }
    for i in 0..3 {
        let grab = gizmo.grab_point(Handle::Ring(i));
        let drag = Drag::begin(Handle::Ring(i), goal, &ray_through(&camera, &grab)).expect("a drag");
        let r = grab - goal.position;
        let turned_point = goal.position + nalgebra::Rotation3::from_axis_angle(&Vec3::ith_axis(i), 0.4) * r;
        let moved = drag.update(&ray_through(&camera, &turned_point)).unwrap();
        assert_eq!(moved.position, goal.position, "ring {i} moved the goal");
        let turn = orientation_error(&moved.orientation, &goal.orientation);
        assert!(
            (turn.norm() - 0.4).abs() < 1e-6 && (turn.normalize()[i] - 1.0).abs() < 1e-6,
            "ring {i} turned {turn:?}"
        );
    }
}

#[dual_test]
fn reachability_matches_forward_kinematics() {
    let mut rng = Rng::new(32);
    for _ in 0..200 {
        let p = Kinematics::new(&rng.q()).p_wrist_in_base();
        assert!(reachable(&p), "FK gave an 'unreachable' wrist position {p:?}");
    }
    assert!(!reachable(&Vec3::new(0.9, 0.3, 0.2)), "0.95 m away is beyond reach");
    assert!(!reachable(&Vec3::new(0.05, 0.05, 0.5)), "inside the shoulder-offset cylinder is unreachable");
}

#[dual_test]
fn the_centre_ball_moves_the_goal_in_the_view_plane_under_the_pointer() {
    let camera = OrbitCamera::default();
    let goal = Pose::of(&Kinematics::new(&puma_core::Joints::new(0.3, -0.8, 0.9, 0.5, -0.7, 0.2)));
    let gizmo = Gizmo::new(goal.position, camera.eye());
    let grab = ray_through(&camera, &gizmo.grab_point(Handle::Center));
    assert_eq!(gizmo.pick(&grab), Some(Handle::Center), "the centre's grab point picks the centre");
    let drag = Drag::begin(Handle::Center, goal, &grab).expect("a drag");
    let [x, y] = camera.project(&goal.position, W, H).unwrap();
    for (dx, dy) in [(40.0, 0.0), (0.0, -55.0), (-70.0, 30.0)] {
        let ray = camera.ray(x + dx, y + dy, W, H);
        let moved = drag.update(&ray).expect("the view plane faces the ray");
        let shift = moved.position - goal.position;
        assert!(shift.dot(&grab.direction).abs() < 1e-9, "in the view plane: {shift:?}");
        assert!(shift.norm() > 0.01, "moved {shift:?} for ({dx}, {dy}) px");
        let miss = (moved.position - ray.origin).cross(&ray.direction).norm();
        assert!(miss < 1e-9, "the goal stays under the pointer (misses by {miss:e} m)");
        assert_eq!(moved.orientation, goal.orientation, "the centre does not turn the goal");
    }
}

#[dual_test]
fn the_wheel_zooms_toward_the_point_under_the_pointer() {
    let mut camera = OrbitCamera::default();
    let (x, y) = (900.0, 200.0);
    let ray = camera.ray(x, y, W, H);
    let forward = (camera.target - camera.eye()).normalize();
    let point = ray.at((camera.target - ray.origin).dot(&forward) / ray.direction.dot(&forward));
    let before = camera.distance;
    camera.zoom_toward(0.7, &ray);
    assert!((camera.distance - 0.7 * before).abs() < 1e-12, "zoomed in by 0.7");
    let [px, py] = camera.project(&point, W, H).unwrap();
    assert!(
        (px - x).abs() < 1e-6 && (py - y).abs() < 1e-6,
        "the point stays at ({x}, {y}), now ({px}, {py})"
    );
    // Toward the middle of the view the target does not move (the old zoom toward the base's target).
    let mut centred = OrbitCamera::default();
    let target = centred.target;
    centred.zoom_toward(1.3, &centred.ray(W / 2.0, H / 2.0, W, H));
    assert!((centred.target - target).norm() < 1e-9);
}
