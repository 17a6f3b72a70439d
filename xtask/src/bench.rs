//! `cargo xtask bench`: the servo tick natively (criterion) and in wasm (Node), the real-time factor and
//! the wasm/native ratio, the frame budget, the integrator's energy drift, and the build and test times
//! beside their targets. Figures, not pass/fail: the README quotes them.

use crate::root;
use crate::setup::{self, run};
use std::process::Command;

/// The benchmarked cases: three modes far from singularities, and `goto` inside all three locks. Each
/// also runs as `NAME-reference`, on the general algorithms the closed forms replaced.
const MODES: [&str; 4] = ["float", "jgoto", "goto", "goto-singular"];
/// The targets in wasm [ns per tick] (issue 16): `goto` off singularities, and inside all three locks.
const WASM_TARGETS: [(&str, f64); 2] = [("goto", 500.0), ("goto-singular", 800.0)];
/// Ticks per criterion iteration (crate/bench/benches/tick.rs).
const TICKS_PER_ITERATION: f64 = 100.0;

/// The number after `"key":` at or after the first occurrence of `after` in `json`.
fn number_after(json: &str, after: &str, key: &str) -> Option<f64> {
    let start = json.find(after)?;
    let rest = &json[start..];
    let at = rest.find(&format!("\"{key}\":"))? + key.len() + 3;
    let text: String = rest[at..]
        .chars()
        .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+'))
        .collect();
    text.parse().ok()
}

