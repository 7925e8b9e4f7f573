//! Combiner arithmetic, behind a trait so that tiers with other number
//! formats plug into the same evaluator: [`FloatArith`] here, the
//! quantized tier's [`crate::quantized::QuantizedArith`], a bit-exact
//! integer tier later.
//!
//! A register value [`CombinerArith::V`] always has four lanes (r, g, b, a).
//! Ops are defined lane-wise on all four lanes; the evaluator keeps the rgb
//! lanes of the colour combiner's result and the alpha lane of the alpha
//! combiner's. For every op except DOTPRODUCT3 the alpha lane of a result
//! depends only on the alpha lanes of the arguments, so "an alpha op works on
//! the arguments' alpha" holds by construction.
//!
//! Formulas of [`FloatArith`]: `docs/sources.md`
//! section b (DXVK and Wine, file by file), checked against the Direct3D 9 documentation of
//! `D3DTEXTUREOP`. Notation: a0, a1, a2 = ARG0..2 after modifiers, sat =
//! clamp to [0, 1].

use std::fmt::Debug;

use texstage_model::color::d3dcolor_to_unit;
use texstage_model::TextureOp;

pub use crate::quantized::Precision;

/// The registers an op may read besides its arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpContext<V> {
    /// DIFFUSE (for BLENDDIFFUSEALPHA's α).
    pub diffuse: V,
    /// This stage's texture sample T (BLENDTEXTUREALPHA(PM)'s α).
    pub texture: V,
    /// TFACTOR (BLENDFACTORALPHA's α).
    pub tfactor: V,
    /// CURRENT as the stage reads it (BLENDCURRENTALPHA's α).
    pub current: V,
    /// The destination register's value before this stage (what DISABLE and
    /// the bump ops leave in place).
    pub dest: V,
    /// The card's combiner precision, for the tiers that model it
    /// ([`crate::quantized::QuantizedArith`] rounds and clamps each op's
    /// result to it); [`FloatArith`] ignores it and saturates to [0, 1]
    /// inside each op, as [`Precision::FLOAT`] (the reference card) says.
    pub precision: Precision,
}

/// The arithmetic of one tier.
pub trait CombinerArith {
    /// One four-lane register value (r, g, b, a).
    type V: Copy + Debug + PartialEq;

    /// A short name for the tier, for traces and reports.
    const NAME: &'static str;

    /// A value from unit floats `[r, g, b, a]`.
    fn from_unit(rgba: [f32; 4]) -> Self::V;
    /// The value as unit floats `[r, g, b, a]`.
    fn to_unit(v: Self::V) -> [f32; 4];
    /// A value from a `D3DCOLOR` (0xAARRGGBB).
    fn from_d3dcolor(c: u32) -> Self::V;

    /// `D3DTA_COMPLEMENT`: 1 − x on every lane.
    fn complement(v: Self::V) -> Self::V;
    /// `D3DTA_ALPHAREPLICATE`: x.aaaa.
    fn alpha_replicate(v: Self::V) -> Self::V;
    /// rgb lanes of `rgb`, alpha lane of `alpha`.
    fn merge(rgb: Self::V, alpha: Self::V) -> Self::V;
    /// Lane-wise product (PREMODULATE's C·T).
    fn modulate(a: Self::V, b: Self::V) -> Self::V;
    /// BUMPENVMAPLUMINANCE's scaling of the next stage's sample: every lane
    /// of `t` times sat(`l`·`lscale` + `loffset`).
    fn luminance(t: Self::V, l: f32, lscale: f32, loffset: f32) -> Self::V;

    /// Applies `op` lane-wise to the modified arguments `args` (index 0 =
    /// ARG0). DISABLE, BUMPENVMAP and BUMPENVMAPLUMINANCE return
    /// `ctx.dest` (the evaluator handles their side effects).
    fn apply_op(op: TextureOp, args: [Self::V; 3], ctx: &OpContext<Self::V>) -> Self::V;

    /// CURRENT after the last stage as the post-cascade (specular add,
    /// fog, alpha test) reads it, unit floats: the float tier hands it on
    /// as it is ([`CombinerArith::to_unit`]); a tier whose combiners hold
    /// signed values clamps it to [0, 1] there.
    fn cascade_output(v: Self::V) -> [f32; 4] {
        Self::to_unit(v)
    }
}

/// The float ("fast") tier: `f32` math, the semantics of DXVK's v3
/// ubershader (docs/sources.md b.2, DXVK v3), which also saturates MODULATE.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FloatArith;

type F4 = [f32; 4];

/// Clamp to [0, 1]; NaN becomes 0 (like the NaN-safe `nmin`/`nmax` DXVK uses).
fn sat(x: f32) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, 1.0)
    }
}

