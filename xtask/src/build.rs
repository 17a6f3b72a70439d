//! `cargo xtask build`: the three release wasm modules (the page over WebGPU, the page over WebGL2, the
//! JavaScript API alone), wasm-bindgen's JS glue and wasm-opt for each (with the imports' names shortened,
//! `imports.rs`), the code editor's bundle (esbuild), precompressed copies for the server, and the loader's
//! table of versioned module URLs, into web/pkg/.

use crate::root;
use crate::setup::{self, run};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// One module the build produces.
struct Module {
    /// The name the loader and the size line use.
    name: &'static str,
    /// Its crate in crate/modules/: puma-lab with the module's features (the renderer, or none).
    package: &'static str,
    /// Where it goes, under web/pkg/.
    dir: &'static str,
    /// Its download budget, wasm + JS glue gzip, in KiB.
    budget_kib: f64,
    /// The cargo profile (Cargo.toml). Modules of one profile share their dependencies' builds.
    profile: &'static str,
    /// The wasm-opt level, chosen by measured size and speed (README, "Download size").
    opt_level: &'static str,
}

/// The page's modules first, then the one Node, the grader and the Workers load from web/pkg/ itself
/// (`spec/js-api.md`). The wasm-opt levels, measured on 2026-12-16 (README, "Download"): for the page
/// modules `-O1` gives the smallest *gzip* (WebGL2 900 kB against 936 kB at `-Oz`, WebGPU 271 against
/// 275 kB: `-Oz`'s smaller raw code compresses worse) in a quarter of the time (9 s against 44 s); for the
/// API module, whose servo tick Node and the benches time, `-Oz` keeps the tick (goto 722 ns against 937
/// at `-O1`, 705 at `-O3`) at about the same size.
const MODULES: [Module; 3] = [
    Module {
        name: "webgpu",
        package: "puma-lab-webgpu",
        dir: "webgpu",
        budget_kib: 250.0,
        profile: "page",
        opt_level: "-O1",
    },
    Module {
        name: "webgl2",
        package: "puma-lab-webgl2",
        dir: "webgl2",
        budget_kib: 1000.0,
        profile: "page",
        opt_level: "-O1",
    },
    Module {
        name: "api",
        package: "puma-lab-api",
        dir: "",
        budget_kib: 120.0,
        profile: "page",
        opt_level: "-Oz",
    },
];

/// FNV-1a, 64 bits: the content hash of a served file. `cargo xtask serve` computes the same one for its
/// ETag and for deciding that a `?v=` URL names the file's current content (and so may be cached for good).
pub fn content_hash(bytes: &[u8]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &byte in bytes {
        hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
    }
    format!("{hash:016x}")
}

fn io(path: &Path, e: std::io::Error) -> String {
    format!("{}: {e}", path.display())
}

