//! Pins singularity handling (handout equations (1)–(3) and "Finding a joint torque to escape"): the
//! selection matrix for all 8 lock combinations, the escape torques' directions, bit-for-bit agreement with
//! the plain law away from singularities, every preset reaching its goal within the torque limits, the
//! beyond-reach preset at rest, small torque steps at flag switches, and a seeded random stress test.

mod common;

use common::{Rng, dual_test};
use nalgebra::{SVD, UnitQuaternion, Vector3, Vector6};
use puma_core::control::Pose;
use puma_core::control::detection::Locks;
use puma_core::control::gains::Gains;
use puma_core::control::get_escape_torque::{GoalCache, get_escape_torque, goal_configuration_of};
use puma_core::control::get_nonsingular_selection::get_nonsingular_selection;
use puma_core::control::modes::Mode;
use puma_core::control::orientation::orientation_error;
use puma_core::model::puma560::{Q_MAX, Q_MIN, elbow_straight_angle};
use puma_core::model::singularity_functions::SingularDirections;
use puma_core::model::tick::Dynamics;
use puma_core::presets::{head_lock_q2, presets};
use puma_core::{Joints, Kinematics, Lab, Settings, SingularityFunctions};

fn all_combinations() -> impl Iterator<Item = Locks> {
    (0..8u8).map(|b| Locks { head: b & 1 != 0, elbow: b & 2 != 0, wrist: b & 4 != 0 })
}

/// A configuration exactly in the given locks (and near none of the others).
fn exactly_in(locks: &Locks) -> Joints {
    let q3 = if locks.elbow { elbow_straight_angle() } else { 0.9 };
    let q2 = if locks.head { head_lock_q2(q3) } else { -0.6 };
    Joints::new(0.3, q2, q3, 0.4, if locks.wrist { 0.0 } else { 0.8 }, 0.2)
}

#[dual_test]
fn selection_matrix_for_all_eight_combinations() {
    let mut rng = Rng::new(21);
    for locks in all_combinations() {
        for sample in 0..20 {
            // The exact singular configuration first, then random ones (S is defined everywhere).
            let q = if sample == 0 { exactly_in(&locks) } else { rng.q() };
            let kin = Kinematics::new(&q);
            let sel = get_nonsingular_selection(&kin, &locks);
            let n = 6 - locks.count();
            assert_eq!(sel.rows, n, "{locks:?}: n′ = {} rows, expected {n}", sel.rows);
            let s = sel.s.rows(0, n).into_owned();
            let gram = &s * s.transpose();
            let orth = (gram - nalgebra::DMatrix::identity(n, n)).abs().max();
            assert!(orth < 1e-12, "{locks:?}: rows not orthonormal (|SSᵀ − I| = {orth:e}) at {q:?}");
            assert!(sel.s.rows(n, 6 - n).iter().all(|&x| x == 0.0), "{locks:?}: padding rows not zero");
            let dirs = SingularDirections::new(&kin);
            let linear = |v: nalgebra::Vector3<f64>| Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
            let angular = |v: nalgebra::Vector3<f64>| Vector6::new(0.0, 0.0, 0.0, v.x, v.y, v.z);
            for (active, u, name) in [
                (locks.head, linear(dirs.head), "y1"),
                (locks.elbow, linear(dirs.elbow), "p/|p|"),
                (locks.wrist, angular(dirs.wrist), "x4"),
            ] {
                if active {
                    let leak = (sel.s * u).abs().max();
                    assert!(leak < 1e-12, "{locks:?}: S does not remove {name} (|S u| = {leak:e}) at {q:?}");
                }
            }
            if sample == 0 {
                let j_r = (sel.s * kin.jacobian()).rows(0, n).into_owned();
                let sigma = SVD::new(j_r, false, false).singular_values.min();
                assert!(
                    sigma > 1e-3,
                    "{locks:?}: J_r = S J not full rank at the exact singularity (σ_min = {sigma:e})"
                );
            }
        }
    }
}

