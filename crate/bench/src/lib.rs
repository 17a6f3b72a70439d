//! Empty: this package exists for its benchmark, `benches/tick.rs` (`cargo xtask bench` runs it), so that
//! criterion is compiled for the benchmark alone and not for every `cargo test` of puma-core.
