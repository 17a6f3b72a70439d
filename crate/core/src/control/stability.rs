//! Discrete stability of the undecoupled PD laws at the servo rate, and the gain scale that keeps them
//! stable.
//!
//! The modes without dynamic decoupling (njhold, njgoto, nhold, ngoto) apply their gains as torques
//! [N·m/rad, N·m·s/rad] or forces [N/m, N·s/m] straight to the arm, so the loop each joint (or
//! operational axis) sees is I q̈ = −kp q − kv q̇ with the arm's own inertia I. Integrated by semi-implicit
//! Euler at period dt, with a = kv·dt/I and b = kp·dt²/I, one tick maps (q, q̇·dt) by
//!
//! ```text
//! [1 − b   1 − a]
//! [ −b     1 − a]      trace 2 − a − b, determinant 1 − a,
//! ```
//!
//! and Jury's test for z² − (2 − a − b) z + (1 − a) says the loop is stable exactly when 0 < a < 2,
//! b > 0 and 2a + b < 4. Without the rotors, joint 6 weighs about 4e-5 kg·m², so the default kv = 40 at
//! 1 kHz gives a ≈ 1000: the loop explodes within milliseconds. The lab keeps such a loop stable by
//! scaling that joint's (or axis's) kp and kv together by s = min(1, MARGIN / (2a + b)), which keeps
//! kp/kv (the gotos' desired rate) and uses at most half of the stability bound: with the scaled gains
//! 2a + b ≤ 2. It is the same as the law acting on an inertia floor of I/s. The decoupled modes
//! multiply by A (or Λ) and see I = 1, where the ranges of kp and kv keep 2a + b below 1.8.
//!
//! For joint i, I is the smallest inertia the joint can show, 1/(A⁻¹)ᵢᵢ (the other joints moving
//! freely). The operational axes are too coupled for one axis at a time (the three wrist joints share
//! the rotation): `stable_op_gains` takes the largest eigenvalue of each 3-axis block instead.

use crate::math::{Jacobian, Joints};
use crate::model::tick::Dynamics;
use crate::push::Push;
use nalgebra::{Matrix3, Vector6};

/// The most of Jury's bound 2a + b < 4 the scaled gains use.
pub const MARGIN: f64 = 2.0;

/// The factor in (0, 1] by which a PD loop with gains `kp`, `kv` on inertia `inertia` is scaled to keep
/// 2a + b ≤ `MARGIN` at period `dt` (1 when it already does, or when the inertia is infinite).
pub fn gain_scale(kp: f64, kv: f64, inertia: f64, dt: f64) -> f64 {
    let load = (2.0 * kv * dt + kp * dt * dt) / inertia;
    if load > MARGIN { MARGIN / load } else { 1.0 }
}

/// The smallest inertia of each joint, 1/(A⁻¹)ᵢᵢ [kg·m²].
pub fn joint_inertias(d: &Dynamics) -> Joints {
    let a_inv = d.solve_a_matrix(&Jacobian::identity());
    Joints::from_fn(|i, _| 1.0 / a_inv[(i, i)])
}

/// The operational gains of the undecoupled op modes (nhold, ngoto), scaled to keep their loop stable.
///
/// The wrist centre's translation and rotation are each a 3-axis loop ẍ = Λ⁻¹ f with Λ⁻¹ = J A⁻¹ Jᵀ,
/// strongly coupled across axes (the three wrist joints share the rotation), so each block's loads are
/// the largest eigenvalues of Kv^½ Λ⁻¹ Kv^½ (for a) and Kp^½ Λ⁻¹ Kp^½ (for b), and the block's six gains
/// are scaled together.
pub fn stable_op_gains(
    d: &Dynamics,
    kp: &Vector6<f64>,
    kv: &Vector6<f64>,
    dt: f64,
) -> (Vector6<f64>, Vector6<f64>) {
    let lambda_inv = d.j * d.solve_a_matrix(&d.j.transpose());
    let mut scale = Vector6::repeat(1.0);
    for start in [0, 3] {
        let block = lambda_inv.fixed_view::<3, 3>(start, start).into_owned();
        let largest = |gains: &Vector6<f64>| {
            let root = Matrix3::from_diagonal(&gains.fixed_rows::<3>(start).map(f64::sqrt));
            (root * block * root).symmetric_eigenvalues().max()
        };
        let load = 2.0 * largest(kv) * dt + largest(kp) * dt * dt;
        if load > MARGIN {
            scale.fixed_rows_mut::<3>(start).fill(MARGIN / load);
        }
    }
    (kp.component_mul(&scale), kv.component_mul(&scale))
}

/// `kp` and `kv` with each coordinate scaled by `gain_scale` on `inertia`; unchanged, bit for bit, where
/// the loop is already within the margin.
pub fn stable_gains(
    kp: &Vector6<f64>,
    kv: &Vector6<f64>,
    inertia: &Vector6<f64>,
    dt: f64,
) -> (Vector6<f64>, Vector6<f64>) {
    let scale = Vector6::from_fn(|i, _| gain_scale(kp[i], kv[i], inertia[i], dt));
    (kp.component_mul(&scale), kv.component_mul(&scale))
}

/// The push spring's stiffness [N/m], scaled where its loop would be unstable at period `dt`.
///
/// The spring acts on the joints as K = k J_pᵀJ_p with damping `push::DAMPING_TIME` · K, proportional to
/// it, so its modes are exactly those of J_p A⁻¹ J_pᵀ (the inverse of the grabbed point's effective mass):
/// the largest eigenvalue λ gives a = DAMPING_TIME·k·λ·dt and b = k·λ·dt². Grabbing the hand with the
/// rotor inertia off at the largest stiffness would otherwise explode (a ≈ 8).
pub fn stable_push_stiffness(d: &Dynamics, push: &Push, stiffness: f64, dt: f64) -> f64 {
    let p = push.point_in_base(&d.kin);
    // J_pᵀ in the first three columns of a 6×6 (the rest zero), so that A's factor solves it as it is.
    let j_p_t = Jacobian::from_fn(|j, axis| {
        if j < push.link && axis < 3 {
            d.kin.z_in_base(j).cross(&(p - d.kin.origin_in_base(j)))[axis]
        } else {
            0.0
        }
    });
    let inverse_mass = (j_p_t.transpose() * d.solve_a_matrix(&j_p_t)).fixed_view::<3, 3>(0, 0).into_owned();
    let lambda = inverse_mass.symmetric_eigenvalues().max();
    let k = stiffness * lambda;
    stiffness * gain_scale(k, crate::push::DAMPING_TIME * k, 1.0, dt)
}
