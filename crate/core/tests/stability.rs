//! Pins the lab's stability: Jury's bound on the semi-implicit Euler PD loop (`control/stability.rs`), every
//! mode with the default gains staying stable with the rotor inertia on and off (also when it is switched
//! off mid-motion), the push spring likewise, absurd commanded torques stopping the lab, and no setting at
//! the ends of its range (min, tiny, max) in any mode producing NaN.

mod common;

use common::dual_test;

use puma_core::control::modes::Mode;
use puma_core::control::stability::{MARGIN, gain_scale};
use puma_core::settings::{Access, FIELDS};
use puma_core::{Joints, Kinematics, Lab, LabState, Settings};

fn start() -> Joints {
    Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2)
}

fn target() -> Joints {
    Joints::new(0.65, -0.45, 0.85, 0.15, -1.05, 0.55)
}

/// The largest |x| of a 1-DOF PD loop I ẍ = −kp x − kv ẋ under semi-implicit Euler over `ticks`, from x = 1.
fn one_dof_peak(a: f64, b: f64, ticks: u32) -> f64 {
    // With I = 1 and dt = 1: kv = a, kp = b.
    let (mut x, mut v, mut peak) = (1.0_f64, 0.0_f64, 0.0_f64);
    for _ in 0..ticks {
        v += -b * x - a * v;
        x += v;
        peak = peak.max(x.abs());
    }
    peak
}

#[dual_test]
fn jury_bound_is_where_the_discrete_loop_turns_unstable() {
    // Inside 0 < a < 2, b > 0, 2a + b < 4 the loop decays; just outside it grows.
    for (a, b) in [(1.9, 0.15), (0.5, 2.9), (1.0, 1.0), (0.02, 0.001)] {
        assert!(2.0 * a + b < 4.0);
        let peak = one_dof_peak(a, b, 20_000);
        assert!(peak < 50.0, "a = {a}, b = {b}: peak {peak:e} inside the bound");
    }
    for (a, b) in [(1.9, 0.25), (0.5, 3.1), (2.05, 0.01)] {
        let peak = one_dof_peak(a, b, 2000);
        assert!(peak > 1e6, "a = {a}, b = {b}: peak {peak:e}, expected growth outside the bound");
    }
    // The scale brings any loop to 2a + b = MARGIN, half the bound, and leaves a stable one alone.
    let (kp, kv, inertia, dt) = (400.0, 40.0, 4e-5, 1e-3);
    let s = gain_scale(kp, kv, inertia, dt);
    let load = (2.0 * s * kv * dt + s * kp * dt * dt) / inertia;
    assert!((load - MARGIN).abs() < 1e-9, "scaled load {load}");
    assert!(one_dof_peak(s * kv * dt / inertia, s * kp * dt * dt / inertia, 20_000) <= 1.0);
    assert_eq!(gain_scale(kp, kv, 0.2, dt), 1.0, "a stable loop is not scaled");
}

/// Every finite number of a state.
fn all_finite(s: &LabState) -> bool {
    let p = &s.pose;
    s.q.iter()
        .chain(s.dq.iter())
        .chain(s.tau.iter())
        .chain(s.tau_commanded.iter())
        .chain(p.position.iter())
        .chain(p.orientation.coords.iter())
        .all(|x| x.is_finite())
        && s.time.is_finite()
        && s.torque_ratio_peak.is_finite()
}

/// A lab in motion: 0.3 s of a joint goto toward `target()` from `start()`, then `mode` with both goals
/// at `target()`'s pose.
fn moving_lab(settings: Settings, mode: Mode) -> Lab {
    let mut lab = Lab::new(settings).unwrap();
    lab.reset(Some(start())).unwrap();
    lab.set_joint_goal(target()).unwrap();
    let goal = puma_core::control::Pose::of(&Kinematics::new(&target()));
    lab.set_goal_pose(goal).unwrap();
    lab.set_mode(Mode::JGoto);
    lab.step((0.3 * settings.servo_rate) as u32).unwrap();
    lab.set_mode(mode);
    lab
}

#[dual_test]
fn every_mode_with_the_defaults_is_stable_with_the_rotor_inertia_on_and_off() {
    for rotor_inertia in [true, false] {
        for mode in Mode::ALL {
            let mut lab = moving_lab(Settings { rotor_inertia, ..Settings::default() }, mode);
            let ran = lab.step(3000).unwrap();
            let s = lab.state();
            let what = format!("{} with rotorInertia {rotor_inertia}", mode.name());
            assert!(!s.diverged && ran == 3000, "{what} diverged after {ran} ticks: {}", s.message);
            assert!(all_finite(&s), "{what}: a number is not finite");
            let rate = s.dq.abs().max();
            eprintln!("{what}: {rate:.2e} rad/s after 3 s");
            // The decoupled modes and the joint holds come to rest within 3 s; the undecoupled
            // operational ones are weak on the heavy arm (kp in N/m) and may still swing, slowly.
            let limit = if matches!(mode, Mode::Float | Mode::NHold | Mode::NGoto) { 1.0 } else { 0.05 };
            assert!(rate < limit, "{what}: still moving at {rate:.3} rad/s after 3 s (limit {limit})");
        }
    }
}

#[dual_test]
fn switching_the_rotor_inertia_off_in_motion_keeps_every_mode_stable() {
    for mode in Mode::ALL {
        let mut lab = moving_lab(Settings::default(), mode);
        lab.step(200).unwrap();
        lab.set_settings(Settings { rotor_inertia: false, ..Settings::default() }).unwrap();
        let ran = lab.step(2000).unwrap();
        let s = lab.state();
        assert!(
            !s.diverged && ran == 2000,
            "{} diverged {ran} ticks after the switch: {}",
            mode.name(),
            s.message
        );
    }
}

