//! `cargo xtask build`: the release wasm module, wasm-bindgen's JS glue and wasm-opt, and the code editor's
//! bundle (esbuild), into web/pkg/.

use crate::root;
use crate::setup::{self, run};
use flate2::Compression;
use flate2::write::GzEncoder;
use std::io::Write;
use std::path::Path;
use std::process::Command;

fn gzip_len(bytes: &[u8]) -> usize {
    let mut encoder = GzEncoder::new(Vec::new(), Compression::best());
    encoder.write_all(bytes).expect("writing to memory");
    encoder.finish().expect("writing to memory").len()
}

fn size_of(path: &Path) -> Result<(usize, usize), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((bytes.len(), gzip_len(&bytes)))
}

/// Runs `wasm-opt -O3` on `wasm` in place, unless its bytes are those of the last run, whose output is
/// kept in `cache` (wasm-opt takes about a minute here; an unchanged module need not wait for it).
fn optimise(wasm_opt: &Path, features: &[&str], wasm: &Path, cache: &Path) -> Result<(), String> {
    let io = |path: &Path, e: std::io::Error| format!("{}: {e}", path.display());
    let (cached_input, cached_output) = (cache.join("input.wasm"), cache.join("output.wasm"));
    let input = std::fs::read(wasm).map_err(|e| io(wasm, e))?;
    if std::fs::read(&cached_input).is_ok_and(|bytes| bytes == input) && cached_output.is_file() {
        println!("xtask: wasm-opt skipped: the module is unchanged since the last build");
        std::fs::copy(&cached_output, wasm).map_err(|e| io(wasm, e))?;
        return Ok(());
    }
    println!("xtask: optimising with wasm-opt -O3 (binaryen from npm)");
    run(Command::new(wasm_opt).arg("-O3").args(features).arg(wasm).arg("-o").arg(wasm))?;
    std::fs::create_dir_all(cache).map_err(|e| io(cache, e))?;
    // The output first: a cached input is only ever beside the output it produced.
    let _ = std::fs::remove_file(&cached_input);
    std::fs::copy(wasm, &cached_output).map_err(|e| io(&cached_output, e))?;
    std::fs::write(&cached_input, &input).map_err(|e| io(&cached_input, e))?;
    Ok(())
}

/// Bundles the "Your code" editor (CodeMirror 6, web/code/editor.entry.js) with esbuild from npm into
/// `pkg`/editor.js, one minified ES module the page serves itself (no CDN). The npm packages live in
/// tests/node_modules, which esbuild is told to resolve from (`NODE_PATH`).
fn bundle_editor(root: &Path, pkg: &Path) -> Result<(), String> {
    setup::npm_packages()?;
    let esbuild = root.join("tests/node_modules/.bin/esbuild");
    println!("xtask: bundling the code editor with esbuild (npm)");
    run(Command::new(&esbuild)
        .arg(root.join("web/code/editor.entry.js"))
        .args(["--bundle", "--format=esm", "--minify", "--target=es2020", "--log-level=warning"])
        .arg(format!("--outfile={}", pkg.join("editor.js").display()))
        .env("NODE_PATH", root.join("tests/node_modules"))
        .current_dir(root))
}

/// Builds web/pkg/ and prints its size.
pub fn build() -> Result<(), String> {
    setup::wasm_target()?;
    setup::wasm_bindgen_cli()?;
    let wasm_opt = setup::wasm_opt()?;
    let root = root();
    println!("xtask: building the crate for wasm32 (release)");
    run(Command::new("cargo")
        .args(["build", "--package", "puma-lab", "--lib", "--release", "--target", "wasm32-unknown-unknown"])
        .current_dir(&root))?;
    let pkg = root.join("web/pkg");
    std::fs::create_dir_all(&pkg).map_err(|e| format!("{}: {e}", pkg.display()))?;
    let input = root.join("target/wasm32-unknown-unknown/release/puma_lab.wasm");
    run(Command::new(setup::cargo_bin().join("wasm-bindgen"))
        .args(["--target", "web", "--out-name", "puma_lab", "--out-dir"])
        .arg(&pkg)
        .arg(&input))?;
    let wasm = pkg.join("puma_lab_bg.wasm");
    // The features Rust 1.95 enables by default for wasm32-unknown-unknown, plus SIMD (.cargo/config.toml);
    // wasm-opt must accept them.
    let features = [
        "--enable-bulk-memory",
        "--enable-mutable-globals",
        "--enable-nontrapping-float-to-int",
        "--enable-sign-ext",
        "--enable-reference-types",
        "--enable-multivalue",
        "--enable-simd",
    ];
    optimise(&wasm_opt, &features, &wasm, &root.join("target/wasm-opt-cache"))?;
    // Node loads web/pkg/puma_lab.js as an ES module through this file (`spec/js-api.md`).
    std::fs::write(
        pkg.join("package.json"),
        "{\n  \"name\": \"puma-lab\",\n  \"type\": \"module\",\n  \"main\": \"puma_lab.js\",\n  \"private\": true\n}\n",
    )
    .map_err(|e| format!("web/pkg/package.json: {e}"))?;
    bundle_editor(&root, &pkg)?;
    let (wasm, wasm_gzip) = size_of(&pkg.join("puma_lab_bg.wasm"))?;
    let (js, js_gzip) = size_of(&pkg.join("puma_lab.js"))?;
    let (editor, editor_gzip) = size_of(&pkg.join("editor.js"))?;
    let kb = |n: usize| n as f64 / 1000.0;
    println!(
        "xtask: web/pkg/puma_lab_bg.wasm {:.1} kB ({:.1} kB gzip), puma_lab.js {:.1} kB ({:.1} kB gzip); \
         download {:.1} kB gzip (budget 1000 kB, aim 600 kB); editor.js {:.1} kB ({:.1} kB gzip, loaded after \
         the first frame)",
        kb(wasm),
        kb(wasm_gzip),
        kb(js),
        kb(js_gzip),
        kb(wasm_gzip + js_gzip),
        kb(editor),
        kb(editor_gzip)
    );
    Ok(())
}
