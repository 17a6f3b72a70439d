//! Pins that goals whose own pose lies inside a lock's band are reached: for seeded random goal
//! configurations inside each lock's bound, from starts up to 0.4 rad away per joint, `goto` with handling
//! on arrives within 8 s (5 mm, 2°) in at least 98 % of the trials, never diverges and never passes the
//! torque limits with the limit switch off; and a goal inside a band is held without a limit cycle.

mod common;

use common::{Rng, dual_test};
use puma_core::control::Pose;
use puma_core::control::modes::Mode;
use puma_core::control::orientation::orientation_error;
use puma_core::model::puma560::{Q_MAX, Q_MIN, elbow_straight_angle};
use puma_core::presets::head_lock_q2;
use puma_core::{Joints, Kinematics, Lab, Settings, SingularityFunctions};

/// Trials per lock: the 300 natively; fewer in wasm under Node, where ticks cost more.
#[cfg(not(target_arch = "wasm32"))]
const TRIALS: usize = 300;
#[cfg(target_arch = "wasm32")]
const TRIALS: usize = 40;

#[derive(Clone, Copy, Debug)]
enum Lock {
    Head,
    Elbow,
    Wrist,
}

/// A random configuration within the limits (0.15 rad margin) whose `lock` function lies inside its bound.
fn in_band(lock: Lock, rng: &mut Rng) -> Joints {
    let bound = Settings::default().singularity_bound;
    loop {
        let mut q = Joints::from_fn(|i, _| rng.range(Q_MIN[i] + 0.15, Q_MAX[i] - 0.15));
        match lock {
            Lock::Elbow => q[2] = elbow_straight_angle() + rng.range(-0.2, 0.2),
            Lock::Head => q[1] = head_lock_q2(q[2]) + rng.range(-0.15, 0.15),
            Lock::Wrist => q[4] = rng.range(-0.14, 0.14),
        }
        let f = SingularityFunctions::new(&q);
        let (value, bound) = match lock {
            Lock::Head => (f.head, bound.head),
            Lock::Elbow => (f.elbow, bound.elbow),
            Lock::Wrist => (f.wrist, bound.wrist),
        };
        let within = (0..6).all(|i| (Q_MIN[i] + 0.1..=Q_MAX[i] - 0.1).contains(&q[i]));
        if value.abs() < bound && within {
            return q;
        }
    }
}

fn errors(lab: &Lab) -> (f64, f64) {
    let s = lab.state();
    (
        (s.goal.position - s.pose.position).norm(),
        orientation_error(&s.goal.orientation, &s.pose.orientation).norm(),
    )
}

fn arrived(lab: &Lab) -> bool {
    let (ep, er) = errors(lab);
    ep < 0.005 && er < 2f64.to_radians()
}

/// A lab in `goto` from `start` toward the pose of `target`.
fn goto(start: Joints, target: &Joints) -> Lab {
    let mut lab = Lab::new(Settings::default()).unwrap();
    lab.reset(Some(start)).unwrap();
    lab.set_mode(Mode::Goto);
    lab.set_goal_pose(Pose::of(&Kinematics::new(target))).unwrap();
    lab
}

fn stress(lock: Lock, seed: u64) {
    let mut rng = Rng::new(seed);
    let (mut misses, mut over_limit, mut kicks) = (Vec::new(), Vec::new(), 0);
    for trial in 0..TRIALS {
        let target = in_band(lock, &mut rng);
        // A start from which the goto's first tick (its step in desired velocity from rest, which asks
        // for kv · vMax at the wrist wherever the arm is) stays within the limits: the test is about the
        // band, not about that kick, which at a few poses near the head cylinder exceeds joint 1's limit
        // with handling on or off alike.
        let (start, mut lab) = loop {
            let start = Joints::from_fn(|i, _| {
                (target[i] + rng.range(-0.4, 0.4)).clamp(Q_MIN[i] + 0.1, Q_MAX[i] - 0.1)
            });
            let mut lab = goto(start, &target);
            lab.step(1).unwrap();
            if lab.state().torque_ratio_peak <= 1.0 {
                break (start, lab);
            }
            kicks += 1;
        };
        let mut arrival = None;
        for tick in 0..8000 {
            if lab.step(1).unwrap() == 0 {
                break;
            }
            if arrived(&lab) {
                arrival.get_or_insert(tick);
            } else {
                arrival = None;
            }
        }
        let s = lab.state();
        assert!(!s.diverged, "{lock:?} #{trial} diverged from {start:?} toward {target:?}: {}", s.message);
        if s.torque_ratio_peak > 1.0 {
            over_limit.push(format!("#{trial} {:.2} from {start:?} toward {target:?}", s.torque_ratio_peak));
        }
        if arrival.is_none() {
            let (ep, er) = errors(&lab);
            misses.push(format!("#{trial} {:.1} mm {:.1}° (target {target:?})", ep * 1e3, er.to_degrees()));
        }
    }
    let reached = TRIALS - misses.len();
    println!(
        "{lock:?}: {reached} of {TRIALS} reached within 8 s, {} over the torque limits ({kicks} starts redrawn)",
        over_limit.len()
    );
    assert!(over_limit.is_empty(), "{lock:?}: peak torque ratio over 1 in {}", over_limit.join("; "));
    assert!(
        reached * 100 >= 98 * TRIALS,
        "{lock:?}: {reached} of {TRIALS} in-band goals reached within 8 s; misses: {}",
        misses.join("; ")
    );
}

#[dual_test]
fn head_band_goals_are_reached() {
    stress(Lock::Head, 101);
}

#[dual_test]
fn elbow_band_goals_are_reached() {
    stress(Lock::Elbow, 102);
}

#[dual_test]
fn wrist_band_goals_are_reached() {
    stress(Lock::Wrist, 103);
}

#[dual_test]
fn a_goal_inside_a_band_is_held_without_a_limit_cycle() {
    // After arrival the error must only shrink (to within numerical noise) over 30 s: the escape's target
    // is the goal's own configuration, so it does not move with the arm.
    let mut rng = Rng::new(104);
    for lock in [Lock::Head, Lock::Elbow, Lock::Wrist] {
        let target = in_band(lock, &mut rng);
        let start =
            Joints::from_fn(|i, _| (target[i] + rng.range(-0.3, 0.3)).clamp(Q_MIN[i] + 0.1, Q_MAX[i] - 0.1));
        let mut lab = goto(start, &target);
        let mut largest_after_arrival: Option<f64> = None;
        let mut previous = f64::INFINITY;
        for second in 0..30 {
            lab.step(1000).unwrap();
            let (ep, er) = errors(&lab);
            let e = ep + er * 0.1; // 0.1 m per rad: one number for both
            if arrived(&lab) {
                assert!(
                    e <= previous + 1e-4,
                    "{lock:?}: error grew from {previous:.5} to {e:.5} at {second} s after arriving"
                );
                largest_after_arrival = Some(largest_after_arrival.map_or(e, |m: f64| m.max(e)));
                previous = e;
            }
        }
        assert!(largest_after_arrival.is_some(), "{lock:?}: never arrived at {target:?} from {start:?}");
    }
}
