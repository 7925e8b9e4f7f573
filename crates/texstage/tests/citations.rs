//! Citations a reader of this repository alone can follow.
//!
//! Walks the repository's text files (README, docs, crates, scenes, shaders,
//! ci) and fails, naming `file:line`, on any path outside the repository
//! (the parent checkout's `shared/` folder, absolute `/work` paths, the
//! research notes kept there) and on the private shorthand those notes
//! introduced (a word for DXVK, Wine and Mesa together). Citations go to the public source itself or to a point
//! of `docs/sources.md`; every such point (`docs/sources.md d.14`,
//! `sources.md#b10`) must exist there as an `<a id="...">` anchor.
//!
//! The forbidden strings are assembled with `concat!` so this file does not
//! match itself.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Substrings no tracked text may contain (compared case-insensitively).
const FORBIDDEN: &[&str] = &[
    concat!("..", "/shared", "/"),
    concat!("shared", "/reference"),
    concat!("shared", "/yardsticks"),
    concat!("shared", "/seed"),
    concat!("/wo", "rk/"),
    concat!("pe", "ers-fixed-function"),
    concat!("hardware", "-profiles.md"),
    concat!("seed", "-techniques.md"),
    concat!("accuracy", "-and-render-checks"),
    concat!("performance", "-baseline.md"),
    concat!("code-style", "-anchors"),
];

/// A word no tracked text may use: the shorthand for the outside notes.
const FORBIDDEN_WORD: &str = concat!("pe", "ers");

/// Top-level entries scanned; directories recursively, minus `target` and
/// hidden folders.
const SCANNED: &[&str] = &[
    "README.md",
    "Cargo.toml",
    "rustfmt.toml",
    ".gitignore",
    "crates",
    "docs",
    "scenes",
    "shaders",
    "ci",
    ".ci",
];

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn collect(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .map(|e| e.expect("directory entry").path())
            .collect();
        entries.sort();
        for entry in entries {
            let name = entry.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if entry.is_dir() && (name == "target" || name.starts_with('.')) {
                continue;
            }
            collect(&entry, out);
        }
    } else if path.is_file() {
        out.push(path.to_path_buf());
    }
}

/// Whether `line` holds `word` as a whole word (letters, digits and `_`
/// on neither side), ignoring case.
fn has_word(line: &str, word: &str) -> bool {
    let lower = line.to_lowercase();
    let is_word_char = |c: char| c.is_alphanumeric() || c == '_';
    lower.match_indices(word).any(|(at, _)| {
        let before = lower[..at].chars().next_back();
        let after = lower[at + word.len()..].chars().next();
        !before.is_some_and(is_word_char) && !after.is_some_and(is_word_char)
    })
}

/// The `docs/sources.md` anchors a line cites: `sources.md`, `#` and an id, and
/// `sources.md X.N` (with `, Y.M` following) or `sources.md section X`.
fn cited_anchors(line: &str) -> Vec<String> {
    let mut ids = Vec::new();
    for (at, m) in line.match_indices("sources.md") {
        let rest = &line[at + m.len()..];
        if let Some(anchor) = rest.strip_prefix('#') {
            let id: String = anchor
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
                .collect();
            ids.push(id);
            continue;
        }
        let mut rest = rest.trim_start_matches(['`', ']', ')', ',', ':', ' ']);
        if let Some(section) = rest.strip_prefix("section ") {
            if let Some(c) = section.chars().next().filter(char::is_ascii_lowercase) {
                ids.push(c.to_string());
            }
            continue;
        }
        // Points like `d.14`, `b.10`, then optionally `, b.9` and so on.
        loop {
            let mut chars = rest.chars();
            let (Some(letter), Some('.')) = (chars.next(), chars.next()) else {
                break;
            };
            let digits: String = chars.take_while(char::is_ascii_digit).collect();
            if !letter.is_ascii_lowercase() || digits.is_empty() {
                break;
            }
            ids.push(format!("{letter}{digits}"));
            rest = &rest[2 + digits.len()..];
            // Skip a range's tail (`–13`) before looking for `, x.N`.
            rest = rest.trim_start_matches(|c: char| c == '–' || c == '-' || c.is_ascii_digit());
            match rest.strip_prefix(", ") {
                Some(next) => rest = next,
                None => break,
            }
        }
    }
    ids
}

