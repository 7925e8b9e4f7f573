//! `SetRenderState(state, value)` after its opening `(`: the modelled
//! render states (table in [`crate::tss::render`]) by `D3DRS_*` /
//! `D3DRENDERSTATE_*` name or code; every other render state warns.

use super::calls::{skip_casts, Call};
use super::Parser;
use crate::tss::build::{Note, PResult};
use crate::tss::cursor::Cursor;
use crate::tss::expr::{value, Env};
use crate::tss::lexer::{clip, Tok};
use crate::tss::render::{check, render_by_code, render_by_name, render_names, want, RenderDef};
use crate::tss::states::closest;

const MODELLED: &str = "texstage models D3DRS_TEXTUREFACTOR, SPECULARENABLE, ALPHATESTENABLE, ALPHAREF, \
                        ALPHAFUNC, ALPHABLENDENABLE, SRCBLEND, DESTBLEND, BLENDOP, BLENDFACTOR, \
                        COLORWRITEENABLE, the FOG* states, and Direct3D 5/6's \
                        D3DRENDERSTATE_TEXTUREMAPBLEND and COLORKEYENABLE";

/// Direct3D 9 render states texstage does not model (`d3d9types.h`), so
/// that one of them is reported as not modelled rather than as a
/// misspelling of a modelled state (`ZENABLE` is not `FOGENABLE`).
const UNMODELLED: &[&str] = &[
    "ZENABLE",
    "FILLMODE",
    "SHADEMODE",
    "ZWRITEENABLE",
    "LASTPIXEL",
    "CULLMODE",
    "ZFUNC",
    "DITHERENABLE",
    "RANGEFOGENABLE",
    "STENCILENABLE",
    "STENCILFAIL",
    "STENCILZFAIL",
    "STENCILPASS",
    "STENCILFUNC",
    "STENCILREF",
    "STENCILMASK",
    "STENCILWRITEMASK",
    "CLIPPING",
    "LIGHTING",
    "AMBIENT",
    "COLORVERTEX",
    "LOCALVIEWER",
    "NORMALIZENORMALS",
    "DIFFUSEMATERIALSOURCE",
    "SPECULARMATERIALSOURCE",
    "AMBIENTMATERIALSOURCE",
    "EMISSIVEMATERIALSOURCE",
    "VERTEXBLEND",
    "CLIPPLANEENABLE",
    "POINTSIZE",
    "POINTSIZE_MIN",
    "POINTSIZE_MAX",
    "POINTSPRITEENABLE",
    "POINTSCALEENABLE",
    "MULTISAMPLEANTIALIAS",
    "MULTISAMPLEMASK",
    "SCISSORTESTENABLE",
    "SLOPESCALEDEPTHBIAS",
    "ANTIALIASEDLINEENABLE",
    "TWOSIDEDSTENCILMODE",
    "COLORWRITEENABLE1",
    "COLORWRITEENABLE2",
    "COLORWRITEENABLE3",
    "SRGBWRITEENABLE",
    "DEPTHBIAS",
    "SEPARATEALPHABLENDENABLE",
    "SRCBLENDALPHA",
    "DESTBLENDALPHA",
    "BLENDOPALPHA",
    "ZBIAS",
    "ALPHAREF2",
    "EDGEANTIALIAS",
    "ANTIALIAS",
    "TEXTUREPERSPECTIVE",
    "WRAP0",
    "WRAP1",
    "WRAP2",
    "WRAP3",
    "WRAP4",
    "WRAP5",
    "WRAP6",
    "WRAP7",
];

impl Parser<'_> {
    pub(super) fn render_state(&mut self, c: &mut Cursor<'_>, call: &Call<'_>) -> PResult<()> {
        skip_casts(c);
        let Some(t) = c.bump() else {
            return Err(c.error_expected("a render state (D3DRS_*)"));
        };
        // Ok(def): modelled; Err(name): recognised as a render state, not modelled.
        let found: Result<&'static RenderDef, String> = match &t.tok {
            Tok::Ident(s) => match s
                .strip_prefix("D3DRS_")
                .or_else(|| s.strip_prefix("D3DRENDERSTATE_"))
            {
                Some(bare) => render_by_name(bare).ok_or_else(|| s.clone()),
                None => {
                    let help = match render_by_name(s) {
                        Some(d) => format!("did you mean `D3DRS_{}`?", d.name),
                        None => "render states are D3DRS_* (DX7: D3DRENDERSTATE_*), e.g. D3DRS_TEXTUREFACTOR"
                            .to_string(),
                    };
                    return Err(Note::new(
                        t.pos,
                        format!("expected a render state (D3DRS_*), found `{}`", clip(s)),
                    )
                    .help(help));
                }
            },
            Tok::Int(n) => render_by_code(*n).ok_or_else(|| format!("{n}")),
            _ => {
                return Err(Note::new(
                    t.pos,
                    format!("expected a render state (D3DRS_*), found {}", t.describe()),
                )
                .help("write e.g. SetRenderState(D3DRS_TEXTUREFACTOR, 0xff808080)"));
            }
        };
        call.comma(c, "the render state")?;
        let def = match found {
            Ok(def) => def,
            Err(state) => {
                c.skip_arg();
                let bare = state
                    .strip_prefix("D3DRS_")
                    .or_else(|| state.strip_prefix("D3DRENDERSTATE_"));
                let names = render_names();
                let near = match bare {
                    Some(b) if !UNMODELLED.contains(&b) => closest(&state, names.iter().map(String::as_str)),
                    _ => None,
                };
                let help = match near {
                    Some(near) => format!("did you mean `{near}`? {MODELLED}"),
                    None => MODELLED.to_string(),
                };
                self.b.warn(
                    Note::new(
                        t.pos,
                        format!("render state {} is not modelled yet; ignored", clip(&state)),
                    )
                    .help(help),
                );
                return call.close(c);
            }
        };
        let env = Env {
            vars: &self.vars,
            native: false,
        };
        let v = value(c, &env, want(def.field.kind()))?;
        let mut warnings = Vec::new();
        let checked = check(def, &v, true, &mut |n| warnings.push(n))?;
        call.close(c)?;
        for w in warnings {
            self.b.warn(w);
        }
        self.b.set_render(def, checked, v.pos);
        Ok(())
    }
}
