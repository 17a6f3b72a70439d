//! OpDynamics (handout): the laws that turn the desired acceleration f′ of the wrist centre into joint
//! torques. The plain law, the handout's singular law for one set of locks (equations (1)–(3)) from a
//! given S and Γ0, and the blend of the laws across the lock bands. Which law runs at a tick, and where S
//! and Γ0 come from, is the `SingularityHandler`'s choice (`handler.rs`).

use super::detection::{Locks, Weights};
use super::get_nonsingular_selection::Selection;
use super::pseudo_inverse::pseudo_inverse;
use crate::math::{Jacobian, Joints, Mat3, Vec3};
use crate::model::cholesky::solve_padded;
use crate::model::tick::{Algorithms, Dynamics};
use nalgebra::{Matrix6, Vector6};

/// M⁻¹ b by cofactors (Cramer's rule), or M⁺ b when the block is singular to working precision
/// (|det M| ≤ 1e-13 ‖M‖³, compared squared so that no square root is taken).
fn solve_or_pseudo(m: &Mat3, b: &Vec3) -> Vec3 {
    // Cofactors of M; M⁻¹ = Cᵀ / det.
    let c00 = m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)];
    let c01 = m[(1, 2)] * m[(2, 0)] - m[(1, 0)] * m[(2, 2)];
    let c02 = m[(1, 0)] * m[(2, 1)] - m[(1, 1)] * m[(2, 0)];
    let det = m[(0, 0)] * c00 + m[(0, 1)] * c01 + m[(0, 2)] * c02;
    // `.max(f64::MIN_POSITIVE)` as a comparison (the same value, NaN included): `f64::max` is a call to
    // `fmax` in wasm.
    let norm_squared = m.norm_squared();
    let scale_squared = if norm_squared > f64::MIN_POSITIVE { norm_squared } else { f64::MIN_POSITIVE };
    if det * det > 1e-26 * scale_squared * scale_squared * scale_squared {
        let inv_det = 1.0 / det;
        let c10 = m[(0, 2)] * m[(2, 1)] - m[(0, 1)] * m[(2, 2)];
        let c11 = m[(0, 0)] * m[(2, 2)] - m[(0, 2)] * m[(2, 0)];
        let c12 = m[(0, 1)] * m[(2, 0)] - m[(0, 0)] * m[(2, 1)];
        let c20 = m[(0, 1)] * m[(1, 2)] - m[(0, 2)] * m[(1, 1)];
        let c21 = m[(0, 2)] * m[(1, 0)] - m[(0, 0)] * m[(1, 2)];
        let c22 = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
        return Vec3::new(
            (c00 * b.x + c10 * b.y + c20 * b.z) * inv_det,
            (c01 * b.x + c11 * b.y + c21 * b.z) * inv_det,
            (c02 * b.x + c12 * b.y + c22 * b.z) * inv_det,
        );
    }
    pseudo_inverse(m, 1e-9 * scale_squared.sqrt()) * b
}

/// J⁻¹ x using the wrist-centre Jacobian's block structure J = [[Jv_arm, 0], [Jω_arm, Jω_wrist]]:
/// two 3×3 solves instead of a 6×6 one. An exactly singular block falls back to its pseudo-inverse, as a
/// plain implementation with `pinv` would; near (not at) a singularity the result is as large as the
/// plain law makes it.
pub fn solve_jacobian(d: &Dynamics, x: &Vector6<f64>) -> Joints {
    let j = &d.j;
    // The blocks entry by entry (a view's `into_owned`, like `from_fn`, takes nalgebra's generic iterator
    // path, which wasm does not inline).
    let block = |row: usize, col: usize| {
        let at = |r: usize, c: usize| j[(row + r, col + c)];
        Mat3::new(at(0, 0), at(0, 1), at(0, 2), at(1, 0), at(1, 1), at(1, 2), at(2, 0), at(2, 1), at(2, 2))
    };
    let arm = solve_or_pseudo(&block(0, 0), &Vec3::new(x[0], x[1], x[2]));
    let rest = Vec3::new(x[3], x[4], x[5]) - block(3, 0) * arm;
    let wrist = solve_or_pseudo(&block(3, 3), &rest);
    Joints::new(arm.x, arm.y, arm.z, wrist.x, wrist.y, wrist.z)
}

