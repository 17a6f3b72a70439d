//! Grading: the handout's checkable goals, run on a fixed suite of scenarios with any handler.
//!
//! - `criteria`: the one table of pass criteria (time, tolerances, the basic test, rest).
//! - `suite`: the scenarios (every singular and approach preset, plus seeded random starts in each lock set).
//! - `grade`: runs each scenario on a fresh lab and judges it against the criteria.

pub mod criteria;
pub mod grade;
pub mod suite;

pub use criteria::{CRITERIA, Criteria};
pub use grade::{Report, SAMPLE_TICKS, Sample, ScenarioReport, grade, grading_settings, run_scenario};
pub use suite::{
    Expect, LOCK_SETS, MAX_RANDOM, Scenario, SuiteOptions, find_scenario, scenario_names, suite,
};