fn escape_acceleration(q: Joints, dx: Vector6<f64>, locks: Locks) -> Joints {
    let d = Dynamics::new(&q, &Joints::zeros(), true);
    d.solve_a(&get_escape_torque(&d, &dx, &locks, &Gains::from(&Settings::default()).joint, None))
}

#[dual_test]
fn escape_torques_point_out_of_each_lock_toward_the_goal() {
    let straight = elbow_straight_angle();
    // Elbow, goal nearer: bend (q3 leaves straight); the shoulder turns the other way.
    let q = Joints::new(0.2, -0.6, straight, 0.3, 0.8, 0.2);
    let inward = -SingularDirections::new(&Kinematics::new(&q)).elbow * 0.1;
    let a = escape_acceleration(
        q,
        Vector6::new(inward.x, inward.y, inward.z, 0.0, 0.0, 0.0),
        Locks { elbow: true, ..Locks::default() },
    );
    assert!(a[2].abs() > 1.0 && a[1] * a[2] < 0.0, "elbow bend: q̈2 = {:.2}, q̈3 = {:.2}", a[1], a[2]);
    // The bend moves q2 away from its nearer limit (here the upper one, 45°: q2 must decrease).
    assert!(
        Q_MAX[1] - q[1] < q[1] - Q_MIN[1] && a[1] < 0.0,
        "elbow bend moves q2 toward its nearer limit: q̈2 = {:.2}",
        a[1]
    );
    // Elbow slightly bent, goal farther: straighten (q3 toward atan2(d4, a3)).
    let q = Joints::new(0.2, -0.6, straight + 0.1, 0.3, 0.8, 0.2);
    let outward = SingularDirections::new(&Kinematics::new(&q)).elbow * 0.1;
    let a = escape_acceleration(
        q,
        Vector6::new(outward.x, outward.y, outward.z, 0.0, 0.0, 0.0),
        Locks { elbow: true, ..Locks::default() },
    );
    assert!(a[2] < -1.0, "elbow straighten from a +0.1 rad bend: q̈3 = {:.2}", a[2]);
    // Head, goal along y1: q1 turns (either way aligns x1 with ±y1; it must turn).
    let q = Joints::new(0.2, head_lock_q2(0.9), 0.9, 0.3, 0.8, 0.2);
    let y1 = SingularDirections::new(&Kinematics::new(&q)).head * 0.1;
    let a = escape_acceleration(
        q,
        Vector6::new(y1.x, y1.y, y1.z, 0.0, 0.0, 0.0),
        Locks { head: true, ..Locks::default() },
    );
    assert!(a[0].abs() > 1.0, "head escape: q̈1 = {:.3}", a[0]);
    // Head near the q1 limit: the short way (toward +160°) is blocked, so it turns the long way round.
    let q = Joints::new(Q_MAX[0] - 0.2, head_lock_q2(0.9), 0.9, 0.3, 0.8, 0.2);
    let kin = Kinematics::new(&q);
    let (x1, y1) = (kin.base_from_link[0].axis(0), SingularDirections::new(&kin).head);
    let toward = (y1 * 1.0 + x1 * 0.3) * 0.1; // aligning x1 needs +0.28 rad (blocked) or −2.86 rad
    let a = escape_acceleration(
        q,
        Vector6::new(toward.x, toward.y, toward.z, 0.0, 0.0, 0.0),
        Locks { head: true, ..Locks::default() },
    );
    assert!(a[0] < -1.0, "head escape at the q1 limit should go the long way (negative): q̈1 = {:.3}", a[0]);
    // Wrist, goal turned about x4: q4 and q6 turn opposite ways.
    let q = Joints::new(0.3, -0.8, 1.2, 0.5, 0.0, 0.2);
    let x4 = SingularDirections::new(&Kinematics::new(&q)).wrist * 0.5;
    let a = escape_acceleration(
        q,
        Vector6::new(0.0, 0.0, 0.0, x4.x, x4.y, x4.z),
        Locks { wrist: true, ..Locks::default() },
    );
    assert!(a[3].abs() > 1.0 && a[3] * a[5] < 0.0, "wrist escape: q̈4 = {:.2}, q̈6 = {:.2}", a[3], a[5]);
}

