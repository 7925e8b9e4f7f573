//! The CPU reference evaluator of the Direct3D 7–9 texture-stage machine:
//! the **oracle** that texstage's GPU output is checked against, pixel by
//! pixel.
//!
//! It is written independently of the shader generator
//! (`texstage-shadergen`): the two share the data model
//! ([`texstage_model`]) and nothing else — in particular not the op
//! formulas, which are restated here from the sources:
//! `docs/sources.md` (its section b gives the per-op formulas read from
//! DXVK and Wine, with their files and functions, section d the fifteen
//! semantics points) and the Direct3D 9 documentation of `D3DTEXTUREOP`,
//! `D3DTA_*` and `D3DTEXTURESTAGESTATETYPE`.
//!
//! - [`texture`]: sampling (point/bilinear, five address modes).
//! - [`lod`]: level of detail: MAG/MIN choice and mip-level selection.
//! - [`arith`]: the combiner arithmetic behind [`CombinerArith`], with the
//!   float tier [`FloatArith`]; [`quantized`]: the quantized tier
//!   [`QuantizedArith`] (a card's combiner precision, docs/tiers.md);
//!   [`exact`]: the exact tier [`ExactArith`] (integer combiners,
//!   fixed-point filtering and blending, docs/tiers.md "exact");
//!   [`tier`]: [`ArithTier`], which of them a pass is evaluated with.
//! - [`evaluate`]: [`evaluate_pixel`], the cascade itself.
//! - [`post`]: after the cascade (specular add, fog, alpha test), then
//!   [`blend`] and [`framebuffer`] against the render target.
//! - [`trace`]: [`Trace`], every value of every stage, for `texstage trace`.
//! - [`dither`]: the card's ordered dither of writes into a 16-bit target.
//! - [`frame`]: the whole CPU frame: per-vertex texgen, the rasteriser and
//!   the per-pass framebuffer walk the accuracy comparison and `trace` share.
//!
//! # Choices where the sources disagree or are silent
//!
//! 1. **MODULATE is saturated** (DXVK v3 after PR #5643; DXVK v2 and Wine
//!    leave it unclamped). With every input in [0, 1] the product cannot
//!    exceed 1, so this only shows with out-of-range inputs.
//! 2. **An op that reads TEXTURE with no texture bound runs as
//!    SELECTARG1(CURRENT)** ([`evaluate::unbound_op`]): Wine's wined3d
//!    `is_invalid_op` rule, which Wine's conformance tests (d3d9
//!    `test_shademode`, ddraw7 `test_texture_wrong_caps`, d3d8
//!    `test_fixed_function_fvf`) hold to native drivers; the default
//!    MODULATE(TEXTURE, CURRENT) with no texture gives the diffuse colour.
//!    Not taken: DXVK v3's "end the cascade" rule. Where an unbound texture
//!    is still sampled implicitly (BLENDTEXTUREALPHA) it reads as
//!    (0,0,0,1) ([`UNBOUND_TEXTURE`]; DXVK v2, d9vk #306).
//! 3. **No DXVK fix-ups** (docs/sources.md d.9): a last stage writing TEMP is not
//!    forced to CURRENT; stage 0 with TEMP and ALPHAOP=DISABLE keeps TEMP's
//!    alpha 0 rather than getting diffuse alpha (Wine does neither).
//! 4. **ALPHAOP=DISABLE with colour enabled keeps the destination's previous
//!    alpha** (docs/sources.md d.10; DXVK and Wine agree, Direct3D leaves it undefined).
//! 5. **DOTPRODUCT3 as ALPHAOP alone** (colour op something else) dots the
//!    rgb of its arguments and writes the result to alpha, as Wine's GLSL
//!    generator does and as the Direct3D doc formula `S_rgba = Σ Arg1·Arg2`
//!    over r, g, b reads. Every other alpha op depends on the argument
//!    alpha lanes only.
//! 6. **Bump stages**: the colour op passes the destination through and the
//!    alpha op is skipped, so the stage writes nothing (Wine; DXVK still
//!    evaluates the alpha op, docs/sources.md b.8) — the generator's key treats a bump
//!    stage's ALPHAOP and RESULTARG as dead accordingly. BUMPENVMAP as an
//!    ALPHAOP does nothing. The bump texture is sampled as stored: the
//!    caller hands it float-stored, decoded before filtering (an RGBA8
//!    texture of no declared format by `TextureImage::bump_decoded`: R = du,
//!    G = dv signed 8-bit, `V8U8` = SNORM, byte as `i8` / 127 clamped to −1,
//!    docs/sources.md d.13; B = L and A unsigned). R, G, B of the sample are du, dv,
//!    L; the same stage's TEXTURE *argument* reads the same texel. An
//!    unbound bump texture gives du = dv = L = 0.
//! 7. **PREMODULATE** (approximate: DXVK v3 only, "native behaviour
//!    unclear"): the stage outputs ARG1; at the next active stage, reads of
//!    CURRENT (arguments and BLENDCURRENTALPHA's α) see C·T(next), rgb if
//!    the colour op was PREMODULATE and alpha if the alpha op was.
//! 8. **Both combiners of a stage read the registers as they were before
//!    the stage** (what hardware combiners and DXVK's and Wine's generated code do
//!    in all but order-dependent corner cases).
//! 9. **BLEND*ALPHA's α** is the raw register's alpha, without argument
//!    modifiers; BLENDTEXTUREALPHA uses this stage's sample even when no
//!    argument reads TEXTURE (docs/sources.md b.4).
//! 10. **Texture coordinates** are `texcoords[TEXCOORDINDEX].xy`; an index
//!     above 7 on an active stage is an error. Non-finite coordinates
//!     sample as 0. Texgen is per vertex ([`texgen`]); the host rasterises
//!     its results into the set slots. Cube stages sample with [`cube`]. The MAG/MIN choice and
//!     the mip levels follow Vulkan's level-of-detail rules ([`lod`]) over
//!     texstage's own box-filtered chain (`texstage_model::texture::mip_chain`).
//! 11. **After the cascade** ([`post`]): the specular add (rgb, unclamped),
//!     fog (rgb; the unclamped colour is fogged, as DXVK does) and the
//!     alpha test (8-bit comparison, as DXVK does), in that order;
//!     [`post::framebuffer`] then blends against the target and applies
//!     the colour write mask.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// No panics on input: library code returns errors (the tests may unwrap).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic, clippy::unreachable)
)]

pub mod arith;
pub mod cube;
pub mod dither;
pub mod evaluate;
pub mod exact;
pub mod frame;
pub mod lod;
pub mod post;
pub mod quantized;
pub mod texgen;
pub mod texture;
pub mod tier;
pub mod trace;

#[cfg(test)]
mod tests;

pub use arith::{BumpCarry, BumpSource, CombinerArith, FloatArith, OpContext, PostOutcome, Precision, Texel};
pub use evaluate::{
    evaluate_pixel, evaluate_pixel_at, evaluate_pixel_with, PixelInputs, PixelResult, ReferenceError,
    StageTexture, UNBOUND_TEXTURE,
};
pub use exact::{ExactArith, ExactParams};
pub use lod::Derivatives;
pub use post::{blend, framebuffer, AlphaTestTrace, FogTrace, PostTrace};
pub use quantized::QuantizedArith;
pub use texture::{Address, Filter, MipFilter, SamplerState};
pub use tier::ArithTier;
pub use trace::{ArgTrace, CombinerOutcome, CombinerTrace, StageTrace, Trace};
