//! PUMA Lab's driver: `cargo xtask build | serve [--port N] [--no-build] | test | bench | scenarios [--check]
//! | grade FILE.js [--json OUT] [--seed N] | links | doc-units | soak [--hours H] | help`.
//!
//! Everything a fresh machine of this project's kind lacks is installed on first use, right before the
//! first step that needs it: the wasm target, wasm-bindgen-cli of the exact version in Cargo.lock, the npm
//! packages of `tests/` (playwright-core, pngjs, binaryen's wasm-opt) and Debian's Chromium and Xvfb
//! (apt-get, only when run as root; otherwise an error names the packages). `PUMA_LAB_CHROMIUM` names
//! another browser binary.

mod bench;
mod build;
mod doc_units;
mod generated;
mod grade;
mod imports;
mod links;
mod scenarios;
mod serve;
mod setup;
mod soak;
mod test;

use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "\
usage: cargo xtask <command>

  build                 build the three wasm modules (WebGPU page, WebGL2 page, API alone) into web/pkg/
                        (installs what is missing) and print each size against its budget
  serve [--port N]      build, then serve web/ on http://127.0.0.1:N/ (default 8080; 0 picks a free port)
        [--no-build]    serve what web/pkg/ already holds
  test                  every check: fmt, clippy (native + wasm), cargo doc, native tests, the README's
                        scenario table, wasm tests in Node, JS API tests, browser tests; ends with
                        `N passed, M failed`
  bench                 time the servo tick natively (criterion) and in wasm (Node); energy drift
  scenarios             run every preset with handling on and off; write the table into README.md
            [--check]   compare README.md's table with a fresh run instead; fail with the differences
  grade FILE.js         grade a student's ES module (any of getNonsingularSelection, getEscapeTorque,
                        opDynamics) on the grading suite in Node and print the table; --own-solution
                        instead of FILE grades the lab's own
        [--json OUT]    also write Gradescope's results.json to OUT
        [--seed N]      the seed of the random scenarios (default 1); [--random N] per lock set (default
                        2, at most 20); [--timeout S] per scenario (default 30)
  doc-units             escape the unit brackets ([m], [rad], ...) of doc comments that rustdoc reads as
                        broken intra-doc links, until `cargo doc` passes with warnings denied
  soak [--hours H]      build, then drive one lab in Node for H hours (default 1) through seeded presets,
                        goals and settings; print the real-time factor, wasm memory at start and end,
                        divergences and goals reached
  links                 check that every link of README.md and docs/*.md resolves inside the repository
                        (also a native test)
  help                  this text

environment: PUMA_LAB_CHROMIUM=PATH  the browser for the browser tests and the frame bench
             (default /usr/bin/chromium, installed with apt-get as root when missing)";

/// The workspace root (the folder above `xtask/`).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("build") => build::build(),
        Some("serve") => serve::command(&args[1..]),
        Some("test") => test::command(),
        Some("bench") => bench::command(),
        Some("links") => links::command(),
        Some("doc-units") => doc_units::command(),
        Some("scenarios") => scenarios::command(&args[1..]),
        Some("grade") => grade::command(&args[1..]),
        Some("soak") => soak::command(&args[1..]),
        Some("help" | "--help" | "-h") | None => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown command '{other}'\n\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}
