//! The Cholesky factor A = L Lᵀ of a 6×6 symmetric positive definite matrix, unrolled over fixed-size
//! arrays (the tick's A⁻¹: nalgebra's generic factor costs more than the closed-form A itself in wasm).

use crate::math::{Jacobian, Joints, MassMatrix};

/// L of A = L Lᵀ (lower triangle), with the reciprocals of its diagonal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cholesky6 {
    /// L by rows; entries above the diagonal are zero.
    l: [[f64; 6]; 6],
    /// 1 / L_ii.
    inv_diag: [f64; 6],
}

// Index loops, as the factorisation is written in the textbooks; fixed bounds, so they unroll.
#[allow(clippy::needless_range_loop)]
impl Cholesky6 {
    /// Factors the symmetric matrix `a` (its lower triangle is read); `None` when it is not positive
    /// definite (a pivot ≤ 0 or not finite).
    pub fn new(a: &MassMatrix) -> Option<Self> {
        let mut l = [[0.0; 6]; 6];
        let mut inv_diag = [0.0; 6];
        for j in 0..6 {
            let mut pivot = a[(j, j)];
            for k in 0..j {
                pivot -= l[j][k] * l[j][k];
            }
            if !(pivot > 0.0 && pivot.is_finite()) {
                return None;
            }
            let diag = pivot.sqrt();
            l[j][j] = diag;
            inv_diag[j] = 1.0 / diag;
            for i in j + 1..6 {
                let mut sum = a[(i, j)];
                for k in 0..j {
                    sum -= l[i][k] * l[j][k];
                }
                l[i][j] = sum * inv_diag[j];
            }
        }
        Some(Self { l, inv_diag })
    }

    /// A⁻¹ x: L y = x forward, then Lᵀ z = y backward.
    pub fn solve(&self, x: &Joints) -> Joints {
        let (l, inv) = (&self.l, &self.inv_diag);
        let mut y = [0.0; 6];
        for i in 0..6 {
            let mut sum = x[i];
            for k in 0..i {
                sum -= l[i][k] * y[k];
            }
            y[i] = sum * inv[i];
        }
        for i in (0..6).rev() {
            let mut sum = y[i];
            for k in i + 1..6 {
                sum -= l[k][i] * y[k];
            }
            y[i] = sum * inv[i];
        }
        Joints::from(y)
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