/// Runs `wasm-opt` at `level` on `wasm` in place, unless its bytes are those of the last run at that level,
/// whose output is kept in `cache` (wasm-opt takes up to a minute here; an unchanged module need not wait
/// for it).
fn optimise(
    wasm_opt: &Path,
    level: &str,
    features: &[&str],
    wasm: &Path,
    cache: &Path,
) -> Result<(), String> {
    let (cached_input, cached_output) = (cache.join("input.wasm"), cache.join("output.wasm"));
    let input = std::fs::read(wasm).map_err(|e| io(wasm, e))?;
    if std::fs::read(&cached_input).is_ok_and(|bytes| bytes == input) && cached_output.is_file() {
        println!("xtask: wasm-opt skipped: {} is unchanged since the last build", wasm.display());
        std::fs::copy(&cached_output, wasm).map_err(|e| io(wasm, e))?;
        return Ok(());
    }
    let started = Instant::now();
    run(Command::new(wasm_opt).arg(level).args(features).arg(wasm).arg("-o").arg(wasm))?;
    println!("xtask: wasm-opt {level}: {:.1} s", started.elapsed().as_secs_f64());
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

/// Minifies the JS glue wasm-bindgen wrote into `dir` with esbuild (its comments and long local names are
/// most of it: about half the glue's gzip size). The exports keep their names.
fn minify_glue(root: &Path, dir: &Path) -> Result<(), String> {
    let glue = dir.join("puma_lab.js");
    run(Command::new(root.join("tests/node_modules/.bin/esbuild"))
        .arg(&glue)
        .args(["--minify", "--format=esm", "--target=es2020", "--log-level=warning", "--allow-overwrite"])
        .arg(format!("--outfile={}", glue.display()))
        .current_dir(root))
}

/// Writes `file`.gz and `file`.br beside each file, for the server to send as they are: zlib's gzip at
/// level 9 and brotli at quality 11, both from Node's zlib (Node is needed anyway; zlib's deflate is about
/// 1 % smaller than flate2's here). Both are kept by content hash under `cache`, so an unchanged file is not
/// compressed again (brotli takes seconds on the WebGL2 module).
fn precompress(files: &[PathBuf], cache: &Path) -> Result<(), String> {
    std::fs::create_dir_all(cache).map_err(|e| io(cache, e))?;
    let mut missing = Vec::new();
    let mut copies = Vec::new();
    for file in files {
        let bytes = std::fs::read(file).map_err(|e| io(file, e))?;
        let key = content_hash(&bytes);
        for ext in ["gz", "br"] {
            let cached = cache.join(format!("{key}.{ext}"));
            if !cached.is_file() {
                missing.push((file.clone(), cached.clone()));
            }
            copies.push((cached, PathBuf::from(format!("{}.{ext}", file.display()))));
        }
    }
    if !missing.is_empty() {
        let script = "const zlib = require('node:zlib'), fs = require('node:fs');\n\
            const args = process.argv.slice(1);\n\
            for (let i = 0; i < args.length; i += 2) {\n\
              const input = fs.readFileSync(args[i]);\n\
              const out = args[i + 1].endsWith('.gz')\n\
                ? zlib.gzipSync(input, { level: 9 })\n\
                : zlib.brotliCompressSync(input, { params: { [zlib.constants.BROTLI_PARAM_QUALITY]: 11,\n\
                    [zlib.constants.BROTLI_PARAM_SIZE_HINT]: input.length } });\n\
              fs.writeFileSync(args[i + 1] + '.part', out);\n\
              fs.renameSync(args[i + 1] + '.part', args[i + 1]);\n\
            }\n";
        let mut node = Command::new("node");
        node.arg("-e").arg(script);
        for (file, cached) in &missing {
            node.arg(file).arg(cached);
        }
        let started = Instant::now();
        run(&mut node)?;
        println!(
            "xtask: {} compressed copies (Node's zlib): {:.1} s",
            missing.len(),
            started.elapsed().as_secs_f64()
        );
    }
    for (cached, out) in &copies {
        std::fs::copy(cached, out).map_err(|e| io(out, e))?;
    }
    Ok(())
}

/// Size of one module: raw and gzip bytes of the wasm and of the JS glue.
struct Size {
    wasm: usize,
    wasm_gzip: usize,
    js: usize,
    js_gzip: usize,
}

/// The sizes of `dir`'s module: the gzip ones are those of the .gz copies the server sends.
fn size(dir: &Path) -> Result<Size, String> {
    let len = |name: &str| {
        std::fs::metadata(dir.join(name)).map(|m| m.len() as usize).map_err(|e| io(&dir.join(name), e))
    };
    Ok(Size {
        wasm: len("puma_lab_bg.wasm")?,
        wasm_gzip: len("puma_lab_bg.wasm.gz")?,
        js: len("puma_lab.js")?,
        js_gzip: len("puma_lab.js.gz")?,
    })
}

/// The benchmark's API module: the shipped one plus the reference algorithms and the JS hook that
/// switches a lab to them (`tests/bench/tick.mjs`), built apart, into target/bench-pkg/.
const BENCH_MODULE: Module = Module {
    name: "api-reference",
    package: "puma-lab-bench",
    dir: "",
    budget_kib: f64::INFINITY,
    profile: "page",
    opt_level: "-Oz",
};

/// Builds the benchmark's API module (`BENCH_MODULE`) and returns its folder, for `PUMA_LAB_PKG`.
pub fn build_bench_module() -> Result<PathBuf, String> {
    setup::wasm_target()?;
    setup::wasm_bindgen_cli()?;
    let wasm_opt = setup::wasm_opt()?;
    setup::npm_packages()?;
    let root = root();
    let out = root.join("target/bench-pkg");
    build_module(&root, &BENCH_MODULE, &wasm_opt, &out)?;
    // Node reads the glue as an ES module through this file, as it does web/pkg's.
    std::fs::write(out.join("package.json"), "{ \"type\": \"module\", \"private\": true }\n")
        .map_err(|e| io(&out.join("package.json"), e))?;
    Ok(out)
}

/// What `out`'s files for `module` were made from, and what they are: the content hash of cargo's module
/// (`input`), the wasm-opt level, this xtask's modification time (which stands for the steps), and the
/// content hashes of the files in `out` that those steps wrote.
fn stamp(module: &Module, input: &Path, out: &Path) -> Result<String, String> {
    let hash = |path: &Path| std::fs::read(path).map(|bytes| content_hash(&bytes)).map_err(|e| io(path, e));
    let xtask = std::env::current_exe().and_then(std::fs::metadata).and_then(|m| m.modified()).ok();
    let mut text = format!("{} {} {xtask:?} {}\n", hash(input)?, module.opt_level, out.display());
    for name in ["puma_lab_bg.wasm", "puma_lab.js"] {
        text.push_str(&format!("{name} {}\n", hash(&out.join(name))?));
    }
    Ok(text)
}

/// Builds one module's crate, runs wasm-bindgen into `out`, and wasm-opt on the result.
fn build_module(root: &Path, module: &Module, wasm_opt: &Path, out: &Path) -> Result<(), String> {
    let started = Instant::now();
    println!("xtask: building the {} module for wasm32 (profile {})", module.name, module.profile);
    // One package per cargo run: packages built together would have their features unified.
    run(Command::new("cargo")
        .args([
            "build",
            "--package",
            module.package,
            "--lib",
            "--target",
            "wasm32-unknown-unknown",
            "--profile",
        ])
        .arg(module.profile)
        .current_dir(root))?;
    std::fs::create_dir_all(out).map_err(|e| io(out, e))?;
    let input = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| root.join("target"), PathBuf::from)
        .join("wasm32-unknown-unknown")
        .join(module.profile)
        .join(format!("{}.wasm", module.package.replace('-', "_")));
    // The steps after cargo rewrite `out` from cargo's module alone: skip them when the module, the steps
    // (this xtask) and their last outputs are unchanged.
    let stamp_path = root.join("target/module-stamps").join(module.name);
    if std::fs::read_to_string(&stamp_path)
        .is_ok_and(|text| stamp(module, &input, out).is_ok_and(|now| now == text))
    {
        println!("xtask: the {} module is unchanged since the last build", module.name);
        return Ok(());
    }
    let _ = std::fs::remove_file(&stamp_path);
    run(Command::new(setup::cargo_bin().join("wasm-bindgen"))
        .args(["--target", "web", "--out-name", "puma_lab", "--out-dir"])
        .arg(out)
        .arg(&input))?;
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
    let cache = root.join("target/wasm-opt-cache").join(format!("{}{}", module.name, module.opt_level));
    optimise(wasm_opt, module.opt_level, &features, &out.join("puma_lab_bg.wasm"), &cache)?;
    crate::imports::shorten(&out.join("puma_lab_bg.wasm"), &out.join("puma_lab.js"))?;
    minify_glue(root, out)?;
    std::fs::create_dir_all(root.join("target/module-stamps")).map_err(|e| io(&stamp_path, e))?;
    std::fs::write(&stamp_path, stamp(module, &input, out)?).map_err(|e| io(&stamp_path, e))?;
    println!("xtask: the {} module: {:.1} s", module.name, started.elapsed().as_secs_f64());
    Ok(())
}

