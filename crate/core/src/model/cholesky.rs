//! The Cholesky factor A = L Lᵀ of a 6×6 symmetric positive definite matrix, as straight-line code
//! (`cholesky_unrolled.rs`, generated): the tick's A⁻¹. nalgebra's generic factor costs more than the
//! closed-form A itself in wasm.

use super::cholesky_unrolled::{factor, solve};
use crate::math::{Jacobian, Joints, MassMatrix};

/// L of A = L Lᵀ, with the reciprocals of its diagonal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cholesky6 {
    /// L's lower triangle packed by rows (L_ij at i(i+1)/2 + j).
    l: [f64; 21],
    /// 1 / L_ii.
    inv_diag: [f64; 6],
}

impl Cholesky6 {
    /// Factors the symmetric matrix `a` (its lower triangle is read); `None` when it is not positive
    /// definite (a pivot ≤ 0 or not finite).
    pub fn new(a: &MassMatrix) -> Option<Self> {
        factor(a).map(|(l, inv_diag)| Self { l, inv_diag })
    }

    /// A⁻¹ x: L y = x forward, then Lᵀ z = y backward.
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
}
