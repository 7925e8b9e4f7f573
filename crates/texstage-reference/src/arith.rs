//! Combiner arithmetic, behind a trait so that tiers with other number
//! formats plug into the same evaluator: [`FloatArith`] here, the
//! quantized tier's [`crate::quantized::QuantizedArith`] and the bit-exact
//! integer tier's [`crate::exact::ExactArith`].
//!
//! A register value [`CombinerArith::V`] always has four lanes (r, g, b, a).
//! Ops are defined lane-wise on all four lanes; the evaluator keeps the rgb
//! lanes of the colour combiner's result and the alpha lane of the alpha
//! combiner's. For every op except DOTPRODUCT3 the alpha lane of a result
//! depends only on the alpha lanes of the arguments, so "an alpha op works on
//! the arguments' alpha" holds by construction.
//!
//! Besides the ops, a tier owns how a stage's texture becomes its TEXTURE
//! register (2D and cube sampling, the colour key test on the sample),
//! what a bump stage hands the next stage and how BUMPENVMAPLUMINANCE
//! scales it, and the post-cascade. The trait's default methods are the
//! float sampler and post-cascade ([`crate::texture`], [`crate::cube`],
//! [`crate::post`]), which the float and quantized tiers use unchanged;
//! the exact tier overrides them with its fixed-point rules.
//!
//! Formulas of [`FloatArith`]: `docs/sources.md`
//! section b (DXVK and Wine, file by file), checked against the Direct3D 9 documentation of
//! `D3DTEXTUREOP`. Notation: a0, a1, a2 = ARG0..2 after modifiers, sat =
//! clamp to [0, 1].

use std::fmt::Debug;

use texstage_model::color::d3dcolor_to_unit;
use texstage_model::legacy::ColorKeyRange;
use texstage_model::{RenderState, Stage, StageSetup, TextureImage, TextureOp, MAX_STAGES};

use crate::cube::DirectionDerivatives;
use crate::evaluate::{StageTexture, UNBOUND_TEXTURE};
use crate::lod::{sample_levels, Derivatives};
use crate::post::PostTrace;
use crate::texture::{decode_unorm, SamplerState};
use crate::{PixelInputs, ReferenceError};

pub use crate::quantized::Precision;

/// The registers an op may read besides its arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OpContext<V, P = Precision> {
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
    /// The card's combiner precision as the tier applies it
    /// ([`CombinerArith::Params`]): a [`Precision`] for the float and
    /// quantized tiers ([`crate::quantized::QuantizedArith`] rounds and
    /// clamps each op's result to it; [`FloatArith`] ignores it and
    /// saturates to [0, 1] inside each op, as [`Precision::FLOAT`], the
    /// reference card, says), [`crate::exact::ExactParams`] for the exact
    /// tier.
    pub precision: P,
}

/// A stage's texture sample as a tier reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Texel<V> {
    /// The TEXTURE register's value, before a preceding
    /// BUMPENVMAPLUMINANCE's scale.
    pub value: V,
    /// The sample as unit floats: what the float sampler filtered (the
    /// float tiers' colour key and bump offset read it unrounded), or the
    /// exact tier's integers / 255.
    pub unit: [f32; 4],
}

/// What a bump stage (colour op BUMPENVMAP or BUMPENVMAPLUMINANCE) hands
/// the next stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BumpCarry<V> {
    /// The (u, v) offset the float tiers add to the next stage's
    /// coordinate: M00·du + M10·dv, M01·du + M11·dv. The exact tier fills
    /// it with the same product of its integer (du, dv) / 255, for traces
    /// only: it offsets in fixed point ([`crate::exact::sample`]).
    pub offset: [f32; 2],
    /// For BUMPENVMAPLUMINANCE: (L, LSCALE, LOFFSET), L as a unit float.
    pub luminance: Option<(f32, f32, f32)>,
    /// The bump stage's TEXTURE register (after a preceding
    /// BUMPENVMAPLUMINANCE's scale): du, dv, L in r, g, b.
    pub texel: V,
    /// `D3DTSS_BUMPENVMAT00, 01, 10, 11` of the bump stage.
    pub matrix: [f32; 4],
}

