//! The pass criteria of the grader, in one table: `CRITERIA`. The README, the page and `cargo xtask grade`
//! all show these numbers; nothing else decides a pass.
//!
//! They are the scenario table's (`cargo xtask scenarios`): a goal is reached when the wrist centre stays
//! within 5 mm and 2° of it from some time until the end of an 8 s run.

/// What a scenario must show to pass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Criteria {
    /// How long each scenario runs \[s\] (simulated, at the default 1 kHz servo rate).
    pub seconds: f64,
    /// A goal is reached while the wrist centre is this close to its position \[m\].
    pub position_tolerance: f64,
    /// … and this close to its orientation (the rotation angle between them) \[rad\].
    pub angle_tolerance: f64,
    /// The handout's basic test: the largest |τ_commanded,i| / limit_i over the run, with the torque limit
    /// switch off, may not exceed this \[1\].
    pub torque_ratio_max: f64,
    /// For a goal beyond reach: at the end every joint rate is below this (the arm is at rest) [rad/s].
    pub rest_speed: f64,
    /// For a goal beyond reach: the final position error may exceed the least possible one (the distance
    /// from the goal to the nearest reachable point) by at most this \[m\].
    pub rest_margin: f64,
}

/// The grader's criteria (one table; see the README's "Grading" section).
pub const CRITERIA: Criteria = Criteria {
    seconds: 8.0,
    position_tolerance: 0.005,
    angle_tolerance: 2.0 * core::f64::consts::PI / 180.0,
    torque_ratio_max: 1.0,
    rest_speed: 0.01,
    rest_margin: 0.01,
};

impl Criteria {
    /// The table as rows (criterion, value with its unit, what it means), for the README, the page and the
    /// instructor's grader.
    pub fn rows(&self) -> Vec<(&'static str, String, &'static str)> {
        vec![
            ("run time", format!("{} s", self.seconds), "each scenario runs this long from rest, goto mode"),
            (
                "goal reached",
                format!(
                    "{} mm and {}°",
                    self.position_tolerance * 1e3,
                    self.angle_tolerance.to_degrees().round()
                ),
                "the wrist centre stays this close to the goal from some time to the end of the run",
            ),
            (
                "basic test",
                format!("peak torque ratio ≤ {}", self.torque_ratio_max),
                "the largest abs(τ commanded) / torque limit over joints and ticks, with the torque limit off",
            ),
            ("no divergence", "none".into(), "the run never diverges and never stops on a fault in the code"),
            (
                "goal beyond reach: at rest",
                format!("joint rates < {} rad/s", self.rest_speed),
                "every joint, at the end of the run (instead of reaching the goal)",
            ),
            (
                "goal beyond reach: as near as it can",
                format!("{} mm", self.rest_margin * 1e3),
                "final position error at most this above the distance to the nearest reachable point",
            ),
        ]
    }
}
