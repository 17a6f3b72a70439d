//! Runs every preset with singularity handling off, on (blended) and on with the handout's switching law,
//! and prints the lab's headline table, one row per preset, side by side: with handling off the peak
//! torque ratio and whether the run diverged; with it on the time to goal, the final error and the peak
//! ratio; the switching law's peak ratio; the largest torque step at a lock-flag switch.
//! `cargo xtask scenarios` writes it into the README.

use puma_core::control::orientation::orientation_error;
use puma_core::presets::presets;
use puma_core::{Lab, Settings};

/// Goal tolerances of the lab's tests: 5 mm and 2°.
const POSITION_TOL: f64 = 0.005;
const ANGLE_TOL: f64 = 2.0 * core::f64::consts::PI / 180.0;
const SECONDS: f64 = 8.0;

struct Outcome {
    time_to_goal: Option<f64>,
    position_error: f64,
    angle_error: f64,
    ratio_peak: f64,
    step_at_switch: f64,
    diverged: bool,
}

fn run(name: &str, settings: Settings) -> Outcome {
    let mut lab = Lab::new(settings).expect("valid settings");
    lab.load_preset(name).expect("known preset");
    let mut last = lab.state();
    let (mut time_to_goal, mut step_at_switch) = (None, 0.0f64);
    let ticks = (SECONDS * settings.servo_rate) as usize;
    for k in 0..ticks {
        if lab.step(1).expect("valid") == 0 {
            break;
        }
        let s = lab.state();
        let step = (s.tau_commanded - last.tau_commanded).abs().max();
        if k > 0 && s.singularities != last.singularities {
            step_at_switch = step_at_switch.max(step);
        }
        let ep = (s.goal.position - s.pose.position).norm();
        let er = orientation_error(&s.goal.orientation, &s.pose.orientation).norm();
        if ep < POSITION_TOL && er < ANGLE_TOL {
            time_to_goal.get_or_insert(s.time);
        } else {
            time_to_goal = None;
        }
        last = s;
    }
    Outcome {
        time_to_goal,
        position_error: (last.goal.position - last.pose.position).norm(),
        angle_error: orientation_error(&last.goal.orientation, &last.pose.orientation).norm(),
        ratio_peak: last.torque_ratio_peak,
        step_at_switch,
        diverged: lab.state().diverged,
    }
}

/// How a run ends with the torque limit off: diverged, fails the basic test (peak ratio > 1), or passes.
fn verdict(o: &Outcome) -> &'static str {
    if o.diverged {
        "diverged"
    } else if o.ratio_peak > 1.0 {
        "fails"
    } else {
        "passes"
    }
}

fn time_to_goal(o: &Outcome) -> String {
    match (o.diverged, o.time_to_goal) {
        (true, _) => "diverged".to_string(),
        (false, Some(t)) => format!("{t:.2}"),
        (false, None) => "not reached".to_string(),
    }
}

fn main() {
    let on = Settings::default();
    let off = Settings { singularity_handling: false, ..on };
    let switching = Settings { singularity_blend: false, ..on };
    println!(
        "| preset | off: peak torque ratio | off: basic test | on: time to goal [s] | on: final error [mm, °] | on: peak torque ratio | on, handout switching: peak torque ratio | largest torque step at a flag switch, blended / switching [N·m] |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for preset in presets() {
        let (o_off, o_on, o_sw) = (run(preset.name, off), run(preset.name, on), run(preset.name, switching));
        println!(
            "| {} | {:.2} | {} | {} | {:.1}, {:.1} | {:.2} | {:.2} | {:.2} / {:.2} |",
            preset.name,
            o_off.ratio_peak,
            verdict(&o_off),
            time_to_goal(&o_on),
            o_on.position_error * 1000.0,
            o_on.angle_error.to_degrees(),
            o_on.ratio_peak,
            o_sw.ratio_peak,
            o_on.step_at_switch,
            o_sw.step_at_switch,
        );
    }
}
