//! The modelled device calls `SetTextureStageState` and `SetTexture`,
//! after their opening `(` (`SetRenderState` is in `render.rs`).

use super::{snippet, Parser};
use crate::texgen::TexGen;
use crate::tss::build::{stage_index, Note, PResult, Written};
use crate::tss::cursor::Cursor;
use crate::tss::expr::{cast_len, value, Env, Val, Want};
use crate::tss::lexer::{clip, Tok};
use crate::tss::states::{state_by_code, state_by_name, state_names, suggest, StateDef, StateKind};
use crate::tss::values::{
    as_arg, as_color, as_float, as_index, as_op, as_result, as_texcoord, as_transform_flags,
    unmodelled_texgen,
};

impl Parser<'_> {
    /// The leading stage argument of `SetTextureStageState` and `SetTexture`,
    /// checked to be 0..=7, and the comma after it.
    pub(super) fn stage_argument(&self, c: &mut Cursor<'_>, call: &Call<'_>) -> PResult<usize> {
        let env = Env {
            vars: &self.vars,
            native: false,
        };
        let sv = value(c, &env, Want::Index)?;
        let stage = stage_index(as_index(&sv)?, sv.pos)?;
        call.comma(c, "the stage")?;
        Ok(stage)
    }

    pub(super) fn texture_stage_state(&mut self, c: &mut Cursor<'_>, call: &Call<'_>) -> PResult<()> {
        let stage = self.stage_argument(c, call)?;
        let env = Env {
            vars: &self.vars,
            native: false,
        };
        let def = stage_state(c)?;
        call.comma(c, "the state")?;
        let want = match def.kind {
            StateKind::Op(_) => Want::Op,
            StateKind::Arg(..) | StateKind::Result => Want::Arg,
            StateKind::TexCoord => Want::TexCoord,
            StateKind::Float(_) => Want::Float,
            StateKind::Constant => Want::Color,
            StateKind::Sampler(slot) => return self.sampler_value(c, call, stage, slot),
            StateKind::Transform => Want::Index,
        };
        let v = value(c, &env, want)?;
        let written = match def.kind {
            StateKind::Op(_) => Written::Op(as_op(&v)?),
            StateKind::Arg(..) => Written::Arg(as_arg(&v)?),
            StateKind::Result => Written::Result(as_result(&v)?),
            StateKind::TexCoord => {
                let (index, texgen) = as_texcoord(&v)?;
                if let Some(note) = unmodelled_texgen(texgen, index, v.pos) {
                    self.b.warn(note);
                }
                let texgen = if texgen.generates() {
                    texgen
                } else {
                    TexGen::PassThru
                };
                Written::TexCoord(index, texgen)
            }
            StateKind::Float(_) => {
                let f = as_float(&v, true, def.name)?;
                if let Val::Int(i) = &v.val {
                    if f.is_subnormal() {
                        self.b.warn(Note::new(v.pos, format!(
                            "the DWORD {} is read as the bit pattern of the float {f:e}, as Direct3D reads it",
                            i.value
                        ))
                        .help(format!("for the number {}, write F2DW({}.0f)", i.value, i.value)));
                    }
                }
                Written::Float(f)
            }
            StateKind::Transform => Written::Transform(as_transform_flags(&v)?),
            StateKind::Constant | StateKind::Sampler(_) => Written::Color(as_color(&v)?),
        };
        call.close(c)?;
        self.b.write(stage, def, written, v.pos);
        Ok(())
    }

    pub(super) fn texture(&mut self, c: &mut Cursor<'_>, call: &Call<'_>) -> PResult<()> {
        let stage = self.stage_argument(c, call)?;
        skip_casts(c);
        let pos = c.pos();
        let ends_arg = |c: &Cursor<'_>| match c.nth(1) {
            None => true,
            Some(t) => t.is(")") || t.is(","),
        };
        let file = match c.peek_tok() {
            Some(Tok::Str(s)) if ends_arg(c) => {
                c.bump();
                Some(s.as_str())
            }
            Some(Tok::Ident(n)) if matches!(n.as_str(), "NULL" | "nullptr") && ends_arg(c) => {
                c.bump();
                None
            }
            Some(Tok::Int(0)) if ends_arg(c) => {
                c.bump();
                None
            }
            _ => {
                let skipped = c.skip_arg();
                if skipped.is_empty() {
                    return Err(c.error_expected("a texture: a file name in quotes, or NULL"));
                }
                self.b.warn(
                    Note::new(
                        pos,
                        format!(
                            "cannot tell which file `{}` holds; stage {stage} is left unbound",
                            snippet(skipped)
                        ),
                    )
                    .help(format!(
                        "write the file name instead, e.g. SetTexture({stage}, \"bricks.png\")"
                    )),
                );
                None
            }
        };
        call.close(c)?;
        self.b.set_texture(stage, file, pos);
        Ok(())
    }
}

