//! `cargo xtask grade (FILE.js | --own-solution) [--json OUT] [--seed N] [--random N] [--timeout S]`:
//! grades a student's ES module on the grading suite in Node (`xtask/grade.mjs`, which runs the student's
//! code in worker threads with a timeout per scenario), prints the table, and with `--json` writes
//! Gradescope's `results.json`. Builds web/pkg first when it is missing.

use crate::{build, root, setup};
use std::process::Command;

pub fn command(args: &[String]) -> Result<(), String> {
    if !root().join("web/pkg/puma_lab.js").exists() {
        build::build()?;
    }
    let status = Command::new("node")
        .arg(root().join("xtask/grade.mjs"))
        .args(args)
        .env("PATH", setup::path_with_cargo_bin())
        .status()
        .map_err(|e| format!("cannot run node: {e}"))?;
    match status.code() {
        Some(0) => Ok(()),
        Some(2) => Err("grade: see the usage above".into()),
        _ => Err(format!("the grader failed ({status})")),
    }
}
