//! Runs every preset with singularity handling on (blended and the handout's switching law) and off, and
//! prints the lab's headline table: time to goal, final error, peak torque ratio, largest torque step at
//! a lock-flag switch. `cargo xtask scenarios` writes it into the README.

use puma_core::control::orientation::orientation_error;
use puma_core::presets::presets;
use puma_core::{Lab, Settings};

/// Goal tolerances of the lab's tests: 5 mm and 2°.
const POSITION_TOL: f64 = 0.005;
const ANGLE_TOL: f64 = 2.0 * core::f64::consts::PI / 180.0;
const SECONDS: f64 = 5.0;

struct Outcome {
    time_to_goal: Option<f64>,
    position_error: f64,
    angle_error: f64,
    ratio_peak: f64,
    step_at_switch: f64,
    step_max: f64,
    diverged: bool,
}

fn run(name: &str, settings: Settings) -> Outcome {
    let mut lab = Lab::new(settings).expect("valid settings");
    lab.load_preset(name).expect("known preset");
    let mut last = lab.state();
    let (mut time_to_goal, mut step_at_switch, mut step_max) = (None, 0.0f64, 0.0f64);
    let ticks = (SECONDS * settings.servo_rate) as usize;
    for k in 0..ticks {
        if lab.step(1).expect("valid") == 0 {
            break;
        }
        let s = lab.state();
        let step = (s.tau_commanded - last.tau_commanded).abs().max();
        if k > 0 {
            step_max = step_max.max(step);
            if s.singularities != last.singularities {
                step_at_switch = step_at_switch.max(step);
            }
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
        step_max,
        diverged: last.diverged,
    }
}

fn main() {
    let laws = [
        ("on (blended)", Settings::default()),
        ("on (handout switching)", Settings { singularity_blend: false, ..Settings::default() }),
        ("off", Settings { singularity_handling: false, ..Settings::default() }),
    ];
    println!(
        "| preset | handling | time to goal [s] | final error [mm, °] | peak torque ratio | largest torque step at a flag switch [N·m] | largest torque step [N·m] |"
    );
    println!("|---|---|---|---|---|---|---|");
    for preset in presets() {
        for (law, settings) in laws {
            let o = run(preset.name, settings);
            let time = match (o.diverged, o.time_to_goal) {
                (true, _) => "diverged".to_string(),
                (false, Some(t)) => format!("{t:.2}"),
                (false, None) => "not reached".to_string(),
            };
            println!(
                "| {} | {law} | {time} | {:.1}, {:.1} | {:.2} | {:.2} | {:.2} |",
                preset.name,
                o.position_error * 1000.0,
                o.angle_error.to_degrees(),
                o.ratio_peak,
                o.step_at_switch,
                o.step_max
            );
        }
    }
}
