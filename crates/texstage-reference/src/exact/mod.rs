//! The exact tier (docs/tiers.md, "exact"): integer emulation of a card's
//! combiners, texture filtering in fixed point with the card's weight
//! bits, the bump offset in fixed point with the card's matrix bits, and
//! integer blending into the target's levels. The GPU's
//! `texstage_exact.glsl` implements the same rules apart; the GPU test
//! holds the two equal bit for bit on the same interpolants.
//!
//! - [`arith`]: fdiv, rdiv, m, q, the op table and the post-cascade.
//! - [`sample`]: addressing, POINT and LINEAR filtering, the bump offset,
//!   the luminance scale.
//! - [`cube`]: face selection and the face position in fixed point.
//! - [`framebuffer`]: levels, e(L), integer blending, the dithered store.
//! - [`refuse`]: what the tier refuses ([`ReferenceError::NotModelledByExactTier`]).
//!
//! [`ExactArith`] is the tier behind [`CombinerArith`]; [`ExactParams`] is
//! what it knows of the card.

pub mod arith;
pub mod cube;
pub mod framebuffer;
pub mod refuse;
pub mod sample;

use texstage_model::legacy::ColorKeyRange;
use texstage_model::profile::{ClampPoint, CombinerPrecision, Profile};
use texstage_model::{RenderState, Stage, StageSetup, TextureImage, TextureOp, MAX_STAGES};

use crate::arith::{BumpCarry, BumpSource, CombinerArith, OpContext, PostOutcome, Texel};
use crate::cube::DirectionDerivatives;
use crate::evaluate::StageTexture;
use crate::lod::Derivatives;
use crate::texture::SamplerState;
use crate::{PixelInputs, Precision, ReferenceError};

use self::arith::{m, q, I4};

/// The guard range of a card that clamps only at the end (`clamp =
/// "final"`): ±16 in 1/255, which keeps every product below 2²⁵.
pub const GUARD: i32 = 4080;

/// What the exact tier knows of a card.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ExactParams {
    /// The combiner's lowest value in 1/255 (255·range_min).
    pub lo: i32,
    /// The combiner's highest value in 1/255 (255·range_max).
    pub hi: i32,
    /// Every op's result is clamped to [lo, hi]; else to ±[`GUARD`].
    pub per_stage: bool,
    /// Bilinear weight bits wb, 1..=8.
    pub weight_bits: u32,
    /// Bump-matrix fraction bits eb, 1..=8.
    pub bump_bits: u32,
}

impl Default for ExactParams {
    /// An 8-bit unsigned [0, 1] per-stage card with 8-bit weights and
    /// matrix: what a float combiner runs as.
    fn default() -> Self {
        Self {
            lo: 0,
            hi: 255,
            per_stage: true,
            weight_bits: 8,
            bump_bits: 8,
        }
    }
}

impl ExactParams {
    /// The tier on a card of combiners `combiner`, `bilinear_weight_bits`
    /// and `bump_env_bits`, with the doc's holds: a float combiner (more
    /// than [`crate::quantized::FLOAT_FRACTION_BITS`] fraction bits, as
    /// [`Precision::of`] counts them: the `reference` profile) runs as an
    /// 8-bit unsigned [0, 1] per-stage card; the weight and matrix bits are
    /// held to 1..=8 (finer ones, the GeForce3's float matrix and the
    /// reference's, run at 8: more would overflow the `i32` products).
    pub fn of(combiner: &CombinerPrecision, bilinear_weight_bits: u8, bump_env_bits: u8) -> Self {
        let hold = |bits: u8| u32::from(bits).clamp(1, 8);
        let weight_bits = hold(bilinear_weight_bits);
        let bump_bits = hold(bump_env_bits);
        if Precision::of(combiner).steps.is_none() {
            return Self {
                weight_bits,
                bump_bits,
                ..Self::default()
            };
        }
        Self {
            lo: 255 * i32::from(combiner.range_min),
            hi: 255 * i32::from(combiner.range_max),
            per_stage: combiner.clamp == ClampPoint::PerStage,
            weight_bits,
            bump_bits,
        }
    }

    /// [`ExactParams::of`] the profile's combiner, `bilinear_weight_bits`
    /// and `bump_env_bits`.
    pub fn of_profile(profile: &Profile) -> Self {
        Self::of(
            &profile.combiner.value,
            profile.bilinear_weight_bits.value,
            profile.bump_env_bits.value,
        )
    }

    /// The tier at a quantized tier's [`Precision`] (what
    /// [`crate::evaluate_pixel_at`] is given), with 8-bit weights and
    /// matrix: a float precision runs as [0, 255] per stage, a grid's
    /// range becomes 255·range.
    pub fn of_precision(p: &Precision) -> Self {
        if p.steps.is_none() {
            return Self::default();
        }
        let scaled = |x: f32| q(x, 255.0, -(1 << 20), 1 << 20);
        Self {
            lo: scaled(p.lo),
            hi: scaled(p.hi),
            per_stage: p.per_stage,
            ..Self::default()
        }
    }

    /// An op's result as the card holds it: clamped to [lo, hi] per stage,
    /// else to the guard range.
    pub fn clamp(&self, x: i32) -> i32 {
        if self.per_stage {
            x.clamp(self.lo, self.hi.max(self.lo))
        } else {
            x.clamp(-GUARD, GUARD)
        }
    }
}

