//! `cargo xtask doc-units`: escapes the unit brackets of doc comments (`[m]`, `[rad]`, …) that rustdoc
//! reads as broken intra-doc links, so that `cargo doc` passes with warnings denied (`cargo xtask test`).
//!
//! STYLE.md writes units in brackets; rustdoc treats `[m]` as a link to an item `m`. This rewrites
//! exactly the spots rustdoc reports, and only where the source has the plain `[X]` (a real intra-doc
//! link is written with backticks, `` [`X`] ``, and is left for a person to fix).

use crate::root;
use std::collections::BTreeMap;
use std::process::Command;

/// Where rustdoc reported unresolved links: (file, line) → the links' texts.
type Reports = BTreeMap<(String, usize), Vec<String>>;

/// Whether cargo doc passed, and the unresolved links it reported.
fn unresolved() -> Result<(bool, Reports), String> {
    let out = Command::new("cargo")
        .args(["doc", "--workspace", "--no-deps"])
        .env("RUSTDOCFLAGS", "-D warnings")
        .current_dir(root())
        .output()
        .map_err(|e| format!("cannot run cargo doc: {e}"))?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    let mut found = Reports::new();
    let mut lines = stderr.lines();
    while let Some(line) = lines.next() {
        let Some(text) = line.split_once("unresolved link to `").and_then(|(_, rest)| rest.strip_suffix('`'))
        else {
            continue;
        };
        let Some(place) = lines.next().and_then(|l| l.trim().strip_prefix("--> ")) else { continue };
        let mut parts = place.rsplitn(3, ':');
        let (_col, line_no, file) = (parts.next(), parts.next(), parts.next());
        if let (Some(file), Some(Ok(n))) = (file, line_no.map(str::parse::<usize>)) {
            found.entry((file.to_string(), n)).or_default().push(text.to_string());
        }
    }
    Ok((out.status.success(), found))
}

/// Escapes the first plain `[text]` in the doc-comment block starting at `start` (0-based line).
fn escape_in(lines: &mut [String], start: usize, text: &str) -> bool {
    let plain = format!("[{text}]");
    for line in lines.iter_mut().skip(start) {
        let doc = line.trim_start();
        if !(doc.starts_with("///") || doc.starts_with("//!") || doc.starts_with("#[")) {
            return false;
        }
        let mut from = 0;
        while let Some(at) = line[from..].find(&plain).map(|i| i + from) {
            if !line[..at].ends_with('\\') {
                line.replace_range(at..at + plain.len(), &format!("\\[{text}\\]"));
                return true;
            }
            from = at + plain.len();
        }
    }
    false
}

/// Runs cargo doc, escapes what it reports, and repeats until it passes or nothing more can be fixed.
pub fn command() -> Result<(), String> {
    for _ in 0..8 {
        let (ok, found) = unresolved()?;
        if ok {
            println!("xtask: cargo doc passes with warnings denied");
            return Ok(());
        }
        let mut fixed = 0;
        let mut by_file: BTreeMap<String, Vec<(usize, Vec<String>)>> = BTreeMap::new();
        for ((file, n), texts) in found {
            by_file.entry(file).or_default().push((n, texts));
        }
        for (file, spots) in by_file {
            let path = root().join(&file);
            let source = std::fs::read_to_string(&path).map_err(|e| format!("{file}: {e}"))?;
            let mut lines: Vec<String> = source.split('\n').map(String::from).collect();
            for (n, texts) in spots {
                for text in texts {
                    if escape_in(&mut lines, n - 1, &text) {
                        println!("xtask: {file}:{n}: [{text}] → \\[{text}\\]");
                        fixed += 1;
                    }
                }
            }
            std::fs::write(&path, lines.join("\n")).map_err(|e| format!("{file}: {e}"))?;
        }
        if fixed == 0 {
            return Err("cargo doc still fails, and not on unit brackets: run it to see why".into());
        }
    }
    Err("cargo doc still fails after 8 rounds of fixes".into())
}
