//! The canonical shader key: the part of a stage setup a shader depends on.
//!
//! Built from the setup the way DXVK and Wine normalise their fixed-function
//! keys (docs/sources.md section c): stages from the first COLOROP=DISABLE
//! on are dropped, arguments an op does not read are cleared, the alpha op of
//! a DOTPRODUCT3 stage is ignored (it writes alpha), and a texture is only
//! recorded where the stage really samples it. Two setups that differ only in
//! state the shader cannot observe give equal keys. The post-cascade part
//! ([`crate::post::PostKey`]: specular add, fog formula, alpha-test
//! function) is normalised the same way; blending and the colour write
//! mask are pipeline state and never in this key. The card's ordered
//! dither ([`crate::dither::KeyDither`]) is added by the draw, and only
//! where it changes the pixel.

use std::fmt;

use texstage_model::stage::{Arg, ArgSource, Combiner, ResultTarget, TextureOp};
use texstage_model::texgen::TexGen;
use texstage_model::{Stage, StageKinds, StageSetup, TextureKind};

/// The precision tier a shader is generated for (docs/tiers.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Tier {
    /// Float maths in the shader; the RGBA8 target quantises once at the end.
    #[default]
    Fast,
    /// Every op's result rounded to the card's combiner precision and
    /// clamped to its range, inputs rounded to 8 bits
    /// ([`crate::quantized`]). The key carries the precision (two cards of
    /// the same precision share a shader).
    Quantized(texstage_model::profile::CombinerPrecision),
    /// Integer emulation of the card's arithmetic, texture filtering and
    /// framebuffer (docs/tiers.md, "exact"; [`crate::exact`]).
    Exact(crate::exact::ExactPrecision),
}

/// A tier as the command line names it, before a card gives its precision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TierKind {
    /// [`Tier::Fast`].
    #[default]
    Fast,
    /// [`Tier::Quantized`].
    Quantized,
    /// [`Tier::Exact`].
    Exact,
}

impl TierKind {
    /// Every tier, in order of cost.
    pub const ALL: [TierKind; 3] = [TierKind::Fast, TierKind::Quantized, TierKind::Exact];

    /// The tier's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            TierKind::Fast => "fast",
            TierKind::Quantized => "quantized",
            TierKind::Exact => "exact",
        }
    }

    /// The tier named `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// This tier on the card `profile`.
    pub fn on(self, profile: &texstage_model::profile::Profile) -> Tier {
        match self {
            TierKind::Fast => Tier::Fast,
            TierKind::Quantized => Tier::Quantized(profile.combiner.value),
            TierKind::Exact => Tier::Exact(crate::exact::ExactPrecision::of(profile)),
        }
    }
}

impl Tier {
    /// The helper library (in `shaders/`) the generated shader includes.
    pub fn helper_library(self) -> &'static str {
        match self {
            Tier::Fast => "texstage_fast.glsl",
            Tier::Quantized(_) => "texstage_quantized.glsl",
            Tier::Exact(_) => "texstage_exact.glsl",
        }
    }

    /// The tier's name on the command line.
    pub fn name(self) -> &'static str {
        self.kind().name()
    }

    /// The tier without its precision.
    pub fn kind(self) -> TierKind {
        match self {
            Tier::Fast => TierKind::Fast,
            Tier::Quantized(_) => TierKind::Quantized,
            Tier::Exact(_) => TierKind::Exact,
        }
    }
}

impl fmt::Display for Tier {
    /// `fast`, or `quantized(9 bits [-1, 1] per_stage)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tier::Fast => f.write_str("fast"),
            Tier::Quantized(p) => {
                let clamp = match p.clamp {
                    texstage_model::profile::ClampPoint::PerStage => "per_stage",
                    texstage_model::profile::ClampPoint::Final => "final",
                };
                write!(
                    f,
                    "quantized({} bits [{}, {}] {clamp})",
                    p.bits, p.range_min, p.range_max
                )
            }
            Tier::Exact(p) => write!(f, "exact({p})"),
        }
    }
}

/// One channel's combiner with unread arguments cleared (`None`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct KeyCombiner {
    /// The op.
    pub op: TextureOp,
    /// ARG0..ARG2; `None` where the op does not read the argument.
    pub args: [Option<Arg>; 3],
}

impl KeyCombiner {
    fn from_combiner(c: &Combiner) -> Self {
        let reads = c.op.reads_args();
        Self {
            op: c.op,
            args: std::array::from_fn(|i| reads[i].then_some(c.args[i])),
        }
    }