pub(super) fn skip_casts(c: &mut Cursor<'_>) {
    while let Some(n) = cast_len(c) {
        for _ in 0..n {
            c.bump();
        }
    }
}

/// A `D3DTSS_*` name or code.
fn stage_state(c: &mut Cursor<'_>) -> PResult<&'static StateDef> {
    skip_casts(c);
    let Some(t) = c.peek() else {
        return Err(c.error_expected("a texture stage state (D3DTSS_*)"));
    };
    match &t.tok {
        Tok::Ident(s) => {
            c.bump();
            let shown = clip(s);
            match s.strip_prefix("D3DTSS_") {
                Some(rest) => state_by_name(rest).ok_or_else(|| {
                    Note::new(t.pos, format!("unknown texture stage state `{shown}`"))
                        .help(suggest(s, &state_names()))
                }),
                None => {
                    let help = match state_by_name(s) {
                        Some(d) => format!("did you mean `D3DTSS_{}`?", d.name),
                        None => suggest(s, &state_names()),
                    };
                    Err(Note::new(
                        t.pos,
                        format!("expected a texture stage state (D3DTSS_*), found `{shown}`"),
                    )
                    .help(help))
                }
            }
        }
        Tok::Int(n) => {
            c.bump();
            state_by_code(*n).ok_or_else(|| {
                Note::new(t.pos, format!("unknown texture stage state {n}")).help(
                    "D3DTSS_* codes: COLOROP=1, COLORARG1=2, COLORARG2=3, ALPHAOP=4, ALPHAARG1=5, ALPHAARG2=6, \
                     BUMPENVMAT00..11=7..10, TEXCOORDINDEX=11, ADDRESS=12, ADDRESSU=13, ADDRESSV=14, \
                     BORDERCOLOR=15, MAGFILTER=16, MINFILTER=17, MIPFILTER=18, MIPMAPLODBIAS=19, \
                     MAXMIPLEVEL=20, MAXANISOTROPY=21, BUMPENVLSCALE=22, BUMPENVLOFFSET=23, ADDRESSW=25, \
                     COLORARG0=26, ALPHAARG0=27, RESULTARG=28, CONSTANT=32",
                )
            })
        }
        _ => Err(c.error_expected("a texture stage state (D3DTSS_*)")),
    }
}

/// A call being read, for argument-list messages.
pub(super) struct Call<'n> {
    pub name: &'n str,
    pub params: &'n str,
}

impl Call<'_> {
    pub fn comma(&self, c: &mut Cursor<'_>, after: &str) -> PResult<()> {
        c.expect(",", &format!("after {after}"))
            .map(|_| ())
            .map_err(|n| n.help(format!("`{}` takes ({})", self.name, self.params)))
    }

    pub fn close(&self, c: &mut Cursor<'_>) -> PResult<()> {
        if let Some(t) = c.peek().filter(|t| t.is(",")) {
            return Err(Note::new(
                t.pos,
                format!("too many arguments: `{}` takes ({})", self.name, self.params),
            )
            .help(format!("write {}({})", self.name, self.params)));
        }
        c.expect(")", &format!("to close the call to `{}`", self.name))
            .map(|_| ())
    }
}
