//! Pins shareable links: what a lab encodes restores the same settings, mode, goal and preset in a fresh
//! lab; a malformed link restores what it can and names each entry it dropped.

mod common;

use common::dual_test;
use puma_core::control::modes::Mode;
use puma_core::share::{apply, decode, encode, encode_with_comparison};
use puma_core::{Joints, Lab, Settings, Vec3};

fn lab() -> Lab {
    Lab::new(Settings::default()).unwrap()
}

fn restored(hash: &str) -> (Lab, Vec<String>) {
    let (shared, problems) = decode(hash);
    let mut lab = lab();
    apply(&mut lab, &shared);
    (lab, problems)
}

#[dual_test]
fn a_fresh_lab_encodes_only_its_mode() {
    assert_eq!(encode(&lab()), "mode=jhold");
}

#[dual_test]
fn settings_mode_and_goal_round_trip() {
    let mut a = lab();
    let mut s = *a.settings();
    s.kp_op.fill(300.0);
    s.kv_joint = Joints::from_column_slice(&[10.0, 20.0, 30.0, 40.0, 50.0, 60.5]);
    s.torque_limit = true;
    s.singularity_blend = false;
    s.singularity_bound.elbow = 0.1;
    s.v_max = 0.123_456_7;
    a.set_settings(s).unwrap();
    a.set_mode(Mode::Track);
    let turn = nalgebra::UnitQuaternion::from_euler_angles(0.3, -0.2, 0.1);
    let goal = Vec3::new(0.35, -0.2, 0.55);
    let q = turn.quaternion();
    a.set_goal(goal, Some([q.w, q.i, q.j, q.k])).unwrap();
    let hash = encode(&a);
    assert!(hash.contains("kpOp=300&"), "{hash}");
    assert!(hash.contains("kvJoint=10,20,30,40,50,60.5"), "{hash}");
    assert!(!hash.contains("servoRate"), "defaults are left out: {hash}");
    let (b, problems) = restored(&format!("#{hash}"));
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(b.mode(), Mode::Track);
    let (sa, sb) = (a.settings(), b.settings());
    assert_eq!(sa.kp_op, sb.kp_op);
    assert_eq!(sa.kv_joint, sb.kv_joint);
    assert_eq!((sb.torque_limit, sb.singularity_blend, sb.singularity_bound.elbow), (true, false, 0.1));
    assert!((sa.v_max - sb.v_max).abs() < 1e-6);
    assert!((b.goal().position - goal).norm() < 1e-6);
    assert!(b.goal().orientation.angle_to(&turn) < 1e-5);
    // Encoding the restored lab gives the same link.
    assert_eq!(encode(&b), hash);
}

#[dual_test]
fn a_preset_round_trips_exactly_and_a_joint_goal_too() {
    let mut a = lab();
    a.load_preset("ready-all-three").unwrap();
    let hash = encode(&a);
    assert_eq!(hash, "mode=goto&preset=ready-all-three", "the preset's own goal is not repeated");
    let (b, problems) = restored(&hash);
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(b.preset(), Some("ready-all-three"));
    assert_eq!(b.goal(), a.goal());
    assert_eq!(b.sim_state().q, a.sim_state().q);
    // A reset forgets the preset.
    let mut c = b.clone();
    c.reset(None).unwrap();
    assert_eq!(c.preset(), None);

    let mut j = lab();
    j.set_mode(Mode::JGoto);
    let goal = Joints::from_column_slice(&[0.5, -1.0, 1.2, 0.3, -0.4, 0.25]);
    j.set_joint_goal(goal).unwrap();
    let (k, problems) = restored(&encode(&j));
    assert!(problems.is_empty(), "{problems:?}");
    assert_eq!(k.mode(), Mode::JGoto);
    assert!((k.joint_goal() - goal).norm() < 1e-6);
}

#[dual_test]
fn a_malformed_link_keeps_the_defaults_and_names_every_dropped_entry() {
    let hash = "#kpOp=abc&mode=fly&preset=nope&servoRate=1e9&zzz=1&goal=1,2&kvJoint=1,2,3&torqueLimit=yes\
                &jointGoal=0,0,0,0,0,NaN&%zz&vMax=0.3";
    let (lab, problems) = restored(hash);
    let expected = [
        "kpOp=abc",
        "mode=fly",
        "preset=nope",
        "servoRate=1e9",
        "zzz=1",
        "goal=1,2",
        "kvJoint=1,2,3",
        "torqueLimit=yes",
        "jointGoal=",
        "%zz=",
    ];
    for key in expected {
        assert!(problems.iter().any(|p| p.starts_with(key)), "no problem reported for {key}: {problems:?}");
    }
    assert_eq!(problems.len(), expected.len(), "{problems:?}");
    // What was valid is kept; the rest is the default.
    let want = Settings { v_max: 0.3, ..Settings::default() };
    assert_eq!(*lab.settings(), want);
    assert_eq!(lab.mode(), puma_core::lab::DEFAULT_MODE);
    assert!(problems.iter().any(|p| p.contains("10000")), "the servo rate's range is named: {problems:?}");
}

