//! Prints the energy drift of 10 s of free motion (τ = G) for the integrator, at several servo rates.
use puma_lab::model::dynamics::{gravity_torque, mass_matrix_with_rotors};
use puma_lab::sim::{Dynamics, State, integrate};
use puma_lab::{Joints, Kinematics};

fn kinetic(s: &State) -> f64 {
    0.5 * s.dq.dot(&(mass_matrix_with_rotors(&Kinematics::new(&s.q)) * s.dq))
}

fn main() {
    let qd0s = [
        ("slow", Joints::new(0.05, -0.04, 0.03, -0.1, 0.12, -0.1)),
        ("wrist fast", Joints::new(0.05, -0.04, 0.03, -1.0, 0.8, -1.0)),
    ];
    for (name, qd0) in qd0s {
        for rate in [500.0, 1000.0, 4000.0] {
            let mut s = State { q: Joints::new(0.3, -0.8, 1.2, 0.5, -0.7, 0.2), dq: qd0, time: 0.0 };
            let e0 = kinetic(&s);
            let mut worst = 0.0f64;
            for _ in 0..(10.0 * rate) as usize {
                let d = Dynamics::new(&s, true);
                s = integrate(&s, &d, &gravity_torque(&d.kin), 1.0 / rate).unwrap();
                worst = worst.max(((kinetic(&s) - e0) / e0).abs());
            }
            println!("{name:10} {rate:5} Hz: E0 {e0:.4e} J, drift at 10 s {:+.2e}, worst {worst:.2e}", (kinetic(&s) - e0) / e0);
        }
    }
}
