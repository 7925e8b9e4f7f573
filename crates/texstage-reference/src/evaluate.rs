//! The cascade: evaluates the eight texture stages for one pixel.
//!
//! Semantics (each cited by its point of `docs/sources.md`, sections b
//! and d, and has a test in `tests::semantics`):
//! - COLOROP=DISABLE at stage n ends the cascade (docs/sources.md d.1).
//! - CURRENT starts as diffuse, TEMP as (0,0,0,0); RESULTARG picks the
//!   register written (docs/sources.md d.9). No DXVK fix-ups: the last stage is
//!   *not* forced to CURRENT, stage 0 alpha is *not* patched (Wine does
//!   neither; the Direct3D docs describe neither).
//! - Both combiners of a stage read the registers as they were before the
//!   stage; the colour result gives rgb, the alpha result gives alpha.
//! - DOTPRODUCT3 as colour op writes alpha too and ignores ALPHAOP (docs/sources.md d.4).
//! - ALPHAOP=DISABLE keeps the destination's previous alpha (docs/sources.md d.10).
//! - Arguments: COMPLEMENT, then ALPHAREPLICATE, never clamped (docs/sources.md b.1).
//! - An op reading TEXTURE with no texture bound runs as SELECTARG1(CURRENT)
//!   ([`unbound_op`], Wine's `is_invalid_op`); where an unbound texture is
//!   still sampled implicitly (BLENDTEXTUREALPHA's α) it reads as
//!   [`UNBOUND_TEXTURE`] (DXVK v2).
//! - Bump ops pass the destination through and perturb stage n+1's
//!   coordinates (docs/sources.md b.8, b.9, d.11–13).
//! - With a source colour key ([`StageSetup::color_key_test`]), a pixel
//!   whose stage-0 sampled colour lies in the key is discarded
//!   (docs/sources.md p.2).

use texstage_model::stage::Combiner;
use texstage_model::{
    Arg, ArgSource, Bindings, ResultTarget, StageBinding, StageSetup, TextureImage, TextureKind, TextureOp,
    MAX_STAGES,
};

use crate::arith::{BumpCarry, BumpSource, CombinerArith, OpContext, Precision, Texel};
use crate::lod::Derivatives;
use crate::texture::{check_image, SamplerState};
use crate::trace::{ArgTrace, CombinerOutcome, CombinerTrace, StageTrace, Trace};

/// What a stage's TEXTURE register reads when no texture is bound and the
/// stage still samples it implicitly (BLENDTEXTUREALPHA's α, a PREMODULATE
/// product): an op that reads TEXTURE through an argument never gets here,
/// since it runs as SELECTARG1(CURRENT) ([`unbound_op`]).
///
/// DXVK and Mesa disagree on this value (docs/sources.md d.3): DXVK v2 returns (0,0,0,1) (commit
/// 35a9934c, d9vk #306), DXVK v3 returns 0 for alpha-only or implicit
/// sampling (commit 0b49a398), Mesa returns 0. The reference takes DXVK
/// v2's opaque black, the value d9vk #306 matched to native.
pub const UNBOUND_TEXTURE: [f32; 4] = [0.0, 0.0, 0.0, 1.0];

/// The interpolated inputs of one pixel, as unit floats.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelInputs {
    /// Vertex colour 0 (DIFFUSE).
    pub diffuse: [f32; 4],
    /// Vertex colour 1 (SPECULAR); read by the SPECULAR argument whatever
    /// SPECULARENABLE says (DXVK commit 95d591a8; docs/sources.md d.15).
    pub specular: [f32; 4],
    /// The eight texture-coordinate sets; stages use x and y.
    pub texcoords: [[f32; 4]; MAX_STAGES],
    /// The pixel's depth: Direct3D's z in 0..1 after the divide by w
    /// (`gl_FragCoord.z` on the GPU), interpolated linearly in screen
    /// space. Table fog reads it ([`crate::post`]).
    pub depth: f32,
}

