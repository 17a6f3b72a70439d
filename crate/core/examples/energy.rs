//! Prints the energy drift of 10 s of free motion with gravity compensated (τ = G) under the simulator's
//! semi-implicit Euler integrator, at several servo rates (`cargo xtask bench` runs it).
use puma_core::model::dynamics::{gravity_torque, mass_matrix_with_rotors};
use puma_core::model::puma560::{Q_MAX, Q_MIN};
use puma_core::model::tick::Dynamics;
use puma_core::sim::{State, integrate};
use puma_core::{Joints, Kinematics};

fn kinetic(s: &State) -> f64 {
    0.5 * s.dq.dot(&(mass_matrix_with_rotors(&Kinematics::new(&s.q)) * s.dq))
}

fn main() {
    let qd0s = [
        ("slow", Joints::new(0.05, -0.04, 0.03, -0.1, 0.12, -0.1)),
        ("medium", Joints::new(0.1, -0.08, 0.06, 0.12, 0.1, 0.3)),
    ];
    for (name, qd0) in qd0s {
        for rate in [500.0, 1000.0, 4000.0] {
            let mut s = State { q: Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2), dq: qd0, time: 0.0 };
            let e0 = kinetic(&s);
            let (mut worst, mut stop) = (0.0f64, false);
            for _ in 0..(10.0 * rate) as usize {
                let d = Dynamics::new(&s.q, &s.dq, true);
                s = integrate(&s, &d, &gravity_torque(&d.kin), 1.0 / rate).unwrap();
                worst = worst.max(((kinetic(&s) - e0) / e0).abs());
                stop |= (0..6).any(|i| s.q[i] > Q_MAX[i] || s.q[i] < Q_MIN[i]);
            }
            let note = if stop {
                " (touched a joint stop, whose damping dissipates: not integrator error)"
            } else {
                ""
            };
            println!(
                "{name:6} {rate:5} Hz: E0 {e0:.4e} J, relative drift at 10 s {:+.2e}, worst {worst:.2e}{note}",
                (kinetic(&s) - e0) / e0
            );
        }
    }
}
