//! After the cascade: the specular add, fog and the alpha test (in that
//! order, docs/sources.md d.15), then blending against the render target
//! and the colour write mask ([`blend`], [`framebuffer`]).
//!
//! Written from the Direct3D 9 documentation of `D3DRENDERSTATETYPE`,
//! `D3DFOGMODE` ("Fog Formulas"), `D3DBLEND`, `D3DBLENDOP` and
//! `D3DCMPFUNC`, and docs/sources.md b.10 "Where clamping happens"; not from the
//! shader generator. Unit floats throughout, whatever the combiner tier:
//!
//! - **Specular add**: rgb += specular.rgb, alpha untouched, *not* clamped
//!   (the UNORM target clamps; docs/sources.md b.10). Fog then reads the unclamped
//!   colour, as DXVK's generated code does.
//! - **Fog**: f = (end − z)/(end − start) (LINEAR), e^(−density·z) (EXP),
//!   e^(−(density·z)²) (EXP2) on the pixel's depth z, or the interpolated
//!   specular alpha for vertex fog with FOGVERTEXMODE NONE; f is clamped to
//!   [0, 1] with NaN → 0 (DXVK's NaN-safe nmin/nmax, docs/sources.md b.10); rgb =
//!   f·rgb + (1 − f)·FOGCOLOR.rgb, alpha untouched. Which formula applies
//!   is [`RenderState::fog`] (table fog wins over vertex fog; a computed
//!   vertex mode is approximated per pixel, see `docs/render-state.md`).
//! - **Alpha test** with 8-bit precision emulation, as DXVK does: the
//!   alpha, clamped, becomes round(a·255) and is compared with ALPHAREF's
//!   low 8 bits; a failing pixel is discarded (the target keeps its value).
//! - **Blending** (ALPHABLENDENABLE): the source is clamped to [0, 1] (an
//!   RGBA8 target is fixed-point), `src·Fs op dst·Fd` per channel, the same
//!   factors for alpha (no SEPARATEALPHABLENDENABLE), MIN/MAX ignore the
//!   factors, the result is clamped to [0, 1].

use texstage_model::color::d3dcolor_to_unit;
use texstage_model::post_cascade::{Blend, BlendOp, CompareFunc, FogFormula};
use texstage_model::RenderState;

use crate::{PixelInputs, PixelResult};

/// What happened after the cascade.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PostTrace {
    /// The specular rgb added (SPECULARENABLE TRUE).
    pub specular_added: Option<[f32; 3]>,
    /// The fog applied (FOGENABLE TRUE).
    pub fog: Option<FogTrace>,
    /// The alpha test (ALPHATESTENABLE TRUE, ALPHAFUNC not ALWAYS).
    pub alpha_test: Option<AlphaTestTrace>,
    /// The shader's output: the pixel before blending (unclamped).
    pub output: [f32; 4],
}

/// One pixel's fog.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FogTrace {
    /// Which formula.
    pub formula: FogFormula,
    /// What it read: the depth z, or the specular alpha for vertex fog.
    pub input: f32,
    /// The fog factor f (1 = no fog), clamped.
    pub factor: f32,
    /// FOGCOLOR as unit rgb.
    pub color: [f32; 3],
}

/// One pixel's alpha test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AlphaTestTrace {
    /// ALPHAFUNC.
    pub func: CompareFunc,
    /// The pixel's alpha as round(sat(a)·255).
    pub alpha8: u32,
    /// ALPHAREF & 0xFF.
    pub reference: u32,
    /// Whether the pixel passed (else it is discarded).
    pub passed: bool,
}

/// Clamp to [0, 1], NaN → 0.
fn sat(x: f32) -> f32 {
    if x > 0.0 {
        x.min(1.0)
    } else {
        0.0
    }
}

/// The fog factor of `formula` at depth `z` (or specular alpha `spec_a`).
fn fog_factor(formula: FogFormula, render: &RenderState, z: f32, spec_a: f32) -> (f32, f32) {
    let d = render.fog_density;
    match formula {
        FogFormula::SpecularAlpha => (spec_a, sat(spec_a)),
        FogFormula::Linear => (z, sat((render.fog_end - z) / (render.fog_end - render.fog_start))),
        FogFormula::Exp => (z, sat((-(d * z)).exp())),
        FogFormula::Exp2 => (z, sat((-(d * z) * (d * z)).exp())),
    }
}

