//! `cargo xtask test`: every check in order, stopping at the first failure, then `N passed, M failed`.

use crate::root;
use crate::setup;
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How a step's output is counted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Counts {
    /// A check without tests of its own (fmt, clippy, build): one pass or one failure.
    Check,
    /// cargo test / wasm-bindgen-test-runner: `test result: ok. N passed; M failed; ...` lines.
    Cargo,
    /// node --test with the spec reporter: `ℹ pass N` and `ℹ fail M`.
    Node,
}

#[derive(Debug, Default)]
struct Tally {
    passed: usize,
    failed: usize,
}

fn number_before(line: &str, word: &str) -> Option<usize> {
    let at = line.find(word)?;
    line[..at].split_whitespace().last()?.parse().ok()
}

fn count_line(kind: Counts, line: &str, tally: &mut Tally) {
    match kind {
        Counts::Check => {}
        Counts::Cargo => {
            if let Some(rest) = line.trim().strip_prefix("test result: ") {
                tally.passed += number_before(rest, " passed").unwrap_or(0);
                tally.failed += number_before(rest, " failed").unwrap_or(0);
            }
        }
        Counts::Node => {
            let trimmed = line.trim_start_matches(|c: char| !c.is_ascii_alphanumeric());
            if let Some(n) = trimmed.strip_prefix("pass ").and_then(|n| n.trim().parse::<usize>().ok()) {
                tally.passed += n;
            } else if let Some(n) = trimmed.strip_prefix("fail ").and_then(|n| n.trim().parse::<usize>().ok())
            {
                tally.failed += n;
            }
        }
    }
}

/// Clock ticks of /proc's times: USER_HZ, which Linux reports as 100 on every architecture it runs on.
const TICKS_PER_SECOND: f64 = 100.0;

/// The fields of `/proc/PID/stat` after the command name (which is in parentheses and may hold spaces):
/// the state first, then utime, stime, cutime and cstime at 11 to 14. None off Linux.
fn proc_stat(pid: &str) -> Option<Vec<String>> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    Some(stat.rsplit_once(") ")?.1.split_whitespace().map(str::to_string).collect())
}

/// The seconds of the clock-tick fields `at` of `fields`, summed.
fn seconds_of(fields: &[String], at: &[usize]) -> Option<f64> {
    let ticks: Option<f64> = at.iter().map(|&i| fields.get(i)?.parse::<f64>().ok()).sum();
    Some(ticks? / TICKS_PER_SECOND)
}

/// CPU seconds (user + system) of this process's children that have ended.
fn children_cpu_seconds() -> Option<f64> {
    seconds_of(&proc_stat("self")?, &[13, 14])
}

