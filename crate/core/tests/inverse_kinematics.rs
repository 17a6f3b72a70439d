//! Pins the closed-form inverse kinematics: over seeded random configurations within the limits, every
//! solution reproduces the pose to 1e-10 and lies within the limits, the original configuration is among
//! them (q4 + q6 only at the wrist lock), `nearest` from q returns q, and points beyond reach or inside
//! the d2 + d3 cylinder about the waist axis give none.

mod common;

use common::{Rng, dual_test, max_abs};
use core::f64::consts::{PI, TAU};
use puma_core::math::Mat3;
use puma_core::model::inverse_kinematics::{
    SHOULDER_OFFSET, SolutionCache, arm_solutions, elbow_angles, nearest, nearest_position, shoulder_angle,
    solutions, waist_angles, wrist_solutions,
};
use puma_core::model::puma560::{A2, A3, D4, Q_MAX, Q_MIN, elbow_straight_angle};
use puma_core::{Joints, Kinematics, SingularityFunctions, Vec3};

const SAMPLES: usize = 3000;
const POSE_TOLERANCE: f64 = 1e-10;
/// Angles are recovered less precisely than poses near a lock; samples this close to one are skipped
/// where the test compares angles.
const NEAR_LOCK: f64 = 1e-3;
const ANGLE_TOLERANCE: f64 = 1e-8;

/// The wrist centre [m] and R06 at `q`.
fn pose(q: &Joints) -> (Vec3, Mat3) {
    let kin = Kinematics::new(q);
    (kin.p_wrist_in_base(), kin.base_from_wrist_rotation())
}

/// The largest pose error of `q` against the goal: position [m] and R06 entries [1].
fn pose_error(q: &Joints, p: &Vec3, r: &Mat3) -> f64 {
    let (pq, rq) = pose(q);
    (pq - p).norm().max(max_abs((rq - r).iter().copied()))
}

/// |a − b| modulo 2π, in [0, π] [rad].
fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

/// The largest joint gap modulo 2π; with `wrist_lock` q4 and q6 are compared through q4 + q6 only.
fn joint_gap(a: &Joints, b: &Joints, wrist_lock: bool) -> f64 {
    let mut gap = 0.0f64;
    for i in 0..6 {
        if !(wrist_lock && (i == 3 || i == 5)) {
            gap = gap.max(angle_gap(a[i], b[i]));
        }
    }
    if wrist_lock {
        gap = gap.max(angle_gap(a[3] + a[5], b[3] + b[5]));
    }
    gap
}

fn assert_within_limits(q: &Joints, context: &str) {
    for i in 0..6 {
        assert!(
            (Q_MIN[i]..=Q_MAX[i]).contains(&q[i]),
            "{context}: q{} = {} outside [{}, {}] in {q:?}",
            i + 1,
            q[i],
            Q_MIN[i],
            Q_MAX[i]
        );
    }
}

/// Whether `q` is within `NEAR_LOCK` of a head, elbow or wrist lock.
fn near_lock(q: &Joints) -> bool {
    let f = SingularityFunctions::new(q);
    f.head.abs() < NEAR_LOCK || f.elbow.abs() < NEAR_LOCK || f.wrist.abs() < NEAR_LOCK
}

/// Checks every solution for the pose of `q` and returns (closest gap to q, solution count, worst pose
/// error).
fn check_solutions(q: &Joints, q4_hint: f64, wrist_lock: bool) -> (f64, usize, f64) {
    let (p, r) = pose(q);
    let found = solutions(&p, &r, q4_hint);
    assert!(!found.is_empty(), "no solution for the pose of {q:?} (p = {p:?})");
    let (mut closest, mut worst) = (f64::INFINITY, 0.0f64);
    for s in found.iter() {
        let err = pose_error(s, &p, &r);
        worst = worst.max(err);
        assert!(err <= POSE_TOLERANCE, "solution {s:?} of {q:?}: pose error {err:e} > {POSE_TOLERANCE:e}");
        assert_within_limits(s, &format!("solution of {q:?}"));
        closest = closest.min(joint_gap(s, q, wrist_lock));
    }
    (closest, found.len(), worst)
}

