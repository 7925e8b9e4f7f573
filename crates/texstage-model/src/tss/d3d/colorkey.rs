//! `SetColorKey(stage, flags, low[, high])` after its opening `(`: the
//! source colour key (`DDCKEY_SRCBLT`) of the texture bound to `stage`,
//! texstage's stand-in for DirectDraw's `IDirectDrawSurface::SetColorKey
//! (flags, &DDCOLORKEY)` on that texture (a surface pointer and a struct
//! cannot be followed through pasted code, so the stage names the
//! texture, as `SetTexture(stage, "file")` does). DirectDraw's own
//! two-argument form is recognised and reported as not modelled.

use super::calls::{skip_casts, Call};
use super::{snippet, Parser};
use crate::legacy::ColorKey;
use crate::tss::build::{Note, PResult, Pos};
use crate::tss::cursor::Cursor;
use crate::tss::expr::{value, Env, Want};
use crate::tss::lexer::{clip, Tok};
use crate::tss::values::as_color;

/// `DDCKEY_*` flags (ddraw.h).
const DDCKEY: &[(&str, u32)] = &[
    ("DDCKEY_COLORSPACE", 0x1),
    ("DDCKEY_DESTBLT", 0x2),
    ("DDCKEY_DESTOVERLAY", 0x4),
    ("DDCKEY_SRCBLT", 0x8),
    ("DDCKEY_SRCOVERLAY", 0x10),
];
const COLORSPACE: u32 = 0x1;
const SRCBLT: u32 = 0x8;

const FORM: &str = "write SetColorKey(stage, DDCKEY_SRCBLT, 0x00ff00ff) for one colour, or \
                    SetColorKey(stage, DDCKEY_SRCBLT | DDCKEY_COLORSPACE, low, high) for a range";

impl Parser<'_> {
    pub(super) fn set_color_key(&mut self, c: &mut Cursor<'_>, call: &Call<'_>) -> PResult<()> {
        skip_casts(c);
        if let Some((name, pos)) = c.peek().and_then(|t| Some((t.ident()?, t.pos))) {
            if name.starts_with("DDCKEY_") {
                // DirectDraw's SetColorKey(flags, &ddck) on a surface.
                c.skip_arg();
                let _ = c.eat(",");
                let key = c.skip_arg();
                self.b.warn(
                    Note::new(
                        pos,
                        format!(
                            "DirectDraw's SetColorKey({}, {}) is not modelled: texstage cannot tell which \
                             texture the surface is or what the DDCOLORKEY holds; ignored",
                            clip(name),
                            snippet(key)
                        ),
                    )
                    .help(FORM),
                );
                return call.close(c);
            }
        }
        let stage = self.stage_argument(c, call)?;
        let flags_at = c.pos();
        let flags = ddckey_flags(c.skip_arg(), flags_at)?;
        if flags & !(SRCBLT | COLORSPACE) != 0 || flags & SRCBLT == 0 {
            return Err(Note::new(
                flags_at,
                format!("colour key flags {flags:#x} are not a source blit key"),
            )
            .help(format!(
                "texstage models the texture's source key only (DDCKEY_SRCBLT, optionally | DDCKEY_COLORSPACE); {FORM}"
            )));
        }
        call.comma(c, "the flags")?;
        let env = Env {
            vars: &self.vars,
            native: false,
        };
        let lv = value(c, &env, Want::Color)?;
        let low = as_color(&lv)?;
        let high = if c.eat(",").is_some() {
            let hv = value(c, &env, Want::Color)?;
            Some((as_color(&hv)?, hv.pos))
        } else {
            None
        };
        call.close(c)?;
        let high = match high {
            Some((h, pos)) if flags & COLORSPACE == 0 => {
                if h != low {
                    self.b.warn(
                        Note::new(
                            pos,
                            format!(
                                "without DDCKEY_COLORSPACE the key is the one colour {low:#010x}; \
                                 the high value {h:#010x} is ignored, as DirectDraw ignores it"
                            ),
                        )
                        .help("add | DDCKEY_COLORSPACE to key the range low..high"),
                    );
                }
                low
            }
            Some((h, pos)) => {
                if h < low {
                    return Err(Note::new(
                        pos,
                        format!("the colour key's high value {h:#010x} is below its low value {low:#010x}"),
                    )
                    .help(
                        "DDCOLORKEY runs from dwColorSpaceLowValue up to dwColorSpaceHighValue: swap them",
                    ));
                }
                h
            }
            None => low,
        };
        self.b.set_color_key(stage, ColorKey { low, high }, lv.pos);
        Ok(())
    }
}

/// The `DDCKEY_*` names and numbers of `toks`, joined by `|`.
fn ddckey_flags(toks: &[crate::tss::lexer::Token], at: Pos) -> PResult<u32> {
    if toks.is_empty() {
        return Err(Note::new(at, "expected colour key flags (DDCKEY_*)").help(FORM));
    }
    let mut flags = 0;
    for (i, t) in toks.iter().enumerate() {
        let want_value = i & 1 == 0;
        let v = match (&t.tok, want_value) {
            (Tok::Int(n), true) => *n,
            (Tok::Ident(name), true) => match DDCKEY.iter().find(|(n, _)| n == name) {
                Some((_, v)) => *v,
                None => {
                    return Err(
                        Note::new(t.pos, format!("unknown colour key flag `{}`", clip(name))).help(format!(
                            "the flags are DDCKEY_SRCBLT and DDCKEY_COLORSPACE; {FORM}"
                        )),
                    )
                }
            },
            (Tok::Punct("|"), false) => continue,
            _ => {
                return Err(Note::new(
                    t.pos,
                    format!("expected colour key flags (DDCKEY_*), found {}", t.describe()),
                )
                .help(FORM))
            }
        };
        flags |= v;
    }
    if toks.last().is_some_and(|t| t.is("|")) {
        let last = &toks[toks.len() - 1];
        return Err(Note::new(last.end, "expected a DDCKEY_* flag after `|`").help(FORM));
    }
    Ok(flags)
}
