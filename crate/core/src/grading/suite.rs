//! The grading suite: every singular and approach preset, and a seeded set of random starts inside each
//! lock and each combination of locks, each with a reachable goal.
//!
//! A random scenario for a lock set starts with the functions of exactly those locks between 20 % and
//! 80 % of their bound (inside the band, never on the exact singularity, where the plain law's
//! pseudo-inverse fallback would hide its failure) and every other lock outside its blend band. Its goal is
//! the pose of a configuration within the joint limits (so it is reachable), up to 0.5 rad per joint from
//! the start and outside every blend band: a goal inside a band is reached along its singular direction
//! only by the escape's slow approach, which `crate/core/tests/in_band_goals.rs` pins separately. A start
//! whose very first tick (the goto's step in desired velocity from rest) already asks the lab's own
//! solution for more than the torque limits is drawn again: the scenario is about the lock, not that kick.
//! Last, a draw is kept only if the lab's own solution passes it, so that every scenario is known to be
//! feasible within the criteria (a goal the joint limits keep out of reach in time would fail everyone):
//! over seeds 1–100 with 5 per set, that rejects 1 draw in 3500.

use super::grade::run_scenario;
use crate::control::Pose;
use crate::control::detection::Locks;
use crate::control::modes::Mode;
use crate::control::orientation::orientation_error;
use crate::lab::Lab;
use crate::math::Joints;
use crate::model::kinematics::Kinematics;
use crate::model::puma560::{Q_MAX, Q_MIN, elbow_straight_angle};
use crate::model::singularity_functions::{SingularityFunctions, head_lock_q2};
use crate::model::workspace::{nearest_reachable, reachable};
use crate::presets::{Preset, presets};
use crate::settings::{BLEND_BAND, Settings, SingularityBound};

/// What a scenario asks of the arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Expect {
    /// Reach the goal (within the criteria's tolerances) and stay there.
    Reach,
    /// The goal is beyond reach: come to rest as near to it as the arm can, `least_error` \[m\] away (the
    /// distance from the goal to the nearest reachable point).
    Rest { least_error: f64 },
}

/// One graded scenario: reset to `q0`, `goto` mode, goal `goal`, run for the criteria's time.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub name: String,
    pub description: String,
    /// The start \[rad\].
    pub q0: Joints,
    /// The goal of `goto` (wrist centre, base frame).
    pub goal: Pose,
    pub expect: Expect,
}

/// Which random scenarios the suite holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SuiteOptions {
    /// The seed of the random starts and goals (the same seed gives the same suite everywhere).
    pub seed: u64,
    /// How many random scenarios per lock set (7 sets: each lock alone, each pair, all three).
    pub random: usize,
}

impl Default for SuiteOptions {
    /// Seed 1, two random scenarios per lock set: 14 random scenarios next to the 12 presets.
    fn default() -> Self {
        Self { seed: 1, random: 2 }
    }
}

/// The most random scenarios per lock set (so that a suite always grades in reasonable time).
pub const MAX_RANDOM: usize = 20;

/// The seven non-empty lock sets, in the suite's order, with their names.
pub const LOCK_SETS: [(&str, Locks); 7] = [
    ("head", Locks { head: true, elbow: false, wrist: false }),
    ("elbow", Locks { head: false, elbow: true, wrist: false }),
    ("wrist", Locks { head: false, elbow: false, wrist: true }),
    ("head-elbow", Locks { head: true, elbow: true, wrist: false }),
    ("head-wrist", Locks { head: true, elbow: false, wrist: true }),
    ("elbow-wrist", Locks { head: false, elbow: true, wrist: true }),
    ("all-three", Locks { head: true, elbow: true, wrist: true }),
];

/// The presets of the suite: those that start in a lock or approach one (every preset but the control
/// case, far from every singularity).
fn selected_presets() -> impl Iterator<Item = Preset> {
    let bound = Settings::default().singularity_bound;
    presets().into_iter().filter(move |p| {
        let in_lock = Locks::detect(&SingularityFunctions::new(&p.q0), &bound).count() > 0;
        in_lock || p.name.starts_with("approach-")
    })
}

fn from_preset(p: Preset) -> Scenario {
    Scenario {
        name: p.name.into(),
        description: p.description.into(),
        q0: p.q0,
        goal: p.goal,
        expect: expectation(&p.q0, &p.goal),
    }
}

/// The suite: the presets that start in a lock or approach one, then `options.random` random scenarios
/// per lock set.
pub fn suite(options: &SuiteOptions) -> Vec<Scenario> {
    let mut scenarios: Vec<Scenario> = selected_presets().map(from_preset).collect();
    for set in 0..LOCK_SETS.len() {
        scenarios.extend((0..options.random).map(|index| random_scenario(options.seed, set, index)));
    }
    scenarios
}

/// Reach a reachable goal; rest as near as possible to one beyond reach (joint limits aside).
fn expectation(q0: &Joints, goal: &Pose) -> Expect {
    if reachable(&goal.position) {
        Expect::Reach
    } else {
        let nearest = nearest_reachable(&goal.position, q0[0], 0.0);
        Expect::Rest { least_error: (goal.position - nearest).norm() }
    }
}

/// SplitMix64: a tiny, seeded, platform-independent generator (the same numbers natively and in wasm).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// Uniform in ±[lo, hi).
    fn signed(&mut self, lo: f64, hi: f64) -> f64 {
        let x = self.range(lo, hi);
        if self.next_u64() & 1 == 0 { x } else { -x }
    }
}

