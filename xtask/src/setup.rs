//! Installing what a fresh machine lacks, each step only when it is missing.

use crate::root;
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::process::Command;

thread_local! {
    /// Where [`run`] sends its commands' output on this thread (set by [`logged`]); None: the terminal.
    static LOG: RefCell<Option<PathBuf>> = const { RefCell::new(None) };
}

/// Runs `install` with the output of every command it runs through [`run`] appended to `log` instead of
/// the terminal, so that an install in a background thread does not interleave with a check's output.
pub fn logged<T>(log: &Path, install: impl FnOnce() -> T) -> T {
    LOG.with_borrow_mut(|l| *l = Some(log.to_path_buf()));
    let result = install();
    LOG.with_borrow_mut(|l| *l = None);
    result
}

/// Runs a command to completion with inherited output (or into this thread's [`logged`] file); an error
/// names it.
pub fn run(cmd: &mut Command) -> Result<(), String> {
    let shown = format!("{cmd:?}");
    if let Some(log) = LOG.with_borrow(Clone::clone) {
        let file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&log)
            .map_err(|e| format!("{}: {e}", log.display()))?;
        let copy = file.try_clone().map_err(|e| format!("{}: {e}", log.display()))?;
        cmd.stdout(copy).stderr(file);
    }
    let status = cmd.status().map_err(|e| format!("cannot start {shown}: {e}"))?;
    if status.success() { Ok(()) } else { Err(format!("{shown} failed with {status}")) }
}

/// Runs a command and returns its stdout, or None when it cannot run or fails.
fn output(cmd: &mut Command) -> Option<String> {
    let out = cmd.output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

/// `$CARGO_HOME/bin` (default `~/.cargo/bin`), where `cargo install` puts binaries.
pub fn cargo_bin() -> PathBuf {
    let home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(std::env::var_os("HOME").unwrap_or_default()).join(".cargo"));
    home.join("bin")
}

/// PATH with `$CARGO_HOME/bin` first, so that children find wasm-bindgen and its test runner.
pub fn path_with_cargo_bin() -> std::ffi::OsString {
    let mut paths = vec![cargo_bin()];
    if let Some(path) = std::env::var_os("PATH") {
        paths.extend(std::env::split_paths(&path));
    }
    std::env::join_paths(paths).expect("PATH entries are valid")
}

/// The wasm32-unknown-unknown target of the active toolchain.
pub fn wasm_target() -> Result<(), String> {
    let installed =
        output(Command::new("rustup").args(["target", "list", "--installed"])).unwrap_or_default();
    if installed.lines().any(|l| l.trim() == "wasm32-unknown-unknown") {
        return Ok(());
    }
    println!("xtask: installing the wasm32-unknown-unknown target");
    run(Command::new("rustup").args(["target", "add", "wasm32-unknown-unknown"]))
}

/// The wasm-bindgen version that Cargo.lock pins for the crate.
pub fn wasm_bindgen_version() -> Result<String, String> {
    let lock = std::fs::read_to_string(root().join("Cargo.lock")).map_err(|e| format!("Cargo.lock: {e}"))?;
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line == "name = \"wasm-bindgen\""
            && let Some(version) = lines.next().and_then(|l| l.strip_prefix("version = \""))
        {
            return Ok(version.trim_end_matches('"').to_string());
        }
    }
    Err("Cargo.lock has no wasm-bindgen package".into())
}

/// wasm-bindgen-cli (wasm-bindgen and wasm-bindgen-test-runner) of exactly the crate's version.
pub fn wasm_bindgen_cli() -> Result<(), String> {
    let version = wasm_bindgen_version()?;
    let binary = cargo_bin().join("wasm-bindgen");
    let have = output(Command::new(&binary).arg("--version")).unwrap_or_default();
    let runner = cargo_bin().join("wasm-bindgen-test-runner");
    if have.split_whitespace().nth(1) == Some(version.as_str()) && runner.exists() {
        return Ok(());
    }
    println!("xtask: installing wasm-bindgen-cli {version} (a few minutes on a fresh machine)");
    // No --locked: the CLI's own lock file pins a webpki-roots that this registry does not have.
    // Only the two programs the project runs, and no TLS (rustls and ring, which only a WebDriver over
    // https would need; the tests run in Node): 4.4 min of CPU instead of 5.5 for a plain install, cold here.
    // Unoptimised (opt-level 0, no debug info): 1.4 min of CPU instead of 4.4 (opt-level 1: 3.6; 1 for
    // walrus, wasmparser, hashbrown and the CLI's support crate, 0 for the rest: 2.8), for a wasm-bindgen
    // that takes 1.3 s instead of 0.4 on the WebGL2 module and 12 s instead of 6 for the wasm tests' runs
    // (2026-12-17). On a fresh machine the install runs beside the first checks, whose cores it takes.
    run(Command::new("cargo")
        .env("CARGO_PROFILE_RELEASE_OPT_LEVEL", "0")
        .env("CARGO_PROFILE_RELEASE_DEBUG", "0")
        .args([
            "install",
            "wasm-bindgen-cli",
            "--version",
            &version,
            "--force",
            "--no-default-features",
            "--bin",
            "wasm-bindgen",
            "--bin",
            "wasm-bindgen-test-runner",
        ]))
}

