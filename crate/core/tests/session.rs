//! Pins the page's session: the clock (speed, pause, single steps, the 0.1 s catch-up cap, the real-time
//! factor), the reset counter (every kind of reset, including one at the same time value, which guessing
//! from time going back misses), the trail and the history cleared on a reset, and the A/B comparison
//! following A; and the draw pacer's average rate at any animation-frame rate.

mod common;

use common::{Rng, dual_test};
use puma_core::control::modes::Mode;
use puma_core::session::{Command, DrawPacer, MAX_FRAME_TIME, TRAIL_LENGTH, UNCAPPED_DRAW_RATE};
use puma_core::{Lab, Session, Settings, Vec3};

fn session() -> Session {
    Session::new(Lab::new(Settings::default()).unwrap())
}

fn time(s: &Session) -> f64 {
    s.lab().sim_state().time
}

/// `frames` frames of `elapsed` real seconds each.
fn run(s: &mut Session, frames: u32, elapsed: f64) {
    for _ in 0..frames {
        s.advance(elapsed);
    }
}

#[dual_test]
fn the_clock_runs_real_time_at_the_speed_and_caps_a_long_frame() {
    let mut s = session();
    // 60 frames of 1/60 s at 1 kHz: one simulated second, to the tick.
    run(&mut s, 60, 1.0 / 60.0);
    assert!((time(&s) - 1.0).abs() < 1.5e-3, "after 1 s of frames: t = {} s", time(&s));
    assert!((s.real_time_factor() - 1.0).abs() < 0.05, "real-time factor {}", s.real_time_factor());
    // A tab hidden for a minute simulates at most MAX_FRAME_TIME when it returns.
    let before = time(&s);
    s.advance(60.0);
    let ran = time(&s) - before;
    assert!((ran - MAX_FRAME_TIME).abs() < 1.5e-3, "a 60 s frame ran {ran} s");
    // Bad elapsed times run nothing.
    let before = time(&s);
    s.advance(f64::NAN);
    s.advance(-1.0);
    assert_eq!(time(&s), before);
    // At speed 2 a second of frames simulates two.
    s.apply(Command::SetSpeed(2.0)).unwrap();
    let before = time(&s);
    run(&mut s, 60, 1.0 / 60.0);
    assert!((time(&s) - before - 2.0).abs() < 1.5e-3, "speed 2: {} s", time(&s) - before);
    assert!(s.apply(Command::SetSpeed(10.0)).is_err(), "speed 10 is out of range");
    assert!(s.apply(Command::SetSpeed(0.0)).is_err(), "speed 0 is out of range");
    assert_eq!(s.speed(), 2.0, "a refused speed changes nothing");
}

#[dual_test]
fn paused_the_lab_stands_still_but_steps_one_tick_at_a_time() {
    let mut s = session();
    s.apply(Command::SetMode(Mode::Float)).unwrap();
    run(&mut s, 10, 0.02);
    s.apply(Command::Pause(None)).unwrap();
    assert!(s.paused());
    let t = time(&s);
    run(&mut s, 30, 0.02);
    assert_eq!(time(&s), t, "paused: no ticks");
    s.apply(Command::Step).unwrap();
    let dt = 1.0 / s.lab().settings().servo_rate;
    assert!((time(&s) - t - dt).abs() < 1e-12, "one step is one tick: {} s", time(&s) - t);
    // Paused, the history holds one sample per simulated time, not one per frame.
    let n = s.history().len();
    run(&mut s, 5, 0.02);
    assert_eq!(s.history().len(), n + 1, "the five paused frames share one time");
    s.apply(Command::Pause(Some(false))).unwrap();
    run(&mut s, 5, 0.02);
    assert!(time(&s) > t + 0.09, "running again: t = {}", time(&s));
}

#[dual_test]
fn every_reset_is_counted_even_at_the_same_time_value() {
    let mut s = session();
    assert_eq!(s.resets(), 0);
    // Paused at t = 0: a reset does not move time back, yet it is a reset.
    s.apply(Command::Pause(Some(true))).unwrap();
    s.advance(0.02);
    assert_eq!(time(&s), 0.0);
    s.apply(Command::Reset(None)).unwrap();
    assert_eq!(s.resets(), 1, "a reset at t = 0 counts");
    s.apply(Command::LoadPreset("ready-all-three")).unwrap();
    assert_eq!(s.resets(), 2, "a preset load is a reset");
    let (shared, problems) = puma_core::share::decode("mode=goto&preset=elbow-lock-near");
    assert!(problems.is_empty(), "{problems:?}");
    s.apply(Command::Restore(Box::new(shared))).unwrap();
    assert_eq!(s.resets(), 3, "a link restore counts");
    assert_eq!(s.lab().preset(), Some("elbow-lock-near"));
    // A reset made to the lab from outside (a script's lab.reset() between frames) is reported.
    let mut outside = Lab::new(Settings::default()).unwrap();
    s.swap_lab(&mut outside);
    outside.reset(None).unwrap();
    s.swap_lab(&mut outside);
    s.reset_outside();
    assert_eq!(s.resets(), 4);
    // A refused reset or preset is no reset.
    assert!(s.apply(Command::LoadPreset("no-such-preset")).is_err());
    let mut out_of_range = *s.lab().joint_goal();
    out_of_range[1] = 10.0;
    assert!(s.apply(Command::Reset(Some(out_of_range))).is_err());
    assert_eq!(s.resets(), 4, "refused resets are not counted");
}