#[dual_test]
fn the_undecoupled_modes_stay_stable_at_the_largest_gains_and_slowest_servo() {
    // kv = 200 at 250 Hz: kv·dt = 0.8, so a = 0.8 / I is far past 2 on the wrist joints even with rotors.
    let settings = Settings {
        servo_rate: 250.0,
        kp_joint: Joints::repeat(10_000.0),
        kv_joint: Joints::repeat(200.0),
        kp_op: Joints::repeat(10_000.0),
        kv_op: Joints::repeat(200.0),
        ..Settings::default()
    };
    for rotor_inertia in [true, false] {
        for mode in [Mode::NjHold, Mode::NjGoto, Mode::NHold, Mode::NGoto] {
            let mut lab = moving_lab(Settings { rotor_inertia, ..settings }, mode);
            let ran = lab.step(1000).unwrap();
            let s = lab.state();
            assert!(
                !s.diverged,
                "{} rotor {rotor_inertia}: diverged after {ran} ticks: {}",
                mode.name(),
                s.message
            );
        }
    }
}

#[dual_test]
fn an_absurd_commanded_torque_stops_the_lab_with_a_message() {
    use puma_core::sim::{ABSURD_TORQUE_RATIO, check_command};
    let limits = Joints::from(puma_core::model::puma560::TORQUE_LIMITS);
    assert!(check_command(&(limits * 2875.0), &limits, 1.0).is_ok(), "the plain law's table peak is allowed");
    let mut tau = limits * 0.5;
    tau[3] = 1.2e10;
    let err = check_command(&tau, &limits, 1.25).unwrap_err().message;
    assert!(err.contains("joint 4") && err.contains("1.2000e10") && err.contains("t = 1.250"), "{err}");
    tau[3] = f64::NAN;
    assert!(check_command(&tau, &limits, 1.0).is_err(), "NaN is refused");
    // Set limits below the motors' do not lower the ceiling.
    let tiny = Joints::repeat(0.01);
    assert!(check_command(&(limits * (ABSURD_TORQUE_RATIO * 0.99)), &tiny, 0.0).is_ok());
}

/// Values at each end of `range`: min, the smallest positive number above it where min is 0, and max.
fn ends((min, max): (f64, f64)) -> Vec<f64> {
    if min == 0.0 { vec![0.0, 1e-300, f64::MIN_POSITIVE * 1e-10, max] } else { vec![min, max] }
}

#[dual_test]
fn every_setting_at_the_ends_of_its_range_in_every_mode_never_makes_nan() {
    let mut runs = 0;
    for field in &FIELDS {
        let (Access::Number(..) | Access::Six(..)) = field.access else { continue };
        for x in ends(field.range) {
            for mode in Mode::ALL {
                for rotor_inertia in [true, false] {
                    let mut settings = Settings { rotor_inertia, ..Settings::default() };
                    assert!(field.set_number(&mut settings, None, x));
                    settings.validate().unwrap_or_else(|e| panic!("{} = {x:e}: {e}", field.name));
                    let mut lab = moving_lab(settings, mode);
                    lab.step(150).unwrap();
                    let s = lab.state();
                    let what = format!("{} = {x:e} in {} (rotor {rotor_inertia})", field.name, mode.name());
                    assert!(all_finite(&s), "{what}: a number is not finite ({})", s.message);
                    assert!(!s.diverged || !s.message.is_empty(), "{what}: diverged without a message");
                    runs += 1;
                }
            }
        }
    }
    assert!(runs > 500, "only {runs} runs");
}

#[dual_test]
fn a_tiny_kv_whose_desired_twist_overflows_the_norm_still_points_at_the_goal() {
    // kp/kv = 1e304: each entry of the desired twist is finite, its norm is not.
    for mode in [Mode::Goto, Mode::NGoto, Mode::Track] {
        let settings = Settings {
            kp_op: Joints::repeat(10_000.0),
            kv_op: Joints::repeat(1e-300),
            ..Settings::default()
        };
        let mut lab = moving_lab(settings, mode);
        lab.step(20).unwrap();
        let s = lab.state();
        assert!(!s.diverged && all_finite(&s), "{}: {}", mode.name(), s.message);
    }
}

#[dual_test]
fn pushing_any_link_at_the_largest_stiffness_with_the_rotor_inertia_off_stays_stable() {
    use puma_core::push::Push;
    use puma_core::{Kinematics, Vec3};
    for rotor_inertia in [true, false] {
        for link in 1..=6 {
            let settings = Settings { rotor_inertia, push_stiffness: 5000.0, ..Settings::default() };
            let mut lab = Lab::new(settings).unwrap();
            lab.set_mode(Mode::Float);
            let push = Push { link, point: Vec3::new(0.0, 0.0, 0.05), target: Vec3::zeros() };
            let start = push.point_in_base(&Kinematics::new(&lab.sim_state().q));
            lab.set_push(Some(Push { target: start + Vec3::new(0.1, 0.1, 0.0), ..push }));
            let ran = lab.step(2000).unwrap();
            let s = lab.state();
            assert!(
                !s.diverged,
                "link {link}, rotor {rotor_inertia}: diverged after {ran} ticks: {}",
                s.message
            );
        }
    }
}
