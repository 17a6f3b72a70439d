//! The root-free Cholesky factorisation A = U D Uᵀ of a 6×6 symmetric positive definite matrix (U unit
//! upper triangular, D diagonal), as straight-line code (`cholesky_unrolled.rs`, generated): the tick's
//! A⁻¹. No square roots, and U⁻¹ keeps the zeros of the wrist-centre Jacobian's linear rows, which
//! `j_a_inv_j_t` uses. nalgebra's generic factor costs more than the closed-form A itself in wasm.

use super::cholesky_unrolled::{factor, j_a_inv_j_t, solve, solve_spd3, solve_spd4, solve_spd5};
use crate::math::{Jacobian, Joints, MassMatrix};

/// U and D of A = U D Uᵀ, stored as the L D Lᵀ of A with reversed rows and columns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cholesky6 {
    /// L's strict lower triangle packed by rows (reversed indices).
    l: [f64; 15],
    /// 1 / D_i (reversed indices).
    inv_diag: [f64; 6],
}

impl Cholesky6 {
    /// Factors the symmetric matrix `a` (its lower triangle is read); `None` when it is not positive
    /// definite (a pivot ≤ 0 or not finite).
    pub fn new(a: &MassMatrix) -> Option<Self> {
        let mut factored = Self { l: [0.0; 15], inv_diag: [0.0; 6] };
        factored.refactor(a).then_some(factored)
    }

    /// `Cholesky6::new(a)` written in place (the tick's factor is kept, not copied there each tick);
    /// false, and the factor unchanged, when `a` is not positive definite.
    pub fn refactor(&mut self, a: &MassMatrix) -> bool {
        factor(a, &mut self.l, &mut self.inv_diag)
    }

    /// A⁻¹ x = U⁻ᵀ D⁻¹ U⁻¹ x: two triangular solves and a scaling.
    pub fn solve(&self, x: &Joints) -> Joints {
        solve(&self.l, &self.inv_diag, x)
    }

    /// A⁻¹ M, column by column.
    pub fn solve_matrix(&self, m: &Jacobian) -> Jacobian {
        let mut out = Jacobian::zeros();
        for j in 0..6 {
            out.set_column(j, &self.solve(&m.column(j).into_owned()));
        }
        out
    }

    /// J A⁻¹ Jᵀ for the wrist-centre Jacobian `j`, whose upper-right 3×3 block (the wrist joints' share
    /// of the linear velocity) is zero and is not read: symmetric, by the factor's half solves only.
    pub fn j_a_inv_j_t(&self, j: &Jacobian) -> Jacobian {
        j_a_inv_j_t(&self.l, &self.inv_diag, j)
    }
}

/// M⁻¹ b for a symmetric `m` that is the identity past its leading n×n block and a `b` that is zero past
/// n (1 ≤ n ≤ 6; the singular law's S Λ⁻¹ Sᵀ and S x for n′ = n): `Cholesky6::new(m)` and its solve, bit
/// for bit, with the padding's exact zeros left out (the block of at least 3×3 alone, factored and solved
/// in one). `None` when `m` is not positive definite (a pivot ≤ 0 or not finite).
pub fn solve_padded(m: &MassMatrix, b: &Joints, n: usize) -> Option<Joints> {
    match n {
        0..=3 => solve_spd3(m, b),
        4 => solve_spd4(m, b),
        5 => solve_spd5(m, b),
        _ => Cholesky6::new(m).map(|factor| factor.solve(b)),
    }
}