/// τ = Jᵀ(Λ f′ + μ + p): the plain operational-space law at the wrist centre.
///
/// Λ = (J A⁻¹ Jᵀ)⁻¹ = J⁻ᵀ A J⁻¹, so Jᵀ Λ = A J⁻¹. The Coriolis/centrifugal and gravity terms are the exact
/// ones, μ = J̄ᵀ b − Λ J̇ q̇ and p = J̄ᵀ G with J̄ = A⁻¹ Jᵀ Λ; for a square, non-singular J, Jᵀ J̄ᵀ = I, so
/// τ = A J⁻¹ (f′ − J̇ q̇) + b + G and the closed loop is exactly ẍ = f′.
/// `bias` is J̇ q̇ (`Kinematics::bias_acceleration`), computed once per tick by the caller.
pub fn op_dynamics_plain(d: &Dynamics, f_prime: &Vector6<f64>, bias: &Vector6<f64>) -> Joints {
    d.a * solve_jacobian(d, &(f_prime - bias)) + d.b_plus_g
}

/// The reduced operational-space terms of equations (1) and (2) for one selection, padded to 6×6 past n′.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReducedDynamics {
    /// J_r = S J (1), with zero rows past n′.
    pub j_r: Matrix6<f64>,
    /// Λ_r = (J_r A⁻¹ J_rᵀ)⁻¹ (2) on its n′×n′ block, with the identity past n′.
    pub lambda_r: Matrix6<f64>,
    /// A⁻¹ J_rᵀ (kept for the null-space projection).
    pub a_inv_j_r_t: Matrix6<f64>,
}

/// J_r and Λ_r for `selection` at `d` (equations (1) and (2)).
pub fn reduced_dynamics(d: &Dynamics, selection: &Selection) -> ReducedDynamics {
    // (1) The reduced Jacobian, padded to 6×6 with zero rows past n′.
    let j_r = selection.s * d.j;
    // (2) Λ_r: invert J_r A⁻¹ J_rᵀ on its n′×n′ block (the padding's identity keeps the 6×6 invertible
    // and touches nothing, since every padded row of J_r and S is zero).
    let a_inv_j_r_t = d.solve_a_matrix(&j_r.transpose());
    let mut m = j_r * a_inv_j_r_t;
    for k in selection.rows..6 {
        m[(k, k)] = 1.0;
    }
    let lambda_r = match m.cholesky() {
        Some(factor) => factor.inverse(),
        // J_r lost rank (a combination the selection does not cover): least squares instead.
        None => pseudo_inverse(&m, 1e-12),
    };
    ReducedDynamics { j_r, lambda_r, a_inv_j_r_t }
}