/// What a bump stage samples, for [`CombinerArith::bump_carry`].
#[derive(Debug, Clone, Copy)]
pub struct BumpSource<'a, V> {
    /// The stage's levels (`None`: nothing bound).
    pub levels: Option<&'a [TextureImage]>,
    /// Its sampler state.
    pub sampler: &'a SamplerState,
    /// Its (u, v), after the transform and a preceding bump stage's offset.
    pub uv: [f32; 2],
    /// The derivatives of its coordinate set.
    pub derivatives: Option<&'a Derivatives>,
    /// Its TEXTURE register as the tier holds it (after a preceding
    /// BUMPENVMAPLUMINANCE's scale).
    pub texture: V,
}

/// The post-cascade's outcome for one pixel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PostOutcome {
    /// CURRENT as it leaves the cascade, unit floats ([`CombinerArith::cascade_output`]).
    pub cascade_output: [f32; 4],
    /// The pixel colour after the specular add and fog, unit floats.
    pub color: [f32; 4],
    /// The alpha test discarded the pixel.
    pub discarded: bool,
    /// What happened.
    pub trace: PostTrace,
}

/// The arithmetic of one tier.
pub trait CombinerArith {
    /// One four-lane register value (r, g, b, a).
    type V: Copy + Debug + PartialEq;

    /// What the tier knows of the card ([`OpContext::precision`]).
    type Params: Copy + Debug + PartialEq;

    /// A short name for the tier, for traces and reports.
    const NAME: &'static str;

    /// The tier's parameters for a card of combiner precision `precision`
    /// (what [`crate::evaluate_pixel_at`] is given).
    fn params_of(precision: &Precision) -> Self::Params;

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
    /// BUMPENVMAPLUMINANCE's scaling of the next stage's sample `t` by the
    /// bump stage's `carry` (called when `carry.luminance` is set): for
    /// the float tiers every lane of `t` times sat(L·LSCALE + LOFFSET).
    fn luminance(t: Self::V, carry: &BumpCarry<Self::V>, params: &Self::Params) -> Self::V;

    /// Applies `op` lane-wise to the modified arguments `args` (index 0 =
    /// ARG0). DISABLE, BUMPENVMAP and BUMPENVMAPLUMINANCE return
    /// `ctx.dest` (the evaluator handles their side effects).
    fn apply_op(op: TextureOp, args: [Self::V; 3], ctx: &OpContext<Self::V, Self::Params>) -> Self::V;

    /// CURRENT after the last stage as the post-cascade (specular add,
    /// fog, alpha test) reads it, unit floats: the float tier hands it on
    /// as it is ([`CombinerArith::to_unit`]); a tier whose combiners hold
    /// signed values clamps it to [0, 1] there.
    fn cascade_output(v: Self::V) -> [f32; 4] {
        Self::to_unit(v)
    }

