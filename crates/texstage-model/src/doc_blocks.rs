//! Test support: the fenced code blocks of a markdown document, so the
//! tests of `scene` and `tss` can parse every example in
//! `docs/scene-format.md` and `docs/tss-format.md` (the module docs).

/// Each fenced code block of `markdown` (1-based line of its first line,
/// info string, body).
pub(crate) fn fenced_blocks(markdown: &str) -> Vec<(usize, String, String)> {
    let mut out = Vec::new();
    let mut open: Option<(usize, String, String)> = None;
    for (n, line) in markdown.lines().enumerate() {
        match (&mut open, line.trim_start().strip_prefix("```")) {
            (None, Some(info)) => open = Some((n + 2, info.trim().to_string(), String::new())),
            (Some(_), Some(_)) => out.extend(open.take()),
            (Some((.., body)), None) => {
                body.push_str(line);
                body.push('\n');
            }
            (None, None) => {}
        }
    }
    assert!(open.is_none(), "an unclosed code block");
    out
}