#[dual_test]
fn a_reset_clears_the_trail_and_the_history() {
    let mut s = session();
    s.apply(Command::LoadPreset("ready-all-three")).unwrap();
    run(&mut s, 120, 1.0 / 60.0);
    assert!(s.trail().len() > 10, "the wrist moved: {} trail points", s.trail().len());
    assert!(s.trail().len() <= TRAIL_LENGTH);
    assert!(s.history().len() > 100, "{} samples", s.history().len());
    s.apply(Command::Reset(None)).unwrap();
    assert_eq!(s.trail().len(), 0);
    assert_eq!(s.history().len(), 0);
    s.advance(0.0);
    assert_eq!(s.history().len(), 1, "a new history starts at the reset");
    assert_eq!(s.history().last().unwrap().time, 0.0);
    // A reset at the same time as the last sample still starts a new history and trail.
    s.apply(Command::Pause(Some(true))).unwrap();
    s.advance(0.02);
    let before = s.resets();
    s.apply(Command::Reset(None)).unwrap();
    assert_eq!(s.resets(), before + 1);
    assert!(s.history().is_empty() && s.trail().len() == 0, "cleared at the same time value");
}

#[dual_test]
fn b_follows_a_and_restarts_with_every_reset() {
    let mut s = session();
    assert!(s.comparison().is_none());
    s.apply(Command::Compare(None)).unwrap();
    let b = s.comparison().expect("B on");
    assert!(!b.settings().singularity_handling);
    s.apply(Command::SetMode(Mode::Goto)).unwrap();
    let mut goal = *s.lab().goal();
    goal.position += Vec3::new(0.05, 0.1, -0.1);
    s.apply(Command::SetGoal(goal)).unwrap();
    let mut settings = *s.lab().settings();
    settings.kp_op.fill(300.0);
    s.apply(Command::SetSettings(Box::new(settings))).unwrap();
    run(&mut s, 30, 1.0 / 60.0);
    let b = s.comparison().unwrap();
    assert_eq!(b.goal(), s.lab().goal());
    assert_eq!(b.mode(), Mode::Goto);
    assert_eq!(b.settings().kp_op, settings.kp_op);
    assert!(!b.settings().singularity_handling, "B keeps handling off");
    assert_eq!(b.sim_state().time, time(&s), "B runs A's ticks");
    // A single step steps B too.
    s.apply(Command::Step).unwrap();
    assert_eq!(s.comparison().unwrap().sim_state().time, time(&s));
    // A reset restarts B from A's state, as does a preset, and a reset from outside.
    s.apply(Command::Reset(None)).unwrap();
    assert_eq!(s.comparison().unwrap().sim_state().time, 0.0);
    assert_eq!(s.comparison().unwrap().sim_state().q, s.lab().sim_state().q);
    s.apply(Command::LoadPreset("elbow-lock-near")).unwrap();
    assert_eq!(s.comparison().unwrap().sim_state().q, s.lab().sim_state().q);
    assert_eq!(s.comparison().unwrap().preset(), Some("elbow-lock-near"));
    run(&mut s, 30, 1.0 / 60.0);
    let mut outside = Lab::new(Settings::default()).unwrap();
    s.swap_lab(&mut outside);
    outside.reset(None).unwrap();
    s.swap_lab(&mut outside);
    s.reset_outside();
    assert_eq!(s.comparison().unwrap().sim_state().time, 0.0, "restarted after a reset from outside");
    assert_eq!(s.comparison().unwrap().sim_state().q, s.lab().sim_state().q);
    // Compare(Some(true)) while on keeps B; off drops it.
    run(&mut s, 10, 1.0 / 60.0);
    s.apply(Command::Compare(Some(true))).unwrap();
    assert!(s.comparison().unwrap().sim_state().time > 0.0, "switching on while on keeps B's run");
    s.apply(Command::Compare(None)).unwrap();
    assert!(s.comparison().is_none());
}

#[dual_test]
fn a_link_restores_the_comparison_on_or_off() {
    let mut s = session();
    let (with, _) = puma_core::share::decode("preset=ready-all-three&ab=1");
    s.apply(Command::Restore(Box::new(with))).unwrap();
    let b = s.comparison().expect("the link's ab=1 starts the comparison");
    assert_eq!(b.sim_state().q, s.lab().sim_state().q, "from the restored start");
    assert!(!b.settings().singularity_handling);
    let (without, _) = puma_core::share::decode("preset=ready-all-three");
    s.apply(Command::Restore(Box::new(without))).unwrap();
    assert!(s.comparison().is_none(), "a link without ab stops it");
}

