//! `cargo xtask soak [--hours H]`: builds the wasm module, then runs tests/soak/soak.mjs in Node for H
//! hours of wall time (default 1; fractions allowed) and prints its figures: the real-time factor, wasm
//! memory at the start and the end, episodes, goals reached and divergences. Run it under `nice` on a
//! shared machine: it keeps one core busy.

use crate::root;
use crate::setup::run;
use std::process::Command;

/// Reads `--hours H` from `args` (default 1 hour) as seconds.
fn seconds(args: &[String]) -> Result<f64, String> {
    match args {
        [] => Ok(3600.0),
        [flag, hours] if flag == "--hours" => match hours.parse::<f64>() {
            Ok(h) if h > 0.0 && h <= 48.0 => Ok(h * 3600.0),
            _ => Err(format!("soak: --hours must be a number in (0, 48], got '{hours}'")),
        },
        _ => Err(format!("soak: expected [--hours H], got '{}'", args.join(" "))),
    }
}

/// Builds, then soaks for the requested time.
pub fn command(args: &[String]) -> Result<(), String> {
    let seconds = seconds(args)?;
    crate::build::build()?;
    println!("xtask: soak for {seconds:.0} s (tests/soak/soak.mjs)");
    run(Command::new("node")
        .arg("tests/soak/soak.mjs")
        .env("PUMA_LAB_SOAK_SECONDS", format!("{seconds}"))
        .current_dir(root()))
}
