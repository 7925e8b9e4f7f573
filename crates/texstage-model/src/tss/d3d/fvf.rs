//! `SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_TEX1)`: the vertex
//! format, as `|`-joined `D3DFVF_*` names, `D3DFVF_TEXCOORDSIZE1..4(n)`
//! macros, numbers and parentheses ([`crate::fvf`] decodes the word).
//!
//! Direct3D 8's `SetVertexShader(fvf)` reads the same way. Object-like
//! `#define`s (the SDK samples' `#define D3DFVF_CUSTOMVERTEX (...)`) are
//! expanded before this runs ([`super::macros`]). A name that is still no
//! `D3DFVF_*` flag (a Direct3D 9 shader object, `NULL`, a misspelling)
//! makes the call a located warning that leaves the vertex format unset,
//! as every unmodelled call is; a malformed word (no position, a bad size,
//! unknown bits) is an error.

use super::calls::Call;
use super::Parser;
use crate::fvf::{texcoord_size_bits, VertexFormat, FVF_NAMES};
use crate::setup::StateRef;
use crate::tss::build::{Note, PResult};
use crate::tss::cursor::Cursor;
use crate::tss::lexer::{clip, Tok};

const HELP: &str =
    "write D3DFVF_* names joined by |, e.g. SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_TEX1)";

impl Parser<'_> {
    /// `SetFVF(fvf)`, after its `(`.
    pub(super) fn set_fvf(&mut self, c: &mut Cursor<'_>, call: &Call<'_>) -> PResult<()> {
        let pos = c.pos();
        if let Some(note) = unknown_name(c.rest()) {
            c.skip_arg();
            call.close(c)?;
            self.b.warn(note);
            return Ok(());
        }
        let code = fvf_or(c, 0)?;
        call.close(c)?;
        let format = VertexFormat::decode(code).map_err(|e| Note::new(pos, e).help(HELP))?;
        self.b.setup.vertex_format = Some(format);
        self.b.record(StateRef::render("FVF"), pos);
        Ok(())
    }
}

/// The first name in the argument (up to its closing `)`) that is neither
/// a `D3DFVF_*` flag nor a `D3DFVF_TEXCOORDSIZEn` macro, as a warning.
fn unknown_name(toks: &[crate::tss::lexer::Token]) -> Option<Note> {
    let mut depth = 0usize;
    for t in toks {
        match &t.tok {
            Tok::Punct("(") => depth += 1,
            Tok::Punct(")") if depth == 0 => return None,
            Tok::Punct(")") => depth -= 1,
            Tok::Ident(name)
                if !name.starts_with("D3DFVF_TEXCOORDSIZE") && !FVF_NAMES.iter().any(|(n, _)| n == name) =>
            {
                let names: Vec<String> = FVF_NAMES.iter().map(|(n, _)| n.to_string()).collect();
                return Some(
                    Note::new(
                        t.pos,
                        format!(
                            "`{}` is not a D3DFVF_* flag texstage knows (a shader, or a function-like macro?): not modelled here; the vertex format stays unset",
                            clip(name)
                        ),
                    )
                    .help(format!(
                        "{}; or write the flags themselves",
                        crate::tss::states::suggest(name, &names)
                    )),
                );
            }
            _ => {}
        }
    }
    None
}

/// `term ('|' term)*`.
fn fvf_or(c: &mut Cursor<'_>, depth: usize) -> PResult<u32> {
    let mut v = fvf_term(c, depth)?;
    while c.eat("|").is_some() {
        v |= fvf_term(c, depth)?;
    }
    Ok(v)
}

fn fvf_term(c: &mut Cursor<'_>, depth: usize) -> PResult<u32> {
    if depth > 16 {
        return Err(Note::new(c.pos(), "parentheses nested too deeply").help(HELP));
    }
    if c.eat("(").is_some() {
        let v = fvf_or(c, depth + 1)?;
        c.expect(")", "to close the parenthesis")?;
        return Ok(v);
    }
    let Some(t) = c.peek() else {
        return Err(c.error_expected("a D3DFVF_* value").help(HELP));
    };
    match &t.tok {
        Tok::Int(n) => {
            c.bump();
            Ok(*n)
        }
        Tok::Ident(name) => {
            c.bump();
            if let Some(size) = name.strip_prefix("D3DFVF_TEXCOORDSIZE") {
                let size: u8 = size.parse().unwrap_or(0);
                c.expect("(", &format!("after `{}`", clip(name)))?;
                let set = match c.bump().map(|t| &t.tok) {
                    Some(Tok::Int(n)) => *n,
                    _ => {
                        return Err(Note::new(t.pos, "D3DFVF_TEXCOORDSIZEn takes a set number 0..7")
                            .help("write e.g. D3DFVF_TEXCOORDSIZE3(0)"))
                    }
                };
                c.expect(")", "after the set number")?;
                return texcoord_size_bits(size, set).ok_or_else(|| {
                    Note::new(
                        t.pos,
                        format!("`{}({set})` is not a texture-coordinate size", clip(name)),
                    )
                    .help("use D3DFVF_TEXCOORDSIZE1..4 with a set 0..7")
                });
            }
            FVF_NAMES
                .iter()
                .find(|(n, _)| n == name)
                .map(|&(_, v)| v)
                .ok_or_else(|| {
                    Note::new(t.pos, format!("`{}` is not a D3DFVF_* flag", clip(name))).help(HELP)
                })
        }
        _ => Err(c.error_expected("a D3DFVF_* value").help(HELP)),
    }
}