#[dual_test]
fn the_laws_run_since_the_last_reset_are_kept_for_the_peak() {
    let mut s = session();
    assert!(s.laws_run().none(), "nothing ran yet");
    run(&mut s, 3, 0.01);
    let laws = s.laws_run();
    assert!(laws.handling_blended && !laws.no_handling && !laws.mixed(), "{laws:?}");
    // Switching handling off mid-run: the peak since the reset now comes from both laws.
    let mut off = *s.lab().settings();
    off.singularity_handling = false;
    s.apply(Command::SetSettings(Box::new(off))).unwrap();
    assert!(!s.laws_run().mixed(), "a switch alone runs no tick");
    run(&mut s, 3, 0.01);
    assert!(s.laws_run().mixed() && s.laws_run().no_handling, "{:?}", s.laws_run());
    // A reset clears them (as it clears the lab's peak); a single step counts.
    s.apply(Command::Reset(None)).unwrap();
    assert!(s.laws_run().none());
    s.apply(Command::Step).unwrap();
    let laws = s.laws_run();
    assert!(laws.no_handling && !laws.mixed(), "{laws:?}");
    s.reset_outside();
    assert!(s.laws_run().none(), "a reset from outside clears them too");
}

/// The times [ms] of the frames that drew, for a pacer capped at `rate` over `seconds` of animation
/// frames at `fps` with `jitter` (a fraction of the frame interval, uniform).
fn paced(fps: f64, jitter: f64, rate: f64, seconds: f64) -> Vec<f64> {
    let mut rng = Rng::new(7);
    let mut pacer = DrawPacer::new();
    let (mut t, mut drawn) = (0.0, Vec::new());
    while t < seconds * 1000.0 {
        t += 1000.0 / fps * (1.0 + rng.range(-jitter, jitter));
        if pacer.due(t, rate) {
            pacer.drew();
            drawn.push(t);
        }
    }
    drawn
}

#[dual_test]
fn the_draw_pacer_keeps_the_average_at_the_cap_at_any_frame_rate() {
    let cases =
        [(35.0, 0.0), (40.0, 0.0), (50.0, 0.0), (60.0, 0.0), (60.0, 0.1), (100.0, 0.0), (144.0, 0.05)];
    for (fps, jitter) in cases {
        let drawn = paced(fps, jitter, 30.0, 20.0);
        let per_second = drawn.len() as f64 / 20.0;
        assert!((per_second - 30.0).abs() < 0.3, "{fps} Hz ± {jitter}: {per_second} draws/s, cap 30");
        // No burst either: at most the cap's 15 draws in any half second, and two the credit may bank.
        let most = (0..drawn.len()).map(|i| drawn[i..].iter().take_while(|&&t| t < drawn[i] + 500.0).count());
        let most = most.max().unwrap_or(0);
        assert!(most <= 17, "{fps} Hz ± {jitter}: {most} draws in half a second at a cap of 30");
    }
    // Below the cap every frame draws.
    let per_second = paced(20.0, 0.0, 30.0, 20.0).len() as f64 / 20.0;
    assert!((per_second - 20.0).abs() < 0.1, "20 Hz under a cap of 30: {per_second} draws/s");
}

#[dual_test]
fn an_uncapped_pacer_draws_every_frame_and_the_first_frame_always_draws() {
    let mut pacer = DrawPacer::new();
    for k in 0..1000 {
        // 0.1 ms apart: far above 1000 frames/s.
        assert!(pacer.due(f64::from(k) * 0.1, UNCAPPED_DRAW_RATE), "frame {k} paced at the uncapped rate");
        pacer.drew();
    }
    let mut pacer = DrawPacer::new();
    assert!(pacer.due(12_345.0, 1.0), "the first frame draws, whatever the cap");
    pacer.drew();
    // After an idle spell (the start) the credit holds one more draw, then nothing until it is earned.
    assert!(pacer.due(12_350.0, 1.0), "the banked draw");
    pacer.drew();
    assert!(!pacer.due(12_355.0, 1.0), "10 ms after the first, at a cap of 1 frame/s, nothing is due");
    assert!(pacer.due(13_355.0, 1.0), "a second later it is");
    // Frames far faster than 1000 a second, uncapped, leave nothing owed when a cap is set later.
    let mut pacer = DrawPacer::new();
    for k in 0..1000 {
        assert!(pacer.due(f64::from(k) * 0.01, UNCAPPED_DRAW_RATE));
        pacer.drew();
    }
    assert!(
        pacer.due(10.0 + 1000.0 / 30.0, 30.0),
        "a cap set after uncapped frames draws within its interval"
    );
    // A frame that was not presented (the canvas showed it already) spends nothing: the next is due.
    let mut pacer = DrawPacer::new();
    assert!(pacer.due(0.0, 30.0));
    assert!(pacer.due(16.7, 30.0), "no draw was spent, so the next frame is due too");
}
