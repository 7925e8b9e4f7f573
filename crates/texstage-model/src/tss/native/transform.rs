//! Texture-coordinate transforms in the native syntax, inside `stage N { }`:
//!
//! ```text
//! transform = count3 | projected     # D3DTSS_TEXTURETRANSFORMFLAGS
//! texmatrix = [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]   # SetTransform(D3DTS_TEXTUREn)
//! ```
//!
//! `transform` takes `disable`, `count1` .. `count4` and `projected` (any
//! case, with or without `D3DTTFF_`), joined by `|`, or a number.
//! `texmatrix` takes the 16 entries `_11, _12, ... _44` of the Direct3D
//! (row-vector) matrix; each must be finite.

use super::super::build::{Note, PResult, Written};
use super::super::expr::Want;
use super::super::lexer::{clip, Tok};
use super::super::states::{StateKind, TTFF_FLAGS};
use super::super::values::as_float;
use super::Parser;
use crate::stage::TextureTransform;

const HELP: &str = "write e.g. transform = count2, or count3 | projected, or disable";

impl Parser<'_, '_> {
    /// `transform = count3 | projected`.
    pub(super) fn transform_flags(&mut self, stage: usize) -> PResult<()> {
        let start = self.c.pos();
        let mut flags = 0u32;
        loop {
            let pos = self.c.pos();
            match self.c.peek().map(|t| &t.tok) {
                Some(Tok::Ident(w)) => {
                    let upper = w.to_ascii_uppercase();
                    let full = if upper.starts_with("D3DTTFF_") {
                        upper
                    } else {
                        format!("D3DTTFF_{upper}")
                    };
                    let Some(&(_, v)) = TTFF_FLAGS.iter().find(|(n, _)| *n == full) else {
                        return Err(
                            Note::new(pos, format!("unknown transform flag `{}`", clip(w))).help(HELP)
                        );
                    };
                    flags |= v;
                    self.c.bump();
                }
                Some(Tok::Int(n)) => {
                    flags |= *n;
                    self.c.bump();
                }
                _ => return Err(self.c.error_expected("a transform flag").help(HELP)),
            }
            if self.c.eat("|").is_none() {
                break;
            }
        }
        if !TextureTransform::valid_flags(flags) {
            return Err(Note::new(start, format!("unknown texture-transform flags {flags:#x}")).help(HELP));
        }
        self.write(stage, StateKind::Transform, Written::Transform(flags), start);
        Ok(())
    }

    /// `texmatrix = [16 numbers]`.
    pub(super) fn texture_matrix(&mut self, stage: usize) -> PResult<()> {
        let open = self.c.expect("[", "to start the 16 matrix entries")?.pos;
        let mut m = [0.0f32; 16];
        let mut n = 0usize;
        if !self.c.is("]") {
            loop {
                let v = self.value(Want::Number)?;
                let f = as_float(&v, false, "a texture matrix entry")?;
                let Some(slot) = m.get_mut(n) else {
                    return Err(Note::new(v.pos, "texmatrix takes 16 numbers; this is the 17th")
                        .help("write the 16 entries _11 .. _44"));
                };
                *slot = f;
                n += 1;
                if self.c.eat(",").is_none() {
                    break;
                }
            }
        }
        self.c.expect("]", "to close the matrix")?;
        if n != 16 {
            return Err(Note::new(open, format!("texmatrix takes 16 numbers, found {n}"))
                .help("write the rows _11.._14, _21.._24, _31.._34, _41.._44"));
        }
        self.b.set_texture_matrix(stage, m, open);
        Ok(())
    }
}
