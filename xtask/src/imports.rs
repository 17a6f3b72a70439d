//! Short names for a module's imports from its JS glue: wasm-bindgen names each imported function
//! `__wbg_<name>_<16 hex digits>` under the module `./puma_lab_bg.js`, and both the wasm's import section
//! and the glue's import object spell every name out. Renamed to `a`, `b`, … `ba`, … in both (in the order
//! of the import section, so the same input always gives the same output), the WebGPU module measured
//! 12 kB less gzip (7 in the wasm, 5 in the glue). The glue keeps its exports' names.

use std::collections::HashMap;
use std::path::Path;

/// The module wasm-bindgen's glue provides the imports under; renamed to `SHORT_MODULE`.
const GLUE_MODULE: &str = "./puma_lab_bg.js";
const SHORT_MODULE: &str = "a";

/// Reads an unsigned LEB128 number at `*at`, advancing past it.
fn leb(bytes: &[u8], at: &mut usize) -> Result<u32, String> {
    let mut value: u64 = 0;
    for shift in (0..35).step_by(7) {
        let byte = *bytes.get(*at).ok_or("the wasm ends inside a number")?;
        *at += 1;
        value |= u64::from(byte & 0x7f) << shift;
        if byte & 0x80 == 0 {
            return u32::try_from(value).map_err(|_| "a number in the wasm is too large".to_string());
        }
    }
    Err("a number in the wasm is longer than 5 bytes".into())
}

fn write_leb(out: &mut Vec<u8>, mut value: u32) {
    loop {
        let byte = (value & 0x7f) as u8;
        value >>= 7;
        if value == 0 {
            out.push(byte);
            return;
        }
        out.push(byte | 0x80);
    }
}

/// A byte string (a LEB128 length, then the bytes) at `*at`.
fn name<'a>(bytes: &'a [u8], at: &mut usize) -> Result<&'a [u8], String> {
    let len = leb(bytes, at)? as usize;
    let text = bytes.get(*at..*at + len).ok_or("the wasm ends inside a name")?;
    *at += len;
    Ok(text)
}

fn write_name(out: &mut Vec<u8>, text: &[u8]) {
    write_leb(out, text.len() as u32);
    out.extend_from_slice(text);
}

/// Skips a table's or a memory's limits (flags, minimum, and the maximum when flag bit 0 is set).
fn skip_limits(bytes: &[u8], at: &mut usize) -> Result<(), String> {
    let flags = *bytes.get(*at).ok_or("the wasm ends inside limits")?;
    *at += 1;
    leb(bytes, at)?;
    if flags & 1 != 0 {
        leb(bytes, at)?;
    }
    Ok(())
}

/// The `index`th short name: `a`…`z`, `A`…`Z`, then two letters, and so on.
fn short_name(mut index: usize) -> String {
    const LETTERS: &[u8] = b"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ";
    let mut name = Vec::new();
    loop {
        name.push(LETTERS[index % LETTERS.len()]);
        index /= LETTERS.len();
        if index == 0 {
            break;
        }
        index -= 1;
    }
    name.reverse();
    String::from_utf8(name).expect("ASCII letters")
}

/// The wasm with each function imported from `GLUE_MODULE` renamed, and the renames (old → new).
fn rename_imports(wasm: &[u8]) -> Result<(Vec<u8>, HashMap<String, String>), String> {
    if wasm.get(..8) != Some(b"\0asm\x01\0\0\0".as_slice()) {
        return Err("not a wasm module (version 1)".into());
    }
    let mut out = wasm[..8].to_vec();
    let mut renames = HashMap::new();
    let mut at = 8;
    while at < wasm.len() {
        let start = at;
        let id = wasm[at];
        at += 1;
        let size = leb(wasm, &mut at)? as usize;
        let end = at + size;
        if end > wasm.len() {
            return Err("a section runs past the end of the wasm".into());
        }
        if id != 2 {
            out.extend_from_slice(&wasm[start..end]);
            at = end;
            continue;
        }
        let count = leb(wasm, &mut at)?;
        let mut section = Vec::with_capacity(size);
        write_leb(&mut section, count);
        for _ in 0..count {
            let module = name(wasm, &mut at)?;
            let field = name(wasm, &mut at)?;
            let desc_start = at;
            let kind = *wasm.get(at).ok_or("the wasm ends inside an import")?;
            at += 1;
            match kind {
                0 => drop(leb(wasm, &mut at)?),
                1 => {
                    at += 1; // the element type
                    skip_limits(wasm, &mut at)?;
                }
                2 => skip_limits(wasm, &mut at)?,
                3 => at += 2, // the value type and mutability
                4 => {
                    at += 1; // the tag's attribute
                    leb(wasm, &mut at)?;
                }
                other => return Err(format!("an import of unknown kind {other}")),
            }
            if module == GLUE_MODULE.as_bytes() {
                let field = std::str::from_utf8(field).map_err(|_| "an import name is not UTF-8")?;
                let short = short_name(renames.len());
                write_name(&mut section, SHORT_MODULE.as_bytes());
                write_name(&mut section, short.as_bytes());
                if renames.insert(field.to_string(), short).is_some() {
                    return Err(format!("{field} is imported twice"));
                }
            } else {
                write_name(&mut section, module);
                write_name(&mut section, field);
            }
            section.extend_from_slice(&wasm[desc_start..at]);
        }
        if at != end {
            return Err("the import section's size does not match its imports".into());
        }
        out.push(2);
        write_leb(&mut out, section.len() as u32);
        out.extend_from_slice(&section);
    }
    Ok((out, renames))
}