#[dual_test]
fn each_single_lock_preset_leaves_its_lock_and_approaches_the_goal() {
    for (name, measure) in [("head-lock", 0usize), ("elbow-lock-near", 1), ("wrist-lock", 2)] {
        let mut lab = Lab::new(Settings::default()).unwrap();
        lab.load_preset(name).unwrap();
        let f = |lab: &Lab| {
            let f = SingularityFunctions::new(&lab.state().q);
            [f.head, f.elbow, f.wrist][measure].abs()
        };
        let error = |lab: &Lab| {
            let s = lab.state();
            (s.goal.position - s.pose.position).norm()
                + orientation_error(&s.goal.orientation, &s.pose.orientation).norm()
        };
        let (f0, e0) = (f(&lab), error(&lab));
        lab.step(1500).unwrap();
        let (f1, e1) = (f(&lab), error(&lab));
        assert!(f1 > f0 + 0.02, "{name}: singularity measure {f0:.3} → {f1:.3} after 1.5 s");
        assert!(e1 < 0.8 * e0, "{name}: goal error {e0:.3} → {e1:.3} after 1.5 s");
    }
}

#[dual_test]
fn outside_singularities_handling_on_and_off_agree_bit_for_bit() {
    let run = |handling: bool| {
        let mut lab = Lab::new(Settings { singularity_handling: handling, ..Settings::default() }).unwrap();
        lab.load_preset("far-from-singular").unwrap();
        (0..40)
            .map(|_| {
                lab.step(100).unwrap();
                let s = lab.state();
                (s.q, s.tau_commanded, s.singularities)
            })
            .collect::<Vec<_>>()
    };
    let (on, off) = (run(true), run(false));
    for (k, (a, b)) in on.iter().zip(&off).enumerate() {
        assert_eq!(a.2, Locks::default(), "the far preset entered a lock at t = {} s", (k + 1) as f64 * 0.1);
        assert_eq!(a.0, b.0, "q differs at t = {} s with handling on and off", (k + 1) as f64 * 0.1);
        assert_eq!(a.1, b.1, "τ differs at t = {} s with handling on and off", (k + 1) as f64 * 0.1);
    }
}

#[dual_test]
fn every_preset_reaches_its_goal_within_the_torque_limits() {
    for preset in presets() {
        let mut lab = Lab::new(Settings::default()).unwrap();
        assert!(!lab.settings().torque_limit, "the torque-limit switch must be off for this test");
        lab.load_preset(preset.name).unwrap();
        let mut last_tau = lab.state().tau_commanded;
        let mut late_step = 0.0f64;
        for k in 0..5000 {
            lab.step(1).unwrap();
            let s = lab.state();
            if k >= 3000 {
                late_step = late_step.max((s.tau_commanded - last_tau).abs().max());
            }
            last_tau = s.tau_commanded;
        }
        let s = lab.state();
        let name = preset.name;
        assert!(!s.diverged, "{name}: {}", s.message);
        assert!(s.torque_ratio_peak <= 1.0, "{name}: torque ratio peak {:.3} > 1", s.torque_ratio_peak);
        let ep = (s.goal.position - s.pose.position).norm();
        let er = orientation_error(&s.goal.orientation, &s.pose.orientation).norm().to_degrees();
        if name == "elbow-lock-beyond-reach" || name == "head-lock-inward" {
            // Beyond reach (past the straight elbow, or inside the head-lock cylinder): the arm comes to
            // rest at the nearest point and stays there, without chatter.
            assert!(s.dq.abs().max() < 1e-3, "{name}: still moving at {:.2e} rad/s", s.dq.abs().max());
            assert!(
                late_step < 0.01,
                "{name}: torque changes by {late_step:.3} N·m per tick in the last 2 s"
            );
            assert!(ep > 0.1, "{name}: a goal beyond reach was 'reached' ({ep:.3} m)");
        } else {
            assert!(
                ep < 0.005 && er < 2.0,
                "{name}: errors {:.1} mm, {er:.2}° after 5 s (5 mm, 2°)",
                ep * 1000.0
            );
        }
    }
}

