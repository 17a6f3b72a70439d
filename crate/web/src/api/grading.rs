//! `gradeAssignment(code, options?)`: the grading suite on fresh labs with a student's functions (or the
//! lab's own), and the helpers the page's "Check my code" and `cargo xtask grade` use:
//! `gradingCriteria()` (the one criteria table) and `gradingScenarioNames(options?)`.
//!
//! Every scenario runs on its own new `Lab`; no other lab, the page's included, is touched.

use super::convert::{
    ToJs, describe, get, is_array, is_plain_object, js_error, keys, object, read_number, short_string, to_js,
};
use super::student::set_student_code;
use js_sys::Array;
use puma_core::control::handler::CustomHandler;
use puma_core::error::{InputError, check_range};
use puma_core::grading::{
    CRITERIA, Expect, MAX_RANDOM, Report, Scenario, ScenarioReport, SuiteOptions, find_scenario,
    run_scenario, scenario_names,
};
use puma_core::{Lab, Settings};
use wasm_bindgen::prelude::*;

/// The largest seed accepted: JavaScript's `Number.MAX_SAFE_INTEGER`, so that every seed is exact.
const MAX_SEED: f64 = 9_007_199_254_740_991.0;

/// What `gradeAssignment`'s options select.
struct Options {
    suite: SuiteOptions,
    /// The names to run, in the suite's order; all of them when `scenarios` is not given.
    names: Vec<String>,
    /// Whether each scenario's report carries its plotted series.
    series: bool,
}

/// A whole number within [min, max] named `arg`.
fn read_count(arg: &'static str, value: &JsValue, max: f64) -> Result<f64, InputError> {
    let x = read_number(arg, None, value)?;
    check_range(arg, None, x, 0.0, max)?;
    if x.fract() != 0.0 {
        return Err(InputError::Invalid { arg, reason: format!("= {x} is not a whole number") });
    }
    Ok(x)
}

/// `{ seed?, random?, scenarios?, series? }` (or undefined / null for the defaults), each field checked.
fn read_options(options: &JsValue) -> Result<Options, InputError> {
    let mut suite = SuiteOptions::default();
    let mut wanted: Option<JsValue> = None;
    let mut series = false;
    if !(options.is_undefined() || options.is_null()) {
        if !is_plain_object("options", options)? {
            return Err(InputError::Invalid {
                arg: "options",
                reason: format!(
                    "must be {{ seed?, random?, scenarios? }} or undefined, got {}",
                    describe(options)
                ),
            });
        }
        for key in keys("options", options)?.iter() {
            let name = short_string(&key).unwrap_or_default();
            match name.as_str() {
                "seed" => {
                    suite.seed =
                        read_count("options.seed", &get("options.seed", options, &key)?, MAX_SEED)? as u64
                }
                "random" => {
                    let value = get("options.random", options, &key)?;
                    suite.random = read_count("options.random", &value, MAX_RANDOM as f64)? as usize;
                }
                "scenarios" => wanted = Some(get("options.scenarios", options, &key)?),
                "series" => {
                    let value = get("options.series", options, &key)?;
                    series = value.as_bool().ok_or_else(|| InputError::Invalid {
                        arg: "options.series",
                        reason: format!("must be true or false, got {}", describe(&value)),
                    })?;
                }
                _ => {
                    return Err(InputError::UnknownName {
                        arg: "option",
                        name,
                        allowed: "seed, random, scenarios, series".into(),
                    });
                }
            }
        }
    }
    let all = scenario_names(&suite);
    let names = match wanted {
        None => all,
        Some(list) => read_names(&list, &all)?,
    };
    Ok(Options { suite, names, series })
}

/// The scenario names in `list` (an array of strings, each in `all`), in the suite's order.
fn read_names(list: &JsValue, all: &[String]) -> Result<Vec<String>, InputError> {
    const ARG: &str = "options.scenarios";
    if !is_array(ARG, list)? {
        return Err(InputError::NotAnArray { arg: ARG, found: describe(list) });
    }
    let length = get(ARG, list, &"length".into())?.as_f64().unwrap_or(0.0) as u32;
    let mut chosen = vec![false; all.len()];
    for i in 0..length {
        let item = js_sys::Reflect::get_u32(list, i)
            .map_err(|thrown| super::convert::unreadable(ARG, Some(i as usize), &thrown))?;
        let Some(name) = short_string(&item) else {
            return Err(InputError::Invalid {
                arg: ARG,
                reason: format!("has {} at [{i}], not a scenario's name", describe(&item)),
            });
        };
        let Some(k) = all.iter().position(|n| *n == name) else {
            return Err(InputError::UnknownName { arg: "scenario", name, allowed: all.join(", ") });
        };
        chosen[k] = true;
    }
    Ok(all.iter().zip(chosen).filter(|(_, c)| *c).map(|(n, _)| n.clone()).collect())
}

