//! The reference trajectory's scenario: a 2 s `goto` whose wrist turns through the wrist lock (q5 from
//! +0.3 to −0.3 rad through 0), with default settings (singularity handling on, blended).
//!
//! Shared by the example that writes the committed file (`examples/reference_trajectory.rs`) and by the
//! test that compares native and wasm runs against it (`tests/reference_trajectory.rs`). Regenerate the file
//! after a deliberate change of behaviour with
//! `cargo run -p puma-core --example reference_trajectory > crate/core/tests/data/goto-through-wrist-lock.csv`.

#![allow(dead_code)]

use puma_core::control::Pose;
use puma_core::control::modes::Mode;
use puma_core::model::kinematics::Kinematics;
use puma_core::{Joints, Lab, Settings};

/// Simulated ticks at the default 1 kHz servo rate (2 s).
pub const TICKS: u32 = 2000;
/// One row every this many ticks.
pub const EVERY: u32 = 10;
/// The CSV header: the tick, the joint angles [rad], then the three lock flags (0 or 1).
pub const HEADER: &str = "tick,q1,q2,q3,q4,q5,q6,head,elbow,wrist";

/// The start [rad]: away from the head and elbow locks, the wrist bent by +0.3 rad (outside its band).
pub fn start() -> Joints {
    Joints::new(0.3, -0.8, 1.2, 0.5, 0.3, 0.2)
}

/// The goal configuration [rad]: the same arm with the wrist bent the other way, so the wrist centre stays
/// put and the hand turns about the joint-5 axis through q5 = 0.
pub fn goal() -> Joints {
    Joints::new(0.3, -0.8, 1.2, 0.5, -0.3, 0.2)
}

/// One sampled tick: the tick number, q [rad], and the head, elbow and wrist flags.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub tick: u32,
    pub q: [f64; 6],
    pub locks: [bool; 3],
}

/// Runs the scenario and samples it: the start, then every `EVERY` ticks up to `TICKS`.
pub fn run() -> Vec<Row> {
    let mut lab = Lab::new(Settings::default()).expect("defaults are valid");
    lab.reset(Some(start())).expect("within limits");
    lab.set_mode(Mode::Goto);
    lab.set_goal_pose(Pose::of(&Kinematics::new(&goal()))).expect("a reachable goal");
    let sample = |lab: &Lab, tick| {
        let state = lab.state();
        let l = state.singularities;
        Row { tick, q: core::array::from_fn(|i| state.q[i]), locks: [l.head, l.elbow, l.wrist] }
    };
    let mut rows = vec![sample(&lab, 0)];
    for k in 1..=TICKS / EVERY {
        lab.step(EVERY).expect("valid");
        rows.push(sample(&lab, k * EVERY));
    }
    rows
}

/// The rows as CSV, with the header; `{:e}` prints the shortest text that parses back to the same f64.
pub fn to_csv(rows: &[Row]) -> String {
    let mut out = format!("{HEADER}\n");
    for row in rows {
        let q: Vec<String> = row.q.iter().map(|x| format!("{x:e}")).collect();
        let locks: Vec<&str> = row.locks.iter().map(|&on| if on { "1" } else { "0" }).collect();
        out += &format!("{},{},{}\n", row.tick, q.join(","), locks.join(","));
    }
    out
}

/// Parses what `to_csv` wrote.
pub fn from_csv(text: &str) -> Vec<Row> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(HEADER), "the reference file's header");
    lines
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), 10, "a reference row has 10 fields: {line}");
            let number = |i: usize| fields[i].parse::<f64>().unwrap_or_else(|e| panic!("{line}: {e}"));
            Row {
                tick: fields[0].parse().unwrap_or_else(|e| panic!("{line}: {e}")),
                q: core::array::from_fn(|i| number(i + 1)),
                locks: core::array::from_fn(|i| fields[7 + i] == "1"),
            }
        })
        .collect()
}
