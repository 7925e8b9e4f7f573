//! A scene prepared for drawing: each pass's setup loaded, the scene's
//! overrides applied and its textures loaded and bound
//! ([`texstage_model::binding::Bindings`], built once here and read by the
//! shader key, the reference and the GPU upload alike).

use texstage_model::binding::{Bindings, TextureKind};
use texstage_model::format::TextureFormat;
use texstage_model::legacy;
use texstage_model::scene::{Geometry, PassSpec, Scene};
use texstage_model::scene_texture::TextureSource;
use texstage_model::texture::TextureImage;
use texstage_model::tss::load_tss;
use texstage_model::validate_device::StageTexture;
use texstage_model::{StageSetup, MAX_STAGES};
use texstage_reference::{ArithTier, ExactParams};
use texstage_shadergen::{Tier, TierKind};

use crate::error::RenderError;
use crate::geometry;
use crate::textures::TextureLoader;

/// Makes every stage's texture matrix the identity, as Direct3D treats
/// them for pre-transformed vertices (see [`prepare`]).
pub fn skip_texture_matrices(setup: &mut StageSetup) {
    for stage in &mut setup.stages {
        stage.transform.matrix = texstage_model::stage::IDENTITY;
    }
}

/// What `scene` draws under `setup`'s vertex format, located on error.
pub fn scene_geometry(
    scene: &Scene,
    setup: &StageSetup,
) -> Result<crate::vertices::DrawGeometry, RenderError> {
    pass_geometry(scene, &scene.geometry, setup)
}

/// What a pass of `scene` drawing `geometry` (its own or the scene's,
/// [`texstage_model::scene::PassSpec::geometry`]) draws under `setup`'s
/// vertex format, located on error.
pub fn pass_geometry(
    scene: &Scene,
    geometry: &Geometry,
    setup: &StageSetup,
) -> Result<crate::vertices::DrawGeometry, RenderError> {
    crate::vertices::build_for(scene, geometry, setup.vertex_format.as_ref()).map_err(|error| {
        let at = setup.origin(texstage_model::setup::StateRef::render("FVF"));
        let file = at.map_or_else(|| scene.file.display().to_string(), |loc| loc.to_string());
        RenderError::Geometry { file, error }
    })
}

/// A stage setup with its textures bound: everything a draw needs besides geometry.
#[derive(Debug, Clone)]
pub struct PreparedSetup {
    /// The setup.
    pub setup: StageSetup,
    /// What each stage samples (levels, kind, sampler state), built once
    /// from the loaded textures: what the key, the reference and the GPU
    /// upload all read.
    pub bindings: Bindings,
    /// Each bound texture's `D3DFORMAT` as the scene or setup stored it (a
    /// PNG is `A8R8G8B8`, a bump stage's PNG `V8U8`): what validation on a
    /// hardware profile reads ([`PreparedSetup::stage_textures`]).
    pub formats: [Option<TextureFormat>; MAX_STAGES],
    /// The scene pass ([`Scene::passes`]) whose geometry this draws: its
    /// own index, or the pass it was split from on a card
    /// ([`crate::card`]).
    pub pass: usize,
    /// The card's ordered-dither pattern, drawn with where the setup sets
    /// DITHERENABLE and the target has fewer than 8 bits
    /// (`texstage_reference::dither`); `None` without a profile.
    pub dither: Option<texstage_model::profile::DitherPattern>,
    /// The precision tier the pass is drawn at, with the card's precision
    /// where the tier needs it (docs/tiers.md): what the GPU's shader key
    /// and the reference's arithmetic ([`PreparedSetup::reference_tier`])
    /// both read. [`Tier::Fast`] unless [`crate::card::plan_on_card_at`]
    /// or [`PreparedSetup::at_tier`] asks for another.
    pub tier: Tier,
}

impl PreparedSetup {
    /// `setup` with `textures` (each with its kind; a cube's six faces
    /// stacked, `texstage_model::cube::CubeTexture::stacked`) bound.
    pub fn new(setup: StageSetup, textures: [Option<(TextureImage, TextureKind)>; MAX_STAGES]) -> Self {
        let bindings = Bindings::new(&setup, textures);
        Self::bound(setup, bindings)
    }

    /// A setup with 2D textures only.
    pub fn flat(setup: StageSetup, textures: [Option<TextureImage>; MAX_STAGES]) -> Self {
        let bindings = Bindings::flat(&setup, textures);
        Self::bound(setup, bindings)
    }

