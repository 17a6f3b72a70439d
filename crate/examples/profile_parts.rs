use puma_lab::control::Pose;
use puma_lab::model::dynamics::*;
use puma_lab::sim::{Dynamics, State};
use puma_lab::{Joints, Kinematics};
use std::hint::black_box;
use std::time::Instant;

fn time<T>(name: &str, mut f: impl FnMut() -> T) {
    let n = 200_000;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        for _ in 0..n {
            black_box(f());
        }
        best = best.min(t.elapsed().as_secs_f64() / n as f64);
    }
    println!("{name:28} {:6.0} ns", best * 1e9);
}

fn main() {
    let q = black_box(Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2));
    let qd = black_box(Joints::new(0.5, -0.4, 0.3, -0.2, 0.6, -0.1));
    let kin = Kinematics::new(&q);
    let state = State { q, dq: qd, time: 0.0 };
    let d = Dynamics::new(&state, true);
    time("Kinematics::new", || Kinematics::new(black_box(&q)));
    time("jacobian", || black_box(&kin).jacobian());
    time("mass_matrix", || mass_matrix(black_box(&kin)));
    time("coriolis_and_gravity", || coriolis_and_gravity(black_box(&kin), &qd));
    time("gravity_torque", || gravity_torque(black_box(&kin)));
    time("cholesky (nalgebra)", || black_box(d.a).cholesky());
    time("solve_a", || black_box(&d).solve_a(&qd));
    time("bias_acceleration", || black_box(&kin).bias_acceleration(&qd));
    time("Pose::of", || Pose::of(black_box(&kin)));
    time("Dynamics::new", || Dynamics::new(black_box(&state), true));
}
