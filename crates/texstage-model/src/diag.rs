//! Located diagnostics: every error and warning names file, line and column.

use std::fmt;
use std::path::PathBuf;

/// A place in a source file (1-based line and column).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SourceLocation {
    /// The file as the user named it.
    pub file: PathBuf,
    /// 1-based line.
    pub line: u32,
    /// 1-based column (in characters).
    pub col: u32,
}

impl SourceLocation {
    /// A location in `file` at `line:col`.
    pub fn new(file: impl Into<PathBuf>, line: u32, col: u32) -> Self {
        Self {
            file: file.into(),
            line,
            col,
        }
    }
}

impl fmt::Display for SourceLocation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.col)
    }
}

/// How serious a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// The input is rejected.
    Error,
    /// The input is accepted, but something in it is not modelled.
    Warning,
}

/// One message about the user's input, with its location and a hint of what to do.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// Where it was found.
    pub location: SourceLocation,
    /// What is wrong.
    pub message: String,
    /// What the user can do about it.
    pub help: Option<String>,
    /// The source line the location points into, shown under the message
    /// with a caret at the column ([`Diagnostic::with_source`]).
    pub source_line: Option<String>,
}

/// The longest stretch of a source line shown under a message, in
/// characters; a longer line is shown as the window around the column.
const MAX_SHOWN_LINE: usize = 120;

impl Diagnostic {
    /// An error at `location`.
    pub fn error(location: SourceLocation, message: impl Into<String>, help: Option<String>) -> Self {
        Self {
            severity: Severity::Error,
            location,
            message: message.into(),
            help,
            source_line: None,
        }
    }

    /// This diagnostic with its line of `text` attached for the caret display.
    pub fn with_source(mut self, text: &str) -> Self {
        let index = self.location.line.saturating_sub(1) as usize;
        self.source_line = text.lines().nth(index).map(str::to_string);
        self
    }
}

/// Writes `line` with a caret under character column `col` (1-based):
/// tabs shown as one space so the caret stays under its character, and a
/// long line cut to the window around the column.
fn write_caret(f: &mut fmt::Formatter<'_>, line_no: u32, line: &str, col: u32) -> fmt::Result {
    let chars: Vec<char> = line
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect();
    let col = (col.max(1) as usize - 1).min(chars.len());
    let start = col.saturating_sub(MAX_SHOWN_LINE / 2).min(chars.len());
    let end = (start + MAX_SHOWN_LINE).min(chars.len());
    let mut shown: String = chars[start..end].iter().collect();
    let mut caret_at = col - start;
    if start > 0 {
        shown.insert(0, '…');
        caret_at += 1;
    }
    if end < chars.len() {
        shown.push('…');
    }
    let number = line_no.to_string();
    let gutter = " ".repeat(number.len());
    write!(
        f,
        "\n {number} | {}\n {gutter} | {}^",
        shown.trim_end(),
        " ".repeat(caret_at)
    )
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{}: {kind}: {}", self.location, self.message)?;
        if let Some(line) = &self.source_line {
            write_caret(f, self.location.line, line, self.location.col)?;
        }
        if let Some(help) = &self.help {
            write!(f, "\n  help: {help}")?;
        }
        Ok(())
    }
}

/// Every error found in one file, in the order found; never empty.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostics {
    first: Box<Diagnostic>,
    rest: Vec<Diagnostic>,
}

/// The most errors reported from one file; the parse stops at the next.
pub const MAX_ERRORS_PER_FILE: usize = 20;

impl Diagnostics {
    /// One error.
    pub fn one(first: Diagnostic) -> Self {
        Self {
            first: Box::new(first),
            rest: Vec::new(),
        }
    }

    /// The errors in `all`, or `None` when there are none.
    pub fn from_vec(all: Vec<Diagnostic>) -> Option<Self> {
        let mut all = all.into_iter();
        let first = all.next()?;
        Some(Self {
            first: Box::new(first),
            rest: all.collect(),
        })
    }

    /// The first error found.
    pub fn first(&self) -> &Diagnostic {
        &self.first
    }

    /// Every error, first to last.
    pub fn iter(&self) -> impl Iterator<Item = &Diagnostic> {
        std::iter::once(&*self.first).chain(&self.rest)
    }

    /// How many errors.
    pub fn len(&self) -> usize {
        1 + self.rest.len()
    }

    /// Never true: there is always a first error.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Each error with its source line from `text`.
    pub fn with_source(self, text: &str) -> Self {
        Self {
            first: Box::new(self.first.with_source(text)),
            rest: self.rest.into_iter().map(|d| d.with_source(text)).collect(),
        }
    }
}

impl From<Diagnostic> for Diagnostics {
    fn from(d: Diagnostic) -> Self {
        Self::one(d)
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{d}")?;
        }
        if !self.rest.is_empty() {
            write!(
                f,
                "\n{} errors in {}",
                self.len(),
                self.first.location.file.display()
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(line: u32, col: u32) -> Diagnostic {
        Diagnostic::error(
            SourceLocation::new("a.tss", line, col),
            "bad",
            Some("fix it".into()),
        )
    }

    #[test]
    fn the_caret_sits_under_the_column() {
        let d = at(2, 5).with_source("first\n\tab cdef\nthird");
        assert_eq!(
            d.to_string(),
            "a.tss:2:5: error: bad\n 2 |  ab cdef\n   |     ^\n  help: fix it"
        );
    }

    #[test]
    fn a_long_line_is_cut_around_the_column() {
        let line = format!("{}X{}", "a".repeat(500), "b".repeat(500));
        let d = at(1, 501).with_source(&line);
        let shown = d.to_string();
        let lines: Vec<&str> = shown.lines().collect();
        let caret = lines[2].find('^').unwrap();
        // The caret's char index equals the X's char index in the shown line.
        let x = lines[1].chars().position(|c| c == 'X').unwrap();
        assert_eq!(lines[2][..caret].chars().count(), x);
        assert!(lines[1].chars().count() < 140, "{}", lines[1]);
    }

    #[test]
    fn a_location_past_the_text_shows_no_line() {
        let d = at(9, 1).with_source("one line");
        assert!(!d.to_string().contains('|'));
    }

    #[test]
    fn several_errors_are_all_shown_and_counted() {
        let all = Diagnostics::from_vec(vec![at(1, 1), at(3, 2)]).unwrap();
        let text = all.to_string();
        assert!(text.contains("a.tss:1:1") && text.contains("a.tss:3:2"), "{text}");
        assert!(text.ends_with("2 errors in a.tss"), "{text}");
        assert!(Diagnostics::from_vec(Vec::new()).is_none());
    }
}