    /// `setup` with `bindings`, drawing the scene's first pass undithered.
    fn bound(setup: StageSetup, bindings: Bindings) -> Self {
        let formats = default_formats(&setup, &bindings);
        Self {
            setup,
            bindings,
            formats,
            pass: 0,
            dither: None,
            tier: Tier::Fast,
        }
    }

    /// The pass drawn at `kind` on the card `profile` (or the `reference`
    /// profile without one).
    pub fn at_tier(self, kind: TierKind, profile: &texstage_model::profile::Profile) -> Self {
        Self {
            tier: kind.on(profile),
            ..self
        }
    }

    /// The reference's arithmetic for this pass's tier.
    pub fn reference_tier(&self) -> ArithTier {
        match self.tier {
            Tier::Fast => ArithTier::Float,
            Tier::Quantized(p) => ArithTier::quantized(&p),
            Tier::Exact(e) => ArithTier::Exact(ExactParams::of(
                &e.combiner,
                e.bilinear_weight_bits,
                e.bump_env_bits,
            )),
        }
    }

    /// The bound textures as ValidateDevice sees them.
    pub fn stage_textures(&self) -> [Option<StageTexture>; MAX_STAGES] {
        std::array::from_fn(|i| {
            let b = self.bindings.get(i)?;
            Some(StageTexture {
                format: self.formats[i].unwrap_or(TextureFormat::A8R8G8B8),
                kind: b.kind(),
                size: b.extent(),
            })
        })
    }
}

/// A loaded image's format when nothing names one: a float-stored
/// (signed) image is `V8U8`, any other `A8R8G8B8`.
fn default_formats(setup: &StageSetup, bindings: &Bindings) -> [Option<TextureFormat>; MAX_STAGES] {
    std::array::from_fn(|i| {
        bindings.get(i).map(|b| {
            if b.base().is_float() || setup.stages[i].color.op.is_bump() {
                TextureFormat::V8U8
            } else {
                TextureFormat::A8R8G8B8
            }
        })
    })
}

/// The format a scene texture entry names, if any.
fn source_format(source: &TextureSource) -> Option<TextureFormat> {
    match source {
        TextureSource::File { format, .. } => *format,
        TextureSource::Inline { format, .. } => Some(*format),
        TextureSource::Cube(_) => None,
    }
}

/// Loads the scene's setup file and textures, and applies the scene's
/// overrides (texture bindings, light in TEXTUREFACTOR). For
/// pre-transformed vertices the texture matrices become the identity:
/// Direct3D does not apply them to XYZRHW vertices (the TEXTURETRANSFORMFLAGS
/// count and projection still apply; docs/sources.md d.14, DXVK PR #4015).
pub fn prepare(scene: &Scene) -> Result<PreparedSetup, RenderError> {
    prepare_pass(scene, &scene.first_pass(), &mut TextureLoader::new())
}

/// Every pass of `scene` prepared ([`Scene::passes`]), the scene's own
/// setup first, then its `[[passes]]` in order: each with the scene's
/// light override, the texture matrices of its own geometry when that is
/// pre-transformed, and its own texture overrides, loaded and bound as the
/// scene's own are.
pub fn prepare_passes(scene: &Scene) -> Result<Vec<PreparedSetup>, RenderError> {
    // One loader for every pass: a file bound on several stages or passes
    // is decoded once.
    let mut loader = TextureLoader::new();
    scene
        .passes()
        .map(|pass| prepare_pass(scene, &pass, &mut loader))
        .collect()
}