/// Waits for `child`; returns whether it succeeded and the CPU seconds (user + system) that it and the
/// descendants it waited for used, which on a shared machine says more than the wall time. They are read
/// from the ended child before it is reaped (Linux; None elsewhere).
fn wait_with_cpu(child: &mut Child) -> (bool, Option<f64>) {
    let pid = child.id().to_string();
    let mut cpu = None;
    while let Some(fields) = proc_stat(&pid) {
        if fields.first().is_some_and(|state| state == "Z") {
            cpu = seconds_of(&fields, &[11, 12, 13, 14]);
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    (child.wait().is_ok_and(|s| s.success()), cpu)
}

/// How one step ended.
struct Outcome {
    ok: bool,
    tally: Tally,
    seconds: f64,
    cpu: Option<f64>,
}

/// Prints a step's last line and adds its counts to `total`; `how` says how it ran when not in its turn.
fn report(name: &str, kind: Counts, mut outcome: Outcome, how: &str, total: &mut Tally) -> bool {
    let tally = &mut outcome.tally;
    if kind == Counts::Check {
        if outcome.ok { tally.passed = 1 } else { tally.failed = 1 }
    } else if !outcome.ok && tally.failed == 0 {
        tally.failed = 1; // failed before or outside any test (a build error, a crash)
    }
    let cpu = outcome.cpu.map_or_else(String::new, |cpu| format!(", CPU {cpu:.0} s"));
    println!(
        "<== {name}: {} in {:.1} s{cpu}{how} ({} passed, {} failed)",
        if outcome.ok { "ok" } else { "FAILED" },
        outcome.seconds,
        tally.passed,
        tally.failed
    );
    total.passed += tally.passed;
    total.failed += tally.failed;
    outcome.ok
}

/// Runs one step, echoing its output and counting its tests. Returns whether it succeeded.
fn step(name: &str, kind: Counts, cmd: &mut Command, total: &mut Tally) -> bool {
    println!("\n==> {name}");
    let started = Instant::now();
    cmd.current_dir(root()).env("PATH", setup::path_with_cargo_bin()).stdout(Stdio::piped());
    let mut child = match cmd.spawn() {
        Ok(child) => child,
        Err(e) => {
            println!("xtask: cannot start {name}: {e}");
            total.failed += 1;
            return false;
        }
    };
    let mut tally = Tally::default();
    for line in BufReader::new(child.stdout.take().expect("piped stdout")).lines().map_while(Result::ok) {
        println!("{line}");
        count_line(kind, &line, &mut tally);
    }
    let (ok, cpu) = wait_with_cpu(&mut child);
    report(name, kind, Outcome { ok, tally, seconds: started.elapsed().as_secs_f64(), cpu }, "", total)
}

/// A step started before its turn, in the background, with its output (stdout and stderr) going to `log`.
struct Early {
    log: PathBuf,
    handle: JoinHandle<(bool, f64, Option<f64>)>,
}

impl Early {
    /// Starts `cmd`; when it cannot, `cmd` is left to run in its turn as any other step.
    fn start(cmd: &mut Command, log: PathBuf) -> Result<Self, String> {
        let file = std::fs::File::create(&log).map_err(|e| format!("{}: {e}", log.display()))?;
        let err = file.try_clone().map_err(|e| format!("{}: {e}", log.display()))?;
        cmd.current_dir(root()).env("PATH", setup::path_with_cargo_bin()).stdout(file).stderr(err);
        let started = Instant::now();
        let mut child = cmd.spawn().map_err(|e| {
            cmd.stdout(Stdio::inherit()).stderr(Stdio::inherit());
            e.to_string()
        })?;
        let handle = std::thread::spawn(move || {
            let (ok, cpu) = wait_with_cpu(&mut child);
            (ok, started.elapsed().as_secs_f64(), cpu)
        });
        Ok(Self { log, handle })
    }

    /// Waits for it, echoes its output and reports it in its turn.
    fn finish(self, name: &str, kind: Counts, total: &mut Tally) -> bool {
        println!("\n==> {name}");
        let (ok, seconds, cpu) = self.handle.join().unwrap_or((false, 0.0, None));
        let mut tally = Tally::default();
        for line in std::fs::read_to_string(&self.log).unwrap_or_default().lines() {
            println!("{line}");
            count_line(kind, line, &mut tally);
        }
        let how = ", started early, beside the steps before it";
        report(name, kind, Outcome { ok, tally, seconds, cpu }, how, total)
    }
}

fn cargo(args: &[&str]) -> Command {
    let mut cmd = Command::new("cargo");
    cmd.args(args);
    cmd
}

/// The test files of `folder` through `tests/run.mjs`: node:test with the spec reporter, two files at a
/// time, the slowest first.
fn node_tests(folder: &str) -> Command {
    let mut cmd = Command::new("node");
    cmd.args(["tests/run.mjs", folder]);
    cmd
}

/// What a step needs installed; the installs start together at the beginning ([`Installs`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Need {
    /// The wasm32-unknown-unknown target.
    WasmTarget,
    /// wasm-bindgen-cli (wasm-bindgen and its test runner).
    WasmBindgen,
    /// The npm packages of tests/.
    Npm,
    /// The browser (and Xvfb).
    Browser,
}

impl Need {
    const ALL: [Need; 4] = [Need::WasmTarget, Need::WasmBindgen, Need::Npm, Need::Browser];

    fn name(self) -> &'static str {
        match self {
            Need::WasmTarget => "wasm-target",
            Need::WasmBindgen => "wasm-bindgen-cli",
            Need::Npm => "npm",
            Need::Browser => "browser",
        }
    }

    fn install(self) -> Result<(), String> {
        match self {
            Need::WasmTarget => setup::wasm_target(),
            Need::WasmBindgen => setup::wasm_bindgen_cli(),
            Need::Npm => setup::npm_packages(),
            Need::Browser => setup::chromium(),
        }
    }
}

/// One check: its name, how its output is counted, what it needs installed, and the command.
struct Step {
    name: &'static str,
    counts: Counts,
    needs: &'static [Need],
    cmd: Command,
    /// Whether it may start before its turn, in the background, once what it needs is installed.
    early: bool,
}