/// Builds web/pkg/ and prints each module's size against its budget.
pub fn build() -> Result<(), String> {
    let started = Instant::now();
    setup::wasm_target()?;
    setup::wasm_bindgen_cli()?;
    let wasm_opt = setup::wasm_opt()?;
    let root = root();
    let pkg = root.join("web/pkg");
    std::fs::create_dir_all(&pkg).map_err(|e| io(&pkg, e))?;
    setup::npm_packages()?;
    let mut dirs = Vec::new();
    for module in &MODULES {
        let out = pkg.join(module.dir);
        build_module(&root, module, &wasm_opt, &out)?;
        dirs.push(out);
    }
    // Node loads web/pkg/puma_lab.js as an ES module through this file (`spec/js-api.md`).
    std::fs::write(
        pkg.join("package.json"),
        "{\n  \"name\": \"puma-lab\",\n  \"type\": \"module\",\n  \"main\": \"puma_lab.js\",\n  \"private\": true\n}\n",
    )
    .map_err(|e| format!("web/pkg/package.json: {e}"))?;
    bundle_editor(&root, &pkg)?;
    let mut served = vec![pkg.join("editor.js")];
    for dir in &dirs {
        served.push(dir.join("puma_lab.js"));
        served.push(dir.join("puma_lab_bg.wasm"));
    }
    precompress(&served, &root.join("target/compress-cache"))?;
    write_module_table(&pkg, &dirs)?;
    let kib = |n: usize| n as f64 / 1024.0;
    for (module, dir) in MODULES.iter().zip(&dirs) {
        let s = size(dir)?;
        let total = kib(s.wasm_gzip + s.js_gzip);
        println!(
            "xtask: {:<6} web/pkg/{:<8} wasm {:7.1} KiB ({:6.1} KiB gzip), JS {:5.1} KiB ({:4.1} KiB gzip): \
             {total:6.1} KiB gzip, budget {:.0} KiB{}",
            module.name,
            if module.dir.is_empty() { String::new() } else { format!("{}/", module.dir) },
            kib(s.wasm),
            kib(s.wasm_gzip),
            kib(s.js),
            kib(s.js_gzip),
            module.budget_kib,
            if total <= module.budget_kib { "" } else { "  OVER BUDGET" }
        );
    }
    let editor = std::fs::read(pkg.join("editor.js")).map_err(|e| io(&pkg.join("editor.js"), e))?;
    let editor_gzip =
        std::fs::metadata(pkg.join("editor.js.gz")).map_err(|e| io(&pkg.join("editor.js.gz"), e))?;
    println!(
        "xtask: editor.js {:.1} KiB ({:.1} KiB gzip, loaded after the first frame); build {:.0} s",
        kib(editor.len()),
        kib(editor_gzip.len() as usize),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Writes web/pkg/modules.js: each module's JS glue and wasm URL with its content hash as `?v=`, so that
/// the server may let browsers keep them for good while the table itself is revalidated on each load.
fn write_module_table(pkg: &Path, dirs: &[PathBuf]) -> Result<(), String> {
    let mut text = String::from(
        "// Written by `cargo xtask build`: each module's files with their content hash, for web/loader.js.\n\
         export const modules = {\n",
    );
    for (module, dir) in MODULES.iter().zip(dirs) {
        let hash_of = |name: &str| {
            std::fs::read(dir.join(name))
                .map(|bytes| content_hash(&bytes))
                .map_err(|e| io(&dir.join(name), e))
        };
        let prefix = if module.dir.is_empty() { String::new() } else { format!("{}/", module.dir) };
        text.push_str(&format!(
            "  {}: {{ js: './{prefix}puma_lab.js?v={}', wasm: './{prefix}puma_lab_bg.wasm?v={}' }},\n",
            module.name,
            hash_of("puma_lab.js")?,
            hash_of("puma_lab_bg.wasm")?
        ));
    }
    text.push_str("};\n");
    std::fs::write(pkg.join("modules.js"), text).map_err(|e| format!("web/pkg/modules.js: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stamp changes with cargo's module and with each output file, so that a module is skipped only
    /// when nothing it is made of or makes has changed.
    #[test]
    fn stamp_follows_the_input_and_the_outputs() {
        let dir = std::env::temp_dir().join(format!("xtask-stamp-{}", std::process::id()));
        let out = dir.join("out");
        std::fs::create_dir_all(&out).unwrap();
        let input = dir.join("module.wasm");
        let write = |path: &Path, text: &str| std::fs::write(path, text).unwrap();
        write(&input, "module 1");
        write(&out.join("puma_lab_bg.wasm"), "wasm 1");
        write(&out.join("puma_lab.js"), "js 1");
        let module = &MODULES[2];
        let first = stamp(module, &input, &out).unwrap();
        assert_eq!(stamp(module, &input, &out).unwrap(), first);
        write(&input, "module 2");
        let second = stamp(module, &input, &out).unwrap();
        assert_ne!(second, first);
        write(&out.join("puma_lab.js"), "js 2");
        assert_ne!(stamp(module, &input, &out).unwrap(), second);
        std::fs::remove_file(out.join("puma_lab_bg.wasm")).unwrap();
        assert!(stamp(module, &input, &out).is_err(), "a missing output is never up to date");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