#[dual_test]
fn random_poses_round_trip() {
    let mut rng = Rng::new(560);
    let (mut compared, mut worst_gap, mut worst_pose) = (0, 0.0f64, 0.0f64);
    let mut counts = [0usize; 17];
    for _ in 0..SAMPLES {
        let q = rng.q();
        let (gap, n, err) = check_solutions(&q, q[3], false);
        counts[n] += 1;
        worst_pose = worst_pose.max(err);
        if !near_lock(&q) {
            compared += 1;
            worst_gap = worst_gap.max(gap);
            assert!(gap <= ANGLE_TOLERANCE, "{q:?} is not among its solutions: closest gap {gap:e} rad");
        }
    }
    assert!(compared > SAMPLES * 9 / 10, "only {compared} of {SAMPLES} samples away from the locks");
    eprintln!(
        "IK round trip: {compared} compared, worst angle gap {worst_gap:.2e}, worst pose error \
         {worst_pose:.2e}; samples with n solutions {counts:?}"
    );
}

#[dual_test]
fn wrist_lock_keeps_the_given_q4() {
    let mut rng = Rng::new(561);
    for k in 0..SAMPLES / 3 {
        let mut q = rng.q();
        q[4] = 0.0;
        // The original q4, then another one: q4 + q6 is all the pose fixes.
        let (gap, _, _) = check_solutions(&q, q[3], true);
        let f = SingularityFunctions::new(&q);
        if f.head.abs() >= NEAR_LOCK && f.elbow.abs() >= NEAR_LOCK {
            assert!(gap <= ANGLE_TOLERANCE, "wrist-lock {q:?} not among its solutions: gap {gap:e}");
        }
        let hint = rng.range(Q_MIN[3], Q_MAX[3]);
        check_solutions(&q, hint, true);
        // On q's own arm branch the wrist is locked; the other branches need not be.
        let (_, r) = pose(&q);
        let arm = [q[0], q[1], q[2]];
        let wrists = wrist_solutions(&arm, &r, hint);
        assert!(!wrists.is_empty(), "sample {k}: no wrist solution at the lock {q:?}");
        for w in wrists.iter() {
            assert!(w[0] == hint, "sample {k}: wrist-lock q4 {} is not the given {hint}", w[0]);
            let sum_gap = angle_gap(w[0] + w[2], q[3] + q[5]);
            assert!(sum_gap <= ANGLE_TOLERANCE, "sample {k}: q4 + q6 off by {sum_gap:e} at {q:?}");
        }
    }
}

#[dual_test]
fn nearest_from_q_is_q() {
    let mut rng = Rng::new(562);
    let mut checked = 0;
    for _ in 0..SAMPLES {
        let mut q = rng.q();
        if checked % 4 == 0 {
            q[4] = 0.0;
        }
        let f = SingularityFunctions::new(&q);
        if f.head.abs() < NEAR_LOCK || f.elbow.abs() < NEAR_LOCK {
            continue;
        }
        checked += 1;
        let (p, r) = pose(&q);
        let near = nearest(&q, &p, &r).unwrap_or_else(|| panic!("nearest found nothing for {q:?}"));
        let gap = max_abs((near - q).iter().copied());
        assert!(gap <= ANGLE_TOLERANCE, "nearest from {q:?} is {near:?}: gap {gap:e} rad");
        let arm =
            nearest_position(&q, &p).unwrap_or_else(|| panic!("nearest_position found nothing for {q:?}"));
        let gap = max_abs((0..3).map(|i| arm[i] - q[i]));
        assert!(gap <= ANGLE_TOLERANCE, "nearest_position from {q:?} is {arm:?}: gap {gap:e} rad");
    }
    assert!(checked > SAMPLES / 2, "only {checked} samples checked");
}