/// The handout's singular law for the locks that `selection` removes (equations (1)–(3)):
///
/// J_r = S J (1), Λ_r = (J_r A⁻¹ J_rᵀ)⁻¹ (2),
/// τ = J_rᵀ Λ_r S (f′ − J̇ q̇) + (I − J_rᵀ Λ_r J_r A⁻¹) Γ0 + b + G (3, with the Coriolis terms kept).
///
/// Beyond equation (3) this keeps b and −Λ_r S J̇ q̇, exactly as the plain law does: the controlled n′
/// directions are then linearised exactly (S ẍ = S f′, up to Ṡ), and with S = I the law *is* the plain
/// one, which is what makes blending the two continuous. Γ0 needs no b or G of its own ("don't worry about
/// B or G"); the projection I − J_rᵀ Λ_r J_r A⁻¹ keeps it out of the controlled directions.
///
/// With `Algorithms::ClosedForm` (the lab's default) this is `op_dynamics_singular_shared` on this tick's
/// `TaskInertia`; `Algorithms::Reference` forms J_r, A⁻¹J_rᵀ and Λ_r as 6×6 matrices as written above.
pub fn op_dynamics_singular(
    d: &Dynamics,
    f_prime: &Vector6<f64>,
    bias: &Vector6<f64>,
    selection: &Selection,
    gamma_0: &Joints,
) -> Joints {
    if d.algorithms == Algorithms::ClosedForm {
        return op_dynamics_singular_shared(d, &mut TaskInertia::new(d), f_prime, bias, selection, gamma_0);
    }
    let ReducedDynamics { j_r, lambda_r, a_inv_j_r_t } = reduced_dynamics(d, selection);
    // (3) Task force in the n′ directions, plus the escape torque projected into the null space.
    let task = lambda_r * (selection.s * (f_prime - bias));
    // (I − J_rᵀ Λ_r J_r A⁻¹) Γ0 = Γ0 − J_rᵀ Λ_r (J_r A⁻¹ Γ0), and J_r A⁻¹ = (A⁻¹ J_rᵀ)ᵀ.
    let null_space_part = gamma_0 - j_r.transpose() * (lambda_r * (a_inv_j_r_t.transpose() * gamma_0));
    j_r.transpose() * task + null_space_part + d.b_plus_g
}

/// The inverse of the wrist centre's operational inertia, Λ⁻¹ = J A⁻¹ Jᵀ, computed once per tick and
/// shared by every singular law of the tick (a blend runs up to seven): each law's Λ_r⁻¹ is S Λ⁻¹ Sᵀ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TaskInertia {
    /// J A⁻¹ Jᵀ [1/kg, m/(kg·m²), 1/(kg·m²)].
    pub lambda_inv: Matrix6<f64>,
    /// The last law's Γ0 and J A⁻¹ Γ0: the laws of one blend usually share Γ0 (the lab's own escape does
    /// not depend on the locks), and then solve for it once.
    escape: Option<(Joints, Vector6<f64>)>,
}

impl TaskInertia {
    /// Λ⁻¹ at `d` (`Dynamics::lambda_inv`: half solves with A's factor on J's zero block).
    pub fn new(d: &Dynamics) -> Self {
        Self { lambda_inv: d.lambda_inv(), escape: None }
    }

    /// Takes `a_inv_gamma_0` as A⁻¹ Γ0 for `gamma_0` (a handler's `escape_acceleration`): J A⁻¹ Γ0 is then
    /// J times it, without a solve (equal up to rounding).
    pub fn know_escape(&mut self, d: &Dynamics, gamma_0: &Joints, a_inv_gamma_0: &Joints) {
        if !self.escape.is_some_and(|(last, _)| last == *gamma_0) {
            self.escape = Some((*gamma_0, j_mul(&d.j, a_inv_gamma_0)));
        }
    }

    /// J A⁻¹ Γ0, solved again only for a Γ0 other than the last one.
    fn j_a_inv(&mut self, d: &Dynamics, gamma_0: &Joints) -> Vector6<f64> {
        match self.escape {
            Some((last, product)) if last == *gamma_0 => product,
            _ => {
                let product = j_mul(&d.j, &d.solve_a(gamma_0));
                self.escape = Some((*gamma_0, product));
                product
            }
        }
    }
}

