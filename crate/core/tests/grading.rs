//! Pins the grader (`puma_core::grading`): the lab's own solution passes the whole suite with the very
//! figures of README's scenario table, a do-nothing handler (S = I, Γ0 = 0) fails the basic test in every
//! preset that starts in a lock, a failing handler is reported as such, and the random scenarios start
//! inside exactly their locks (never on the singularity) with reachable goals, as a function of the seed.

mod common;

use common::dual_test;
use nalgebra::{Matrix6, Vector6};
use puma_core::control::detection::Locks;
use puma_core::control::get_nonsingular_selection::Selection;
use puma_core::control::handler::{
    CustomHandler, HandlerError, LabSolution, SingularityHandler, TickContext, TickInput,
};
use puma_core::grading::{
    CRITERIA, Expect, LOCK_SETS, SuiteOptions, find_scenario, grade, run_scenario, scenario_names, suite,
};
use puma_core::model::puma560::{Q_MAX, Q_MIN};
use puma_core::model::workspace::reachable;
use puma_core::{Joints, Settings, SingularityFunctions};

/// The handout's "no treatment": S = I (all six rows), Γ0 = 0, failing from tick `fail_at` if set.
#[derive(Clone, Debug, Default)]
struct DoNothing {
    tick: u64,
    fail_at: Option<u64>,
}

impl SingularityHandler for DoNothing {
    fn selection(&mut self, _: &TickInput<'_>, _: &Locks) -> Result<Selection, HandlerError> {
        if self.fail_at.is_some_and(|at| self.tick >= at) {
            return Err(HandlerError { function: "getNonsingularSelection", reason: "threw: boom".into() });
        }
        Ok(Selection { s: Matrix6::identity(), rows: 6 })
    }

    fn escape_torque(
        &mut self,
        _: &TickInput<'_>,
        _: &Vector6<f64>,
        _: &Locks,
    ) -> Result<Joints, HandlerError> {
        Ok(Joints::zeros())
    }
}

impl CustomHandler for DoNothing {
    fn begin_tick(&mut self, context: &TickContext<'_>) {
        self.tick = context.tick;
    }

    fn clone_box(&self) -> Box<dyn CustomHandler> {
        Box::new(self.clone())
    }
}

/// The handout's switching law with the lab's own S and, unless `zero_escape`, its Γ0: what a correct
/// student's code does (student code switches at the flags; it does not blend).
#[derive(Clone, Debug, Default)]
struct Switching {
    own: LabSolution,
    zero_escape: bool,
}

impl SingularityHandler for Switching {
    fn selection(&mut self, input: &TickInput<'_>, locks: &Locks) -> Result<Selection, HandlerError> {
        self.own.selection(input, locks)
    }

    fn escape_torque(
        &mut self,
        input: &TickInput<'_>,
        f_prime: &Vector6<f64>,
        locks: &Locks,
    ) -> Result<Joints, HandlerError> {
        if self.zero_escape { Ok(Joints::zeros()) } else { self.own.escape_torque(input, f_prime, locks) }
    }
}

impl CustomHandler for Switching {
    fn begin_tick(&mut self, context: &TickContext<'_>) {
        self.own.begin_tick(context.goal);
    }

    fn clone_box(&self) -> Box<dyn CustomHandler> {
        Box::new(self.clone())
    }
}

/// README's scenario table row for `preset`: (on: time to goal, on: final error mm, on: peak ratio).
fn table_row(preset: &str) -> (String, String, String) {
    let readme = include_str!("../../../README.md");
    let row = readme
        .lines()
        .find(|l| l.starts_with(&format!("| {preset} |")))
        .unwrap_or_else(|| panic!("README's scenario table has no row for {preset}"));
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    let millimetres = cells[5].split(',').next().unwrap().to_string();
    (cells[4].to_string(), millimetres, cells[6].to_string())
}

/// README's scenario table: the peak torque ratio of the handout's switching law for `preset`.
fn switching_ratio(preset: &str) -> f64 {
    let readme = include_str!("../../../README.md");
    let row = readme.lines().find(|l| l.starts_with(&format!("| {preset} |"))).unwrap();
    row.split('|').map(str::trim).nth(7).unwrap().parse().unwrap()
}