#[dual_test]
fn pieces_recover_each_angle() {
    let mut rng = Rng::new(563);
    for _ in 0..SAMPLES {
        let q = rng.q();
        if near_lock(&q) {
            continue;
        }
        let (p, _) = pose(&q);
        let elbow = elbow_angles(p.norm());
        let gap = elbow.iter().flatten().fold(f64::INFINITY, |m, &q3| m.min(angle_gap(q3, q[2])));
        assert!(
            gap <= ANGLE_TOLERANCE,
            "elbow_angles(|p| = {}) = {elbow:?}, q3 = {}: gap {gap:e}",
            p.norm(),
            q[2]
        );
        let waist = waist_angles(p.x, p.y);
        let gap = waist.iter().flatten().fold(f64::INFINITY, |m, &q1| m.min(angle_gap(q1, q[0])));
        assert!(
            gap <= ANGLE_TOLERANCE,
            "waist_angles({}, {}) = {waist:?}, q1 = {}: gap {gap:e}",
            p.x,
            p.y,
            q[0]
        );
        // The wrist in frame 1: x1 is the head function, z1 the height.
        let x1 = SingularityFunctions::new(&q).head;
        // Branch order as documented: waist entry 0 in front of the shoulder (x1 > 0), elbow entry 0 bent
        // to q3 below the straight elbow.
        let (side, bend) = (usize::from(x1 < 0.0), usize::from(q[2] > elbow_straight_angle()));
        let (q1, q3) = (waist[side], elbow[bend]);
        let gaps = (
            q1.map_or(f64::INFINITY, |a| angle_gap(a, q[0])),
            q3.map_or(f64::INFINITY, |a| angle_gap(a, q[2])),
        );
        assert!(
            gaps.0 <= ANGLE_TOLERANCE && gaps.1 <= ANGLE_TOLERANCE,
            "{q:?} (x1 = {x1}) is not waist entry {side} {q1:?} and elbow entry {bend} {q3:?}: gaps {gaps:?}"
        );
        let q2 = shoulder_angle(x1, p.z, q[2]);
        let gap = q2.map_or(f64::INFINITY, |q2| angle_gap(q2, q[1]));
        assert!(
            gap <= ANGLE_TOLERANCE,
            "shoulder_angle({x1}, {}, {}) = {q2:?}, q2 = {}: gap {gap:e}",
            p.z,
            q[2],
            q[1]
        );
    }
}

#[dual_test]
fn unreachable_points_give_none() {
    let d = SHOULDER_OFFSET;
    let l = A3.hypot(D4);
    let max_reach = (A2 * A2 + l * l + d * d + 2.0 * A2 * l).sqrt();
    let mut rng = Rng::new(564);
    let r = pose(&Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2)).1;
    for _ in 0..SAMPLES {
        // Beyond reach: a random direction at 1.001 to 2 times the longest reach.
        let dir = Vec3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
        if dir.norm() < 1e-3 {
            continue;
        }
        let far = dir.normalize() * max_reach * rng.range(1.001, 2.0);
        let found = arm_solutions(&far);
        assert!(
            found.is_empty(),
            "{} arm solutions at {far:?}, |p| = {} > reach {max_reach}",
            found.len(),
            far.norm()
        );
        assert!(elbow_angles(far.norm()) == [None, None], "elbow angles at |p| = {}", far.norm());
        assert!(nearest(&Joints::zeros(), &far, &r).is_none(), "nearest found a solution at {far:?}");
        // Inside the cylinder of radius d2 + d3 about z0, at any height.
        let (angle, radius) = (rng.range(-PI, PI), d * rng.range(0.0, 0.999));
        let inside = Vec3::new(radius * angle.cos(), radius * angle.sin(), rng.range(-0.9, 0.9));
        let found = arm_solutions(&inside);
        assert!(
            found.is_empty(),
            "{} arm solutions at {inside:?}, radius {radius} < d2 + d3 = {d}",
            found.len()
        );
        assert!(
            waist_angles(inside.x, inside.y) == [None, None],
            "waist angles inside the cylinder at {inside:?}"
        );
        assert!(
            nearest_position(&Joints::zeros(), &inside).is_none(),
            "nearest_position inside at {inside:?}"
        );
    }
}

#[dual_test]
fn non_finite_input_gives_none() {
    let q = Joints::zeros();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let p = Vec3::new(bad, 0.2, 0.3);
        assert!(arm_solutions(&p).is_empty(), "arm solutions at {p:?}");
        assert!(nearest(&q, &p, &Mat3::identity()).is_none(), "nearest at {p:?}");
        let (p0, _) = pose(&q);
        let r = Mat3::identity() * bad;
        assert!(nearest(&q, &p0, &r).is_none(), "nearest with R06 = {r}");
        assert!(elbow_angles(bad) == [None, None], "elbow angles at {bad}");
        assert!(waist_angles(bad, 0.1) == [None, None], "waist angles at {bad}");
        // At the q = 0 pose (a wrist lock) a non-finite given q4 leaves that arm branch no wrist solution;
        // nearest from such a q still returns a valid solution of another branch, if any.
        assert!(wrist_solutions(&[0.0; 3], &Mat3::identity(), bad).is_empty(), "wrist solutions, q4 = {bad}");
        let mut q_bad = q;
        q_bad[3] = bad;
        if let Some(s) = nearest(&q_bad, &p0, &Mat3::identity()) {
            let err = pose_error(&s, &p0, &Mat3::identity());
            assert!(err <= POSE_TOLERANCE, "nearest from q4 = {bad} is {s:?}: pose error {err:e}");
        }
    }
}

