//! A seeded property test over `Lab`'s API: random sequences of settings (each field in range, at its ends,
//! or out of it, NaN and ±∞ included), modes, goals (joint and operational, some invalid), resets,
//! presets, pushes and steps. Pins: the state never holds a non-finite number, a rejected call changes
//! nothing (state and settings), a lab that diverged says why, and the calls are both accepted and
//! rejected often enough to mean something.

mod common;

use common::{Rng, dual_test};

use puma_core::control::modes::Mode;
use puma_core::push::Push;
use puma_core::settings::{Access, FIELDS};
use puma_core::{Joints, Lab, LabState, Settings, Vec3};

/// A number for a setting of range `(min, max)`: inside, at an end, tiny, just outside, or not finite.
fn value(rng: &mut Rng, (min, max): (f64, f64)) -> f64 {
    match rng.next_u64() % 10 {
        0 => min,
        1 => max,
        2 => min.max(1e-300),
        3 => max * (1.0 + 1e-9) + 1e-9,
        4 => min - 1.0,
        5 => [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, -0.0][(rng.next_u64() % 5) as usize],
        _ => rng.range(min, max),
    }
}

/// Settings with one to three fields changed from `base` (flags flipped, numbers from `value`).
fn settings(rng: &mut Rng, base: &Settings) -> Settings {
    let mut s = *base;
    for _ in 0..1 + rng.next_u64() % 3 {
        let field = &FIELDS[(rng.next_u64() % FIELDS.len() as u64) as usize];
        match field.access {
            Access::Flag(get, set) => *set(&mut s) = !get(&s),
            Access::Number(..) | Access::Six(..) => {
                let index = (rng.next_u64() % 7) as usize;
                let x = value(rng, field.range);
                field.set_number(&mut s, (index < 6).then_some(index), x);
            }
        }
    }
    s
}

fn finite(s: &LabState) -> bool {
    s.q.iter()
        .chain(s.dq.iter())
        .chain(s.tau.iter())
        .chain(s.tau_commanded.iter())
        .chain(s.pose.position.iter())
        .chain(s.pose.orientation.coords.iter())
        .chain(s.goal.position.iter())
        .chain(s.joint_goal.iter())
        .all(|x| x.is_finite())
        && s.time.is_finite()
        && s.torque_ratio_peak.is_finite()
}

/// Joint values within ±`scale`, sometimes with one entry NaN or infinite.
fn joints(rng: &mut Rng, scale: f64) -> Joints {
    let mut q = rng.joints(scale);
    if rng.unit() < 0.1 {
        q[(rng.next_u64() % 6) as usize] = [f64::NAN, f64::INFINITY, 1e300][(rng.next_u64() % 3) as usize];
    }
    q
}

#[dual_test]
fn random_call_sequences_keep_the_lab_finite_and_rejections_change_nothing() {
    let presets: Vec<_> = puma_core::presets::presets().iter().map(|p| p.name).collect();
    let (mut accepted, mut rejected, mut diverged) = (0u32, 0u32, 0u32);
    for seed in 0..12 {
        let mut rng = Rng::new(0x5eed_0000 + seed);
        let mut lab = Lab::new(Settings::default()).unwrap();
        for call in 0..400 {
            let before = (lab.state(), *lab.settings());
            let result = match rng.next_u64() % 9 {
                0 | 1 => {
                    let next = settings(&mut rng, lab.settings());
                    lab.set_settings(next).map(|_| ())
                }
                2 => {
                    lab.set_mode(Mode::ALL[(rng.next_u64() % Mode::ALL.len() as u64) as usize]);
                    Ok(())
                }
                3 => lab.set_joint_goal(joints(&mut rng, 4.0)),
                4 => {
                    let p = Vec3::new(rng.range(-1.5, 1.5), rng.range(-1.5, 1.5), rng.range(-1.0, 1.5));
                    let o = [
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                        rng.range(-1.0, 1.0),
                    ];
                    let o = if rng.unit() < 0.1 { [0.0; 4] } else { o };
                    lab.set_goal(p, (rng.unit() < 0.7).then_some(o))
                }
                5 => {
                    let q = if rng.unit() < 0.3 { None } else { Some(joints(&mut rng, 3.0)) };
                    lab.reset(q)
                }
                6 => lab.load_preset(if rng.unit() < 0.9 {
                    presets[(rng.next_u64() % presets.len() as u64) as usize]
                } else {
                    "nope"
                }),
                7 => {
                    let link = (rng.next_u64() % 8) as f64;
                    let push = Push::new(link, Vec3::new(0.0, 0.0, 0.05), Vec3::new(0.4, 0.1, 0.5));
                    push.map(|p| lab.set_push((rng.unit() < 0.7).then_some(p)))
                }
                _ => lab.step((rng.next_u64() % 300) as u32).map(|_| ()),
            };
            let s = lab.state();
            let what = format!("seed {seed}, call {call}");
            match result {
                Ok(()) => accepted += 1,
                Err(e) => {
                    rejected += 1;
                    assert_eq!((s.clone(), *lab.settings()), before, "{what}: '{e}' changed the lab");
                    assert!(e.to_string().len() < 300, "{what}: a long message: {e}");
                }
            }
            assert!(finite(&s), "{what}: a number of the state is not finite: {s:?}");
            if s.diverged {
                assert!(!s.message.is_empty(), "{what}: diverged without a message");
                diverged += 1;
                // A law that turns NaN is a bug, not a divergence (a kv of 1e-300 once made one).
                assert!(!s.message.contains("NaN"), "{what}: a NaN command: {}", s.message);
                lab.reset(None).unwrap();
            }
        }
    }
    assert!(accepted > 2000 && rejected > 300, "accepted {accepted}, rejected {rejected}");
    eprintln!("lab fuzz: {accepted} accepted, {rejected} rejected, {diverged} divergences (each reset)");
}
