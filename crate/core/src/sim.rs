//! The simulator: state (q, q̇, t), the model quantities of one servo tick, forward dynamics
//! q̈ = A⁻¹(τ − b − G), semi-implicit Euler integration, joint stops, and the divergence guard.
//!
//! Pipeline per tick (MuJoCo's order): position and velocity stage (`model::tick::Dynamics::new`:
//! kinematics, J, A, its Cholesky factor, b + G), control (the caller's τ), actuation (torque clamp),
//! acceleration (A⁻¹ with the joint-stop torques), integration. The controller and the integrator share
//! one `Dynamics`, so A, b, G and J are computed once per tick.

use crate::math::{Joints, MassMatrix};
use crate::model::puma560::{DOF, Q_MAX, Q_MIN, TORQUE_LIMITS};
use crate::model::tick::Dynamics;

/// The arm's state: joint angles \[rad\], rates [rad/s] and simulated time \[s\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    pub q: Joints,
    pub dq: Joints,
    pub time: f64,
}

/// Natural frequency of the joint stops [rad/s]: stiff next to the controller (√400 = 20 rad/s), and
/// ω·dt = 0.15 at 1 kHz, well inside semi-implicit Euler's stability limit of 2.
const STOP_FREQUENCY: f64 = 150.0;
/// How far past a limit the hard clamp allows a joint \[rad\] (1°): the documented worst case.
pub const STOP_MARGIN: f64 = core::f64::consts::PI / 180.0;
/// Joint rates above this are taken as divergence [rad/s] (the PUMA's own maximum is about 4 rad/s).
pub const MAX_RATE: f64 = 100.0;

/// A commanded torque this many times the larger of the joint's set limit and the PUMA's own motor limit
/// is taken as divergence: no law of the lab asks for it short of a numerical blow-up (the plain law
/// near a lock peaks at about 2900× before it diverges by rate; a blown-up link replay reached 1e8×).
pub const ABSURD_TORQUE_RATIO: f64 = 1e4;

/// Refuses a tick whose commanded torque `tau_commanded` [N·m] is absurd: above `ABSURD_TORQUE_RATIO`
/// times the larger of `limits` and the motors' own `TORQUE_LIMITS`, or not finite. `time` is the time
/// the tick would reach \[s\].
pub fn check_command(tau_commanded: &Joints, limits: &Joints, time: f64) -> Result<(), Divergence> {
    for i in 0..DOF {
        // `limits[i].max(TORQUE_LIMITS[i])` as a comparison (the same value, NaN included, as the constant is
        // a number): `f64::max` is a call to `fmax` in wasm.
        let larger = if limits[i] > TORQUE_LIMITS[i] { limits[i] } else { TORQUE_LIMITS[i] };
        let ceiling = ABSURD_TORQUE_RATIO * larger;
        let tau = tau_commanded[i];
        if tau.is_nan() || tau.abs() > ceiling {
            return Err(Divergence {
                message: format!(
                    "the simulation diverged at t = {time:.3} s: joint {} was commanded τ = {tau:.4e} N·m, over \
                     {ABSURD_TORQUE_RATIO:.0e} × its limit ({ceiling:.4e} N·m); stepping stopped, the last good \
                     state is kept (reset to go on)",
                    i + 1,
                ),
            });
        }
    }
    Ok(())
}

/// The torque of the joint stops: a critically damped spring beyond each limit, scaled by the joint's
/// own inertia A_ii so that every joint's stop has the same natural frequency [N·m].
pub fn joint_stop_torque(state: &State, a: &MassMatrix, servo_rate: f64) -> Joints {
    // `STOP_FREQUENCY.min(0.3 * servo_rate)` without the call to `fmin` it is in wasm.
    let omega = if 0.3 * servo_rate < STOP_FREQUENCY { 0.3 * servo_rate } else { STOP_FREQUENCY };
    // `core::array::from_fn`, not nalgebra's `from_fn`, whose generic iterator path is not inlined in wasm.
    Joints::from(core::array::from_fn(|i| {
        let (q, dq) = (state.q[i], state.dq[i]);
        let beyond = if q > Q_MAX[i] {
            q - Q_MAX[i]
        } else if q < Q_MIN[i] {
            q - Q_MIN[i]
        } else {
            return 0.0;
        };
        let inertia = a[(i, i)];
        // Damp only the motion that goes further in, so the stop never pulls the joint back in.
        let inward = if beyond * dq > 0.0 { dq } else { 0.0 };
        -inertia * omega * omega * beyond - 2.0 * inertia * omega * inward
    }))
}

/// Why a tick was refused: the figures that made the state absurd.
#[derive(Clone, Debug, PartialEq)]
pub struct Divergence {
    pub message: String,
}

/// Advances `state` by `dt` under the applied torque `tau` (semi-implicit Euler: q̇ first, then q with the
/// new q̇). Returns the new state, or the divergence that would have happened (the state is not changed).
pub fn integrate(state: &State, dynamics: &Dynamics, tau: &Joints, dt: f64) -> Result<State, Divergence> {
    let stop = joint_stop_torque(state, &dynamics.a, 1.0 / dt);
    let qdd = dynamics.solve_a(&(tau + stop - dynamics.b_plus_g));
    let mut dq = state.dq + qdd * dt;
    let mut q = state.q + dq * dt;
    // The hard clamp: the stop's spring should keep q within STOP_MARGIN; this guarantees it.
    for i in 0..DOF {
        if q[i] > Q_MAX[i] + STOP_MARGIN {
            q[i] = Q_MAX[i] + STOP_MARGIN;
            dq[i] = dq[i].min(0.0);
        } else if q[i] < Q_MIN[i] - STOP_MARGIN {
            q[i] = Q_MIN[i] - STOP_MARGIN;
            dq[i] = dq[i].max(0.0);
        }
    }
    let time = state.time + dt;
    for i in 0..DOF {
        if !(tau[i].is_finite() && qdd[i].is_finite() && dq[i].is_finite() && q[i].is_finite())
            || dq[i].abs() > MAX_RATE
        {
            return Err(Divergence {
                message: format!(
                    "the simulation diverged at t = {time:.3} s: joint {} had τ = {:.4e} N·m, q̈ = {:.4e} rad/s², \
                     q̇ = {:.4e} rad/s (limit {MAX_RATE} rad/s); stepping stopped, the last good state is kept \
                     (reset to go on)",
                    i + 1,
                    tau[i],
                    qdd[i],
                    dq[i]
                ),
            });
        }
    }
    Ok(State { q, dq, time })
}
