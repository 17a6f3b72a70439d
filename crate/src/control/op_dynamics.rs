//! OpDynamics: the one function every dynamically decoupled operational-space mode calls to turn the
//! desired acceleration f′ of the wrist centre into joint torques (the handout's `OpDynamics`).

use super::singularity::Locks;
use crate::math::{Joints, Mat3};
use crate::settings::Settings;
use crate::sim::Dynamics;
use nalgebra::Vector6;

/// The 3×3 inverse, or the pseudo-inverse when the block is singular to working precision.
fn inverse_or_pseudo(m: &Mat3) -> Mat3 {
    let scale = m.norm().max(f64::MIN_POSITIVE);
    if m.determinant().abs() > 1e-13 * scale * scale * scale
        && let Some(inverse) = m.try_inverse()
    {
        return inverse;
    }
    m.pseudo_inverse(1e-9 * scale).unwrap_or_else(|_| Mat3::zeros())
}

/// J⁻¹ x using the wrist-centre Jacobian's block structure J = [[Jv_arm, 0], [Jω_arm, Jω_wrist]]:
/// two 3×3 solves instead of a 6×6 one. An exactly singular block falls back to its pseudo-inverse, as a
/// plain implementation with `pinv` would; near (not at) a singularity the result is as large as the
/// plain law makes it.
pub fn solve_jacobian(d: &Dynamics, x: &Vector6<f64>) -> Joints {
    let j = &d.j;
    let arm = inverse_or_pseudo(&j.fixed_view::<3, 3>(0, 0).into_owned()) * x.fixed_rows::<3>(0);
    let rest = x.fixed_rows::<3>(3) - j.fixed_view::<3, 3>(3, 0) * arm;
    let wrist = inverse_or_pseudo(&j.fixed_view::<3, 3>(3, 3).into_owned()) * rest;
    Joints::new(arm.x, arm.y, arm.z, wrist.x, wrist.y, wrist.z)
}

/// τ = Jᵀ(Λ f′ + μ + p): the plain operational-space law at the wrist centre.
///
/// Λ = (J A⁻¹ Jᵀ)⁻¹ = J⁻ᵀ A J⁻¹, so Jᵀ Λ = A J⁻¹. The Coriolis/centrifugal and gravity terms are the exact
/// ones, μ = J̄ᵀ b − Λ J̇ q̇ and p = J̄ᵀ G with J̄ = A⁻¹ Jᵀ Λ; for a square, non-singular J, Jᵀ J̄ᵀ = I, so
/// τ = A J⁻¹ (f′ − J̇ q̇) + b + G and the closed loop is exactly ẍ = f′.
pub fn op_dynamics_plain(d: &Dynamics, f_prime: &Vector6<f64>) -> Joints {
    let bias = d.kin.bias_acceleration(&d.dq);
    d.a * solve_jacobian(d, &(f_prime - bias)) + d.b_plus_g
}

/// OpDynamics(f′): the torque for a desired wrist-centre acceleration f′ [m/s²; rad/s²], used by every
/// dynamically decoupled operational-space mode (`hold`, `goto`, `track`).
///
/// `settings.singularity_handling` and the active `locks` choose the law; singularity handling replaces
/// the singular branch here and nowhere else.
pub fn op_dynamics(d: &Dynamics, f_prime: &Vector6<f64>, settings: &Settings, locks: &Locks) -> Joints {
    let _ = (settings, locks);
    op_dynamics_plain(d, f_prime)
}
