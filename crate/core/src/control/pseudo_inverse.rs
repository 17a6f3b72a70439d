//! The Moore–Penrose pseudo-inverse of a small square matrix, by one-sided Jacobi SVD (Hestenes 1958):
//! the laws' fallback where a block of J, or the reduced task's M, is singular to working precision; and
//! the singular values alone (the plots' σ_min of J).
//! A few lines in place of nalgebra's general SVD (about 11 KB of wasm), and as accurate: plane rotations
//! orthogonalise M's columns, M V = U Σ, so each singular value comes out to relative precision.

use nalgebra::{SMatrix, SVector};

/// The most sweeps over the column pairs; a 6×6 converges in about six, quadratically.
const MAX_SWEEPS: usize = 40;

/// M⁺ = V Σ⁺ Uᵀ, with every singular value at or below `tolerance` taken as zero (as nalgebra's
/// `pseudo_inverse(tolerance)`).
pub fn pseudo_inverse<const N: usize>(m: &SMatrix<f64, N, N>, tolerance: f64) -> SMatrix<f64, N, N> {
    let (u, v) = orthogonalise(m);
    // Column j of u is σ_j u_j: M⁺ = Σ_j v_j (σ_j u_j)ᵀ / σ_j² over the σ_j above the tolerance.
    let mut inverse = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        let sigma_squared = u.column(j).norm_squared();
        if sigma_squared.sqrt() > tolerance {
            inverse += v.column(j) * (u.column(j).transpose() / sigma_squared);
        }
    }
    inverse
}

/// M's singular values, in no particular order (each to relative precision, the smallest included).
pub fn singular_values<const N: usize>(m: &SMatrix<f64, N, N>) -> SVector<f64, N> {
    let (u, _) = orthogonalise(m);
    SVector::<f64, N>::from_fn(|j, _| u.column(j).norm())
}

/// The one-sided Jacobi sweeps: (U Σ, V) with M V = U Σ, the columns of U Σ mutually orthogonal.
fn orthogonalise<const N: usize>(m: &SMatrix<f64, N, N>) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
    // u starts as M and ends as U Σ; v accumulates the rotations.
    let mut u = *m;
    let mut v = SMatrix::<f64, N, N>::identity();
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..N {
            for q in p + 1..N {
                let (alpha, beta) = (u.column(p).norm_squared(), u.column(q).norm_squared());
                let gamma = u.column(p).dot(&u.column(q));
                // Columns orthogonal to working precision (or zero, or not finite) are left alone.
                if gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() || gamma.is_nan() {
                    continue;
                }
                rotated = true;
                // The rotation that zeroes the pair's inner product (Golub & Van Loan, §8.6.3).
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + zeta.hypot(1.0));
                let c = 1.0 / t.hypot(1.0);
                let s = c * t;
                for w in [&mut u, &mut v] {
                    for k in 0..N {
                        let (wp, wq) = (w[(k, p)], w[(k, q)]);
                        w[(k, p)] = c * wp - s * wq;
                        w[(k, q)] = s * wp + c * wq;
                    }
                }
            }
        }
        if !rotated {
            break;
        }
    }
    (u, v)
}
