//! Pins the live plots' data: the smallest singular value of J against an independent computation and at
//! the singular poses, the rolling window, and the lock spans that shade the plot.

mod common;

use common::{Rng, dual_test};
use puma_core::Kinematics;
use puma_core::control::modes::Mode;
use puma_core::model::puma560::ready_pose;
use puma_core::plots::{History, PlotSample, WINDOW, sigma_min};
use puma_core::{Joints, Lab, Settings};

fn sample(time: f64, locks: [bool; 3]) -> PlotSample {
    PlotSample {
        time,
        torque_ratio: [0.0; 6],
        position_error: 0.0,
        orientation_error: 0.0,
        sigma_min: 1.0,
        locks,
    }
}

#[dual_test]
fn sigma_min_is_the_root_of_the_smallest_eigenvalue_of_j_transpose_j_and_zero_at_singularities() {
    let mut rng = Rng::new(31);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let kin = Kinematics::new(&rng.q());
        let j = kin.jacobian();
        let eig = (j.transpose() * j).symmetric_eigenvalues().min().max(0.0).sqrt();
        worst = worst.max((sigma_min(&kin) - eig).abs());
    }
    assert!(worst < 1e-6, "σ_min vs √λ_min(JᵀJ): {worst:e}");
    // The ready pose is a wrist singularity (s5 = 0) and an elbow-straight one is singular too.
    assert!(sigma_min(&Kinematics::new(&ready_pose())) < 1e-12);
    let bent = Joints::from_column_slice(&[0.3, -0.6, 1.2, 0.4, 0.9, 0.2]);
    assert!(sigma_min(&Kinematics::new(&bent)) > 0.05, "a bent arm is far from singular");
}

#[dual_test]
fn the_history_keeps_the_last_window_and_restarts_when_cleared() {
    let mut h = History::default();
    // 15 s at 100 samples a second (frames): the window, not the capacity, decides.
    for k in 0..=1500 {
        h.push(sample(f64::from(k) * 0.01, [false; 3]));
    }
    let first = h.samples().next().unwrap().time;
    assert!((first - (15.0 - WINDOW)).abs() < 1e-9, "oldest sample at {first} s");
    assert_eq!(h.len(), 1001);
    // At 1 kHz the capacity caps it.
    let mut fast = History::default();
    for k in 0..=15_000 {
        fast.push(sample(f64::from(k) * 0.001, [false; 3]));
    }
    assert_eq!(fast.len(), puma_core::plots::CAPACITY);
    // Paused: the same time replaces the last sample rather than piling up.
    let n = h.len();
    h.push(sample(15.0, [true, false, false]));
    assert_eq!(h.len(), n);
    assert_eq!(h.last().unwrap().locks, [true, false, false]);
    // Reset: the session clears the history (tests/session.rs), and it restarts.
    h.clear();
    assert!(h.is_empty());
    h.push(sample(0.0, [false; 3]));
    assert_eq!(h.len(), 1);
}

#[dual_test]
fn lock_spans_cover_exactly_the_samples_with_the_lock_on() {
    let mut h = History::default();
    let wrist = [false, true, true, false, false, true, true, true];
    for (k, on) in wrist.iter().enumerate() {
        h.push(sample(k as f64, [false, false, *on]));
    }
    assert_eq!(h.lock_spans(2).collect::<Vec<_>>(), vec![(1.0, 3.0), (5.0, 7.0)]);
    assert_eq!(h.lock_spans(0).count(), 0);
}

#[dual_test]
fn a_sample_of_the_lab_measures_the_distance_to_the_goal_of_the_current_mode() {
    let mut lab = Lab::new(Settings::default()).unwrap();
    lab.set_mode(Mode::Goto);
    let here = lab.state().pose.position;
    lab.set_goal(here + puma_core::Vec3::new(0.0, 0.1, 0.0), None).unwrap();
    let s = PlotSample::of(&lab, &Joints::zeros());
    assert!((s.position_error - 0.1).abs() < 1e-12, "goto: {}", s.position_error);
    assert_eq!(s.locks, [true, true, true], "the ready pose is in all three locks");
    assert!(s.sigma_min < 1e-12);
    // In a joint-space mode the goal is the joint goal's pose.
    lab.set_mode(Mode::JGoto);
    let mut q = *lab.joint_goal();
    q[3] += 0.5;
    lab.set_joint_goal(q).unwrap();
    let s = PlotSample::of(&lab, &Joints::from_element(0.5 * 97.6));
    assert!(s.position_error < 1e-12, "q4 does not move the wrist centre: {}", s.position_error);
    // Turning q4 by 0.5 rad at s5 = 0 turns the wrist frame by 0.5 rad.
    assert!((s.orientation_error - 0.5).abs() < 1e-9, "orientation error {}", s.orientation_error);
    assert!((s.torque_ratio[0] - 0.5).abs() < 1e-12, "τ1 ratio {}", s.torque_ratio[0]);
}