#[dual_test]
fn the_notice_text_is_short_and_printable() {
    let long = "x".repeat(500);
    let (_, problems) = decode(&format!("#{long}=%0A%3Cscript%3E"));
    assert_eq!(problems.len(), 1);
    let p = &problems[0];
    assert!(p.len() < 150, "{p}");
    assert!(!p.contains('\n'), "control characters are replaced: {p:?}");
}

#[dual_test]
fn the_comparison_arm_round_trips() {
    let a = lab();
    let with = encode_with_comparison(&a, true);
    assert_eq!(with, "mode=jhold&ab=1");
    assert_eq!(encode_with_comparison(&a, false), encode(&a));
    let (shared, problems) = decode(&with);
    assert!(shared.compare && problems.is_empty(), "{problems:?}");
    assert!(!decode(&encode(&a)).0.compare);
    let (shared, problems) = decode("ab=maybe");
    assert!(!shared.compare);
    assert_eq!(problems.len(), 1, "{problems:?}");
}

#[dual_test]
fn a_moment_link_restores_the_state_on_screen_exactly() {
    use puma_core::control::modes::Mode;
    use puma_core::share::{decode, encode_moment};
    for (preset, mode, ticks) in [
        ("head-lock", None, 700),
        ("wrist-lock", Some(Mode::Track), 333),
        ("ready-all-three", Some(Mode::Hold), 901),
    ] {
        let mut sender = Lab::new(Settings::default()).unwrap();
        let mut settings = *sender.settings();
        settings.singularity_blend = false;
        sender.set_settings(settings).unwrap();
        sender.load_preset(preset).unwrap();
        sender.step(ticks / 2).unwrap();
        if let Some(mode) = mode {
            sender.set_mode(mode);
        }
        sender.set_goal(puma_core::Vec3::new(0.35, 0.2, 0.45), None).unwrap();
        sender.step(ticks / 2).unwrap();
        let link = encode_moment(&sender, true);
        let (shared, problems) = decode(&link);
        assert!(problems.is_empty(), "{link}: {problems:?}");
        assert!(shared.compare);
        let mut receiver = Lab::new(Settings::default()).unwrap();
        puma_core::share::apply(&mut receiver, &shared);
        let (a, b) = (sender.state(), receiver.state());
        assert_eq!(a.q, b.q, "{preset}: q exactly ({link})");
        assert_eq!(a.dq, b.dq, "{preset}: q̇ exactly");
        assert_eq!(a.time, b.time, "{preset}: t");
        assert_eq!(a.mode, b.mode);
        let goal_gap = (sender.goal().position - receiver.goal().position).norm()
            + sender.goal().orientation.angle_to(&receiver.goal().orientation);
        assert!(goal_gap < 1e-12, "{preset}: the goal, to {goal_gap:e} (the quaternion is normalised again)");
        assert_eq!(receiver.preset(), Some(preset), "the preset is kept");
        assert_eq!(receiver.settings(), sender.settings());
        // Not the scenario's start: the run goes on from here, as the sender's does (in goto; a hold
        // captures, and track plans from, the moment's pose, as on a switch).
        if mode.is_some() {
            continue;
        }
        sender.step(50).unwrap();
        receiver.step(50).unwrap();
        let gap = (sender.state().q - receiver.state().q).norm();
        assert!(gap < 1e-6, "{preset}: 50 ticks on, the two runs agree to {gap:e} rad");
    }
}

#[dual_test]
fn a_moment_needs_q_dq_and_t_within_their_ranges() {
    let (shared, problems) = puma_core::share::decode("preset=head-lock&q=0,0,0,0,0,0&t=1");
    assert!(shared.moment.is_none());
    assert!(problems.iter().any(|p| p.contains("needs all three")), "{problems:?}");
    let (shared, problems) = puma_core::share::decode("q=0,0,0,0,0,0&dq=0,0,0,0,0,500&t=1");
    assert!(shared.moment.is_none());
    assert!(problems.iter().any(|p| p.starts_with("dq=") && p.contains("out of range")), "{problems:?}");
}
