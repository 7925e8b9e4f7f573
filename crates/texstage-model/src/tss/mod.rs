#![doc = include_str!("../../../../docs/tss-format.md")]
//!
//! # In the code
//!
//! [`parse_tss`] picks the syntax with [`detect_syntax`] and hands the
//! text to `d3d` (pasted Direct3D code) or `native`; both write through
//! one `build::Builder` into a [`StageSetup`], recording each value's
//! location in [`StageSetup::origins`] and each unmodelled statement in
//! [`StageSetup::warnings`]. `lexer`, `cursor` and `expr` tokenise and
//! evaluate Direct3D expressions; `states`, `values`, `sampler` and
//! `render` map Direct3D names and codes to the model.

mod build;
mod cursor;
mod d3d;
mod expr;
mod lexer;
mod native;
mod render;
mod sampler;
mod states;
mod values;

pub use build::MAX_WARNINGS_PER_FILE;
pub use d3d::{MAX_EXPANDED_TOKENS, MAX_MACRO_DEPTH};
pub use values::is_denormal;

#[cfg(test)]
mod tests_d3d;
#[cfg(test)]
mod tests_doc;
#[cfg(test)]
mod tests_errors;
#[cfg(test)]
mod tests_fvf;
#[cfg(test)]
mod tests_legacy;
#[cfg(test)]
mod tests_native;
#[cfg(test)]
mod tests_prop;
#[cfg(test)]
mod tests_render;
#[cfg(test)]
mod tests_sampler;
#[cfg(test)]
mod tests_transform;

use std::path::Path;

use crate::diag::{Diagnostics, Severity};
use crate::setup::StageSetup;

pub(crate) use build::{Note, Pos};

/// A `.tss` file could not be parsed.
#[derive(Debug, thiserror::Error)]
pub enum TssError {
    /// The file could not be read.
    #[error("{path}: cannot read stage setup: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file has errors, each at a location, shown with its line.
    #[error("{0}")]
    Syntax(Diagnostics),
}

/// The two `.tss` syntaxes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Syntax {
    /// Pasted Direct3D 7/8/9 C/C++ code.
    Direct3D,
    /// The native `stage N { ... }` syntax.
    Native,
}

const C_DIRECTIVES: &[&str] = &[
    "include", "define", "undef", "if", "ifdef", "ifndef", "else", "elif", "endif", "pragma", "error",
    "warning", "line",
];

/// Which syntax `source` is written in: native when its first word, after
/// comments and blank lines, is `stage` followed by a number, or a native
/// setting (`tfactor`, `color`, `texture`, ...) followed by `=`, or when it
/// holds only comments one of which is a `#` comment (not a C directive).
pub fn detect_syntax(source: &str) -> Syntax {
    let cs: Vec<char> = source.chars().collect();
    let mut i = 0;
    let skip_ws = |i: &mut usize| {
        while cs.get(*i).is_some_and(|c| c.is_whitespace()) {
            *i += 1;
        }
    };
    let mut hash_comment = false;
    loop {
        skip_ws(&mut i);
        match (cs.get(i), cs.get(i + 1)) {
            (Some('/'), Some('/')) | (Some('#'), _) => {
                let hash = cs.get(i) == Some(&'#');
                let line_start = i;
                while cs.get(i).is_some_and(|c| *c != '\n') {
                    i += 1;
                }
                if hash {
                    let line: String = cs.get(line_start + 1..i).unwrap_or_default().iter().collect();
                    let word = line
                        .trim_start()
                        .split(|c: char| !c.is_ascii_alphanumeric())
                        .next()
                        .unwrap_or("");
                    hash_comment |= !C_DIRECTIVES.contains(&word);
                }
            }
            (Some('/'), Some('*')) => {
                i += 2;
                while i < cs.len() && !(cs[i] == '*' && cs.get(i + 1) == Some(&'/')) {
                    i += 1;
                }
                i = (i + 2).min(cs.len());
            }
            _ => break,
        }
    }
    let start = i;
    while cs.get(i).is_some_and(|c| c.is_ascii_alphanumeric() || *c == '_') {
        i += 1;
    }
    let word: String = cs.get(start..i).unwrap_or_default().iter().collect();
    skip_ws(&mut i);
    let next = cs.get(i).copied();
    let native = if word.eq_ignore_ascii_case("stage") {
        next.is_some_and(|c| c.is_ascii_digit())
    } else {
        native::is_key(&word) && next == Some('=') && cs.get(i + 1) != Some(&'=')
    };
    if native || (hash_comment && word.is_empty()) {
        Syntax::Native
    } else {
        Syntax::Direct3D
    }
}

/// Parses `.tss` text; `file` names it in diagnostics and is the base for texture paths.
pub fn parse_tss(source: &str, file: &Path) -> Result<StageSetup, TssError> {
    let mut b = build::Builder::new(file);
    if source.trim().is_empty() {
        b.warn_empty();
    }
    let parsed = match detect_syntax(source) {
        Syntax::Native => native::parse(source, &mut b),
        Syntax::Direct3D => d3d::parse(source, &mut b),
    };
    parsed.map_err(|notes| {
        let all = notes
            .into_iter()
            .map(|n| n.into_diagnostic(file, Severity::Error))
            .collect();
        match Diagnostics::from_vec(all) {
            Some(d) => TssError::Syntax(d.with_source(source)),
            None => TssError::Syntax(Diagnostics::one(
                Note::new(Pos { line: 1, col: 1 }, "the parse failed without a message")
                    .into_diagnostic(file, Severity::Error),
            )),
        }
    })?;
    Ok(b.finish())
}

/// Reads and parses a `.tss` file.
pub fn load_tss(path: &Path) -> Result<StageSetup, TssError> {
    let text = crate::text_file::read(path).map_err(|source| TssError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_tss(&text, path)
}
