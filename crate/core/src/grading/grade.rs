//! Runs scenarios on fresh labs and judges each against `CRITERIA`: the same measurements as the scenario
//! table (`cargo xtask scenarios`), so that the lab's own solution passes exactly where the table says.

use super::criteria::CRITERIA;
use super::suite::{Expect, Scenario};
use crate::control::Pose;
use crate::control::handler::CustomHandler;
use crate::control::modes::Mode;
use crate::control::orientation::orientation_error;
use crate::lab::Lab;
use crate::model::kinematics::Kinematics;
use crate::settings::Settings;

/// The result of one scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioReport {
    pub name: String,
    pub description: String,
    pub passed: bool,
    /// The goal was reached and held to the end of the run.
    pub reached: bool,
    /// When the wrist centre came within the tolerances for good \[s\]; `None` when it did not.
    pub time_to_goal: Option<f64>,
    /// Distance from the goal at the end (or when the run stopped) \[m\].
    pub final_position_error: f64,
    /// Rotation angle from the goal orientation at the end \[rad\].
    pub final_angle_error: f64,
    /// max |τ_commanded,i| / limit_i over the run \[1\] (the basic test).
    pub peak_torque_ratio: f64,
    /// The run diverged or stopped on a fault in the handler.
    pub diverged: bool,
    /// Why it passed or failed, in one line.
    pub message: String,
    /// The run every `SAMPLE_TICKS` ticks, for the report's plots.
    pub samples: Vec<Sample>,
}

/// One point of a graded run's plots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Simulated time \[s\].
    pub time: f64,
    /// max_i |τ_commanded,i| / limit_i at this tick \[1\].
    pub torque_ratio: f64,
    /// Distance from the goal \[m\].
    pub position_error: f64,
    /// Rotation angle from the goal orientation \[rad\].
    pub angle_error: f64,
}

/// Ticks between two samples of a graded run (10 ms at the default 1 kHz).
pub const SAMPLE_TICKS: u64 = 10;

/// The results of a suite.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    pub scenarios: Vec<ScenarioReport>,
    pub passed: usize,
    pub total: usize,
    /// passed / total, in \[0, 1\] (1 for an empty suite).
    pub score: f64,
}

/// The settings every scenario runs under: the defaults, with the torque limit switch off (the basic
/// test) and singularity handling on (student code runs only through handling).
pub fn grading_settings() -> Settings {
    Settings { torque_limit: false, singularity_handling: true, ..Settings::default() }
}

fn errors(goal: &Pose, lab: &Lab) -> (f64, f64) {
    let pose = Pose::of(&Kinematics::new(&lab.sim_state().q));
    ((goal.position - pose.position).norm(), orientation_error(&goal.orientation, &pose.orientation).norm())
}

/// Runs `scenario` on a fresh lab with `handler` (`None`: the lab's own solution) and judges it.
pub fn run_scenario(scenario: &Scenario, handler: Option<Box<dyn CustomHandler>>) -> ScenarioReport {
    let settings = grading_settings();
    let mut lab = Lab::new(settings).unwrap_or_else(|_| panic!("the grading settings are valid"));
    lab.set_handler(handler);
    lab.reset(Some(scenario.q0)).unwrap_or_else(|_| panic!("a scenario starts within the joint limits"));
    lab.set_mode(Mode::Goto);
    lab.set_goal_pose(scenario.goal)
        .unwrap_or_else(|_| panic!("a scenario's goal lies within the accepted box"));
    let ticks = (CRITERIA.seconds * settings.servo_rate).round() as u64;
    let mut time_to_goal = None;
    let mut samples = Vec::with_capacity((ticks / SAMPLE_TICKS) as usize + 1);
    for tick in 0..ticks {
        if lab.step(1) != Ok(1) {
            break;
        }
        let (ep, er) = errors(&scenario.goal, &lab);
        if tick % SAMPLE_TICKS == 0 {
            let torque_ratio = lab.tau_commanded().component_div(&settings.torque_limits).amax();
            let time = lab.sim_state().time;
            samples.push(Sample { time, torque_ratio, position_error: ep, angle_error: er });
        }
        if ep < CRITERIA.position_tolerance && er < CRITERIA.angle_tolerance {
            time_to_goal.get_or_insert(lab.sim_state().time);
        } else {
            time_to_goal = None;
        }
    }
    let state = lab.state();
    let (ep, er) = errors(&scenario.goal, &lab);
    let diverged = state.diverged;
    if diverged {
        time_to_goal = None;
    }
    let ratio = state.torque_ratio_peak;
    let speed = state.dq.amax();
    let mut faults = Vec::new();
    if diverged {
        faults.push(format!("the run stopped: {}", state.message));
    }
    if ratio > CRITERIA.torque_ratio_max {
        faults.push(format!("peak torque ratio {ratio:.2} > {} (the basic test)", CRITERIA.torque_ratio_max));
    }
    let mm = |m: f64| m * 1e3;
    match scenario.expect {
        Expect::Reach if time_to_goal.is_none() && !diverged => faults.push(format!(
            "goal not held within {} mm and {:.0}° at {} s ({:.1} mm, {:.1}° off)",
            mm(CRITERIA.position_tolerance),
            CRITERIA.angle_tolerance.to_degrees(),
            CRITERIA.seconds,
            mm(ep),
            er.to_degrees()
        )),
        Expect::Rest { least_error } if !diverged => {
            if speed >= CRITERIA.rest_speed {
                faults.push(format!("goal beyond reach, but still moving at {speed:.3} rad/s at the end"));
            }
            if ep > least_error + CRITERIA.rest_margin || er >= CRITERIA.angle_tolerance {
                faults.push(format!(
                    "goal beyond reach: rests {:.1} mm, {:.1}° off (the nearest reachable point is {:.1} mm off)",
                    mm(ep),
                    er.to_degrees(),
                    mm(least_error)
                ));
            }
        }
        _ => {}
    }
    let passed = faults.is_empty();
    let message = if !passed {
        faults.join("; ")
    } else if let Some(t) = time_to_goal {
        format!("reached in {t:.2} s, peak torque ratio {ratio:.2}")
    } else {
        format!("goal beyond reach: at rest {:.1} mm off, peak torque ratio {ratio:.2}", mm(ep))
    };
    ScenarioReport {
        name: scenario.name.clone(),
        description: scenario.description.clone(),
        passed,
        reached: time_to_goal.is_some(),
        time_to_goal,
        final_position_error: ep,
        final_angle_error: er,
        peak_torque_ratio: ratio,
        diverged,
        message,
        samples,
    }
}

/// Grades `scenarios`, each on a fresh lab with the handler `make_handler` gives for it (`None`: the
/// lab's own solution).
pub fn grade(
    scenarios: &[Scenario],
    mut make_handler: impl FnMut(&Scenario) -> Option<Box<dyn CustomHandler>>,
) -> Report {
    let reports: Vec<ScenarioReport> = scenarios.iter().map(|s| run_scenario(s, make_handler(s))).collect();
    Report::new(reports)
}

impl Report {
    /// The totals of `scenarios`.
    pub fn new(scenarios: Vec<ScenarioReport>) -> Self {
        let passed = scenarios.iter().filter(|s| s.passed).count();
        let total = scenarios.len();
        let score = if total == 0 { 1.0 } else { passed as f64 / total as f64 };
        Self { scenarios, passed, total, score }
    }
}