/// The exact tier: `i32` registers in 1/255 (docs/tiers.md, "exact").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ExactArith;

impl CombinerArith for ExactArith {
    type V = I4;
    type Params = ExactParams;
    const NAME: &'static str = "exact";

    fn params_of(precision: &Precision) -> ExactParams {
        ExactParams::of_precision(precision)
    }

    /// DIFFUSE and SPECULAR: `q(c, 255, 0, 255)` on every lane.
    fn from_unit(rgba: [f32; 4]) -> I4 {
        rgba.map(|c| q(c, 255.0, 0, 255))
    }

    /// x/255 as `f32`: what traces print.
    fn to_unit(v: I4) -> [f32; 4] {
        v.map(|x| x as f32 / 255.0)
    }

    /// TFACTOR and CONSTANT: the `D3DCOLOR`'s bytes.
    fn from_d3dcolor(c: u32) -> I4 {
        let [a, r, g, b] = c.to_be_bytes().map(i32::from);
        [r, g, b, a]
    }

    fn complement(v: I4) -> I4 {
        v.map(|x| 255 - x)
    }

    fn alpha_replicate(v: I4) -> I4 {
        [v[3]; 4]
    }

    fn merge(rgb: I4, alpha: I4) -> I4 {
        [rgb[0], rgb[1], rgb[2], alpha[3]]
    }

    /// PREMODULATE's product: `m(cur, t)` per lane.
    fn modulate(a: I4, b: I4) -> I4 {
        std::array::from_fn(|i| m(a[i], b[i]))
    }

    /// Every lane of `t` becomes `m(t, k)` with k of [`sample::luminance_factor`].
    fn luminance(t: I4, carry: &BumpCarry<I4>, params: &ExactParams) -> I4 {
        let Some((_, lscale, loffset)) = carry.luminance else {
            return t;
        };
        let k = sample::luminance_factor(carry.texel[2], lscale, loffset, params.bump_bits);
        t.map(|x| m(x, k))
    }

    fn apply_op(op: TextureOp, args: [I4; 3], ctx: &OpContext<I4, ExactParams>) -> I4 {
        arith::apply_op(op, args, ctx)
    }

    /// Clamped to [0, 255] as it leaves the cascade.
    fn cascade_output(v: I4) -> [f32; 4] {
        Self::to_unit(v.map(|x| x.clamp(0, 255)))
    }

    fn check_setup(
        setup: &StageSetup,
        textures: &[Option<StageTexture<'_>>; MAX_STAGES],
    ) -> Result<(), ReferenceError> {
        refuse::check(setup, textures)
    }

    fn sample_2d(
        levels: &[TextureImage],
        sampler: &SamplerState,
        uv: [f32; 2],
        bump: Option<&BumpCarry<I4>>,
        _derivatives: Option<&Derivatives>,
        params: &ExactParams,
    ) -> Texel<I4> {
        let value = sample::sample_2d(levels, sampler, uv, bump, params);
        Texel {
            value,
            unit: Self::to_unit(value),
        }
    }

    fn sample_cube(
        levels: &[TextureImage],
        sampler: &SamplerState,
        dir: [f32; 3],
        _derivatives: Option<&DirectionDerivatives>,
        params: &ExactParams,
    ) -> Texel<I4> {
        let value = cube::sample_cube(levels, sampler, dir, params);
        Texel {
            value,
            unit: Self::to_unit(value),
        }
    }

    /// `low ≤ t < high` per channel on the integer texel, with `low =
    /// ceil(255·low_f)` and `high = ceil(255·high_f)` of the range's unit
    /// bounds, in f64.
    fn color_keyed(range: &ColorKeyRange, t: &Texel<I4>) -> bool {
        let bound = |f: f32| (255.0 * f64::from(f)).ceil();
        (0..4).all(|c| {
            let v = f64::from(t.value[c]);
            bound(range.low[c]) <= v && v < bound(range.high[c])
        })
    }

    /// The bump stage's TEXTURE register (du, dv, L in r, g, b) and its
    /// matrix, for the next stage's [`sample::bump_offset`]; `offset` is
    /// M·(du, dv)/255 in `f32`, for traces only.
    fn bump_carry(
        stage: &Stage,
        at: &BumpSource<'_, I4>,
        _previous: Option<&BumpCarry<I4>>,
        _params: &ExactParams,
    ) -> BumpCarry<I4> {
        let t = at.texture;
        let [du, dv, l] = [t[0], t[1], t[2]].map(|x| x as f32 / 255.0);
        let [m00, m01, m10, m11] = stage.bump_env_mat;
        BumpCarry {
            offset: [m00 * du + m10 * dv, m01 * du + m11 * dv],
            luminance: (stage.color.op == TextureOp::BumpEnvMapLuminance).then_some((
                l,
                stage.bump_env_lscale,
                stage.bump_env_loffset,
            )),
            texel: t,
            matrix: stage.bump_env_mat,
        }
    }

    fn post_cascade(
        current: I4,
        specular: I4,
        render: &RenderState,
        _inputs: &PixelInputs,
        _params: &ExactParams,
    ) -> PostOutcome {
        arith::post_cascade(current, specular, render)
    }
}
