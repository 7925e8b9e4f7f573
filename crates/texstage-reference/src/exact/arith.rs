//! The exact tier's integer arithmetic (docs/tiers.md, "exact", sections
//! "Numbers", "The ops" and "After the cascade"): values are `i32` x
//! meaning x/255, products are [`m`] (round to nearest), every op's
//! result is clamped to the card's range or the guard range.
//!
//! Every formula here is the doc's, term for term; the doc is the
//! contract the GPU's `texstage_exact.glsl` implements apart, and the GPU
//! test holds the two equal bit for bit.

use texstage_model::post_cascade::FogFormula;
use texstage_model::{RenderState, TextureOp};

use super::ExactParams;
use crate::arith::{OpContext, PostOutcome};
use crate::post::{AlphaTestTrace, FogTrace, PostTrace};

/// One register: r, g, b, a in 1/255.
pub type I4 = [i32; 4];

/// Floor division `y / d` for d > 0, with integer divisions of
/// non-negative values only: `y ≥ 0 ? y / d : −((−y + d − 1) / d)`.
pub fn fdiv(y: i32, d: i32) -> i32 {
    if y >= 0 {
        y / d
    } else {
        -((-y + d - 1) / d)
    }
}

/// `y / d` to nearest, ties up: `fdiv(y + d / 2, d)` (d / 2 floored).
pub fn rdiv(y: i32, d: i32) -> i32 {
    fdiv(y + d / 2, d)
}

/// The product of two values, `rdiv(a·b, 255)` (255 is odd: no ties).
pub fn m(a: i32, b: i32) -> i32 {
    rdiv(a * b, 255)
}

/// `q(f, s, lo, hi)`: `clamp(floor(f·s + 0.5), lo, hi)` as an integer, the
/// multiply and the add each rounded to `f32` (Rust never fuses them into
/// a multiply-add); NaN becomes 0.
pub fn q(f: f32, s: f32, lo: i32, hi: i32) -> i32 {
    let scaled = f * s;
    let biased = scaled + 0.5;
    if biased.is_nan() {
        return 0;
    }
    // lo and hi are small integers, exact in f32; ±∞ clamp to them.
    biased.floor().clamp(lo as f32, hi as f32) as i32
}

/// `rdiv(x·α + y·(255 − α), 255)`: the BLEND ops.
fn blend(x: i32, y: i32, alpha: i32) -> i32 {
    rdiv(x * alpha + y * (255 - alpha), 255)
}