/// |f| of each lock at `q` against `bound`, as fractions of the bound.
fn fractions(q: &Joints, bound: &SingularityBound) -> [f64; 3] {
    let f = SingularityFunctions::new(q);
    [f.head.abs() / bound.head, f.elbow.abs() / bound.elbow, f.wrist.abs() / bound.wrist]
}

fn within_limits(q: &Joints, margin: f64) -> bool {
    (0..6).all(|i| (Q_MIN[i] + margin..=Q_MAX[i] - margin).contains(&q[i]))
}

/// A start with exactly `locks` set, each lock's function at 20–80 % of its bound.
fn draw_start(rng: &mut Rng, locks: &Locks, bound: &SingularityBound) -> Joints {
    let wanted = [locks.head, locks.elbow, locks.wrist];
    loop {
        let mut q = Joints::from_fn(|i, _| rng.range(Q_MIN[i], Q_MAX[i]) * 0.7);
        if locks.elbow {
            q[2] = elbow_straight_angle() + rng.signed(0.02, 0.2);
        }
        if locks.head {
            q[1] = head_lock_q2(q[2]) + rng.signed(0.01, 0.12);
        }
        if locks.wrist {
            q[4] = rng.signed(0.02, 0.14);
        }
        let f = fractions(&q, bound);
        let fits =
            (0..3).all(|k| if wanted[k] { (0.2..=0.8).contains(&f[k]) } else { f[k] > 1.0 + BLEND_BAND });
        if fits && within_limits(&q, 0.15) {
            return q;
        }
    }
}

/// A goal configuration up to 0.5 rad per joint from `q0`, within the limits and outside every blend band.
fn draw_target(rng: &mut Rng, q0: &Joints, bound: &SingularityBound) -> Joints {
    loop {
        let t = Joints::from_fn(|i, _| (q0[i] + rng.range(-0.4, 0.4)).clamp(Q_MIN[i] + 0.2, Q_MAX[i] - 0.2));
        if fractions(&t, bound).iter().all(|&f| f > 1.0 + BLEND_BAND) {
            return t;
        }
    }
}

/// Whether the lab's own first goto tick from `q0` toward `goal` stays within the torque limits.
fn first_tick_within_limits(q0: &Joints, goal: &Pose) -> bool {
    let mut lab = Lab::new(Settings::default()).unwrap_or_else(|_| panic!("default settings are valid"));
    let started = lab.reset(Some(*q0)).is_ok() && {
        lab.set_mode(Mode::Goto);
        lab.set_goal_pose(*goal).is_ok()
    };
    started && lab.step(1) == Ok(1) && lab.state().torque_ratio_peak <= 1.0
}

/// The `index`-th random scenario of lock set number `set`; its own generator, so that it does not depend
/// on how many others the suite draws.
fn random_scenario(seed: u64, set: usize, index: usize) -> Scenario {
    let (set_name, locks) = &LOCK_SETS[set];
    let bound = Settings::default().singularity_bound;
    let mut rng = Rng(seed.wrapping_mul(0x1000_0000_01B3) ^ ((set as u64) << 32 | index as u64));
    loop {
        let q0 = draw_start(&mut rng, locks, &bound);
        let target = draw_target(&mut rng, &q0, &bound);
        let goal = Pose::of(&Kinematics::new(&target));
        if !first_tick_within_limits(&q0, &goal) {
            continue;
        }
        let start = Pose::of(&Kinematics::new(&q0));
        let distance = (goal.position - start.position).norm();
        let turn = orientation_error(&goal.orientation, &start.orientation).norm();
        let inside: Vec<String> = ["head", "elbow", "wrist"]
            .iter()
            .zip([locks.head, locks.elbow, locks.wrist])
            .zip(fractions(&q0, &bound))
            .filter(|((_, on), _)| *on)
            .map(|((name, _), f)| format!("{name} at {:.0} % of its bound", f * 100.0))
            .collect();
        let scenario = Scenario {
            name: format!("random-{set_name}-{}", index + 1),
            description: format!(
                "Random start (seed {seed}) with {}; a reachable goal {:.0} cm away, turned {:.0}°",
                inside.join(", "),
                distance * 100.0,
                turn.to_degrees()
            ),
            q0,
            goal,
            expect: Expect::Reach,
        };
        // The witness: the lab's own solution must pass it (see the module's documentation).
        if run_scenario(&scenario, None).passed {
            return scenario;
        }
    }
}

/// The names of the suite's scenarios, in order, without drawing any (cheap).
pub fn scenario_names(options: &SuiteOptions) -> Vec<String> {
    let mut names: Vec<String> = selected_presets().map(|p| p.name.to_string()).collect();
    for (set_name, _) in &LOCK_SETS {
        names.extend((1..=options.random).map(|i| format!("random-{set_name}-{i}")));
    }
    names
}

/// The scenario called `name` in the suite of `options` (drawing only that one), if the suite has it.
pub fn find_scenario(options: &SuiteOptions, name: &str) -> Option<Scenario> {
    if let Some(preset) = selected_presets().find(|p| p.name == name) {
        return Some(from_preset(preset));
    }
    let rest = name.strip_prefix("random-")?;
    let (set_name, index) = rest.rsplit_once('-')?;
    let set = LOCK_SETS.iter().position(|(n, _)| *n == set_name)?;
    let index: usize = index.parse().ok()?;
    (1..=options.random).contains(&index).then(|| random_scenario(options.seed, set, index - 1))
}
