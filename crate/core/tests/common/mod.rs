//! Shared helpers for the model tests: a seeded generator and configurations within the joint limits.
#![allow(dead_code)]

use puma_core::Joints;
use puma_core::model::puma560::{Q_MAX, Q_MIN};

/// SplitMix64: a tiny, seeded, platform-independent generator (same numbers natively and in wasm).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// A configuration uniformly within the joint limits [rad].
    pub fn q(&mut self) -> Joints {
        Joints::from_fn(|i, _| self.range(Q_MIN[i], Q_MAX[i]))
    }

    /// Six values uniform in [-scale, scale).
    pub fn joints(&mut self, scale: f64) -> Joints {
        Joints::from_fn(|_, _| self.range(-scale, scale))
    }
}

/// Asserts |actual − expected| ≤ tol, with both numbers and the context in the message.
#[track_caller]
pub fn assert_close(actual: f64, expected: f64, tol: f64, what: &str) {
    let err = (actual - expected).abs();
    assert!(err <= tol, "{what}: got {actual}, expected {expected}, error {err:e} > tolerance {tol:e}");
}

/// The largest absolute entry of a difference.
pub fn max_abs<I: IntoIterator<Item = f64>>(values: I) -> f64 {
    values.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The test attribute for tests that run both natively (`cargo test`) and in wasm under Node
/// (`cargo test --target wasm32-unknown-unknown`, through wasm-bindgen-test).
#[cfg(not(target_arch = "wasm32"))]
pub use std::prelude::v1::test as dual_test;
#[cfg(target_arch = "wasm32")]
pub use wasm_bindgen_test::wasm_bindgen_test as dual_test;
