//! Texture matrices in pasted Direct3D code: `D3DXMATRIX m(16 floats);`,
//! `D3DMATRIX m = { 16 floats };` (inner braces allowed) and
//! `SetTransform(D3DTS_TEXTUREn, &m)` (DX7: `D3DTRANSFORMSTATE_TEXTUREn`,
//! or the raw value 16 + n). The matrix is stored as Direct3D lays it out,
//! `_11 _12 _13 _14 _21 ... _44`; every entry must be a finite number.
//! `SetTransform` of any other transform state (WORLD, VIEW, PROJECTION)
//! is reported as not modelled.

use super::calls::Call;
use super::{Parser, END};
use crate::tss::build::{stage_index, Note, PResult, Pos};
use crate::tss::cursor::Cursor;
use crate::tss::expr::{value, Env, Want};
use crate::tss::lexer::{clip, Token};
use crate::tss::values::as_float;

const MATRIX_TYPES: &[&str] = &["D3DXMATRIX", "D3DMATRIX", "D3DXMATRIXA16"];

/// The stage of a `D3DTS_TEXTUREn` name, `None` for other transform names.
fn texture_state(name: &str) -> Option<u32> {
    let rest = name
        .strip_prefix("D3DTS_TEXTURE")
        .or_else(|| name.strip_prefix("D3DTRANSFORMSTATE_TEXTURE"))?;
    rest.parse().ok()
}

impl Parser<'_> {
    /// A matrix declaration; false when the statement is not one.
    pub(super) fn matrix_declaration(&mut self, stmt: &[Token], end: Pos) -> PResult<bool> {
        let mut c = Cursor::new(stmt, end, END);
        while c
            .peek()
            .and_then(Token::ident)
            .is_some_and(|s| matches!(s, "const" | "static"))
        {
            c.bump();
        }
        if !c
            .peek()
            .and_then(Token::ident)
            .is_some_and(|t| MATRIX_TYPES.contains(&t))
        {
            return Ok(false);
        }
        c.bump();
        let Some((name, npos)) = c.ident() else {
            return Ok(false);
        };
        let close = if c.eat("(").is_some() {
            ")"
        } else if c.eat("=").is_some() && c.eat("{").is_some() {
            "}"
        } else {
            self.b.warn(Note::new(
                npos,
                format!(
                    "matrix `{}` without 16 values is not modelled; using it is an error",
                    clip(name)
                ),
            ));
            return Ok(true);
        };
        let env = Env {
            vars: &self.vars,
            native: false,
        };
        let mut m = [0.0f32; 16];
        let mut depth = 0usize;
        let mut n = 0usize;
        loop {
            while c.eat("{").is_some() {
                depth += 1;
            }
            let v = value(&mut c, &env, Want::Number)?;
            let f = as_float(&v, false, "a texture matrix entry")?;
            let Some(slot) = m.get_mut(n) else {
                return Err(
                    Note::new(v.pos, "a matrix has 16 entries; this is the 17th").help("write 16 numbers")
                );
            };
            *slot = f;
            n += 1;
            while depth > 0 && c.eat("}").is_some() {
                depth -= 1;
            }
            if c.eat(",").is_none() {
                break;
            }
        }
        c.expect(close, "after the matrix entries")?;
        if n != 16 {
            return Err(
                Note::new(npos, format!("matrix `{}` has {n} entries, not 16", clip(name)))
                    .help("write the 16 entries _11, _12, ... _44"),
            );
        }
        if !c.at_end() {
            return Err(c.error_expected("`;` after the matrix"));
        }
        self.mats.insert(name.to_string(), m);
        Ok(true)
    }

    /// `SetTransform(state, &matrix)`, after its `(`.
    pub(super) fn set_transform(&mut self, c: &mut Cursor<'_>, call: &Call<'_>) -> PResult<()> {
        let spos = c.pos();
        let stage = match c.peek().and_then(Token::ident) {
            Some(name) => {
                c.bump();
                texture_state(name).ok_or(name)
            }
            None => {
                let env = Env {
                    vars: &self.vars,
                    native: false,
                };
                let v = value(c, &env, Want::Index)?;
                let n = crate::tss::values::as_index(&v)?;
                n.checked_sub(16).ok_or("a non-texture transform")
            }
        };
        call.comma(c, "the transform state")?;
        let stage = match stage {
            Ok(s) => stage_index(s, spos)?,
            Err(what) => {
                c.skip_arg();
                self.b.warn(Note::new(
                    spos,
                    format!("SetTransform({}) is not modelled yet; ignored", clip(what)),
                ));
                return call.close(c);
            }
        };
        c.eat("&");
        let Some((name, pos)) = c.ident() else {
            return Err(c.error_expected("the matrix, e.g. &m"));
        };
        let Some(&m) = self.mats.get(name) else {
            return Err(
                Note::new(pos, format!("`{}` is not a matrix declared earlier", clip(name)))
                    .help("declare it first, e.g. D3DXMATRIX m(1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1);"),
            );
        };
        call.close(c)?;
        self.b.set_texture_matrix(stage, m, spos);
        Ok(())
    }
}
