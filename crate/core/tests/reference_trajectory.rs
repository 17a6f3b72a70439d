//! Pins the simulation against a committed trajectory: a 2 s `goto` through the wrist lock
//! (`common/reference.rs`), run natively and in wasm, must match `data/goto-through-wrist-lock.csv` to
//! `TOLERANCE` at every sampled tick, lock flags included. Regenerate the file (after a deliberate change
//! of behaviour only) with
//! `cargo run -p puma-core --example reference_trajectory > crate/core/tests/data/goto-through-wrist-lock.csv`.

mod common;
#[path = "common/reference.rs"]
mod reference;

use common::dual_test;

/// The committed reference, written natively by the example.
const REFERENCE: &str = include_str!("data/goto-through-wrist-lock.csv");

/// The largest joint-angle difference allowed from the file [rad]. Native runs on the machine that wrote
/// the file reproduce it bit for bit; the wasm build (simd128) differed by 7.2e-16 rad at most (q5, tick
/// 680; 2026-12-16), from last-bit differences of its libm's sin/cos against glibc's, which the stable
/// closed loop does not amplify. 1e-9 leaves room for another platform's libm, and still fails on any
/// change of behaviour.
const TOLERANCE: f64 = 1e-9;

#[dual_test]
fn goto_through_the_wrist_lock_matches_the_committed_trajectory() {
    let expected = reference::from_csv(REFERENCE);
    let actual = reference::run();
    assert_eq!(
        actual.len(),
        expected.len(),
        "sampled rows: got {}, the file has {}",
        actual.len(),
        expected.len()
    );
    assert!(
        expected.iter().any(|row| row.locks[2]) && expected.iter().any(|row| !row.locks[2]),
        "the reference passes through the wrist lock (on for some rows, off for others)"
    );
    let mut worst = (0.0_f64, 0_u32, 1_usize);
    for (a, e) in actual.iter().zip(&expected) {
        assert_eq!(a.tick, e.tick, "row order");
        assert_eq!(
            a.locks, e.locks,
            "tick {}: lock flags [head, elbow, wrist] {:?}, the file has {:?}",
            a.tick, a.locks, e.locks
        );
        for i in 0..6 {
            let err = (a.q[i] - e.q[i]).abs();
            if err > worst.0 {
                worst = (err, a.tick, i + 1);
            }
        }
    }
    let (err, tick, joint) = worst;
    assert!(
        err <= TOLERANCE,
        "largest difference from the file {err:e} rad (q{joint}, tick {tick}) > {TOLERANCE:e} rad"
    );
    println!("largest difference from the committed trajectory: {err:e} rad (q{joint}, tick {tick})");
}