/// Applies the post-cascade to CURRENT after the last stage: the pixel
/// colour, whether it was discarded, and the trace.
pub(crate) fn apply(
    current: [f32; 4],
    render: &RenderState,
    inputs: &PixelInputs,
) -> ([f32; 4], bool, PostTrace) {
    let mut c = current;
    let mut trace = PostTrace::default();
    if render.specular_enable {
        let s = inputs.specular;
        for k in 0..3 {
            c[k] += s[k];
        }
        trace.specular_added = Some([s[0], s[1], s[2]]);
    }
    if let Some(formula) = render.fog() {
        let (input, f) = fog_factor(formula, render, inputs.depth, inputs.specular[3]);
        let fc = d3dcolor_to_unit(render.fog_color);
        for k in 0..3 {
            c[k] = f * c[k] + (1.0 - f) * fc[k];
        }
        trace.fog = Some(FogTrace {
            formula,
            input,
            factor: f,
            color: [fc[0], fc[1], fc[2]],
        });
    }
    let mut discarded = false;
    if let Some(func) = render.alpha_test() {
        let alpha8 = (sat(c[3]) * 255.0).round() as u32;
        let reference = render.alpha_ref8();
        let passed = compare(func, alpha8, reference);
        discarded = !passed;
        trace.alpha_test = Some(AlphaTestTrace {
            func,
            alpha8,
            reference,
            passed,
        });
    }
    trace.output = c;
    (c, discarded, trace)
}

/// `value func reference`, per `D3DCMPFUNC` ("accept the new pixel if its
/// value is less than the reference", ...).
fn compare(func: CompareFunc, value: u32, reference: u32) -> bool {
    use std::cmp::Ordering::*;
    let o = value.cmp(&reference);
    match func {
        CompareFunc::Never => false,
        CompareFunc::Less => o == Less,
        CompareFunc::Equal => o == Equal,
        CompareFunc::LessEqual => o != Greater,
        CompareFunc::Greater => o == Greater,
        CompareFunc::NotEqual => o != Equal,
        CompareFunc::GreaterEqual => o != Less,
        CompareFunc::Always => true,
    }
}

/// One `D3DBLEND` factor's four lanes (r, g, b, a) for source `s`,
/// destination `d` and `D3DRS_BLENDFACTOR` `k`.
fn factor(b: Blend, s: [f32; 4], d: [f32; 4], k: [f32; 4]) -> [f32; 4] {
    let splat = |x: f32| [x; 4];
    let inv = |v: [f32; 4]| v.map(|x| 1.0 - x);
    match b {
        Blend::Zero => splat(0.0),
        Blend::One => splat(1.0),
        Blend::SrcColor => s,
        Blend::InvSrcColor => inv(s),
        // BOTH* are resolved by RenderState::blend; as a lone factor they
        // read as SRCALPHA / INVSRCALPHA.
        Blend::SrcAlpha | Blend::BothSrcAlpha => splat(s[3]),
        Blend::InvSrcAlpha | Blend::BothInvSrcAlpha => splat(1.0 - s[3]),
        Blend::DestAlpha => splat(d[3]),
        Blend::InvDestAlpha => splat(1.0 - d[3]),
        Blend::DestColor => d,
        Blend::InvDestColor => inv(d),
        Blend::SrcAlphaSat => {
            let f = s[3].min(1.0 - d[3]);
            [f, f, f, 1.0]
        }
        Blend::BlendFactor => k,
        Blend::InvBlendFactor => inv(k),
    }
}

/// What the fixed-function blender writes for source `src` (the shader's
/// output) over destination `dst` (the target's current value), Direct3D
/// semantics; with ALPHABLENDENABLE FALSE it is `src`. The source is
/// clamped to [0, 1] first and the result after (an RGBA8 target).
pub fn blend(src: [f32; 4], dst: [f32; 4], render: &RenderState) -> [f32; 4] {
    let s = src.map(sat);
    let Some(b) = render.blend() else {
        return s;
    };
    let k = d3dcolor_to_unit(render.blend_factor);
    let fs = factor(b.src, s, dst, k);
    let fd = factor(b.dst, s, dst, k);
    std::array::from_fn(|i| {
        let (a, c) = (s[i] * fs[i], dst[i] * fd[i]);
        sat(match b.op {
            BlendOp::Add => a + c,
            BlendOp::Subtract => a - c,
            BlendOp::RevSubtract => c - a,
            BlendOp::Min => s[i].min(dst[i]),
            BlendOp::Max => s[i].max(dst[i]),
        })
    })
}