/// Every `<a id="...">` of `docs/sources.md`.
fn anchors(sources_md: &str) -> BTreeSet<String> {
    sources_md
        .match_indices("<a id=\"")
        .filter_map(|(at, m)| {
            let rest = &sources_md[at + m.len()..];
            rest.find('"').map(|end| rest[..end].to_string())
        })
        .collect()
}

/// The problems of one file's text, as `file:line: what`.
fn scan_text(name: &str, text: &str, known: &BTreeSet<String>) -> Vec<String> {
    let mut problems = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let lower = line.to_lowercase();
        for bad in FORBIDDEN {
            if lower.contains(bad) {
                problems.push(format!(
                    "{name}:{}: cites `{bad}`, a path outside the repository",
                    i + 1
                ));
            }
        }
        if has_word(line, FORBIDDEN_WORD) {
            problems.push(format!(
                "{name}:{}: `{FORBIDDEN_WORD}` shorthand; cite the public source or docs/sources.md",
                i + 1
            ));
        }
        for id in cited_anchors(line) {
            if !known.contains(&id) {
                problems.push(format!("{name}:{}: docs/sources.md has no point `{id}`", i + 1));
            }
        }
    }
    problems
}

#[test]
fn repository_cites_only_sources_inside_it_or_public() {
    let root = repo_root();
    let sources_md = std::fs::read_to_string(root.join("docs/sources.md")).expect("docs/sources.md");
    let known = anchors(&sources_md);
    assert!(
        known.contains("d15") && known.contains("b10"),
        "docs/sources.md lost its anchors"
    );

    let mut files = Vec::new();
    for entry in SCANNED {
        collect(&root.join(entry), &mut files);
    }
    assert!(
        files.len() > 100,
        "found only {} files under {}",
        files.len(),
        root.display()
    );

    let mut problems = Vec::new();
    let mut scanned = 0;
    for file in &files {
        // Binary files (PNGs) are not text and hold no citations.
        let Ok(text) = std::fs::read_to_string(file) else {
            continue;
        };
        scanned += 1;
        let name = file.strip_prefix(&root).unwrap_or(file).display().to_string();
        problems.extend(scan_text(&name, &text, &known));
    }
    assert!(scanned > 100, "scanned only {scanned} text files");
    assert!(
        problems.is_empty(),
        "{} citation problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

/// The scanner itself finds each kind of problem, on the right line.
#[test]
fn scanner_reports_each_problem_with_its_line() {
    let known = anchors("<a id=\"b10\"></a> <a id=\"d14\"></a> <a id=\"c\"></a>");
    let text = [
        "fine: DXVK commit 35a9934c, d9vk#306, docs/sources.md d.14",
        concat!("// see ..", "/shared", "/reference/notes.md"),
        concat!("/// from /wo", "rk/main/notes"),
        concat!("// the ", "Pe", "ers", " (b) formula"),
        concat!(
            "docs/sources",
            ".md b.10, d.99 and [x](sources",
            ".md#nope), sources",
            ".md section c"
        ),
        concat!("peer", "ing and ", "pe", "erset", " are other words"),
    ]
    .join("\n");
    let problems = scan_text("x.rs", &text, &known);
    let lines: Vec<&str> = problems
        .iter()
        .map(|p| p.split(": ").next().unwrap_or(""))
        .collect();
    assert_eq!(
        lines,
        ["x.rs:2", "x.rs:2", "x.rs:3", "x.rs:4", "x.rs:5", "x.rs:5"],
        "{problems:#?}"
    );
    assert!(
        problems[4].contains("`d99`") && problems[5].contains("`nope`"),
        "{problems:#?}"
    );
}
