//! Pins the laws' pseudo-inverse (`control/pseudo_inverse.rs`, one-sided Jacobi): on full-rank matrices it
//! is the inverse, on rank-deficient ones it meets the four Penrose conditions and equals nalgebra's SVD
//! pseudo-inverse, and singular values at or below the tolerance count as zero.

mod common;

use common::{Rng, dual_test, max_abs};
use nalgebra::{DMatrix, DVector, SMatrix};
use puma_core::control::pseudo_inverse::{pseudo_inverse, singular_values};

/// A random orthogonal n×n matrix (the Q of a random matrix's QR).
fn orthogonal(rng: &mut Rng, n: usize) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |_, _| rng.range(-1.0, 1.0)).qr().q()
}

/// U diag(σ) Vᵀ with random U, V and the given singular values.
fn with_singular_values<const N: usize>(rng: &mut Rng, sigma: [f64; N]) -> SMatrix<f64, N, N> {
    let diagonal = DMatrix::from_diagonal(&DVector::from_row_slice(&sigma));
    let m = orthogonal(rng, N) * diagonal * orthogonal(rng, N).transpose();
    SMatrix::from_iterator(m.iter().copied())
}

fn worst<const N: usize>(a: &SMatrix<f64, N, N>, b: &SMatrix<f64, N, N>) -> f64 {
    max_abs((a - b).iter().copied())
}

fn check<const N: usize>(rng: &mut Rng, sigma: [f64; N], tolerance: f64) {
    let m = with_singular_values(rng, sigma);
    let p = pseudo_inverse(&m, tolerance);
    let what = format!("σ = {sigma:?}");
    assert!(worst(&(m * p * m), &m) < 1e-13, "{what}: M M⁺ M ≠ M by {:e}", worst(&(m * p * m), &m));
    let scale = p.amax().max(1.0);
    assert!(worst(&(p * m * p), &p) < 1e-12 * scale, "{what}: M⁺ M M⁺ ≠ M⁺ by {:e}", worst(&(p * m * p), &p));
    let (mp, pm) = (m * p, p * m);
    assert!(worst(&mp, &mp.transpose()) < 1e-13, "{what}: M M⁺ not symmetric");
    assert!(worst(&pm, &pm.transpose()) < 1e-13, "{what}: M⁺ M not symmetric");
    let dynamic = DMatrix::from_iterator(N, N, m.iter().copied());
    let expected = dynamic.svd(true, true).pseudo_inverse(tolerance).expect("tolerance ≥ 0");
    let expected = SMatrix::<f64, N, N>::from_iterator(expected.iter().copied());
    assert!(
        worst(&p, &expected) < 1e-11 * scale,
        "{what}: differs from nalgebra's SVD pseudo-inverse by {:e}",
        worst(&p, &expected)
    );
}

#[dual_test]
fn full_rank_matrices_get_their_inverse() {
    let mut rng = Rng::new(3);
    for _ in 0..50 {
        let m = with_singular_values(&mut rng, [2.0, 0.7, 0.05]);
        let error = worst(&(pseudo_inverse(&m, 1e-9) * m), &SMatrix::<f64, 3, 3>::identity());
        assert!(error < 1e-13, "M⁺ M differs from I by {error:e}");
        let m = with_singular_values(&mut rng, [3.0, 1.0, 0.5, 0.2, 0.1, 0.01]);
        let error = worst(&(pseudo_inverse(&m, 1e-12) * m), &SMatrix::<f64, 6, 6>::identity());
        assert!(error < 1e-12, "6×6: M⁺ M differs from I by {error:e}");
    }
}

#[dual_test]
fn rank_deficient_matrices_meet_the_penrose_conditions() {
    let mut rng = Rng::new(4);
    for _ in 0..50 {
        check(&mut rng, [1.5, 0.4, 0.0], 1e-9);
        check(&mut rng, [0.9, 0.0, 0.0], 1e-9);
        check(&mut rng, [2.0, 1.0, 0.3, 0.1, 0.0, 0.0], 1e-12);
        check(&mut rng, [1.0, 1.0, 1.0, 0.0, 0.0, 0.0], 1e-12);
    }
    assert_eq!(pseudo_inverse(&SMatrix::<f64, 3, 3>::zeros(), 1e-9), SMatrix::<f64, 3, 3>::zeros());
}

#[dual_test]
fn singular_values_within_the_tolerance_count_as_zero() {
    let mut rng = Rng::new(5);
    for _ in 0..20 {
        // 1e-10 is below the tolerance 1e-9: the pseudo-inverse is that of the rank-2 matrix.
        let m = with_singular_values(&mut rng, [1.0, 0.5, 1e-10]);
        let p = pseudo_inverse(&m, 1e-9);
        assert!(p.amax() < 2.0 + 1e-9, "a singular value of 1e-10 was inverted: |M⁺| = {:e}", p.amax());
        assert!(pseudo_inverse(&m, 1e-11).amax() > 1e9, "1e-10 above the tolerance 1e-11 must be inverted");
    }
}

#[dual_test]
fn singular_values_come_out_to_relative_precision() {
    let mut rng = Rng::new(6);
    for _ in 0..50 {
        let sigma = [3.0, 1.0, 0.5, 0.2, 1e-3, 1e-9];
        let mut got: Vec<f64> =
            singular_values(&with_singular_values(&mut rng, sigma)).iter().copied().collect();
        got.sort_by(|a, b| b.total_cmp(a));
        for (g, s) in got.iter().zip(sigma) {
            // Relative to the largest for the small ones: M itself is rounded at 3e-16 · σ_max.
            assert!((g - s).abs() < 1e-13 * 3.0 + 1e-12 * s, "σ {s:e} came out as {g:e}");
        }
    }
    assert_eq!(singular_values(&SMatrix::<f64, 3, 3>::zeros()), nalgebra::Vector3::zeros());
}