    /// The arguments the op reads.
    pub fn read_args(&self) -> impl Iterator<Item = Arg> + '_ {
        self.args.iter().flatten().copied()
    }

    /// True when some read argument selects `source`.
    pub fn reads(&self, source: ArgSource) -> bool {
        self.read_args().any(|a| a.source == source)
    }
}

/// What texture a stage reads, if it samples at all.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StageTexture {
    /// The stage does not sample.
    None,
    /// The stage samples its bound texture with coordinate set `texcoord`.
    Bound {
        /// The texture-coordinate set.
        texcoord: u8,
    },
    /// The stage samples but nothing is bound: only implicit sampling is
    /// left (BLENDTEXTUREALPHA's α, or a PREMODULATE product), since an op
    /// whose argument reads TEXTURE was rewritten ([`UnboundRewrite`]); it
    /// reads the constant [`UNBOUND_TEXTURE_RGBA`].
    Unbound,
}

/// What an unbound texture returns where it is still sampled implicitly
/// (BLENDTEXTUREALPHA's α, PREMODULATE): (0,0,0,1), as DXVK's D2 generator
/// does (commit 35a9934c, d9vk#306).
pub const UNBOUND_TEXTURE_RGBA: [f32; 4] = [0.0, 0.0, 0.0, 1.0];

/// Which of a stage's combiners had an op that reads TEXTURE with no texture
/// bound, and so became SELECTARG1(CURRENT): the stage passes CURRENT
/// through, as Direct3D drivers on real hardware do (Wine's conformance
/// tests d3d9 `test_shademode`, ddraw7 `test_texture_wrong_caps`, d3d8
/// `test_fixed_function_fvf`) and as wined3d implements it
/// (`dlls/wined3d/utils.c`, `is_invalid_op`, applied in
/// `wined3d_ffp_get_fs_settings`). DISABLE and the bump ops are never
/// rewritten (a bump stage already passes its destination through).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct UnboundRewrite {
    /// The colour op was rewritten.
    pub color: bool,
    /// The alpha op was rewritten.
    pub alpha: bool,
}

impl UnboundRewrite {
    /// True when either combiner was rewritten.
    pub fn any(self) -> bool {
        self.color || self.alpha
    }
}

/// `stage` as it runs with (`bound`) or without a texture, and which of its
/// combiners the missing texture rewrote. The key holds the stage as it
/// runs, not the rewrite (a setup that writes SELECTARG1(CURRENT) itself
/// gives the same shader); `explain` names the rewrite
/// ([`crate::report::dropped_state`]).
pub fn as_run(stage: &Stage, bound: bool) -> (Stage, UnboundRewrite) {
    let mut run = *stage;
    let mut rewrite = UnboundRewrite::default();
    if !bound {
        if let Some(c) = without_texture(&stage.color) {
            (run.color, rewrite.color) = (c, true);
        }
        if let Some(c) = without_texture(&stage.alpha) {
            (run.alpha, rewrite.alpha) = (c, true);
        }
    }
    (run, rewrite)
}

/// `c` as the stage runs it when no texture is bound: SELECTARG1(CURRENT)
/// if the op takes TEXTURE as an argument, else `None`. "Takes" is wined3d's
/// test, not [`TextureOp::reads_args`]: ARG1 counts for every op but
/// SELECTARG2, ARG2 for every op but SELECTARG1 (so a PREMODULATE with
/// TEXTURE in ARG2 is rewritten too), ARG0 for MULTIPLYADD and LERP.
fn without_texture(c: &Combiner) -> Option<Combiner> {
    let op = c.op;
    if op == TextureOp::Disable || op.is_bump() {
        return None;
    }
    let texture_in = |slot: usize| c.args[slot].source == ArgSource::Texture;
    let takes_texture = (texture_in(1) && op != TextureOp::SelectArg2)
        || (texture_in(2) && op != TextureOp::SelectArg1)
        || (texture_in(0) && matches!(op, TextureOp::MultiplyAdd | TextureOp::Lerp));
    takes_texture.then(|| Combiner {
        op: TextureOp::SelectArg1,
        args: [c.args[0], Arg::plain(ArgSource::Current), c.args[2]],
    })
}