/// The singular law (3) of `op_dynamics_singular`, rearranged to share `TaskInertia` across laws:
///
/// with M = S Λ⁻¹ Sᵀ = J_r A⁻¹ J_rᵀ (so Λ_r = M⁻¹) and y = S (f′ − J̇ q̇ − J A⁻¹ Γ0),
/// τ = J_rᵀ Λ_r S (f′ − J̇ q̇) + Γ0 − J_rᵀ Λ_r J_r A⁻¹ Γ0 + b + G = Jᵀ Sᵀ (M⁻¹ y) + Γ0 + b + G:
/// one n′×n′ Cholesky solve instead of Λ_r's inverse and the 6×6 products of J_r, and only S's n′ rows
/// enter the products (M symmetric, so its upper triangle is computed once). The same algebra, so the
/// result differs from the reference form only by rounding; a rank-deficient M takes the same
/// least-squares fallback. The products skip the zero half of each row of S (`Half`), and the factor is
/// the n′×n′ block's (`solve_padded`, at least 3×3): both give the 6×6 forms' values bit for bit.
pub fn op_dynamics_singular_shared(
    d: &Dynamics,
    task_inertia: &mut TaskInertia,
    f_prime: &Vector6<f64>,
    bias: &Vector6<f64>,
    selection: &Selection,
    gamma_0: &Joints,
) -> Joints {
    let (s, rows) = (&selection.s, selection.rows);
    // The lab's rows are linear or angular (`get_nonsingular_selection`): their products skip the zero half.
    // (S's rows are read in place: copied out, they would be a strided gather of all 36 entries.)
    let halves: [Half; 6] = core::array::from_fn(|a| if a < rows { Half::of(s, a) } else { Half::Both });
    let x = f_prime - bias - task_inertia.j_a_inv(d, gamma_0);
    let y = Vector6::from(core::array::from_fn(|a| if a < rows { halves[a].dot(s, a, &x) } else { 0.0 }));
    // M = S Λ⁻¹ Sᵀ on its n′×n′ block (upper triangle computed, mirrored), the identity past it.
    let mut m = Matrix6::identity();
    for b in 0..rows {
        let lambda_inv_s_b = halves[b].mul(&task_inertia.lambda_inv, s, b);
        for a in 0..=b {
            let value = halves[a].dot(s, a, &lambda_inv_s_b);
            m[(a, b)] = value;
            m[(b, a)] = value;
        }
    }
    // The n′×n′ block alone: the same result as the padded 6×6 factor, bit for bit (`solve_padded`).
    let z = solve_padded(&m, &y, rows);
    // J_r lost rank (a combination the selection does not cover): least squares instead.
    let z = z.unwrap_or_else(|| pseudo_inverse(&m, 1e-12) * y);
    // Sᵀ z over the n′ rows (S's rows past n′ are zero).
    let mut s_t_z = Vector6::zeros();
    for a in 0..rows {
        halves[a].add_scaled(&mut s_t_z, s, a, z[a]);
    }
    j_transpose_mul(&d.j, &s_t_z) + gamma_0 + d.b_plus_g
}

/// Which half of a row of S can be non-zero: the lab's rows are linear or angular, a student's may be
/// anything. Skipping the zero half drops only products with an exact zero, so the sums keep their values
/// (up to the sign of an exactly zero result).
#[derive(Clone, Copy)]
enum Half {
    /// Entries 0..3 (a direction of the wrist centre's velocity).
    Linear,
    /// Entries 3..6 (a direction of the angular velocity).
    Angular,
    /// Both halves.
    Both,
}

impl Half {
    /// The half that row `a` of `s` is non-zero in.
    fn of(s: &Matrix6<f64>, a: usize) -> Self {
        if s[(a, 3)] == 0.0 && s[(a, 4)] == 0.0 && s[(a, 5)] == 0.0 {
            Self::Linear
        } else if s[(a, 0)] == 0.0 && s[(a, 1)] == 0.0 && s[(a, 2)] == 0.0 {
            Self::Angular
        } else {
            Self::Both
        }
    }

    /// Row `a` of `s` · v, in the order of nalgebra's `dot`, over the non-zero half.
    fn dot(self, s: &Matrix6<f64>, a: usize, v: &Vector6<f64>) -> f64 {
        let term = |k: usize| s[(a, k)] * v[k];
        match self {
            Self::Linear => term(0) + term(1) + term(2),
            Self::Angular => term(3) + term(4) + term(5),
            Self::Both => term(0) + term(1) + term(2) + term(3) + term(4) + term(5),
        }
    }

