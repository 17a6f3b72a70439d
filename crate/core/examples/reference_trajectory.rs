//! Prints the reference trajectory (a `goto` through the wrist lock, `tests/common/reference.rs`) as CSV,
//! the file `tests/reference_trajectory.rs` compares native and wasm runs against:
//! `cargo run -p puma-core --example reference_trajectory > crate/core/tests/data/goto-through-wrist-lock.csv`.

#[path = "../tests/common/reference.rs"]
mod reference;

fn main() {
    print!("{}", reference::to_csv(&reference::run()));
}