#[dual_test]
fn blending_keeps_torque_steps_at_flag_switches_small() {
    let mut worst = (0.0f64, "");
    for preset in presets() {
        let mut lab = Lab::new(Settings::default()).unwrap();
        lab.load_preset(preset.name).unwrap();
        let mut last = lab.state();
        for _ in 0..5000 {
            lab.step(1).unwrap();
            let s = lab.state();
            if s.singularities != last.singularities {
                let step = (s.tau_commanded - last.tau_commanded).abs().max();
                if step > worst.0 {
                    worst = (step, preset.name);
                }
            }
            last = s;
        }
    }
    assert!(worst.0 < 2.0, "largest torque step at a flag switch {:.2} N·m ({})", worst.0, worst.1);
}

#[dual_test]
fn random_starts_near_singularities_never_diverge_and_mostly_arrive() {
    let mut rng = Rng::new(2026);
    let (mut reached, total) = (0, 200);
    let mut misses = Vec::new();
    for trial in 0..total {
        // Start inside a random non-empty set of locks, a little off each exact singularity.
        let bits = 1 + (rng.next_u64() % 7) as u8;
        let locks = Locks { head: bits & 1 != 0, elbow: bits & 2 != 0, wrist: bits & 4 != 0 };
        let mut q = rng.q().map(|x| x * 0.7);
        if locks.elbow {
            q[2] = elbow_straight_angle() + rng.range(-0.1, 0.1);
        }
        if locks.head {
            q[1] = head_lock_q2(q[2]) + rng.range(-0.05, 0.05);
        }
        if locks.wrist {
            q[4] = rng.range(-0.08, 0.08);
        }
        // A reachable goal: the pose of a nearby configuration within the limits, outside every lock's blend
        // band (a goal inside a band is reached along its singular direction only by the escape's slow
        // proportional approach; `cargo xtask scenarios` reports that case).
        let bound = Settings::default().singularity_bound;
        let target = loop {
            let t =
                Joints::from_fn(|i, _| (q[i] + rng.range(-0.5, 0.5)).clamp(Q_MIN[i] + 0.1, Q_MAX[i] - 0.1));
            let f = SingularityFunctions::new(&t);
            let band = 1.0 + puma_core::settings::BLEND_BAND;
            if f.head.abs() > band * bound.head
                && f.elbow.abs() > band * bound.elbow
                && f.wrist.abs() > band * bound.wrist
            {
                break t;
            }
        };
        let goal = puma_core::control::Pose::of(&Kinematics::new(&target));
        let mut lab = Lab::new(Settings::default()).unwrap();
        lab.reset(Some(q)).unwrap();
        lab.set_mode(Mode::Goto);
        let g = goal.orientation.quaternion();
        lab.set_goal(goal.position, Some([g.w, g.i, g.j, g.k])).unwrap();
        lab.step(8000).unwrap();
        let s = lab.state();
        assert!(!s.diverged, "trial {trial} diverged from {q:?}: {}", s.message);
        let ep = (s.goal.position - s.pose.position).norm();
        let er = orientation_error(&s.goal.orientation, &s.pose.orientation).norm().to_degrees();
        if ep < 0.005 && er < 2.0 {
            reached += 1;
        } else {
            misses.push(format!("#{trial} {locks:?}: {:.1} mm {er:.1}°", ep * 1000.0));
        }
    }
    let share = f64::from(reached) / f64::from(total);
    eprintln!("random stress: reached {reached} of {total} ({:.1} %) within 8 s", share * 100.0);
    assert!(
        share >= 0.95,
        "reached {reached} of {total} ({:.1} %) within 8 s; misses: {}",
        share * 100.0,
        misses.join("; ")
    );
}