/// One scenario's result as JavaScript reads it (`spec/js-api.md`, "Grading"), plus what the page needs
/// to load it on the live arm: `q0`, `goal` and whether the goal is beyond reach.
struct JsScenarioReport<'a> {
    name: &'a str,
    description: &'a str,
    passed: bool,
    reached: bool,
    time_to_goal: Option<f64>,
    final_position_error: f64,
    final_angle_error: f64,
    peak_torque_ratio: f64,
    diverged: bool,
    message: &'a str,
    q0: Vec<f64>,
    goal: JsGoal,
    beyond_reach: bool,
    /// With `options.series`: the run every 10 ms, as arrays (the key is left out without).
    series: Option<JsSeries>,
}

struct JsSeries {
    time: Vec<f64>,
    torque_ratio: Vec<f64>,
    position_error: Vec<f64>,
    angle_error: Vec<f64>,
}

struct JsGoal {
    position: Vec<f64>,
    /// R06 as `[w, x, y, z]`.
    orientation: [f64; 4],
}

struct JsReport<'a> {
    passed: usize,
    total: usize,
    score: f64,
    seed: u64,
    random: usize,
    scenarios: Vec<JsScenarioReport<'a>>,
}

impl ToJs for JsScenarioReport<'_> {
    fn to_js(&self) -> JsValue {
        let mut fields = vec![
            ("name", self.name.to_js()),
            ("description", self.description.to_js()),
            ("passed", self.passed.to_js()),
            ("reached", self.reached.to_js()),
            ("timeToGoal", self.time_to_goal.to_js()),
            ("finalPositionError", self.final_position_error.to_js()),
            ("finalAngleError", self.final_angle_error.to_js()),
            ("peakTorqueRatio", self.peak_torque_ratio.to_js()),
            ("diverged", self.diverged.to_js()),
            ("message", self.message.to_js()),
            ("q0", self.q0.to_js()),
            ("goal", self.goal.to_js()),
            ("beyondReach", self.beyond_reach.to_js()),
        ];
        if let Some(series) = &self.series {
            fields.push(("series", series.to_js()));
        }
        object(&fields)
    }
}

impl ToJs for JsSeries {
    fn to_js(&self) -> JsValue {
        object(&[
            ("time", self.time.to_js()),
            ("torqueRatio", self.torque_ratio.to_js()),
            ("positionError", self.position_error.to_js()),
            ("angleError", self.angle_error.to_js()),
        ])
    }
}

impl ToJs for JsGoal {
    fn to_js(&self) -> JsValue {
        object(&[("position", self.position.to_js()), ("orientation", self.orientation.to_js())])
    }
}

impl ToJs for JsReport<'_> {
    fn to_js(&self) -> JsValue {
        object(&[
            ("passed", self.passed.to_js()),
            ("total", self.total.to_js()),
            ("score", self.score.to_js()),
            ("seed", self.seed.to_js()),
            ("random", self.random.to_js()),
            ("scenarios", self.scenarios.to_js()),
        ])
    }
}

fn scenario_js<'a>(scenario: &Scenario, report: &'a ScenarioReport, series: bool) -> JsScenarioReport<'a> {
    let q = scenario.goal.orientation.quaternion();
    let column = |f: fn(&puma_core::grading::Sample) -> f64| report.samples.iter().map(f).collect();
    let series = series.then(|| JsSeries {
        time: column(|s| s.time),
        torque_ratio: column(|s| s.torque_ratio),
        position_error: column(|s| s.position_error),
        angle_error: column(|s| s.angle_error),
    });
    JsScenarioReport {
        name: &report.name,
        description: &report.description,
        passed: report.passed,
        reached: report.reached,
        time_to_goal: report.time_to_goal,
        final_position_error: report.final_position_error,
        final_angle_error: report.final_angle_error,
        peak_torque_ratio: report.peak_torque_ratio,
        diverged: report.diverged,
        message: &report.message,
        q0: scenario.q0.iter().copied().collect(),
        goal: JsGoal {
            position: scenario.goal.position.iter().copied().collect(),
            orientation: [q.w, q.i, q.j, q.k],
        },
        beyond_reach: matches!(scenario.expect, Expect::Rest { .. }),
        series,
    }
}