/// The glue with the renames applied to whole identifiers, and the module's key renamed. Each renamed
/// name must occur exactly once (as its key in the import object), so that no export or local that
/// happens to share a name is renamed with it.
fn rename_in_glue(glue: &str, renames: &HashMap<String, String>) -> Result<String, String> {
    let module_key = format!("\"{GLUE_MODULE}\":");
    if glue.matches(&module_key).count() != 1 {
        return Err(format!("the glue does not name {module_key} exactly once"));
    }
    let glue = glue.replacen(&module_key, &format!("{SHORT_MODULE}:"), 1);
    let is_ident = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '$';
    let mut out = String::with_capacity(glue.len());
    let mut seen: HashMap<&str, usize> = HashMap::new();
    let mut rest = glue.as_str();
    while let Some(start) = rest.find(|c: char| is_ident(c)) {
        out.push_str(&rest[..start]);
        rest = &rest[start..];
        let len = rest.find(|c: char| !is_ident(c)).unwrap_or(rest.len());
        let (word, after) = rest.split_at(len);
        match renames.get_key_value(word) {
            Some((old, new)) => {
                *seen.entry(old.as_str()).or_default() += 1;
                out.push_str(new);
            }
            None => out.push_str(word),
        }
        rest = after;
    }
    out.push_str(rest);
    for old in renames.keys() {
        let n = seen.get(old.as_str()).copied().unwrap_or(0);
        if n != 1 {
            return Err(format!("the glue names the import {old} {n} times, not once"));
        }
    }
    Ok(out)
}

/// Renames the imports of the module `wasm` and of its glue `glue` in place; the number renamed.
pub fn shorten(wasm: &Path, glue: &Path) -> Result<usize, String> {
    let io = |path: &Path, e: std::io::Error| format!("{}: {e}", path.display());
    let bytes = std::fs::read(wasm).map_err(|e| io(wasm, e))?;
    let text = std::fs::read_to_string(glue).map_err(|e| io(glue, e))?;
    let (bytes, renames) = rename_imports(&bytes).map_err(|e| format!("{}: {e}", wasm.display()))?;
    let text = rename_in_glue(&text, &renames).map_err(|e| format!("{}: {e}", glue.display()))?;
    std::fs::write(wasm, bytes).map_err(|e| io(wasm, e))?;
    std::fs::write(glue, text).map_err(|e| io(glue, e))?;
    Ok(renames.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_names_are_distinct_and_short() {
        let names: Vec<String> = (0..52 * 53).map(short_name).collect();
        assert_eq!((names[0].as_str(), names[51].as_str(), names[52].as_str()), ("a", "Z", "aa"));
        assert_eq!(names.iter().collect::<std::collections::HashSet<_>>().len(), names.len());
        assert!(names.iter().all(|n| n.len() <= 2), "{:?}", names.last());
    }

    #[test]
    fn imports_and_glue_are_renamed_together() {
        // (import "./puma_lab_bg.js" "__wbg_f_1" (func 0)), (import "env" "g" (func 0)), then a custom section.
        let mut wasm = b"\0asm\x01\0\0\0".to_vec();
        let mut section = vec![2];
        for (module, field) in [(GLUE_MODULE, "__wbg_f_1"), ("env", "g")] {
            write_name(&mut section, module.as_bytes());
            write_name(&mut section, field.as_bytes());
            section.extend_from_slice(&[0, 0]);
        }
        wasm.push(2);
        write_leb(&mut wasm, section.len() as u32);
        wasm.extend_from_slice(&section);
        wasm.extend_from_slice(&[0, 2, 1, b'x']);
        let (out, renames) = rename_imports(&wasm).unwrap();
        assert_eq!(renames.get("__wbg_f_1").map(String::as_str), Some("a"));
        assert_eq!(renames.len(), 1);
        assert!(out.windows(3).any(|w| w == b"\x01g\0"), "env's import is kept");
        assert!(out.ends_with(&[0, 2, 1, b'x']), "other sections are kept");
        assert_eq!(rename_imports(&out).unwrap().1.len(), 0, "nothing is left under {GLUE_MODULE}");

        let glue = "const i = { __wbg_f_1: function() { return x.__wbg_f_10; } };\n\
                    return { \"./puma_lab_bg.js\": i };";
        let renamed = rename_in_glue(glue, &renames).unwrap();
        assert_eq!(renamed, "const i = { a: function() { return x.__wbg_f_10; } };\nreturn { a: i };");
        let twice = format!("{glue} __wbg_f_1");
        assert!(rename_in_glue(&twice, &renames).is_err(), "a name used twice is refused");
    }
}