impl Default for PixelInputs {
    /// White diffuse (Direct3D's colour for vertices without one), black
    /// specular, all coordinates 0, depth 0 (the near plane).
    fn default() -> Self {
        Self {
            diffuse: [1.0; 4],
            specular: [0.0; 4],
            texcoords: [[0.0; 4]; MAX_STAGES],
            depth: 0.0,
        }
    }
}

/// The pixel and how it came about.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelResult {
    /// The pixel colour the shader outputs, unit floats `[r, g, b, a]`:
    /// CURRENT after the last stage, then the post-cascade (specular add,
    /// fog); not clamped (the target clamps) and not blended
    /// ([`crate::post::framebuffer`] gives the target's value).
    pub color: [f32; 4],
    /// The alpha test failed: the pixel writes nothing.
    pub discarded: bool,
    /// Every stage's values.
    pub trace: Trace,
}

/// Why a setup cannot be evaluated.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ReferenceError {
    /// An active stage's `D3DTSS_TEXCOORDINDEX` names no coordinate set.
    #[error("stage {stage}: TEXCOORDINDEX {index} is out of range (0 to 7)")]
    TexcoordIndexOutOfRange {
        /// The stage.
        stage: usize,
        /// The index it names.
        index: u32,
    },
    /// The texture bound to an active stage has the wrong number of bytes or no texels.
    #[error("stage {stage}: texture of {width}x{height} has {bytes} bytes, expected width*height*4 > 0")]
    MalformedTexture {
        /// The stage.
        stage: usize,
        /// Claimed width.
        width: u32,
        /// Claimed height.
        height: u32,
        /// Bytes present.
        bytes: usize,
    },
    /// The exact tier refuses what it cannot compute in integers the same
    /// way on every driver (docs/tiers.md, "exact": projected
    /// coordinates, mipmaps, MIN ≠ MAG, fog from the depth, textures over
    /// 2048 texels a side).
    #[error(
        "{}the exact tier does not model {what}; use --tier quantized",
        stage.map_or(String::new(), |s| format!("stage {s}: "))
    )]
    NotModelledByExactTier {
        /// The stage at fault, `None` for render state.
        stage: Option<usize>,
        /// What the tier does not model.
        what: &'static str,
    },
}

/// The registers a stage's arguments read.
struct Registers<V> {
    diffuse: V,
    current: V,
    texture: V,
    tfactor: V,
    specular: V,
    temp: V,
    constant: V,
}

impl<V: Copy> Registers<V> {
    fn get(&self, source: ArgSource) -> V {
        match source {
            ArgSource::Diffuse => self.diffuse,
            ArgSource::Current => self.current,
            ArgSource::Texture => self.texture,
            ArgSource::TFactor => self.tfactor,
            ArgSource::Specular => self.specular,
            ArgSource::Temp => self.temp,
            ArgSource::Constant => self.constant,
        }
    }
}

/// What one stage samples, as the evaluator reads it: the levels (level 0
/// first), whether they are a cube's stacked faces, and the reference's
/// reading of the stage's sampler state.
#[derive(Debug, Clone, Copy)]
pub struct StageTexture<'a> {
    /// Level 0 first; an empty slice reads as unbound.
    pub levels: &'a [TextureImage],
    /// The levels are six stacked faces each.
    pub cube: bool,
    /// `D3DSAMP_*`.
    pub sampler: SamplerState,
}

impl<'a> StageTexture<'a> {
    /// What `binding` hands the evaluator.
    pub fn of(binding: &'a StageBinding) -> Self {
        Self {
            levels: binding.levels(),
            cube: binding.kind() == TextureKind::Cube,
            sampler: SamplerState::from(binding.sampler()),
        }
    }
}