/// The handler for `code`: `None` for null (the lab's own solution), else the student's functions, read
/// and checked exactly as `setStudentCode` does (on a scratch lab, so that no other lab is touched).
fn handler_for(code: &JsValue) -> Result<Option<Box<dyn CustomHandler>>, InputError> {
    if code.is_null() {
        return Ok(None);
    }
    let mut scratch = Lab::new(Settings::default()).unwrap_or_else(|_| panic!("default settings are valid"));
    set_student_code(&mut scratch, code)?;
    Ok(scratch.handler().map(|h| h.clone_box()))
}

/// Grades `code` (null: the lab's own solution; or an object with any of the handout's three functions,
/// as for `setStudentCode`) on the grading suite, each scenario on a fresh lab, and returns
/// `{ passed, total, score, seed, random, scenarios: [...] }`.
#[wasm_bindgen(js_name = gradeAssignment)]
pub fn grade_assignment(code: JsValue, options: JsValue) -> Result<JsValue, JsError> {
    let fail = |e: InputError| js_error("gradeAssignment", &e);
    let options = read_options(&options).map_err(fail)?;
    let handler = handler_for(&code).map_err(fail)?;
    let scenarios: Vec<Scenario> =
        options.names.iter().filter_map(|name| find_scenario(&options.suite, name)).collect();
    let reports: Vec<ScenarioReport> =
        scenarios.iter().map(|s| run_scenario(s, handler.as_ref().map(|h| h.clone_box()))).collect();
    let report = Report::new(reports);
    let out = JsReport {
        passed: report.passed,
        total: report.total,
        score: report.score,
        seed: options.suite.seed,
        random: options.suite.random,
        scenarios: scenarios
            .iter()
            .zip(&report.scenarios)
            .map(|(s, r)| scenario_js(s, r, options.series))
            .collect(),
    };
    Ok(to_js(&out))
}

/// The names of the grading suite's scenarios for `options` (`{ seed?, random? }`), in order, without
/// running any: what a progress bar counts.
#[wasm_bindgen(js_name = gradingScenarioNames)]
pub fn grading_scenario_names(options: JsValue) -> Result<Array, JsError> {
    let options = read_options(&options).map_err(|e| js_error("gradingScenarioNames", &e))?;
    Ok(options.names.iter().map(|n| JsValue::from_str(n)).collect())
}

struct JsCriteria {
    seconds: f64,
    position_tolerance: f64,
    angle_tolerance: f64,
    torque_ratio_max: f64,
    rest_speed: f64,
    rest_margin: f64,
    rows: Vec<JsCriterion>,
}

struct JsCriterion {
    criterion: &'static str,
    value: String,
    meaning: &'static str,
}

impl ToJs for JsCriteria {
    fn to_js(&self) -> JsValue {
        object(&[
            ("seconds", self.seconds.to_js()),
            ("positionTolerance", self.position_tolerance.to_js()),
            ("angleTolerance", self.angle_tolerance.to_js()),
            ("torqueRatioMax", self.torque_ratio_max.to_js()),
            ("restSpeed", self.rest_speed.to_js()),
            ("restMargin", self.rest_margin.to_js()),
            ("rows", self.rows.to_js()),
        ])
    }
}

impl ToJs for JsCriterion {
    fn to_js(&self) -> JsValue {
        object(&[
            ("criterion", self.criterion.to_js()),
            ("value", self.value.to_js()),
            ("meaning", self.meaning.to_js()),
        ])
    }
}

/// The grader's pass criteria (SI units) and the same as table rows `{ criterion, value, meaning }`.
#[wasm_bindgen(js_name = gradingCriteria)]
pub fn grading_criteria() -> JsValue {
    let rows = CRITERIA
        .rows()
        .into_iter()
        .map(|(criterion, value, meaning)| JsCriterion { criterion, value, meaning })
        .collect();
    to_js(&JsCriteria {
        seconds: CRITERIA.seconds,
        position_tolerance: CRITERIA.position_tolerance,
        angle_tolerance: CRITERIA.angle_tolerance,
        torque_ratio_max: CRITERIA.torque_ratio_max,
        rest_speed: CRITERIA.rest_speed,
        rest_margin: CRITERIA.rest_margin,
        rows,
    })
}