/// One active stage in canonical form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct KeyStage {
    /// The stage's index in the setup (uniform slots are per stage index).
    pub index: u8,
    /// The colour combiner.
    pub color: KeyCombiner,
    /// The alpha combiner; `None` when the colour op writes alpha itself
    /// (DOTPRODUCT3) or the stage is a bump stage whose alpha is unused.
    pub alpha: Option<KeyCombiner>,
    /// Where the result goes.
    pub result: ResultTarget,
    /// What the stage samples.
    pub texture: StageTexture,
    /// The previous stage was BUMPENVMAP(LUMINANCE): this stage's coordinates
    /// are perturbed; `true` for luminance.
    pub bumped_by_previous: Option<bool>,
    /// The previous stage's (colour, alpha) op was PREMODULATE and this
    /// stage reads CURRENT: those reads see C·T (DXVK v3; docs/sources.md b.6).
    pub premodulated: (bool, bool),
    /// The stage's coordinate transform, when it changes the (u, v) sampled;
    /// only recorded for a stage that samples a bound texture.
    pub transform: Option<KeyTransform>,
    /// The texgen flag of TEXCOORDINDEX (PASSTHRU unless a camera-space mode
    /// and the stage samples a bound texture); with texgen the set number
    /// in [`StageTexture::Bound`] is 0 (unused).
    pub texgen: TexGen,
    /// The bound texture is a cube map, sampled with (u, v, w).
    pub cube: bool,
    /// The exact tier's reading of the stage's sampler state: only in an
    /// exact-tier key, and there only for a stage that samples a bound
    /// texture (the other tiers' sampling is Vulkan sampler state, outside
    /// the key).
    pub exact_sampler: Option<crate::exact::ExactSampler>,
}

/// `D3DTSS_TEXTURETRANSFORMFLAGS` as the shader sees it: the matrix is
/// applied in the vertex shader (its values are uniforms), the COUNT and
/// projective divide in the fragment shader, per pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct KeyTransform {
    /// COUNT1..COUNT4.
    pub count: u8,
    /// `D3DTTFF_PROJECTED` with a count of at least 2.
    pub projected: bool,
    /// The matrix is not the identity, so the vertex shader applies it.
    pub matrix: bool,
}

impl KeyTransform {
    /// The canonical transform of a cube stage: `None` when (u, v, w) are the
    /// coordinate's own (DISABLE, or COUNT3+ with the identity). PROJECTED is
    /// dropped: cube coordinates are not projected (Wine never projects cube
    /// maps, docs/sources.md d.14).
    pub fn new_cube(t: &texstage_model::stage::TextureTransform) -> Option<Self> {
        let count = t.count() as u8;
        let matrix = t.matrix != texstage_model::stage::IDENTITY;
        if count == 0 || (count >= 3 && !matrix) {
            return None;
        }
        Some(Self {
            count,
            projected: false,
            matrix,
        })
    }

    /// The canonical transform of `t`: `None` when the sampled (u, v) are
    /// the set's own (DISABLE; or COUNT2+ unprojected with the identity).
    pub fn new(t: &texstage_model::stage::TextureTransform) -> Option<Self> {
        let count = t.count() as u8;
        let matrix = t.matrix != texstage_model::stage::IDENTITY;
        let projected = t.projected();
        if count == 0 || (count >= 2 && !projected && !matrix) {
            return None;
        }
        Some(Self {
            count,
            projected,
            matrix,
        })
    }
}

/// The canonical key of a generated shader.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ShaderKey {
    /// Active stages in order (the cascade up to the first DISABLE).
    pub stages: Vec<KeyStage>,
    /// The precision tier.
    pub tier: Tier,
    /// What happens after the cascade (specular add, fog, alpha test).
    pub post: crate::post::PostKey,
    /// `D3DRS_SHADEMODE` FLAT, recorded only when the shader reads a vertex
    /// colour (diffuse or specular): those varyings are then `flat`, taken
    /// from the provoking vertex, which Vulkan's default convention makes
    /// the first vertex of each triangle, as Direct3D's flat shading does
    /// (MSDN "Flat Shading (Direct3D 9)"; strips agree, see texstage's
    /// `texstage_model::assembly::triangles`).
    pub flat_colours: bool,
    /// The card's ordered dither, only where it changes the pixel
    /// ([`crate::dither::KeyDither::new`]); [`ShaderKey::new`] leaves it
    /// `None`, the draw sets it ([`ShaderKey::with_dither`]).
    pub dither: Option<crate::dither::KeyDither>,
    /// A source colour key applies (`D3DRENDERSTATE_COLORKEYENABLE` with a
    /// keyed 2D texture on active stage 0, resolved into
    /// [`StageSetup::color_key_test`]): stage 0 samples its texture even
    /// if no op reads it, and a pixel whose sample lies in the key is
    /// discarded before the cascade, as Wine's fixed-function shader does
    /// (`color_key_enabled`). The key's bounds are uniforms.
    pub color_key: bool,
    /// The exact tier's framebuffer (docs/tiers.md, "exact"): its shader
    /// stores the target's levels itself, blending in integers against
    /// the previous pass's levels. [`ShaderKey::new`] leaves it `None`;
    /// an exact-tier draw sets it ([`ShaderKey::with_framebuffer`]).
    pub framebuffer: Option<crate::exact::KeyFramebuffer>,
}