/// Evaluates the texture-stage cascade of `setup` for one pixel.
///
/// `bindings` says what each stage samples: its levels (level 0 first; one
/// level when the stage does not mipmap), 2D or cube, and its `D3DSAMP_*`
/// state. `derivatives[set]` are the screen-space derivatives of
/// coordinate set `set` ([`crate::lod`] says how they choose the filter
/// and the levels); without them every stage reads level 0 with the MAG
/// filter (exact for MIPFILTER NONE when MAG and MIN agree, or the texture
/// is magnified). A bump-perturbed stage uses its set's derivatives
/// without the perturbation's own.
///
/// A cube stage samples its six stacked faces ([`crate::cube`]) with
/// (u, v, w) of the stage's coordinate after the texture transform (COUNT
/// components, the rest 0; PROJECTED is not applied to cube coordinates, as
/// Wine never projects them), with the level of detail of [`crate::cube`],
/// and without a preceding bump stage's offset.
///
/// The result is CURRENT after the last active stage, then the specular
/// add and fog, and whether the alpha test discards the pixel
/// ([`crate::post`]; [`crate::framebuffer`] blends it into the target).
/// Never panics; malformed input gives an error.
pub fn evaluate_pixel<A: CombinerArith>(
    setup: &StageSetup,
    bindings: &Bindings,
    inputs: &PixelInputs,
    derivatives: Option<&[Derivatives; MAX_STAGES]>,
) -> Result<PixelResult, ReferenceError> {
    evaluate_pixel_at::<A>(setup, bindings, inputs, derivatives, &Precision::FLOAT)
}

/// [`evaluate_pixel`] on a card of combiner precision `precision`
/// ([`OpContext::precision`]: what the quantized tier rounds and clamps
/// each op's result to; the float tier ignores it).
pub fn evaluate_pixel_at<A: CombinerArith>(
    setup: &StageSetup,
    bindings: &Bindings,
    inputs: &PixelInputs,
    derivatives: Option<&[Derivatives; MAX_STAGES]>,
    precision: &Precision,
) -> Result<PixelResult, ReferenceError> {
    let textures = std::array::from_fn(|n| bindings.get(n).map(StageTexture::of));
    evaluate_stages::<A>(setup, &textures, inputs, derivatives, precision)
}

/// [`evaluate_pixel`] with the tier's own parameters `params`
/// ([`CombinerArith::Params`]: the exact tier's
/// [`crate::exact::ExactParams`]).
pub fn evaluate_pixel_with<A: CombinerArith>(
    setup: &StageSetup,
    bindings: &Bindings,
    inputs: &PixelInputs,
    derivatives: Option<&[Derivatives; MAX_STAGES]>,
    params: &A::Params,
) -> Result<PixelResult, ReferenceError> {
    let textures = std::array::from_fn(|n| bindings.get(n).map(StageTexture::of));
    evaluate_stages_with::<A>(setup, &textures, inputs, derivatives, params)
}

