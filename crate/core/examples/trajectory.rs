//! Prints, as JSON, the joint angles every 250 ticks of three 5 s scenarios run natively, so that the
//! Node API tests can check that the wasm build gives the same trajectory (`tests/api/determinism`).
//! The calls mirror `tests/api/lab-determinism.test.mjs` exactly.

use puma_core::control::modes::Mode;
use puma_core::{Joints, Lab, Settings, Vec3};

fn run(mode: Mode) -> Vec<Vec<f64>> {
    let mut lab = Lab::new(Settings::default()).expect("defaults are valid");
    lab.reset(Some(Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2))).expect("within limits");
    lab.set_mode(mode);
    match mode {
        Mode::JGoto => lab.set_joint_goal(Joints::new(0.65, -0.45, 0.85, 0.15, -1.05, 0.55)).expect("valid"),
        _ => lab.set_goal(Vec3::new(0.45, 0.05, 0.55), Some([0.9, 0.1, 0.3, -0.2])).expect("valid"),
    }
    (0..20)
        .map(|_| {
            lab.step(250).expect("valid");
            lab.state().q.iter().copied().collect()
        })
        .collect()
}

fn main() {
    let scenarios: Vec<String> = [Mode::Goto, Mode::Track, Mode::JGoto]
        .into_iter()
        .map(|mode| {
            let rows: Vec<String> = run(mode)
                .iter()
                .map(|q| format!("[{}]", q.iter().map(|x| format!("{x:e}")).collect::<Vec<_>>().join(",")))
                .collect();
            format!("\"{}\":[{}]", mode.name(), rows.join(","))
        })
        .collect();
    println!("{{{}}}", scenarios.join(","));
}