/// The render target's value after the pixel: `dst` when the alpha test
/// discarded it, else [`blend`] with the channels COLORWRITEENABLE masks
/// off keeping `dst`. `dst` is the target's stored value (for texstage's
/// RGBA8 target, the clear colour quantised to 8 bits).
pub fn framebuffer(result: &PixelResult, dst: [f32; 4], render: &RenderState) -> [f32; 4] {
    if result.discarded {
        return dst;
    }
    let blended = blend(result.color, dst, render);
    let mask = render.color_write_mask();
    std::array::from_fn(|i| if mask & (1 << i) != 0 { blended[i] } else { dst[i] })
}

#[cfg(test)]
mod tests {
    use super::*;
    use texstage_model::post_cascade::FogMode;

    fn rs(f: impl FnOnce(&mut RenderState)) -> RenderState {
        let mut r = RenderState::default();
        f(&mut r);
        r
    }

    #[test]
    fn specular_adds_rgb_unclamped_then_fog_then_alpha_test() {
        let inputs = PixelInputs {
            specular: [0.5, 0.25, 0.0, 0.9],
            depth: 0.5,
            ..PixelInputs::default()
        };
        let r = rs(|r| {
            r.specular_enable = true;
            r.fog_enable = true;
            r.fog_table_mode = FogMode::Linear;
            r.fog_start = 0.0;
            r.fog_end = 1.0;
            r.fog_color = 0xff00_0000;
            r.alpha_test_enable = true;
            r.alpha_func = CompareFunc::Greater;
            r.alpha_ref = 0x80;
        });
        let (c, discarded, t) = apply([0.8, 0.5, 0.5, 0.5], &r, &inputs);
        // 0.8 + 0.5 = 1.3 (unclamped), fogged by f = 0.5 towards black.
        assert!((c[0] - 0.65).abs() < 1e-6 && (c[1] - 0.375).abs() < 1e-6, "{c:?}");
        assert_eq!(c[3], 0.5);
        let at = t.alpha_test.unwrap();
        assert_eq!((at.alpha8, at.reference), (128, 128));
        assert!(discarded, "128 is not greater than 128");
    }

    #[test]
    fn fog_factors_follow_the_direct3d_formulas() {
        let r = rs(|r| {
            r.fog_density = 2.0;
            r.fog_start = 0.25;
            r.fog_end = 0.75;
        });
        let f = |m| fog_factor(m, &r, 0.5, 0.3).1;
        assert!((f(FogFormula::Linear) - 0.5).abs() < 1e-6);
        assert!((f(FogFormula::Exp) - (-1.0f32).exp()).abs() < 1e-6);
        assert!((f(FogFormula::Exp2) - (-1.0f32).exp()).abs() < 1e-6);
        assert_eq!(f(FogFormula::SpecularAlpha), 0.3);
        assert_eq!(fog_factor(FogFormula::Linear, &r, 0.0, 0.0).1, 1.0);
        let same = rs(|r| r.fog_end = 0.0);
        assert_eq!(
            fog_factor(FogFormula::Linear, &same, 0.0, 0.0).1,
            0.0,
            "0/0 is NaN, clamped to 0"
        );
    }

    #[test]
    fn blends_follow_direct3d() {
        let src = [1.0, 0.5, 0.25, 0.25];
        let dst = [0.0, 0.5, 1.0, 1.0];
        let on = |s, d, op| {
            rs(|r| {
                r.alpha_blend_enable = true;
                r.src_blend = s;
                r.dest_blend = d;
                r.blend_op = op;
            })
        };
        let close = |a: [f32; 4], b: [f32; 4]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6);
        let over = blend(src, dst, &on(Blend::SrcAlpha, Blend::InvSrcAlpha, BlendOp::Add));
        assert!(close(over, [0.25, 0.5, 0.8125, 0.8125]), "{over:?}");
        let both = blend(src, dst, &on(Blend::BothSrcAlpha, Blend::Zero, BlendOp::Add));
        assert_eq!(both, over);
        let add = blend(src, dst, &on(Blend::One, Blend::One, BlendOp::Add));
        assert_eq!(add, [1.0, 1.0, 1.0, 1.0]);
        let modulate = blend(src, dst, &on(Blend::DestColor, Blend::Zero, BlendOp::Add));
        assert_eq!(modulate, [0.0, 0.25, 0.25, 0.25]);
        let min = blend(src, dst, &on(Blend::Zero, Blend::Zero, BlendOp::Min));
        assert_eq!(min, [0.0, 0.5, 0.25, 0.25]);
        let rev = blend(src, dst, &on(Blend::One, Blend::One, BlendOp::RevSubtract));
        assert_eq!(rev, [0.0, 0.0, 0.75, 0.75]);
        let off = blend([1.5, -0.5, f32::NAN, 0.5], dst, &RenderState::default());
        assert_eq!(off, [1.0, 0.0, 0.0, 0.5]);
    }
}