impl ShaderKey {
    /// Derives the key of `setup` with `kinds[n]` bound to stage n (2D,
    /// cube, or nothing): the kinds of the stage bindings
    /// (`texstage_model::Bindings::kinds`), all the key reads of them.
    pub fn new(setup: &StageSetup, kinds: &StageKinds, tier: Tier) -> Self {
        let active = setup.active_stage_count();
        let mut stages = Vec::with_capacity(active);
        // An op reading TEXTURE with nothing bound passes CURRENT through:
        // every later rule sees the stages as they run.
        let runs: Vec<Stage> = (0..active)
            .map(|n| as_run(&setup.stages[n], kinds[n].is_some()).0)
            .collect();
        let color_key = setup.color_key_test.is_some()
            && active > 0
            && kinds[0] == Some(TextureKind::Flat)
            && !setup.stages[0].color.op.is_bump();
        for (n, s) in runs.iter().enumerate() {
            let color = KeyCombiner::from_combiner(&s.color);
            let alpha = if s.color.op == TextureOp::DotProduct3 || s.color.op.is_bump() {
                None
            } else if s.alpha.op.is_bump() {
                // A bump op as the alpha op computes nothing: the destination
                // keeps its alpha, exactly as ALPHAOP = DISABLE.
                Some(KeyCombiner {
                    op: TextureOp::Disable,
                    args: [None; 3],
                })
            } else {
                Some(KeyCombiner::from_combiner(&s.alpha))
            };
            let premodulated = n.checked_sub(1).map_or((false, false), |p| {
                let prev = &runs[p];
                let reads_current = color.reads(ArgSource::Current)
                    || color.op == TextureOp::BlendCurrentAlpha
                    || alpha
                        .is_some_and(|a| a.reads(ArgSource::Current) || a.op == TextureOp::BlendCurrentAlpha);
                let alpha_pm = prev.alpha.op == TextureOp::PreModulate
                    && prev.color.op != TextureOp::DotProduct3
                    && !prev.color.op.is_bump();
                if reads_current && !s.color.op.is_bump() {
                    (prev.color.op == TextureOp::PreModulate, alpha_pm)
                } else {
                    (false, false)
                }
            });
            let samples = premodulated != (false, false)
                || (n == 0 && color_key)
                || s.color.op.is_bump()
                || matches!(
                    s.color.op,
                    TextureOp::BlendTextureAlpha | TextureOp::BlendTextureAlphaPm
                )
                || color.reads(ArgSource::Texture)
                || alpha.is_some_and(|a| {
                    a.reads(ArgSource::Texture)
                        || matches!(
                            a.op,
                            TextureOp::BlendTextureAlpha | TextureOp::BlendTextureAlphaPm
                        )
                });
            let sampled = samples && kinds[n].is_some();
            let texgen = if sampled && s.texgen.generates() {
                s.texgen
            } else {
                TexGen::PassThru
            };
            let cube = sampled && kinds[n] == Some(TextureKind::Cube);
            let texture = match (samples, kinds[n].is_some()) {
                (false, _) => StageTexture::None,
                (true, true) => StageTexture::Bound {
                    texcoord: if texgen == TexGen::PassThru {
                        (s.texcoord_index & 0x7) as u8
                    } else {
                        0
                    },
                },
                (true, false) => StageTexture::Unbound,
            };
            let transform = match (texture, cube) {
                (StageTexture::Bound { .. }, false) => KeyTransform::new(&s.transform),
                (StageTexture::Bound { .. }, true) => KeyTransform::new_cube(&s.transform),
                _ => None,
            };
            let exact_sampler = match (tier, texture) {
                (Tier::Exact(_), StageTexture::Bound { .. }) => {
                    Some(crate::exact::ExactSampler::new(&setup.samplers[n], cube))
                }
                _ => None,
            };
            let bumped_by_previous = n
                .checked_sub(1)
                .map(|p| runs[p].color.op)
                .filter(|op| op.is_bump())
                .map(|op| op == TextureOp::BumpEnvMapLuminance);
            stages.push(KeyStage {
                index: n as u8,
                color,
                alpha,
                // A bump stage writes nothing, so where it would write is dead.
                result: if s.color.op.is_bump() {
                    ResultTarget::Current
                } else {
                    s.result
                },
                texture,
                premodulated,
                bumped_by_previous,
                transform,
                texgen,
                cube,
                exact_sampler,
            });
        }
        // TEMP is only modelled when something reads it. A stage that writes
        // TEMP nobody reads changes nothing the pixel shows, so it is dropped
        // (unless it is a bump stage, which still perturbs the next stage).
        let temp_read = stages
            .iter()
            .any(|st| st.color.reads(ArgSource::Temp) || st.alpha.is_some_and(|a| a.reads(ArgSource::Temp)));
        if !temp_read {
            // Stage 0 stays while it carries the colour key's test.
            stages.retain(|st| {
                st.result == ResultTarget::Current || st.color.op.is_bump() || (color_key && st.index == 0)
            });
        }
        let mut key = Self {
            stages,
            tier,
            post: crate::post::PostKey::new(&setup.render),
            flat_colours: false,
            dither: None,
            color_key,
            framebuffer: None,
        };
        if setup.render.shade_mode.is_flat() {
            key.flat_colours = crate::glsl::reads_vertex_colours(&key);
        }
        key
    }