    /// m (row `a` of `s`)ᵀ, column by column as nalgebra's product, over the row's non-zero half.
    fn mul(self, m: &Matrix6<f64>, s: &Matrix6<f64>, a: usize) -> Vector6<f64> {
        let k = match self {
            Self::Linear => 0,
            Self::Angular => 3,
            Self::Both => return m * s.row(a).transpose(),
        };
        let c = m.as_slice();
        let (r0, r1, r2) = (s[(a, k)], s[(a, k + 1)], s[(a, k + 2)]);
        let mut out = Vector6::zeros();
        for i in 0..6 {
            out[i] = c[6 * k + i] * r0 + c[6 * (k + 1) + i] * r1 + c[6 * (k + 2) + i] * r2;
        }
        out
    }

    /// out += (row `a` of `s`)ᵀ · scale over the row's non-zero half.
    fn add_scaled(self, out: &mut Vector6<f64>, s: &Matrix6<f64>, a: usize, scale: f64) {
        let range = match self {
            Self::Linear => 0..3,
            Self::Angular => 3..6,
            Self::Both => 0..6,
        };
        for i in range {
            out[i] += s[(a, i)] * scale;
        }
    }
}

/// Jᵀ v for the wrist-centre Jacobian (its upper-right 3×3 block zero, not read), each entry summed in
/// the order of nalgebra's `J.transpose() * v` (the zero block's products dropped), without forming Jᵀ.
fn j_transpose_mul(j: &Jacobian, v: &Vector6<f64>) -> Joints {
    let arm = |i: usize| {
        j[(0, i)] * v[0]
            + j[(1, i)] * v[1]
            + j[(2, i)] * v[2]
            + j[(3, i)] * v[3]
            + j[(4, i)] * v[4]
            + j[(5, i)] * v[5]
    };
    let wrist = |i: usize| j[(3, i)] * v[3] + j[(4, i)] * v[4] + j[(5, i)] * v[5];
    Joints::new(arm(0), arm(1), arm(2), wrist(3), wrist(4), wrist(5))
}

/// J v for the wrist-centre Jacobian (its upper-right 3×3 block zero, not read), in the order of
/// nalgebra's `J * v` (the zero block's products dropped).
fn j_mul(j: &Jacobian, v: &Joints) -> Vector6<f64> {
    let linear = |r: usize| j[(r, 0)] * v[0] + j[(r, 1)] * v[1] + j[(r, 2)] * v[2];
    let angular = |r: usize| {
        j[(r, 0)] * v[0]
            + j[(r, 1)] * v[1]
            + j[(r, 2)] * v[2]
            + j[(r, 3)] * v[3]
            + j[(r, 4)] * v[4]
            + j[(r, 5)] * v[5]
    };
    Vector6::new(linear(0), linear(1), linear(2), angular(3), angular(4), angular(5))
}

/// The blend of the laws of every subset of locks (the lab's improvement on switching at the flags):
/// multilinear in each lock's continuous weight (0 outside its band, 1 inside its bound), so the torque
/// never jumps when a flag switches. `law(subset)` is the law for one subset (the plain law for none).
/// Outside every band this is the plain law, bit for bit; where every weight is 0 or 1, one law runs.
pub fn blend<E>(weights: &Weights, mut law: impl FnMut(&Locks) -> Result<Joints, E>) -> Result<Joints, E> {
    let w = [weights.head, weights.elbow, weights.wrist];
    if w.iter().all(|&x| x == 0.0 || x == 1.0) {
        return law(&Locks { head: w[0] == 1.0, elbow: w[1] == 1.0, wrist: w[2] == 1.0 });
    }
    let mut tau = Joints::zeros();
    for bits in 0..8u8 {
        let inside = [bits & 1 != 0, bits & 2 != 0, bits & 4 != 0];
        let share: f64 = (0..3).map(|k| if inside[k] { w[k] } else { 1.0 - w[k] }).product();
        if share == 0.0 {
            continue;
        }
        tau += law(&Locks { head: inside[0], elbow: inside[1], wrist: inside[2] })? * share;
    }
    Ok(tau)
}
