//! `SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_TEX1)`: the vertex
//! format, as `|`-joined `D3DFVF_*` names, `D3DFVF_TEXCOORDSIZE1..4(n)`
//! macros, numbers and parentheses ([`crate::fvf`] decodes the word).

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
        let code = fvf_or(c, 0)?;
        call.close(c)?;
        let format = VertexFormat::decode(code).map_err(|e| Note::new(pos, e).help(HELP))?;
        self.b.setup.vertex_format = Some(format);
        self.b.record(StateRef::render("FVF"), pos);
        Ok(())
    }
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
