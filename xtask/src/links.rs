//! The Markdown links of README.md and docs/*.md resolve inside the repository: each relative target
//! exists (a file or a folder), none leaves the repository or points at an external URL, and an anchor
//! into a Markdown file names one of its headings (GitHub's heading slugs). Run by the native tests.

use std::path::{Component, Path, PathBuf};

/// The Markdown files whose links are checked, relative to the root.
fn documents(root: &Path) -> Vec<PathBuf> {
    let mut files = vec![root.join("README.md")];
    if let Ok(entries) = std::fs::read_dir(root.join("docs")) {
        let mut docs: Vec<PathBuf> = entries
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "md"))
            .collect();
        docs.sort();
        files.extend(docs);
    }
    files
}

/// The text outside fenced code blocks and inline code spans, line by line (code is not a link).
fn prose_lines(text: &str) -> Vec<(usize, String)> {
    let mut in_fence = false;
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            in_fence = !in_fence;
            continue;
        }
        if in_fence {
            continue;
        }
        // Drop `code spans`: every other backtick-delimited piece.
        let prose: String = line.split('`').step_by(2).collect::<Vec<_>>().join(" ");
        out.push((n + 1, prose));
    }
    out
}

/// The targets of inline links and images `[text](target)` and of reference definitions `[x]: target`.
fn link_targets(line: &str) -> Vec<String> {
    let mut targets = Vec::new();
    let mut rest = line;
    while let Some(at) = rest.find("](") {
        let after = &rest[at + 2..];
        let end = after.find(')').unwrap_or(after.len());
        let target = after[..end].split_whitespace().next().unwrap_or("");
        targets.push(target.trim_start_matches('<').trim_end_matches('>').to_string());
        rest = &after[end..];
    }
    let trimmed = line.trim_start();
    if trimmed.starts_with('[')
        && let Some(at) = trimmed.find("]: ")
    {
        targets.push(trimmed[at + 3..].split_whitespace().next().unwrap_or("").to_string());
    }
    targets
}

/// GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || matches!(c, ' ' | '-' | '_'))
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The anchors of a Markdown file's headings (outside code blocks).
fn anchors(text: &str) -> Vec<String> {
    prose_lines(text)
        .into_iter()
        .filter_map(|(_, line)| {
            let hashes = line.chars().take_while(|&c| c == '#').count();
            (1..=6).contains(&hashes).then(|| slug(&line[hashes..]))
        })
        .collect()
}

/// Whether `path` (already joined to a document's folder) stays inside `root`, without touching the disk.
fn stays_inside(root: &Path, path: &Path) -> bool {
    let mut depth: i64 = 0;
    let relative = path.strip_prefix(root).unwrap_or(path);
    for part in relative.components() {
        match part {
            Component::ParentDir => depth -= 1,
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            _ => return false,
        }
        if depth < 0 {
            return false;
        }
    }
    true
}

/// Every broken link, as `file:line: target: why`.
pub fn broken_links(root: &Path) -> Vec<String> {
    let mut problems = Vec::new();
    for doc in documents(root) {
        let name = doc.strip_prefix(root).unwrap_or(&doc).display().to_string();
        let Ok(text) = std::fs::read_to_string(&doc) else {
            problems.push(format!("{name}: cannot be read"));
            continue;
        };
        let folder = doc.parent().unwrap_or(root);
        for (line, prose) in prose_lines(&text) {
            for target in link_targets(&prose) {
                let mut fail = |why: &str| problems.push(format!("{name}:{line}: {target}: {why}"));
                if target.is_empty() {
                    fail("empty link target");
                    continue;
                }
                if target.contains("://") || target.starts_with("mailto:") {
                    fail("an external URL; describe it in a docs/ file instead");
                    continue;
                }
                let (file, anchor) = match target.split_once('#') {
                    Some((file, anchor)) => (file, Some(anchor)),
                    None => (target.as_str(), None),
                };
                let path = if file.is_empty() { doc.clone() } else { folder.join(file) };
                if !stays_inside(root, &path) {
                    fail("leaves the repository");
                    continue;
                }
                if !path.exists() {
                    fail("no such file or folder in the repository");
                    continue;
                }
                if let Some(anchor) = anchor
                    && path.extension().is_some_and(|x| x == "md")
                {
                    let target_text = std::fs::read_to_string(&path).unwrap_or_default();
                    if !anchors(&target_text).iter().any(|a| a == anchor) {
                        fail("no heading with that anchor");
                    }
                }
            }
        }
    }
    problems
}

/// `cargo xtask links`: lists the broken links and fails if there are any.
pub fn command() -> Result<(), String> {
    let problems = broken_links(&crate::root());
    if problems.is_empty() {
        println!("xtask: every link of README.md and docs/*.md resolves inside the repository");
        return Ok(());
    }
    Err(format!("broken links in README.md or docs/:\n{}", problems.join("\n")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_resolve() {
        let problems = broken_links(&crate::root());
        assert!(problems.is_empty(), "broken links in README.md or docs/:\n{}", problems.join("\n"));
    }

    #[test]
    fn the_checker_finds_broken_links() {
        assert_eq!(link_targets("see [a](docs/x.md#y \"t\") and ![b](<c.png>)"), ["docs/x.md#y", "c.png"]);
        assert_eq!(link_targets("[ref]: ../out.md"), ["../out.md"]);
        let prose: Vec<String> =
            prose_lines("`[a](b)` [c](d)\n```\n[e](f)\n```").into_iter().map(|(_, l)| l).collect();
        assert_eq!(prose.iter().flat_map(|l| link_targets(l)).collect::<Vec<_>>(), ["d"]);
        assert_eq!(slug("1. The arm: frames and parameters"), "1-the-arm-frames-and-parameters");
        let root = Path::new("/repo");
        assert!(stays_inside(root, &root.join("docs/../README.md")));
        assert!(!stays_inside(root, &root.join("../shared/spec.md")));
    }
}