/// [`evaluate_pixel_at`] over the evaluator's own view of each stage's texture.
pub(crate) fn evaluate_stages<A: CombinerArith>(
    setup: &StageSetup,
    textures: &[Option<StageTexture<'_>>; MAX_STAGES],
    inputs: &PixelInputs,
    derivatives: Option<&[Derivatives; MAX_STAGES]>,
    precision: &Precision,
) -> Result<PixelResult, ReferenceError> {
    evaluate_stages_with::<A>(setup, textures, inputs, derivatives, &A::params_of(precision))
}

/// [`evaluate_pixel_with`] over the evaluator's own view of each stage's texture.
pub(crate) fn evaluate_stages_with<A: CombinerArith>(
    setup: &StageSetup,
    textures: &[Option<StageTexture<'_>>; MAX_STAGES],
    inputs: &PixelInputs,
    derivatives: Option<&[Derivatives; MAX_STAGES]>,
    params: &A::Params,
) -> Result<PixelResult, ReferenceError> {
    A::check_setup(setup, textures)?;
    let diffuse = A::from_unit(inputs.diffuse);
    let specular = A::from_unit(inputs.specular);
    // The colours as the tier holds them (the quantized tier's are 8-bit)
    // are what the post-cascade reads too.
    let inputs = &PixelInputs {
        diffuse: A::to_unit(diffuse),
        specular: A::to_unit(specular),
        ..*inputs
    };
    let tfactor = A::from_d3dcolor(setup.render.texture_factor);
    let mut current = diffuse;
    let mut temp = A::from_unit([0.0; 4]);
    let mut bump: Option<BumpCarry<A::V>> = None;
    // PREMODULATE of the previous stage, for (colour, alpha).
    let mut premodulate = (false, false);
    let mut stages = Vec::new();
    let mut color_keyed = false;

    for (n, stage) in setup.stages.iter().enumerate().take(setup.active_stage_count()) {
        let set = usize::try_from(stage.texcoord_index)
            .ok()
            .filter(|&i| i < MAX_STAGES);
        let set = set.ok_or(ReferenceError::TexcoordIndexOutOfRange {
            stage: n,
            index: stage.texcoord_index,
        })?;
        let bound = textures[n].filter(|t| !t.levels.is_empty());
        let image = bound.map(|t| t.levels);
        for img in image.unwrap_or_default() {
            check_image(img).map_err(|e| ReferenceError::MalformedTexture {
                stage: n,
                width: e.width,
                height: e.height,
                bytes: e.bytes,
            })?;
        }
        let derivs = derivatives.map(|d| &d[set]);

        // Coordinates: this stage's set, perturbed by a preceding bump stage.
        let carry = bump.take();
        let uv = transformed(&stage.transform, inputs.texcoords[set]);
        let [mut u, mut v] = uv;
        if let Some(c) = &carry {
            u += c.offset[0];
            v += c.offset[1];
        }
        let sampler = &bound.map_or_else(SamplerState::default, |t| t.sampler);
        let texel = match image {
            None => Texel {
                value: A::from_unit(UNBOUND_TEXTURE),
                unit: UNBOUND_TEXTURE,
            },
            Some(img) if bound.is_some_and(|t| t.cube) => {
                let dir = cube_direction(&stage.transform, inputs.texcoords[set]);
                // The transform is linear: the direction's derivatives are
                // the transformed derivatives of the coordinate set.
                let d = derivs.map(|d| {
                    (
                        cube_direction(&stage.transform, d.dx),
                        cube_direction(&stage.transform, d.dy),
                    )
                });
                A::sample_cube(img, sampler, dir, d.as_ref(), params)
            }
            Some(img) => A::sample_2d(img, sampler, uv, carry.as_ref(), derivs, params),
        };
        // The source colour key tests stage 0's sampled colour (docs/sources.md p.2).
        if n == 0 && bound.is_some_and(|t| !t.cube) {
            if let Some(range) = &setup.color_key_test {
                color_keyed = A::color_keyed(range, &texel);
            }
        }
        let mut texture = texel.value;
        if let Some(c) = carry.as_ref().filter(|c| c.luminance.is_some()) {
            texture = A::luminance(texture, c, params);
        }

        // docs/sources.md b.6 PREMODULATE (DXVK v3): CURRENT reads become C·T(next).
        let product = A::modulate(current, texture);
        let current_in = match premodulate {
            (false, false) => current,
            (rgb, alpha) => A::merge(
                if rgb { product } else { current },
                if alpha { product } else { current },
            ),
        };

        let regs = Registers {
            diffuse,
            current: current_in,
            texture,
            tfactor,
            specular,
            temp,
            constant: A::from_d3dcolor(stage.constant),
        };
        let dest = match stage.result {
            ResultTarget::Current => current,
            ResultTarget::Temp => temp,
        };
        let ctx = OpContext {
            diffuse,
            texture,
            tfactor,
            current: current_in,
            dest,
            precision: *params,
        };

        // An op that reads TEXTURE with nothing bound runs as SELECTARG1(CURRENT).
        let (run_color, run_alpha) = match image {
            Some(_) => (stage.color, stage.alpha),
            None => (unbound_op(&stage.color), unbound_op(&stage.alpha)),
        };
        let (color_v, color) = match run_color.op {
            TextureOp::BumpEnvMap | TextureOp::BumpEnvMapLuminance => {
                let source = BumpSource {
                    levels: image,
                    sampler,
                    uv: [u, v],
                    derivatives: derivs,
                    texture,
                };
                bump = Some(A::bump_carry(stage, &source, carry.as_ref(), params));
                passed_through::<A>(stage.color.op, dest, CombinerOutcome::BumpPassThrough)
            }
            _ => combine::<A>(&run_color, &regs, &ctx),
        };
        let (alpha_v, alpha) = if run_color.op == TextureOp::DotProduct3 {
            // docs/sources.md d.4: DOTPRODUCT3 writes all four lanes.
            let outcome = CombinerOutcome::OverriddenByDotProduct3;
            (
                color_v,
                CombinerTrace {
                    op: run_alpha.op,
                    outcome,
                    args: Vec::new(),
                    result: color.result,
                },
            )
        } else {
            match run_alpha.op {
                TextureOp::Disable => passed_through::<A>(run_alpha.op, dest, CombinerOutcome::KeptPrevious),
                // A bump stage's alpha op is skipped, as Wine does (docs/sources.md b.8:
                // DXVK evaluates it; choice 6); bump ops as an alpha op change nothing.
                _ if run_color.op.is_bump() => {
                    passed_through::<A>(run_alpha.op, dest, CombinerOutcome::BumpPassThrough)
                }
                TextureOp::BumpEnvMap | TextureOp::BumpEnvMapLuminance => {
                    passed_through::<A>(run_alpha.op, dest, CombinerOutcome::BumpPassThrough)
                }
                _ => combine::<A>(&run_alpha, &regs, &ctx),
            }
        };
        let written = A::merge(color_v, alpha_v);
        match stage.result {
            ResultTarget::Current => current = written,
            ResultTarget::Temp => temp = written,
        }
        premodulate = (
            run_color.op == TextureOp::PreModulate,
            alpha.outcome == CombinerOutcome::Evaluated && run_alpha.op == TextureOp::PreModulate,
        );

        stages.push(StageTrace {
            stage: n,
            texcoord: [u, v],
            bump_offset: carry.as_ref().map(|c| c.offset),
            texture_bound: image.is_some(),
            texture: A::to_unit(texture),
            current_in: A::to_unit(current_in),
            result_target: stage.result,
            color,
            alpha,
            temp_after: A::to_unit(temp),
            current_after: A::to_unit(current),
        });
    }

    // After the cascade: specular add, fog, alpha test (docs/sources.md d.15).
    let post = A::post_cascade(current, specular, &setup.render, inputs, params);
    Ok(PixelResult {
        color: post.color,
        discarded: post.discarded || color_keyed,
        trace: Trace {
            tier: A::NAME,
            stages,
            cascade_output: post.cascade_output,
            post: post.trace,
            color_keyed,
        },
    })
}

/// The combiner a stage runs when no texture is bound to it: Wine's rule
/// (`dlls/wined3d/utils.c`, `is_invalid_op`, applied in
/// `wined3d_ffp_get_fs_settings`), which matches native drivers in Wine's
/// conformance tests (d3d9 `test_shademode`, ddraw7
/// `test_texture_wrong_caps`, d3d8 `test_fixed_function_fvf`): an op whose
/// ARG1 is TEXTURE (unless the op is SELECTARG2), whose ARG2 is TEXTURE
/// (unless SELECTARG1), or whose ARG0 is TEXTURE (MULTIPLYADD and LERP)
/// becomes SELECTARG1(CURRENT). DISABLE is left alone; so are the bump ops,
/// which pass their destination through already (choice 6).
pub fn unbound_op(combiner: &Combiner) -> Combiner {
    let op = combiner.op;
    if op == TextureOp::Disable || op.is_bump() {
        return *combiner;
    }
    let is_texture = |slot: usize| combiner.args[slot].source == ArgSource::Texture;
    let invalid = (is_texture(1) && op != TextureOp::SelectArg2)
        || (is_texture(2) && op != TextureOp::SelectArg1)
        || (is_texture(0) && matches!(op, TextureOp::MultiplyAdd | TextureOp::Lerp));
    if !invalid {
        return *combiner;
    }
    let mut args = combiner.args;
    args[1] = Arg {
        source: ArgSource::Current,
        complement: false,
        alpha_replicate: false,
    };
    Combiner {
        op: TextureOp::SelectArg1,
        args,
    }
}

/// Reads the arguments `combiner.op` uses and applies the op.
fn combine<A: CombinerArith>(
    combiner: &Combiner,
    regs: &Registers<A::V>,
    ctx: &OpContext<A::V, A::Params>,
) -> (A::V, CombinerTrace) {
    let reads = combiner.op.reads_args();
    let mut args = [A::from_unit([0.0; 4]); 3];
    let mut traces = Vec::new();
    for slot in 0..3 {
        if reads[slot] {
            let arg = combiner.args[slot];
            let (source, modified) = read_arg::<A>(arg, regs);
            args[slot] = modified;
            traces.push(ArgTrace {
                slot: slot as u8,
                arg,
                source: A::to_unit(source),
                modified: A::to_unit(modified),
            });
        }
    }
    let result = A::apply_op(combiner.op, args, ctx);
    let trace = CombinerTrace {
        op: combiner.op,
        outcome: CombinerOutcome::Evaluated,
        args: traces,
        result: A::to_unit(result),
    };
    (result, trace)
}

/// An argument's register value and its value after the modifiers:
/// COMPLEMENT (1 − x) first, then ALPHAREPLICATE (docs/sources.md b.1; the
/// two commute). No clamping (docs/sources.md b.10, "Where clamping happens").
fn read_arg<A: CombinerArith>(arg: Arg, regs: &Registers<A::V>) -> (A::V, A::V) {
    let source = regs.get(arg.source);
    let mut v = source;
    if arg.complement {
        v = A::complement(v);
    }
    if arg.alpha_replicate {
        v = A::alpha_replicate(v);
    }
    (source, v)
}

fn passed_through<A: CombinerArith>(
    op: TextureOp,
    dest: A::V,
    outcome: CombinerOutcome,
) -> (A::V, CombinerTrace) {
    (
        dest,
        CombinerTrace {
            op,
            outcome,
            args: Vec::new(),
            result: A::to_unit(dest),
        },
    )
}

/// The (u, v) a stage samples with after `D3DTSS_TEXTURETRANSFORMFLAGS`,
/// from the Direct3D 9 description of `D3DTEXTURETRANSFORMFLAGS`: with a
/// count, the row vector (u, v, w, q) times the texture matrix; COUNTn keeps
/// n components (the rest read 0); PROJECTED divides the first n−1 by the
/// n-th. DISABLE (count 0) leaves the coordinate alone.
/// The (u, v, w) a cube stage samples with: the coordinate times the
/// matrix, COUNT components passed on (the others 0), no projective divide.
fn cube_direction(t: &texstage_model::stage::TextureTransform, tc: [f32; 4]) -> [f32; 3] {
    let count = (t.flags & 0xff) as usize;
    if count == 0 {
        return [tc[0], tc[1], tc[2]];
    }
    std::array::from_fn(|j| {
        if j < count {
            (0..4).map(|i| tc[i] * t.matrix[4 * i + j]).sum()
        } else {
            0.0
        }
    })
}

fn transformed(t: &texstage_model::stage::TextureTransform, tc: [f32; 4]) -> [f32; 2] {
    let count = (t.flags & 0xff) as usize;
    if count == 0 {
        return [tc[0], tc[1]];
    }
    let column = |j: usize| {
        let mut sum = 0.0f32;
        for (i, c) in tc.iter().enumerate() {
            sum += c * t.matrix[4 * i + j];
        }
        sum
    };
    let projected = t.flags & texstage_model::stage::D3DTTFF_PROJECTED != 0 && count >= 2;
    let passed = if projected { count - 1 } else { count };
    let divisor = if projected { column(count - 1) } else { 1.0 };
    // A divisor that is zero or not a normal float gives (0, 0)
    // (docs/extremes.md, "Projected coordinates"; the GPU's `ts_project`).
    if projected && (divisor.is_nan() || divisor.abs() < f32::MIN_POSITIVE) {
        return [0.0, 0.0];
    }
    let pick = |j: usize| if j < passed { column(j) / divisor } else { 0.0 };
    [pick(0), pick(1)]
}