#[dual_test]
fn the_lab_solution_passes_the_suite_with_the_scenario_tables_figures() {
    let scenarios = suite(&SuiteOptions::default());
    assert_eq!(scenarios.len(), 12 + 7 * SuiteOptions::default().random);
    let report = grade(&scenarios, |_| None);
    let failed: Vec<String> =
        report.scenarios.iter().filter(|s| !s.passed).map(|s| format!("{}: {}", s.name, s.message)).collect();
    assert!(failed.is_empty(), "the lab's own solution fails: {}", failed.join("; "));
    assert_eq!((report.passed, report.total, report.score), (report.total, scenarios.len(), 1.0));
    for s in report.scenarios.iter().filter(|s| !s.name.starts_with("random-")) {
        let (time, millimetres, ratio) = table_row(&s.name);
        let graded_time = s.time_to_goal.map_or("not reached".to_string(), |t| format!("{t:.2}"));
        assert_eq!(graded_time, time, "{}: time to goal, grader vs README's table", s.name);
        assert_eq!(format!("{:.1}", s.final_position_error * 1e3), millimetres, "{}: final error", s.name);
        assert_eq!(format!("{:.2}", s.peak_torque_ratio), ratio, "{}: peak torque ratio", s.name);
    }
}

#[dual_test]
fn a_do_nothing_handler_fails_the_basic_test_where_the_arm_starts_in_a_lock() {
    let bound = Settings::default().singularity_bound;
    let scenarios: Vec<_> = suite(&SuiteOptions { seed: 1, random: 0 })
        .into_iter()
        .filter(|s| Locks::detect(&SingularityFunctions::new(&s.q0), &bound).count() > 0)
        .collect();
    assert_eq!(scenarios.len(), 9, "nine presets start in a lock");
    let report = grade(&scenarios, |_| Some(Box::new(DoNothing::default())));
    for s in &report.scenarios {
        assert!(!s.passed, "{}: a do-nothing handler passed ({})", s.name, s.message);
        assert!(
            s.diverged || s.peak_torque_ratio > CRITERIA.torque_ratio_max,
            "{}: fails but not the basic test: peak {:.2}, {}",
            s.name,
            s.peak_torque_ratio,
            s.message
        );
        assert!(s.message.contains("basic test") || s.message.contains("stopped"), "{}", s.message);
    }
    assert_eq!(report.passed, 0);
    assert_eq!(report.score, 0.0);
}

#[dual_test]
fn a_failing_handler_is_reported_with_its_fault() {
    let scenario = find_scenario(&SuiteOptions::default(), "wrist-lock").unwrap();
    let report = run_scenario(&scenario, Some(Box::new(DoNothing { tick: 0, fail_at: Some(5) })));
    assert!(!report.passed && report.diverged && !report.reached);
    assert_eq!(report.time_to_goal, None);
    assert!(report.message.contains("getNonsingularSelection threw: boom"), "{}", report.message);
    assert!(report.final_position_error.is_finite() && report.peak_torque_ratio.is_finite());
}

#[dual_test]
fn random_scenarios_start_inside_exactly_their_locks_and_aim_at_reachable_goals() {
    let options = SuiteOptions { seed: 7, random: 2 };
    let bound = Settings::default().singularity_bound;
    for s in suite(&options).iter().filter(|s| s.name.starts_with("random-")) {
        let set = s.name.trim_start_matches("random-").rsplit_once('-').unwrap().0;
        let (_, locks) = LOCK_SETS.iter().find(|(n, _)| *n == set).unwrap();
        let f = SingularityFunctions::new(&s.q0);
        assert_eq!(Locks::detect(&f, &bound), *locks, "{}: starts in other locks ({f:?})", s.name);
        let fractions = [f.head / bound.head, f.elbow / bound.elbow, f.wrist / bound.wrist];
        let flags = [locks.head, locks.elbow, locks.wrist];
        for k in 0..3 {
            if flags[k] {
                assert!(fractions[k].abs() >= 0.2, "{}: on the singularity ({fractions:?})", s.name);
            }
        }
        assert!((0..6).all(|i| s.q0[i] > Q_MIN[i] && s.q0[i] < Q_MAX[i]), "{}: {:?}", s.name, s.q0);
        assert!(reachable(&s.goal.position), "{}: goal {:?} beyond reach", s.name, s.goal.position);
        assert_eq!(s.expect, Expect::Reach);
    }
}