#[dual_test]
fn an_unreachable_radial_part_does_not_slow_the_tangential_motion() {
    // Elbow 4° from straight (inside the elbow band): a goal 5 cm across the radial direction plus 50 cm
    // out along it, beyond reach. The goto clips its desired velocity after the selection, so the
    // unreachable radial part takes none of vMax from the 5 cm the arm can move.
    let q0 = Joints::new(0.2, -0.6, elbow_straight_angle() - 4f64.to_radians(), 0.3, 0.8, 0.2);
    let tangential_error = |lab: &Lab| {
        let s = lab.state();
        let radial = s.pose.position.normalize();
        let e = s.goal.position - s.pose.position;
        (e - radial * radial.dot(&e)).norm()
    };
    let mut results = Vec::new();
    for unreachable in [0.0, 0.5] {
        let mut lab = Lab::new(Settings::default()).unwrap();
        lab.reset(Some(q0)).unwrap();
        let kin = Kinematics::new(&q0);
        let radial = kin.p_wrist_in_base().normalize();
        let across = (nalgebra::Vector3::z() - radial * radial.z).normalize();
        let goal = kin.p_wrist_in_base() + across * 0.05 + radial * unreachable;
        lab.set_mode(Mode::Goto);
        lab.set_goal(goal, None).unwrap();
        lab.step(500).unwrap();
        results.push(tangential_error(&lab));
    }
    assert!(results[0] < 0.002, "5 cm across alone: {:.1} mm left after 0.5 s", results[0] * 1e3);
    assert!(
        results[1] < 0.002,
        "5 cm across with 50 cm out of reach: {:.1} mm left after 0.5 s (alone: {:.1} mm)",
        results[1] * 1e3,
        results[0] * 1e3
    );
}

#[dual_test]
fn the_elbow_bends_away_from_the_shoulder_stop() {
    // q2 = 0.6 rad sits 10° below its 45° stop. Bending the elbow further the way it is bent (q3 below
    // straight) would drive q2 into that stop; the escape takes the goal's own configuration, whose branch
    // within the limits bends the other way. The same from the mirror bend (q3 above straight).
    for side in [-1.0, 1.0] {
        let q0 = Joints::new(0.2, 0.6, elbow_straight_angle() + side * 3f64.to_radians(), 0.3, 0.8, 0.2);
        let mut lab = Lab::new(Settings::default()).unwrap();
        lab.reset(Some(q0)).unwrap();
        let kin = Kinematics::new(&q0);
        let goal = kin.p_wrist_in_base() * (1.0 - 0.2 / kin.p_wrist_in_base().norm());
        lab.set_mode(Mode::Goto);
        lab.set_goal(goal, None).unwrap();
        let mut highest_q2 = q0[1];
        let mut arrived = None;
        for tick in 0..8000 {
            lab.step(1).unwrap();
            let s = lab.state();
            highest_q2 = highest_q2.max(s.q[1]);
            if (s.goal.position - s.pose.position).norm() < 0.005 {
                arrived.get_or_insert(tick);
            }
        }
        let s = lab.state();
        let error = (s.goal.position - s.pose.position).norm();
        assert!(
            highest_q2 < Q_MAX[1] - 1f64.to_radians(),
            "side {side}: q2 reached {:.1}° (stop at {:.0}°)",
            highest_q2.to_degrees(),
            Q_MAX[1].to_degrees()
        );
        assert!(arrived.is_some(), "side {side}: still {:.0} mm from the goal after 8 s", error * 1e3);
        assert!(s.torque_ratio_peak <= 1.0, "side {side}: peak torque ratio {:.2}", s.torque_ratio_peak);
    }
}