fn lanes(f: impl Fn(usize) -> f32) -> F4 {
    std::array::from_fn(f)
}

/// `x·α + y·(1 − α)` on every lane, unclamped (docs/sources.md b.4, "Blends").
fn blend(x: F4, y: F4, alpha: f32) -> F4 {
    lanes(|i| x[i] * alpha + y[i] * (1.0 - alpha))
}

impl CombinerArith for FloatArith {
    type V = F4;
    const NAME: &'static str = "float";

    fn from_unit(rgba: F4) -> F4 {
        rgba
    }

    fn to_unit(v: F4) -> F4 {
        v
    }

    fn from_d3dcolor(c: u32) -> F4 {
        d3dcolor_to_unit(c)
    }

    fn complement(v: F4) -> F4 {
        v.map(|x| 1.0 - x)
    }

    fn alpha_replicate(v: F4) -> F4 {
        [v[3]; 4]
    }

    fn merge(rgb: F4, alpha: F4) -> F4 {
        [rgb[0], rgb[1], rgb[2], alpha[3]]
    }

    fn modulate(a: F4, b: F4) -> F4 {
        lanes(|i| a[i] * b[i])
    }

    fn luminance(t: F4, l: f32, lscale: f32, loffset: f32) -> F4 {
        // docs/sources.md b.9 BUMPENVMAPLUMINANCE: T(n+1) ×= sat(L·LSCALE + LOFFSET),
        // all four channels.
        let k = sat(l * lscale + loffset);
        t.map(|x| x * k)
    }

    fn apply_op(op: TextureOp, args: [F4; 3], ctx: &OpContext<F4>) -> F4 {
        use TextureOp as O;
        let [a0, a1, a2] = args;
        let each = |f: &dyn Fn(usize) -> f32| lanes(|i| sat(f(i)));
        match op {
            O::Disable | O::BumpEnvMap | O::BumpEnvMapLuminance => ctx.dest,
            O::SelectArg1 => a1,
            O::SelectArg2 => a2,
            // D3 saturates MODULATE (DXVK PR #5643); D2 and Wine do not.
            O::Modulate => each(&|i| a1[i] * a2[i]),
            O::Modulate2x => each(&|i| 2.0 * a1[i] * a2[i]),
            O::Modulate4x => each(&|i| 4.0 * a1[i] * a2[i]),
            O::Add => each(&|i| a1[i] + a2[i]),
            // The bias is applied once, to the sum; 2X scales after the bias.
            O::AddSigned => each(&|i| a1[i] + a2[i] - 0.5),
            O::AddSigned2x => each(&|i| 2.0 * (a1[i] + a2[i] - 0.5)),
            O::Subtract => each(&|i| a1[i] - a2[i]),
            O::AddSmooth => each(&|i| a1[i] + a2[i] * (1.0 - a1[i])),
            // α is the raw register's alpha (no argument modifiers).
            O::BlendDiffuseAlpha => blend(a1, a2, ctx.diffuse[3]),
            O::BlendTextureAlpha => blend(a1, a2, ctx.texture[3]),
            O::BlendFactorAlpha => blend(a1, a2, ctx.tfactor[3]),
            O::BlendCurrentAlpha => blend(a1, a2, ctx.current[3]),
            O::BlendTextureAlphaPm => each(&|i| a1[i] + a2[i] * (1.0 - ctx.texture[3])),
            // Approximate (DXVK v3 only, docs/sources.md b.6): outputs ARG1; the C·T
            // product is applied by the evaluator at the next stage.
            O::PreModulate => a1,
            // The modulate-and-add family uses ARG1's alpha on all four lanes.
            O::ModulateAlphaAddColor => each(&|i| a1[i] + a1[3] * a2[i]),
            O::ModulateColorAddAlpha => each(&|i| a1[i] * a2[i] + a1[3]),
            O::ModulateInvAlphaAddColor => each(&|i| a1[i] + (1.0 - a1[3]) * a2[i]),
            O::ModulateInvColorAddAlpha => each(&|i| (1.0 - a1[i]) * a2[i] + a1[3]),
            // Both inputs expanded as signed (x − 0.5), ×4, clamped,
            // broadcast to rgba (docs/sources.md d.5).
            O::DotProduct3 => {
                let d: f32 = (0..3).map(|i| (a1[i] - 0.5) * (a2[i] - 0.5)).sum();
                [sat(4.0 * d); 4]
            }
            O::MultiplyAdd => each(&|i| a1[i] * a2[i] + a0[i]),
            // The interpolant is ARG0 (docs/sources.md d.8), unclamped.
            O::Lerp => lanes(|i| a0[i] * a1[i] + (1.0 - a0[i]) * a2[i]),
        }
    }
}