#[dual_test]
fn the_suite_is_a_function_of_its_seed_and_each_scenario_can_be_drawn_alone() {
    let one = SuiteOptions { seed: 3, random: 1 };
    let two = SuiteOptions { seed: 3, random: 2 };
    let (a, b) = (suite(&one), suite(&two));
    assert_eq!(a, suite(&one), "the same seed gives the same suite");
    assert_eq!(scenario_names(&two), b.iter().map(|s| s.name.clone()).collect::<Vec<_>>());
    for s in &a {
        assert_eq!(b.iter().find(|t| t.name == s.name), Some(s), "{}: differs with random = 2", s.name);
        assert_eq!(find_scenario(&one, &s.name).as_ref(), Some(s), "{}: drawn alone", s.name);
    }
    let other = suite(&SuiteOptions { seed: 4, random: 1 });
    assert_eq!(a[..12], other[..12], "the presets do not depend on the seed");
    assert!(a[12..].iter().zip(&other[12..]).all(|(x, y)| x.q0 != y.q0), "another seed, other starts");
    assert_eq!(find_scenario(&one, "random-head-2"), None, "random = 1 has no second draw");
    assert_eq!(find_scenario(&one, "far-from-singular"), None, "the control case is not graded");
}

#[dual_test]
fn the_handouts_switching_law_passes_where_the_scenario_table_says_it_stays_within_the_limits() {
    // A correct student's code switches at the flags; README's table shows that this exceeds the torque
    // limits at the flag switches in 8 of the 12 presets (the lab blends for that reason), so the grader
    // fails it there, on the basic test alone, and passes the rest.
    let scenarios = suite(&SuiteOptions { seed: 1, random: 0 });
    let report = grade(&scenarios, |_| Some(Box::new(Switching::default())));
    for s in &report.scenarios {
        let expected = switching_ratio(&s.name);
        assert_eq!(format!("{:.2}", s.peak_torque_ratio), format!("{expected:.2}"), "{}: peak ratio", s.name);
        assert_eq!(s.passed, expected <= 1.0, "{}: {}", s.name, s.message);
        assert!(s.passed || !s.message.contains("goal not held"), "{}: {}", s.name, s.message);
    }
    assert_eq!(report.passed, 4, "elbow-lock-beyond-reach, head-lock-inward and two approaches pass");
}

#[dual_test]
fn the_selection_alone_without_an_escape_torque_stays_stuck_in_the_locks() {
    // S right, Γ0 = 0: the law no longer blows up, but nothing moves the arm along the singular
    // directions, so no preset that starts in a lock with a reachable goal is reached.
    let scenarios = suite(&SuiteOptions { seed: 1, random: 0 });
    let report =
        grade(&scenarios, |_| Some(Box::new(Switching { zero_escape: true, ..Switching::default() })));
    for s in report.scenarios.iter().filter(|s| !s.name.starts_with("approach-")) {
        let beyond_reach =
            matches!(scenarios.iter().find(|t| t.name == s.name).unwrap().expect, Expect::Rest { .. });
        assert_eq!(s.passed, beyond_reach, "{}: {}", s.name, s.message);
    }
    assert_eq!(report.passed, 2, "only the two goals beyond reach");
}

#[dual_test]
fn the_readme_shows_the_one_criteria_table() {
    let readme = include_str!("../../../README.md");
    let begin = "<!-- grading-criteria:begin -->\n| criterion | value | meaning |\n|---|---|---|\n";
    let start = readme.find(begin).expect("README has the criteria table's markers") + begin.len();
    let end = readme[start..].find("<!-- grading-criteria:end -->").expect("and its end marker") + start;
    let expected: String = CRITERIA
        .rows()
        .iter()
        .map(|(criterion, value, meaning)| format!("| {criterion} | {value} | {meaning} |\n"))
        .collect();
    assert_eq!(
        &readme[start..end],
        expected,
        "README's criteria table differs from CRITERIA; it should read:\n{expected}"
    );
}