fn prepare_pass(
    scene: &Scene,
    pass: &PassSpec<'_>,
    loader: &mut TextureLoader,
) -> Result<PreparedSetup, RenderError> {
    loader.start_pass();
    let setup_path = &pass.setup_path;
    let mut setup = load_tss(setup_path)?;
    // `[animation] bump_matrix_deg_per_frame`: every stage's BUMPENVMAT
    // turned as an application animating it would set it this frame.
    let turn = scene.bump_matrix_turn_deg();
    if turn != 0.0 {
        for stage in &mut setup.stages {
            stage.bump_env_mat = texstage_model::scene::Animation::turn_bump_matrix(stage.bump_env_mat, turn);
        }
    }
    if scene.light.tfactor {
        setup.render.texture_factor = geometry::light_tfactor(scene, pass.geometry);
    }
    if pass_geometry(scene, pass.geometry, &setup)?.pretransformed {
        skip_texture_matrices(&mut setup);
    }
    let mut textures: [Option<(TextureImage, TextureKind)>; MAX_STAGES] = Default::default();
    // Each stage's 2D texture's format, for the period states (`resolve_period_states`).
    let mut formats: [Option<TextureFormat>; MAX_STAGES] = [None; MAX_STAGES];
    // The formats the scene names (for validation on a card, below).
    let mut named: [Option<TextureFormat>; MAX_STAGES] = Default::default();
    let setup_name = setup_path.display().to_string();
    for (stage, binding) in setup.textures.iter().enumerate() {
        if let Some(b) = binding {
            textures[stage] = Some((loader.load(&b.path, stage, &setup_name)?, TextureKind::Flat));
            let alpha = crate::textures::png_has_alpha(&b.path, stage, &setup_name)?;
            formats[stage] = Some(legacy::png_format(alpha));
        }
    }
    for (stage, source) in pass.texture_sources {
        // A cube's faces are stacked in the image (`load_cube`).
        let image = loader.load_scene_texture(scene, *stage, source)?;
        let image = texstage_model::binding::bump_view(&setup, *stage, source, image);
        textures[*stage] = Some((image, TextureKind::of_source(source)));
        named[*stage] = source_format(source);
        formats[*stage] = match source {
            TextureSource::File { format: Some(f), .. } | TextureSource::Inline { format: f, .. } => Some(*f),
            TextureSource::File { path, format: None } => {
                let named_in = scene.file.display().to_string();
                let alpha = crate::textures::png_has_alpha(&scene.base_dir.join(path), *stage, &named_in)?;
                Some(legacy::png_format(alpha))
            }
            TextureSource::Cube(_) => None,
        };
    }
    // A scene entry's colour key overrides the setup's for its stage.
    for k in pass.texture_color_keys {
        if let Some(slot) = setup.color_keys.get_mut(k.stage) {
            *slot = Some(k.key);
            let state = texstage_model::setup::StateRef::stage(k.stage, "COLORKEY");
            setup.origins.insert(state, k.location.clone());
        }
    }
    resolve_period_states(&mut setup, &formats)?;
    let mut prepared = PreparedSetup::new(setup, textures);
    // What validation on a card reads: a named format as named; a bump
    // stage's PNG keeps its signed reading (V8U8); any other PNG its
    // header's format.
    for stage in 0..MAX_STAGES {
        let bump = prepared.setup.stages[stage].color.op.is_bump();
        let chosen = named[stage].or(if bump { None } else { formats[stage] });
        if let (Some(f), Some(slot)) = (chosen, prepared.formats[stage].as_mut()) {
            *slot = f;
        }
    }
    prepared.pass = pass.index;
    Ok(prepared)
}

/// [`resolve_period_states`] for a setup file read alone (`texstage
/// explain x.tss`): the formats of the PNGs its `SetTexture` calls name,
/// from their headers; a file that cannot be read counts as unbound.
pub fn resolve_setup_alone(setup: &mut StageSetup) -> Result<(), RenderError> {
    let formats = std::array::from_fn(|n| {
        let binding = setup.textures[n].as_ref()?;
        let alpha = crate::textures::png_has_alpha(&binding.path, n, "the setup").ok()?;
        Some(legacy::png_format(alpha))
    });
    resolve_period_states(setup, &formats)
}

/// Resolves what the Direct3D 5/6 states leave to the textures
/// ([`texstage_model::legacy`]): MODULATE's alpha op from whether stage
/// 0's texture has alpha, and the colour key the draw tests from stage 0's
/// texture's format. `formats[n]` is stage n's 2D texture's format (`None`:
/// nothing bound, or a cube). Called before the textures are bound, so the
/// key, the reference and the GPU upload all see the resolved stages.
pub fn resolve_period_states(
    setup: &mut StageSetup,
    formats: &[Option<TextureFormat>; MAX_STAGES],
) -> Result<(), RenderError> {
    legacy::resolve_texture_map_blend(setup, formats.map(|f| f.is_none_or(legacy::format_has_alpha)));
    legacy::resolve_color_key(setup, formats).map_err(|(stage, error)| {
        let at = setup.origin(texstage_model::setup::StateRef::stage(stage, "COLORKEY"));
        RenderError::ColorKey {
            file: at.map_or_else(|| "the stage setup".to_string(), ToString::to_string),
            stage,
            error,
        }
    })
}