/// Every check in order: the cheap ones first, then those that need the wasm tools, npm and a browser.
fn steps(xtask: &std::path::Path) -> Vec<Step> {
    let wasm = "wasm32-unknown-unknown";
    let mut doc = cargo(&["doc", "--workspace", "--no-deps"]);
    doc.env("RUSTDOCFLAGS", "-D warnings");
    // The page and the renderer exist only on wasm32: document the web crate there too.
    let mut doc_wasm = cargo(&["doc", "-p", "puma-lab", "--no-deps", "--target", wasm]);
    doc_wasm.args(["--no-default-features", "--features", "render-webgpu"]);
    doc_wasm.env("RUSTDOCFLAGS", "-D warnings");
    let mut scenarios = Command::new(xtask);
    scenarios.args(["scenarios", "--check"]);
    let mut build = Command::new(xtask);
    build.arg("build");
    let mut e2e = node_tests("tests/e2e/");
    e2e.env("PUMA_LAB_XTASK", xtask).env("PUMA_LAB_CHROMIUM", setup::chromium_path());
    let step = |name, counts, needs, cmd| Step { name, counts, needs, cmd, early: false };
    vec![
        step("cargo fmt --check", Counts::Check, &[], cargo(&["fmt", "--all", "--check"])),
        step(
            "clippy (native)",
            Counts::Check,
            &[],
            cargo(&["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"]),
        ),
        // The page is linted over WebGPU: the renderer's code is the same for both backends (nothing of
        // ours is cfg'd on them), and checking wgpu-core, wgpu-hal and naga for WebGL2 took minutes cold.
        step(
            "clippy (wasm32, the page over WebGPU)",
            Counts::Check,
            &[Need::WasmTarget],
            cargo(&[
                "clippy",
                "-p",
                "puma-core",
                "-p",
                "puma-lab",
                "--all-targets",
                "--target",
                wasm,
                "--no-default-features",
                "--features",
                "puma-lab/render-webgpu",
                "--",
                "-D",
                "warnings",
            ]),
        ),
        step(
            "clippy (wasm32, the renderer-free API module)",
            Counts::Check,
            &[Need::WasmTarget],
            cargo(&[
                "clippy",
                "-p",
                "puma-lab",
                "--lib",
                "--target",
                wasm,
                "--no-default-features",
                "--",
                "-D",
                "warnings",
            ]),
        ),
        step("cargo doc (warnings denied)", Counts::Check, &[], doc),
        step(
            "cargo doc of the page and renderer (wasm32, warnings denied)",
            Counts::Check,
            &[Need::WasmTarget],
            doc_wasm,
        ),
        step("native tests (cargo test)", Counts::Cargo, &[], cargo(&["test", "--workspace"])),
        step(
            "README's scenario table is current (cargo xtask scenarios --check)",
            Counts::Check,
            &[],
            scenarios,
        ),
        step(
            "wasm tests in Node (cargo test --target wasm32-unknown-unknown)",
            Counts::Cargo,
            &[Need::WasmTarget, Need::WasmBindgen],
            cargo(&["test", "-p", "puma-core", "--target", wasm, "--lib", "--tests"]),
        ),
        // Early: the release builds of the modules share no build folder with the checks before them (their
        // own cargo profile), and fill the cores those leave idle (a crate linked alone, tests run in one
        // Node process).
        Step {
            early: true,
            ..step(
                "build web/pkg (cargo xtask build)",
                Counts::Check,
                &[Need::WasmTarget, Need::WasmBindgen, Need::Npm],
                build,
            )
        },
        step(
            "JS API tests (node tests/run.mjs tests/api/)",
            Counts::Node,
            &[Need::Npm],
            node_tests("tests/api/"),
        ),
        step(
            "browser tests (node tests/run.mjs tests/e2e/, headless Chromium)",
            Counts::Node,
            &[Need::Npm, Need::Browser],
            e2e,
        ),
    ]
}

/// One install in its thread: what it installs, its log, and the thread.
type Install = (Need, PathBuf, JoinHandle<Result<(), String>>);

/// The installs, all started at once in background threads (each a no-op when its tool is there), so that
/// downloading npm packages and Chromium and compiling wasm-bindgen-cli overlap the first checks; a check
/// waits only for what it needs. Each install's output goes to `target/xtask-setup/NAME.log`.
struct Installs {
    running: Vec<Install>,
    done: Vec<Need>,
    failed: Vec<(Need, String)>,
}

impl Installs {
    fn start() -> Self {
        let dir = root().join("target/xtask-setup");
        let _ = std::fs::create_dir_all(&dir);
        let running = Need::ALL
            .into_iter()
            .map(|need| {
                let log = dir.join(format!("{}.log", need.name()));
                let _ = std::fs::remove_file(&log);
                let path = log.clone();
                (need, log, std::thread::spawn(move || setup::logged(&path, || need.install())))
            })
            .collect();
        Self { running, done: Vec::new(), failed: Vec::new() }
    }