#[dual_test]
fn the_reported_weights_are_what_the_law_applies() {
    // The wrist 3° from straight (inside its bound), the elbow 20° from straight (between its bound,
    // 16°, and the blend band's edge, 24°), the head far from its cylinder.
    let q = Joints::new(0.3, -0.8, elbow_straight_angle() - 20f64.to_radians(), 0.5, 3f64.to_radians(), 0.2);
    let weights = |settings: Settings| {
        let mut lab = Lab::new(settings).unwrap();
        lab.reset(Some(q)).unwrap();
        lab.set_mode(Mode::Goto);
        lab.state().singularity_weights
    };
    let blended = weights(Settings::default());
    assert_eq!(blended.wrist, 1.0, "inside the wrist bound: {blended:?}");
    assert!(blended.elbow > 0.0 && blended.elbow < 1.0, "the elbow inside its blend band only: {blended:?}");
    assert_eq!(blended.head, 0.0, "the head outside its band: {blended:?}");
    let switching = weights(Settings { singularity_blend: false, ..Settings::default() });
    assert_eq!((switching.head, switching.elbow, switching.wrist), (0.0, 0.0, 1.0), "switching: the flags");
    let off = weights(Settings { singularity_handling: false, ..Settings::default() });
    assert_eq!((off.head, off.elbow, off.wrist), (0.0, 0.0, 0.0), "handling off applies none");
    let mut joint_mode = Lab::new(Settings::default()).unwrap();
    joint_mode.reset(Some(q)).unwrap();
    let w = joint_mode.state().singularity_weights;
    assert_eq!((w.head, w.elbow, w.wrist), (0.0, 0.0, 0.0), "jhold does not go through OpDynamics");
}

#[dual_test]
fn a_goal_inside_the_head_cylinder_brings_the_arm_to_rest_on_it() {
    // The wrist centre can never come closer than d2 + d3 to the waist axis: a goal on the axis is
    // unreachable, and the arm must settle at the nearest point (on the cylinder), not oscillate.
    let mut lab = Lab::new(Settings::default()).unwrap();
    lab.load_preset("head-lock-inward").unwrap();
    lab.step(6000).unwrap();
    let settled = lab.state();
    let mut largest_motion: f64 = 0.0;
    for _ in 0..20 {
        lab.step(100).unwrap();
        largest_motion = largest_motion.max((lab.state().pose.position - settled.pose.position).norm());
    }
    let s = lab.state();
    let offset = puma_core::model::inverse_kinematics::SHOULDER_OFFSET;
    let radius = s.pose.position.xy().norm();
    assert!(!s.diverged, "{}", s.message);
    assert!(
        radius < offset + 0.01,
        "at rest {:.1} mm from the axis (cylinder {:.1} mm)",
        radius * 1e3,
        offset * 1e3
    );
    assert!(largest_motion < 0.001, "still moving {:.2} mm over the last 2 s", largest_motion * 1e3);
    assert!(s.dq.amax() < 0.01, "joint rates {:?} at rest", s.dq);
    assert!(s.torque_ratio_peak <= 1.0, "peak torque ratio {:.2}", s.torque_ratio_peak);
}

/// `goal_configuration_of`'s cache keeps a goal's pulled point and R06 only off the waist axis: through one
/// kept cache, a goal on the axis (whose point turns with q1) and goals off it give at every q exactly what
/// a fresh cache gives, and the goal on the axis does give different configurations for different q1.
#[dual_test]
fn the_goal_cache_gives_what_a_fresh_one_gives_on_and_off_the_waist_axis() {
    let mut rng = Rng::new(4242);
    let mut kept = GoalCache::default();
    let turn = UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5);
    for (k, position) in
        [Vector3::new(0.0, 0.0, 0.5), Vector3::new(0.4, 0.1, 0.3), Vector3::new(0.02, -0.01, 0.6)]
            .into_iter()
            .enumerate()
    {
        let goal = Pose { position, orientation: turn };
        let mut seen: Vec<Joints> = Vec::new();
        for _ in 0..20 {
            let q = rng.q();
            let fresh = goal_configuration_of(&q, &goal, &mut GoalCache::default());
            assert_eq!(goal_configuration_of(&q, &goal, &mut kept), fresh, "goal at {position:?} from {q:?}");
            if let Some(found) = fresh
                && !seen.contains(&found)
            {
                seen.push(found);
            }
        }
        if k == 0 {
            assert!(
                seen.len() > 1,
                "the goal on the waist axis gave {} configuration(s): the test checks nothing",
                seen.len()
            );
        }
    }
}