/// The op table of docs/tiers.md ("The ops"), lane by lane, every result
/// clamped ([`ExactParams::clamp`]). DISABLE and the bump ops pass the
/// destination through.
pub fn apply_op(op: TextureOp, [a0, a1, a2]: [I4; 3], ctx: &OpContext<I4, ExactParams>) -> I4 {
    use TextureOp as O;
    let p = &ctx.precision;
    let each = |f: &dyn Fn(usize) -> i32| -> I4 { std::array::from_fn(|i| p.clamp(f(i))) };
    match op {
        O::Disable | O::BumpEnvMap | O::BumpEnvMapLuminance => ctx.dest,
        O::SelectArg1 | O::PreModulate => each(&|i| a1[i]),
        O::SelectArg2 => each(&|i| a2[i]),
        O::Modulate => each(&|i| m(a1[i], a2[i])),
        O::Modulate2x => each(&|i| 2 * m(a1[i], a2[i])),
        O::Modulate4x => each(&|i| 4 * m(a1[i], a2[i])),
        O::Add => each(&|i| a1[i] + a2[i]),
        // The bias is 0x80, not the exact half (docs/tiers.md).
        O::AddSigned => each(&|i| a1[i] + a2[i] - 128),
        O::AddSigned2x => each(&|i| 2 * (a1[i] + a2[i] - 128)),
        O::Subtract => each(&|i| a1[i] - a2[i]),
        O::AddSmooth => each(&|i| a1[i] + m(a2[i], 255 - a1[i])),
        // α is the raw register's alpha (no argument modifiers).
        O::BlendDiffuseAlpha => each(&|i| blend(a1[i], a2[i], ctx.diffuse[3])),
        O::BlendTextureAlpha => each(&|i| blend(a1[i], a2[i], ctx.texture[3])),
        O::BlendFactorAlpha => each(&|i| blend(a1[i], a2[i], ctx.tfactor[3])),
        O::BlendCurrentAlpha => each(&|i| blend(a1[i], a2[i], ctx.current[3])),
        O::BlendTextureAlphaPm => each(&|i| a1[i] + m(a2[i], 255 - ctx.texture[3])),
        O::ModulateAlphaAddColor => each(&|i| a1[i] + m(a1[3], a2[i])),
        O::ModulateColorAddAlpha => each(&|i| m(a1[i], a2[i]) + a1[3]),
        O::ModulateInvAlphaAddColor => each(&|i| a1[i] + m(255 - a1[3], a2[i])),
        O::ModulateInvColorAddAlpha => each(&|i| m(255 - a1[i], a2[i]) + a1[3]),
        O::DotProduct3 => {
            // EXPAND_NORMAL reads max(0, x) (NV_register_combiners.txt): c
            // clamps each input to [0, 255] before 2·c − 255.
            let c = |x: i32| x.clamp(0, 255);
            let sum: i32 = (0..3).map(|i| (2 * c(a1[i]) - 255) * (2 * c(a2[i]) - 255)).sum();
            [p.clamp(rdiv(sum, 255)); 4]
        }
        O::MultiplyAdd => each(&|i| a0[i] + m(a1[i], a2[i])),
        O::Lerp => each(&|i| rdiv(a0[i] * a1[i] + (255 - a0[i]) * a2[i], 255)),
    }
}

/// After the cascade (docs/tiers.md, "After the cascade"): CURRENT clamped
/// to [0, 255]; the specular add (`rgb + specular.rgb`, clamped); vertex
/// fog by the specular alpha f (`rdiv(rgb·f + fog.rgb·(255 − f), 255)`);
/// the alpha test in integers. Fog from the depth is refused before the
/// cascade runs ([`super::refuse`]), so here it cannot occur; should it,
/// the colour is left unfogged rather than guessed.
pub fn post_cascade(current: I4, specular: I4, render: &RenderState) -> PostOutcome {
    let unit = |v: i32| v as f32 / 255.0;
    let mut c = current.map(|x| x.clamp(0, 255));
    let cascade_output = c.map(unit);
    let mut trace = PostTrace::default();
    if render.specular_enable {
        for k in 0..3 {
            c[k] = (c[k] + specular[k]).clamp(0, 255);
        }
        trace.specular_added = Some([unit(specular[0]), unit(specular[1]), unit(specular[2])]);
    }
    if render.fog() == Some(FogFormula::SpecularAlpha) {
        let f = specular[3].clamp(0, 255);
        let [_, r, g, b] = render.fog_color.to_be_bytes().map(i32::from);
        let fog = [r, g, b];
        for k in 0..3 {
            c[k] = rdiv(c[k] * f + fog[k] * (255 - f), 255);
        }
        trace.fog = Some(FogTrace {
            formula: FogFormula::SpecularAlpha,
            input: unit(specular[3]),
            factor: unit(f),
            color: fog.map(unit),
        });
    }
    let mut discarded = false;
    if let Some(func) = render.alpha_test() {
        let alpha8 = c[3].clamp(0, 255) as u32;
        let reference = render.alpha_ref8();
        let passed = func.passes(alpha8, reference);
        discarded = !passed;
        trace.alpha_test = Some(AlphaTestTrace {
            func,
            alpha8,
            reference,
            passed,
        });
    }
    let color = c.map(unit);
    trace.output = color;
    PostOutcome {
        cascade_output,
        color,
        discarded,
        trace,
    }
}