    /// Waits for the install of `need`; an error ends with the last lines of its log.
    fn wait(&mut self, need: Need) -> Result<(), String> {
        if self.done.contains(&need) {
            return Ok(());
        }
        if let Some((_, error)) = self.failed.iter().find(|(n, _)| *n == need) {
            return Err(error.clone());
        }
        let Some(at) = self.running.iter().position(|(n, _, _)| *n == need) else {
            return Ok(());
        };
        let (_, log, handle) = self.running.swap_remove(at);
        let result = handle.join().unwrap_or_else(|_| Err(format!("the {} install panicked", need.name())));
        match result {
            Ok(()) => {
                self.done.push(need);
                Ok(())
            }
            Err(error) => {
                let text = std::fs::read_to_string(&log).unwrap_or_default();
                let lines: Vec<&str> = text.lines().collect();
                let tail = lines[lines.len().saturating_sub(20)..].join("\n");
                let error = format!("{error}\n(the last lines of {}:)\n{tail}", log.display());
                self.failed.push((need, error.clone()));
                Err(error)
            }
        }
    }

    /// Whether `need` is installed, without waiting: false while its install runs or when it failed.
    fn is_ready(&mut self, need: Need) -> bool {
        match self.running.iter().find(|(n, _, _)| *n == need) {
            Some((_, _, handle)) if !handle.is_finished() => false,
            _ => self.wait(need).is_ok(),
        }
    }

    /// Waits for the installs still running, so that none is cut off half-way when xtask exits.
    fn finish(self) {
        if self.running.iter().any(|(_, _, handle)| !handle.is_finished()) {
            println!(
                "xtask: waiting for the installs started in the background (their logs: target/xtask-setup/)"
            );
        }
        for (_, _, handle) in self.running {
            let _ = handle.join();
        }
    }
}

/// Where `cargo xtask test` records its last run, for `cargo xtask bench` to print beside the targets.
pub const LAST_RUN: &str = "target/xtask-test/last-run.txt";

/// Seconds since the Unix epoch (0 if the clock is before it).
pub fn unix_seconds() -> u64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs())
}

/// Writes the run's end (Unix seconds), wall time and counts to `LAST_RUN` (best effort).
fn record_run(seconds: f64, total: &Tally, failed_step: Option<&str>) {
    let finished = unix_seconds();
    let text = format!(
        "finished {finished}\nseconds {seconds:.0}\npassed {}\nfailed {}\nstopped_at {}\n",
        total.passed,
        total.failed,
        failed_step.unwrap_or("-")
    );
    let _ = std::fs::write(root().join(LAST_RUN), text);
}

/// Runs every check in order, each once what it needs is installed, and stops at the first failure.
pub fn command() -> Result<(), String> {
    let started = Instant::now();
    let xtask = std::env::current_exe().map_err(|e| e.to_string())?;
    let mut total = Tally::default();
    let mut installs = Installs::start();
    let mut failed_step = None;
    let mut steps = steps(&xtask);
    let mut early: Vec<Option<Early>> = steps.iter().map(|_| None).collect();
    let log_dir = root().join("target/xtask-test");
    let _ = std::fs::create_dir_all(&log_dir);
    for i in 0..steps.len() {
        for j in i + 1..steps.len() {
            let later = &mut steps[j];
            if later.early && early[j].is_none() && later.needs.iter().all(|&need| installs.is_ready(need)) {
                let log = log_dir.join(format!("step-{j}.log"));
                match Early::start(&mut later.cmd, log) {
                    Ok(started) => {
                        println!("\nxtask: started early, in the background: {}", later.name);
                        early[j] = Some(started);
                    }
                    Err(error) => println!("xtask: cannot start {} early: {error}", later.name),
                }
            }
        }
        let s = &mut steps[i];
        if let Some(started) = early[i].take() {
            if !started.finish(s.name, s.counts, &mut total) {
                failed_step = Some(s.name);
                break;
            }
            continue;
        }
        if let Some(error) = s.needs.iter().find_map(|&need| installs.wait(need).err()) {
            println!("\n==> {}\nxtask: cannot prepare it: {error}", s.name);
            total.failed += 1;
            failed_step = Some(s.name);
            break;
        }
        if !step(s.name, s.counts, &mut s.cmd, &mut total) {
            failed_step = Some(s.name);
            break;
        }
    }
    for started in early.into_iter().flatten() {
        println!("xtask: waiting for a step started early to end (its log: {})", started.log.display());
        let _ = started.handle.join();
    }
    installs.finish();
    let cpu = children_cpu_seconds().map_or_else(String::new, |cpu| format!(", CPU {cpu:.0} s"));
    let seconds = started.elapsed().as_secs_f64();
    println!("\nxtask test: {seconds:.0} s in all{cpu}");
    record_run(seconds, &total, failed_step);
    if let Some(name) = failed_step {
        println!("xtask test: stopped at the first failure: {name}");
    }
    println!("{} passed, {} failed", total.passed, total.failed);
    match failed_step {
        Some(name) => Err(format!("{name} failed")),
        None => Ok(()),
    }
}