    /// What the tier cannot evaluate in `setup` with `textures` (the
    /// exact tier's refusals); the float tiers evaluate everything.
    fn check_setup(
        _setup: &StageSetup,
        _textures: &[Option<StageTexture<'_>>; MAX_STAGES],
    ) -> Result<(), ReferenceError> {
        Ok(())
    }

    /// A 2D stage's sample of `levels` (at least one) at (u, v) `uv` after
    /// the texture transform, offset by a preceding bump stage's `bump`.
    /// The float tiers: the float sampler ([`crate::lod::sample_levels`])
    /// at `uv` + `bump.offset`, then [`CombinerArith::from_unit`].
    fn sample_2d(
        levels: &[TextureImage],
        sampler: &SamplerState,
        uv: [f32; 2],
        bump: Option<&BumpCarry<Self::V>>,
        derivatives: Option<&Derivatives>,
        _params: &Self::Params,
    ) -> Texel<Self::V> {
        let [mut u, mut v] = uv;
        if let Some(c) = bump {
            u += c.offset[0];
            v += c.offset[1];
        }
        let unit = sample_levels(levels, sampler, u, v, derivatives, decode_unorm);
        Texel {
            value: Self::from_unit(unit),
            unit,
        }
    }

    /// A cube stage's sample of `levels` (six stacked faces each) in
    /// direction `dir`. The float tiers: [`crate::cube::sample_cube_levels`].
    fn sample_cube(
        levels: &[TextureImage],
        sampler: &SamplerState,
        dir: [f32; 3],
        derivatives: Option<&DirectionDerivatives>,
        _params: &Self::Params,
    ) -> Texel<Self::V> {
        let unit = crate::cube::sample_cube_levels(levels, sampler, dir, derivatives);
        Texel {
            value: Self::from_unit(unit),
            unit,
        }
    }

    /// True when stage 0's sample `t` lies in the source colour key
    /// `range`. The float tiers test the unrounded sample:
    /// `low <= t < high` in every channel (DirectDraw `DDCOLORKEY`: texels
    /// in [dwColorSpaceLowValue, dwColorSpaceHighValue] are transparent;
    /// the bounds, in the texture's format, are [`ColorKeyRange`]'s). A
    /// keyed pixel is not drawn: the target keeps its value, as Wine's
    /// fragment shader discards it (`shader_glsl_generate_ffp_fragment_shader`).
    fn color_keyed(range: &ColorKeyRange, t: &Texel<Self::V>) -> bool {
        (0..4).all(|c| range.low[c] <= t.unit[c] && t.unit[c] < range.high[c])
    }

    /// What bump stage `stage` hands the next stage (docs/sources.md b.8,
    /// BUMPENVMAP). The float tiers: the stage's texel sampled again in
    /// 2D at `at.uv`, scaled by a preceding BUMPENVMAPLUMINANCE's factor
    /// (`previous`), read as signed (du, dv) and unsigned L: u′ = u +
    /// M00·du + M10·dv, v′ = v + M01·du + M11·dv.
    ///
    /// The scale applies to the texel before it is read as (du, dv, L), as
    /// Wine's fixed-function shader scales `tex<n>` in place before the
    /// next stage's `bumpenv_mat<n> * tex<n>.xy` (wined3d `glsl_shader.c`,
    /// `shader_glsl_generate_ffp_fragment_shader`).
    fn bump_carry(
        stage: &Stage,
        at: &BumpSource<'_, Self::V>,
        previous: Option<&BumpCarry<Self::V>>,
        _params: &Self::Params,
    ) -> BumpCarry<Self::V> {
        let scale = previous.and_then(|c| c.luminance).map_or(1.0, luminance_factor);
        let [u, v] = at.uv;
        let [du, dv, l, _] = at
            .levels
            .map_or(UNBOUND_TEXTURE, |img| {
                sample_levels(img, at.sampler, u, v, at.derivatives, decode_unorm)
            })
            .map(|c| c * scale);
        let [m00, m01, m10, m11] = stage.bump_env_mat;
        BumpCarry {
            offset: [m00 * du + m10 * dv, m01 * du + m11 * dv],
            luminance: (stage.color.op == TextureOp::BumpEnvMapLuminance).then_some((
                l,
                stage.bump_env_lscale,
                stage.bump_env_loffset,
            )),
            texel: at.texture,
            matrix: stage.bump_env_mat,
        }
    }

    /// After the cascade: CURRENT `current` through the specular add, fog
    /// and alpha test of `render`; `specular` is SPECULAR as the tier
    /// holds it, `inputs` the pixel's inputs with the colours as the tier
    /// holds them. The float tiers: [`crate::post`] on
    /// [`CombinerArith::cascade_output`].
    fn post_cascade(
        current: Self::V,
        _specular: Self::V,
        render: &RenderState,
        inputs: &PixelInputs,
        _params: &Self::Params,
    ) -> PostOutcome {
        let cascade_output = Self::cascade_output(current);
        let (color, discarded, trace) = crate::post::apply(cascade_output, render, inputs);
        PostOutcome {
            cascade_output,
            color,
            discarded,
            trace,
        }
    }
}

/// sat(L·LSCALE + LOFFSET) as the float tiers' bump offset scales a bump
/// texel by it (NaN kept, as `f32::clamp` keeps it).
fn luminance_factor((l, lscale, loffset): (f32, f32, f32)) -> f32 {
    (l * lscale + loffset).clamp(0.0, 1.0)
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
    type Params = Precision;
    const NAME: &'static str = "float";

    fn params_of(precision: &Precision) -> Precision {
        *precision
    }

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

    fn luminance(t: F4, carry: &BumpCarry<F4>, _params: &Precision) -> F4 {
        // docs/sources.md b.9 BUMPENVMAPLUMINANCE: T(n+1) ×= sat(L·LSCALE + LOFFSET),
        // all four channels.
        let Some((l, lscale, loffset)) = carry.luminance else {
            return t;
        };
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
