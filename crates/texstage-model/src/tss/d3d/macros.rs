//! Object-like `#define NAME tokens` in pasted code, expanded before the
//! statements are read, so SDK idioms such as
//! `#define D3DFVF_CUSTOMVERTEX (D3DFVF_XYZRHW | D3DFVF_DIFFUSE)` followed by
//! `SetFVF(D3DFVF_CUSTOMVERTEX)`, or `#define BUMP_STAGE 1`, mean what the
//! C preprocessor made of them. `#undef NAME` ends a definition.
//!
//! Function-like macros (`#define F(x) ...`), conditionals and every other
//! directive stay preprocessor lines, which the parser reports as
//! unmodelled. An expanded token carries the position of the name it
//! replaced, so errors point at the use. A macro that names itself,
//! directly or through others, stops expanding there (as C does).
//!
//! Expansion is bounded, so a few lines cannot ask for gigabytes
//! (`#define A1 (A0|A0)` ... `#define A40 (A39|A39)` doubles forty
//! times): nesting deeper than [`MAX_DEPTH`] or a file growing past
//! [`MAX_EXPANDED_TOKENS`] tokens is an error at the use that went over,
//! naming the limit.

use std::collections::{BTreeMap, BTreeSet};

use crate::tss::build::Note;
use crate::tss::lexer::{lex, Mode, Tok, Token};

/// The deepest chain of macros naming macros that is expanded (C
/// compilers allow more; no SDK setup comes near it).
pub const MAX_DEPTH: usize = 32;

/// The most tokens a setup may hold after expansion: 250 000, 25 times
/// the largest pasted setup seen (about 10 000 tokens), and about 25 MB.
pub const MAX_EXPANDED_TOKENS: usize = 250_000;

/// `toks` with every object-like macro defined in them expanded, and the
/// `#define` / `#undef` lines that were understood removed; an error where
/// expansion goes past [`MAX_DEPTH`] or [`MAX_EXPANDED_TOKENS`].
pub(super) fn expand(toks: Vec<Token>) -> Result<Vec<Token>, Note> {
    let mut defined: BTreeMap<String, Vec<Token>> = BTreeMap::new();
    let mut out = Vec::with_capacity(toks.len());
    for t in toks {
        let at = t.pos;
        match &t.tok {
            Tok::Directive(text) => match directive(text) {
                Some(Directive::Define(name, body)) => {
                    defined.insert(name, body);
                }
                Some(Directive::Undef(name)) => {
                    defined.remove(&name);
                }
                None => out.push(t),
            },
            Tok::Ident(name) if defined.contains_key(name) => {
                let mut active = BTreeSet::new();
                substitute(&t, &defined, &mut active, 0, &mut out).map_err(|limit| limit.note(&t))?;
            }
            _ => out.push(t),
        }
        if out.len() > MAX_EXPANDED_TOKENS {
            return Err(Limit::Size.note_at(at, "this line"));
        }
    }
    Ok(out)
}

/// Which bound an expansion went past.
enum Limit {
    Depth,
    Size,
}

impl Limit {
    /// The error at the macro use `at`.
    fn note(self, at: &Token) -> Note {
        let name = match &at.tok {
            Tok::Ident(n) => n.as_str(),
            _ => "this line",
        };
        self.note_at(at.pos, name)
    }

    fn note_at(self, pos: crate::tss::build::Pos, name: &str) -> Note {
        match self {
            Limit::Depth => Note::new(
                pos,
                format!("`{name}` expands through more than {MAX_DEPTH} nested #defines"),
            )
            .help("texstage expands object-like macros at most 32 deep; define the value directly"),
            Limit::Size => Note::new(
                pos,
                format!("the #defines expand this setup past {MAX_EXPANDED_TOKENS} tokens at `{name}`"),
            )
            .help("a macro defined in terms of others repeats them; texstage stops at 250 000 tokens. Write the value out"),
        }
    }
}

enum Directive {
    Define(String, Vec<Token>),
    Undef(String),
}

/// An object-like `#define` or an `#undef`; `None` for anything else
/// (including a body that does not lex as C tokens).
fn directive(text: &str) -> Option<Directive> {
    let rest = text.strip_prefix('#')?.trim_start();
    let (word, rest) = split_word(rest);
    let (name, after) = split_word(rest.trim_start());
    let is_name = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    if !is_name {
        return None;
    }
    match word {
        "undef" => Some(Directive::Undef(name.to_string())),
        // `#define F(x)`: the `(` touches the name, a function-like macro.
        "define" if after.starts_with('(') => None,
        "define" => {
            let body = lex(after, Mode::C).ok()?;
            if body.iter().any(|t| matches!(t.tok, Tok::Directive(_))) {
                return None;
            }
            Some(Directive::Define(name.to_string(), body))
        }
        _ => None,
    }
}

/// The leading identifier-like word of `s` and what follows it.
fn split_word(s: &str) -> (&str, &str) {
    let end = s
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    s.split_at(end)
}

/// Appends the expansion of the macro named by `at` to `out`.
fn substitute(
    at: &Token,
    defined: &BTreeMap<String, Vec<Token>>,
    active: &mut BTreeSet<String>,
    depth: usize,
    out: &mut Vec<Token>,
) -> Result<(), Limit> {
    if out.len() > MAX_EXPANDED_TOKENS {
        return Err(Limit::Size);
    }
    let Tok::Ident(name) = &at.tok else {
        out.push(at.clone());
        return Ok(());
    };
    let body = match defined.get(name) {
        Some(_) if depth >= MAX_DEPTH && !active.contains(name) => return Err(Limit::Depth),
        Some(body) if !active.contains(name) => body,
        _ => {
            out.push(at.clone());
            return Ok(());
        }
    };
    active.insert(name.clone());
    for b in body {
        let placed = Token {
            tok: b.tok.clone(),
            pos: at.pos,
            end: at.end,
        };
        substitute(&placed, defined, active, depth + 1, out)?;
    }
    active.remove(name);
    Ok(())
}