/// `nearest` skips the wrist solutions of arms too far away; this pins that it still returns exactly,
/// bit for bit, the first nearest of all solutions in branch order, on random goals seen from random
/// configurations (many of them near the other branches, at the wrist lock, or on the head cylinder).
#[dual_test]
fn nearest_is_exactly_the_nearest_of_all_solutions() {
    let mut rng = Rng::new(1616);
    let mut pruned_branches_exist = false;
    for sample in 0..2000 {
        let mut goal = rng.q();
        if sample % 7 == 0 {
            goal[4] = 0.0; // the wrist lock: one wrist branch, q4 kept
        }
        let (p, r) = pose(&goal);
        // From a configuration near the goal, or anywhere.
        let q = if sample % 2 == 0 { goal + rng.joints(0.3) } else { rng.q() };
        let all = solutions(&p, &r, q[3]);
        let mut expected: Option<(f64, Joints)> = None;
        for s in all.iter() {
            let d = (s - q).norm_squared();
            if expected.is_none_or(|(best, _)| d < best) {
                expected = Some((d, *s));
            }
        }
        pruned_branches_exist |= all.len() > 4;
        let found = nearest(&q, &p, &r);
        assert_eq!(found, expected.map(|(_, s)| s), "nearest from {q:?} to the pose of {goal:?}");
    }
    assert!(pruned_branches_exist, "no goal had more than one arm branch: the test checks nothing");
}

/// `SolutionCache` skips its scan while q stays near where it last scanned: along walks of small steps
/// (as ticks move q), straight across the switch between two solutions' regions among them, every pick is
/// exactly `nearest`'s, and the walks do cross switches (else the test would check nothing).
#[dual_test]
fn solution_cache_picks_exactly_nearest_along_walks() {
    let mut rng = Rng::new(2718);
    let mut cache = SolutionCache::default();
    let mut switches = 0;
    for _ in 0..60 {
        let goal = rng.q();
        let (p, r) = pose(&goal);
        let all = solutions(&p, &r, goal[3]);
        // From one solution's neighbourhood straight to another's, in steps from 1e-4 to 1e-2 rad, then a
        // random walk.
        let (from, to) = match all.as_slice() {
            [a, .., b] => (*a + rng.joints(0.05), *b + rng.joints(0.05)),
            _ => (goal + rng.joints(0.3), rng.q()),
        };
        let mut q = from;
        let mut last = None;
        for step in 0..400 {
            q = if step < 200 {
                from + (to - from) * (step as f64 / 199.0)
            } else {
                let scale = 10f64.powf(rng.range(-4.0, -2.0));
                q + rng.joints(scale)
            };
            let found = cache.nearest(&q, &p, &r);
            assert_eq!(found, nearest(&q, &p, &r), "from {q:?} to the pose of {goal:?}");
            switches += usize::from(last.is_some() && found != last);
            last = found;
        }
    }
    assert!(switches > 20, "only {switches} switches of the nearest solution: the walks check little");
}

/// `SolutionCache` keeps a goal's solutions while the goal is unchanged: from each of many configurations
/// (the ticks of a run toward one goal, the q4 among them varying at the wrist lock, where it is not
/// kept) it returns exactly, bit for bit, what `nearest` returns, and a goal changed in its last bit is
/// solved again.
#[dual_test]
fn solution_cache_gives_exactly_nearest() {
    let mut rng = Rng::new(1617);
    let mut cache = SolutionCache::default();
    for sample in 0..300 {
        let mut goal = rng.q();
        if sample % 5 == 0 {
            goal[4] = 0.0; // the wrist lock: the solutions depend on q4
        }
        let (p, r) = pose(&goal);
        // The same goal but for one bit, then the goal itself: each must be solved afresh.
        let mut p_next = p;
        p_next.x = f64::from_bits(p.x.to_bits() ^ 1);
        for p in [p, p_next, p] {
            for tick in 0..8 {
                let q = if tick % 2 == 0 { goal + rng.joints(0.3) } else { rng.q() };
                assert_eq!(
                    cache.nearest(&q, &p, &r),
                    nearest(&q, &p, &r),
                    "from {q:?} to the pose of {goal:?} at {p:?}"
                );
            }
        }
    }
    // An unreachable goal gives none, kept or not.
    let far = Vec3::new(5.0, 0.0, 0.0);
    for _ in 0..2 {
        assert!(cache.nearest(&rng.q(), &far, &Mat3::identity()).is_none());
    }
}
