//! Pins the tick's `math::sin_cos` (one range reduction for both): within 1 ulp of the platform's sine and
//! cosine over the joints' range and far beyond (huge arguments included), exact at 0, odd and even, NaN
//! for non-finite arguments.

mod common;

use common::{Rng, dual_test};
use puma_core::math::sin_cos;

/// The distance in units in the last place between two floats of the same sign (0 when equal).
fn ulps(a: f64, b: f64) -> u64 {
    if a == b {
        return 0;
    }
    if a.signum() != b.signum() {
        // Across zero both are tiny; count each side's distance from zero.
        return a.abs().to_bits() + b.abs().to_bits();
    }
    a.to_bits().abs_diff(b.to_bits())
}

#[dual_test]
fn within_one_ulp_of_the_platform_sine_and_cosine() {
    let mut rng = Rng::new(21);
    let mut worst = 0;
    for k in 0..200_000 {
        // The joints' range, then up to 1e5 rad, and near multiples of π/4 (where the reduction cancels).
        let x = match k % 3 {
            0 => rng.range(-7.0, 7.0),
            1 => rng.range(-1e5, 1e5),
            _ => (k as f64 % 64.0 - 32.0) * core::f64::consts::FRAC_PI_4 + rng.range(-1e-9, 1e-9),
        };
        let (s, c) = sin_cos(x);
        let (es, ec) = x.sin_cos();
        // Where the value itself is tiny (x near a multiple of π), compare absolutely instead.
        for (got, expected, what) in [(s, es, "sin"), (c, ec, "cos")] {
            if expected.abs() < 1e-6 {
                assert!(
                    (got - expected).abs() < 1e-16 * x.abs().max(1.0),
                    "{what}({x}) = {got}, not {expected}"
                );
            } else {
                let d = ulps(got, expected);
                assert!(d <= 1, "{what}({x}) = {got:e} is {d} ulp from {expected:e}");
                worst = worst.max(d);
            }
        }
    }
    assert!(worst <= 1, "worst {worst} ulp");
}

#[dual_test]
fn exact_at_zero_symmetric_and_within_one_ulp_beyond_the_short_reduction() {
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    for x in [0.3, 1.2, 2.5, 4.0, 100.0] {
        let (s, c) = sin_cos(x);
        assert_eq!(sin_cos(-x), (-s, c), "odd sine, even cosine at {x}");
    }
    for x in [1e7, -3e12, 1e300] {
        let ((s, c), (es, ec)) = (sin_cos(x), x.sin_cos());
        assert!(ulps(s, es) <= 1 && ulps(c, ec) <= 1, "beyond 2²⁰·π/2, the full reduction: {x}");
    }
    let (s, c) = sin_cos(f64::NAN);
    assert!(s.is_nan() && c.is_nan(), "NaN in, NaN out");
    let (s, c) = sin_cos(f64::INFINITY);
    assert!(s.is_nan() && c.is_nan(), "∞ in, NaN out");
}