    /// The key drawn with `dither` (from [`crate::dither::KeyDither::new`]:
    /// `None` leaves the key as it is).
    pub fn with_dither(self, dither: Option<crate::dither::KeyDither>) -> Self {
        Self { dither, ..self }
    }

    /// The key drawn by the exact tier into `framebuffer`.
    pub fn with_framebuffer(self, framebuffer: Option<crate::exact::KeyFramebuffer>) -> Self {
        Self { framebuffer, ..self }
    }

    /// True when any active stage reads `source` (in colour or alpha).
    pub fn reads(&self, source: ArgSource) -> bool {
        self.stages
            .iter()
            .any(|st| st.color.reads(source) || st.alpha.is_some_and(|a| a.reads(source)))
    }
}

impl fmt::Display for ShaderKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "tier={}", self.tier)?;
        for st in &self.stages {
            write!(f, " | s{}: {}", st.index, combiner_text(&st.color))?;
            match &st.alpha {
                Some(a) => write!(f, " a={}", combiner_text(a))?,
                None => write!(f, " a=(colour op)")?,
            }
            if st.result == ResultTarget::Temp {
                write!(f, " ->temp")?;
            }
            match st.texture {
                StageTexture::None => {}
                StageTexture::Bound { .. } if st.texgen != TexGen::PassThru => {
                    write!(f, " tex@{}", st.texgen.d3d_name().to_ascii_lowercase())?
                }
                StageTexture::Bound { texcoord } => write!(f, " tex@tc{texcoord}")?,
                StageTexture::Unbound => write!(f, " tex=unbound")?,
            }
            if st.cube {
                write!(f, " cube")?;
            }
            if let Some(sampler) = &st.exact_sampler {
                write!(f, " {sampler}")?;
            }

            if st.premodulated != (false, false) {
                write!(
                    f,
                    " premod{}{}",
                    if st.premodulated.0 { "-rgb" } else { "" },
                    if st.premodulated.1 { "-a" } else { "" }
                )?;
            }
            if let Some(lum) = st.bumped_by_previous {
                write!(f, " bumped{}", if lum { "+lum" } else { "" })?;
            }
            if let Some(t) = st.transform {
                let p = if t.projected { "|projected" } else { "" };
                let m = if t.matrix { " matrix" } else { "" };
                write!(f, " count{}{p}{m}", t.count)?;
            }
        }
        if !self.post.is_empty() {
            write!(f, " | post: {}", self.post)?;
        }
        if self.flat_colours {
            write!(f, " | shade=flat")?;
        }
        if let Some(d) = &self.dither {
            write!(f, " | dither={d}")?;
        }
        if self.color_key {
            write!(f, " | colorkey")?;
        }
        if let Some(fb) = &self.framebuffer {
            write!(f, " | {fb}")?;
        }
        Ok(())
    }
}

/// `MODULATE(texture, 1-current.a)`-style text for a combiner.
pub fn combiner_text(c: &KeyCombiner) -> String {
    let args: Vec<String> = c.read_args().map(arg_text).collect();
    format!("{}({})", c.op.d3d_name(), args.join(","))
}

/// `1-texture.a`-style text for an argument.
pub fn arg_text(a: Arg) -> String {
    let mut s = a.source.d3d_name().to_ascii_lowercase();
    if a.alpha_replicate {
        s.push_str(".a");
    }
    if a.complement {
        s = format!("1-{s}");
    }
    s
}