/// Runs every benchmark and prints the table.
pub fn command() -> Result<(), String> {
    let root = root();
    println!("xtask: native ticks (criterion)");
    run(Command::new("cargo").args(["bench", "-p", "puma-bench", "--bench", "tick"]).current_dir(&root))?;
    // Each mode, then its reference: [closed form, reference] per mode.
    let cases = || MODES.iter().flat_map(|mode| [mode.to_string(), format!("{mode}-reference")]);
    let native: Vec<f64> = cases()
        .map(|case| {
            let path = root.join(format!("target/criterion/tick/{case}/new/estimates.json"));
            let json = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            number_after(&json, "\"median\"", "point_estimate")
                .map(|ns| ns / TICKS_PER_ITERATION)
                .ok_or_else(|| format!("no median in {}", path.display()))
        })
        .collect::<Result<_, String>>()?;

    // Built once (whatever changed since the last build), then timed on the unchanged tree.
    crate::build::build()?;
    let unchanged = std::time::Instant::now();
    crate::build::build()?;
    let unchanged = unchanged.elapsed().as_secs_f64();
    // The shipped API module has no reference algorithms: the Node benchmark loads its own build with them.
    let pkg = crate::build::build_bench_module()?;
    println!("xtask: wasm ticks (Node, tests/bench/tick.mjs, the module in {})", pkg.display());
    let out = Command::new("node")
        .arg("tests/bench/tick.mjs")
        .env("PUMA_LAB_PKG", &pkg)
        .current_dir(&root)
        .output()
        .map_err(|e| format!("cannot run node: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(format!("the Node benchmark failed:\n{text}{}", String::from_utf8_lossy(&out.stderr)));
    }
    let json = text.lines().last().unwrap_or_default();
    let wasm: Vec<f64> = cases()
        .map(|case| {
            number_after(json, &format!("\"{case}\""), "median").ok_or(format!("no {case} in {json}"))
        })
        .collect::<Result<_, String>>()?;

    println!("\nServo tick (model + controller + integration), median over repetitions, this machine;");
    println!("closed forms (the lab's tick) and, in the same run, the reference algorithms they replaced:");
    println!(
        "| mode | native [ns] | native reference [ns] | speed-up | wasm in Node [ns] | wasm target [ns] | \
         wasm reference [ns] | speed-up | wasm / native | real-time factor (wasm, 1 kHz) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (i, mode) in MODES.iter().enumerate() {
        let (n, n_ref, w, w_ref) = (native[2 * i], native[2 * i + 1], wasm[2 * i], wasm[2 * i + 1]);
        let target = match WASM_TARGETS.iter().find(|(m, _)| m == mode) {
            Some((_, target)) => format!("≤ {target:.0} ({})", met(w <= *target)),
            None => "—".to_string(),
        };
        println!(
            "| {mode} | {n:.0} | {n_ref:.0} | {:.2}× | {w:.0} | {target} | {w_ref:.0} | {:.2}× | {:.2} | {:.0}× |",
            n_ref / n,
            w_ref / w,
            w / n,
            1e6 / w
        );
    }
    println!(
        "(goto-singular is goto in all three locks, the singular law; reference = RNEA, CRBA and nalgebra's \
         6×6 factorisations, `Algorithms::Reference`)"
    );
    let wasm: Vec<f64> = wasm.iter().step_by(2).copied().collect();
    // The same gotos with the JavaScript reference student as the controller (`setStudentCode`).
    for mode in ["goto", "goto-singular"] {
        let key = format!("\"{mode}-student\"");
        if let Some(student) = number_after(json, &key, "median") {
            let rust = wasm[MODES.iter().position(|m| *m == mode).expect("a benchmarked mode")];
            println!(
                "{mode} with the JS reference student (tests/api/students/reference.mjs): {student:.0} ns/tick, \
                 {:.0}× the Rust solution's {rust:.0} ns",
                student / rust
            );
        }
    }

    println!(
        "\nxtask: frame budget in headless Chromium (tests/bench/frames.mjs; targets: median ≤ 2 ms, p95 ≤ 4 ms, \
         first frame ≤ 1 s)"
    );
    setup::chromium()?;
    run(Command::new("node")
        .arg("tests/bench/frames.mjs")
        .env("PUMA_LAB_XTASK", std::env::current_exe().map_err(|e| e.to_string())?)
        .env("PUMA_LAB_CHROMIUM", setup::chromium_path())
        .current_dir(&root))?;

    println!("\nxtask: integrator energy drift (crate/core/examples/energy.rs)");
    run(Command::new("cargo")
        .args(["run", "--quiet", "--release", "-p", "puma-core", "--example", "energy"])
        .env("PATH", setup::path_with_cargo_bin())
        .current_dir(&root))?;

    println!("\nxtask: builds and test runs (issue 16's targets)");
    let edited = edited_build()?;
    println!(
        "| what | this machine [s] | target [s] |\n|---|---|---|\n\
         | `cargo xtask build`, unchanged tree (what `serve` runs before its server starts) | {unchanged:.1} | \
         page up ≤ 10 ({}) |\n\
         | `cargo xtask build` after an edit of one Rust file of the core (every module rebuilt, wasm-bindgen \
         and wasm-opt run again) | {edited:.1} | ≤ 60 ({}) |",
        met(unchanged <= 10.0),
        met(edited <= 60.0)
    );
    match std::fs::read_to_string(root.join(crate::test::LAST_RUN)) {
        Ok(text) => {
            let field = |key: &str| {
                text.lines().find_map(|l| l.strip_prefix(key)?.strip_prefix(' ')).unwrap_or("?").to_string()
            };
            let finished: u64 = field("finished").parse().unwrap_or(0);
            let now = crate::test::unix_seconds();
            let seconds: f64 = field("seconds").parse().unwrap_or(f64::NAN);
            let stopped = field("stopped_at");
            // A run that stopped at a failure says nothing about the time of a whole run.
            let verdict = if stopped == "-" && field("failed") == "0" {
                met(seconds <= 240.0).to_string()
            } else {
                format!("incomplete: it stopped at {stopped}")
            };
            println!(
                "| the last `cargo xtask test` in this tree ({} passed, {} failed; {:.0} min ago; warm if it \
                 compiled little, cold for a fresh clone's first run) | {seconds:.0} | warm ≤ 240 ({verdict}), \
                 cold ≤ 720 on a fresh 2-core machine (CI runs `.ci/run` on one) |",
                field("passed"),
                field("failed"),
                now.saturating_sub(finished) as f64 / 60.0,
            );
            println!(
                "(the edit above set crate/core/src/lib.rs's modification time: the next `cargo xtask test` \
                 recompiles the core's tests, so it is not a warm run)"
            );
        }
        Err(_) => println!(
            "| `cargo xtask test` | (no run recorded in {}) | warm ≤ 240, cold ≤ 720 |",
            crate::test::LAST_RUN
        ),
    }
    Ok(())
}

fn met(ok: bool) -> &'static str {
    if ok { "met" } else { "not met" }
}

/// Times `cargo xtask build` after an edit of one Rust file of the core: the file's modification time set
/// to now (cargo rebuilds the core and every module), and the module stamps and wasm-opt's cache removed,
/// so that wasm-bindgen and wasm-opt run again as they would for a changed module (touching alone gives
/// cargo the same bytes, which both would recognise).
fn edited_build() -> Result<f64, String> {
    let file = root().join("crate/core/src/lib.rs");
    std::fs::File::options()
        .append(true)
        .open(&file)
        .and_then(|f| f.set_modified(std::time::SystemTime::now()))
        .map_err(|e| format!("{}: {e}", file.display()))?;
    for cache in ["target/module-stamps", "target/wasm-opt-cache"] {
        let _ = std::fs::remove_dir_all(root().join(cache));
    }
    let started = std::time::Instant::now();
    crate::build::build()?;
    Ok(started.elapsed().as_secs_f64())
}