/// The npm packages of tests/ (playwright-core, pngjs, binaryen, and CodeMirror with esbuild for the code
/// editor's bundle), installed from the lock file.
pub fn npm_packages() -> Result<(), String> {
    let tests = root().join("tests");
    let stamp = tests.join("node_modules/.package-lock.json");
    let lock = tests.join("package-lock.json");
    if is_newer_or_equal(&stamp, &lock) {
        return Ok(());
    }
    println!("xtask: installing the npm packages of tests/ (npm ci)");
    run(Command::new("npm").args(["ci", "--no-audit", "--no-fund"]).current_dir(&tests))
}

fn is_newer_or_equal(a: &Path, b: &Path) -> bool {
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    matches!((modified(a), modified(b)), (Some(a), Some(b)) if a >= b)
}

/// Path to npm binaryen's wasm-opt (Debian's wasm-opt 108 produces broken modules).
pub fn wasm_opt() -> Result<PathBuf, String> {
    npm_packages()?;
    let path = root().join("tests/node_modules/.bin/wasm-opt");
    if path.exists() { Ok(path) } else { Err(format!("{} is missing after npm ci", path.display())) }
}

/// The browser the end-to-end tests drive when `PUMA_LAB_CHROMIUM` is not set: Debian's Chromium.
pub const CHROMIUM: &str = "/usr/bin/chromium";

/// The browser the browser tests and the frame benchmark drive: `$PUMA_LAB_CHROMIUM` if set (any
/// Chromium build, e.g. one of another distribution), else [`CHROMIUM`].
pub fn chromium_path() -> PathBuf {
    std::env::var_os("PUMA_LAB_CHROMIUM")
        .filter(|p| !p.is_empty())
        .map_or_else(|| CHROMIUM.into(), PathBuf::from)
}

/// Whether this process runs as root (uid 0), read from /proc so that no libc binding is needed.
fn is_root() -> bool {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|line| line.strip_prefix("Uid:"))
        .and_then(|ids| ids.split_whitespace().next())
        .is_some_and(|uid| uid == "0")
}

/// The browser, and Xvfb for the WebGPU run. A browser named by `PUMA_LAB_CHROMIUM` must exist; Debian's
/// `chromium` and `xvfb` are installed with apt-get when missing, but only as root: otherwise the error
/// names the packages to install.
pub fn chromium() -> Result<(), String> {
    let browser = chromium_path();
    let overridden = std::env::var_os("PUMA_LAB_CHROMIUM").is_some_and(|p| !p.is_empty());
    if overridden && !browser.exists() {
        return Err(format!("PUMA_LAB_CHROMIUM names {}, which does not exist", browser.display()));
    }
    let missing: Vec<&str> = [("chromium", browser.as_path()), ("xvfb", Path::new("/usr/bin/xvfb-run"))]
        .into_iter()
        .filter(|(_, path)| !path.exists())
        .map(|(package, _)| package)
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let packages = missing.join(" ");
    if !is_root() {
        return Err(format!(
            "the browser tests need {packages}, which are missing, and xtask installs them with apt-get only \
             when run as root. Install them (Debian/Ubuntu: `sudo apt-get install -y {packages}`), or point \
             PUMA_LAB_CHROMIUM at a Chromium you have"
        ));
    }
    println!("xtask: installing {packages} with apt-get");
    let apt = |args: &[&str]| {
        let mut cmd = Command::new("apt-get");
        cmd.args(args).env("DEBIAN_FRONTEND", "noninteractive");
        run(&mut cmd)
    };
    apt(&["update"])?;
    let mut args = vec!["install", "-y"];
    args.extend(missing);
    apt(&args)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn logged_sends_both_streams_to_the_file_and_only_on_its_thread() {
        let log = std::env::temp_dir().join(format!("xtask-logged-{}.log", std::process::id()));
        let _ = std::fs::remove_file(&log);
        let script = "echo to-stdout; echo to-stderr >&2";
        logged(&log, || run(Command::new("sh").args(["-c", script]))).expect("sh runs");
        let failed = logged(&log, || run(Command::new("sh").args(["-c", "exit 3"])));
        assert!(failed.is_err_and(|e| e.contains("exit status: 3")), "a failure is still reported");
        let text = std::fs::read_to_string(&log).expect("the log was written");
        assert!(text.contains("to-stdout") && text.contains("to-stderr"), "{text:?}");
        assert!(LOG.with_borrow(Option::is_none), "the thread's output goes back to the terminal");
        let _ = std::fs::remove_file(&log);
    }
}
