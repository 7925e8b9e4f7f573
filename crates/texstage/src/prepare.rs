//! A scene prepared for drawing: each pass's setup loaded, the scene's
//! overrides applied and its textures loaded and bound
//! ([`texstage_model::binding::Bindings`], built once here and read by the
//! shader key, the reference and the GPU upload alike).

use std::path::Path;

use texstage_model::binding::{Bindings, TextureKind};
use texstage_model::scene::Scene;
use texstage_model::texture::TextureImage;
use texstage_model::tss::load_tss;
use texstage_model::{StageSetup, MAX_STAGES};

use crate::error::RenderError;
use crate::geometry;
use crate::textures::load_texture;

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
    crate::vertices::build(scene, setup.vertex_format.as_ref()).map_err(|error| {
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
}

impl PreparedSetup {
    /// `setup` with `textures` (each with its kind; a cube's six faces
    /// stacked, `texstage_model::cube::CubeTexture::stacked`) bound.
    pub fn new(setup: StageSetup, textures: [Option<(TextureImage, TextureKind)>; MAX_STAGES]) -> Self {
        let bindings = Bindings::new(&setup, textures);
        Self { setup, bindings }
    }

    /// A setup with 2D textures only.
    pub fn flat(setup: StageSetup, textures: [Option<TextureImage>; MAX_STAGES]) -> Self {
        let bindings = Bindings::flat(&setup, textures);
        Self { setup, bindings }
    }
}

/// Loads the scene's setup file and textures, and applies the scene's
/// overrides (texture bindings, light in TEXTUREFACTOR). For
/// pre-transformed vertices the texture matrices become the identity:
/// Direct3D does not apply them to XYZRHW vertices (the TEXTURETRANSFORMFLAGS
/// count and projection still apply; docs/sources.md d.14, DXVK PR #4015).
pub fn prepare(scene: &Scene) -> Result<PreparedSetup, RenderError> {
    prepare_setup(scene, &scene.setup_path(), &[], &scene.texture_sources)
}

/// Every pass of `scene` prepared, the scene's own setup first, then its
/// `[[passes]]` in order (each with the scene's overrides of light and
/// pre-transformed texture matrices, and its own texture overrides).
pub fn prepare_passes(scene: &Scene) -> Result<Vec<PreparedSetup>, RenderError> {
    let mut out = vec![prepare(scene)?];
    for pass in &scene.passes {
        let pass = pass.get_ref();
        let path = scene.base_dir.join(&pass.setup);
        out.push(prepare_setup(
            scene,
            &path,
            &scene.pass_texture_overrides(pass),
            &[],
        )?);
    }
    Ok(out)
}

fn prepare_setup(
    scene: &Scene,
    setup_path: &Path,
    overrides: &[(usize, std::path::PathBuf)],
    sources: &[(usize, texstage_model::scene_texture::TextureSource)],
) -> Result<PreparedSetup, RenderError> {
    let setup_path = setup_path.to_path_buf();
    let mut setup = load_tss(&setup_path)?;
    if scene.light.tfactor {
        setup.render.texture_factor = geometry::light_tfactor(scene);
    }
    if scene_geometry(scene, &setup)?.pretransformed {
        skip_texture_matrices(&mut setup);
    }
    let mut textures: [Option<(TextureImage, TextureKind)>; MAX_STAGES] = Default::default();
    let setup_name = setup_path.display().to_string();
    let scene_name = scene.file.display().to_string();
    for (stage, binding) in setup.textures.iter().enumerate() {
        if let Some(b) = binding {
            textures[stage] = Some((load_texture(&b.path, stage, &setup_name)?, TextureKind::Flat));
        }
    }
    for (stage, path) in overrides {
        textures[*stage] = Some((load_texture(path, *stage, &scene_name)?, TextureKind::Flat));
    }
    for (stage, source) in sources {
        // A cube's faces are stacked in the image (`load_cube`).
        let image = crate::textures::load_scene_texture(scene, *stage, source)?;
        let image = texstage_model::binding::bump_view(&setup, *stage, source, image);
        textures[*stage] = Some((image, TextureKind::of_source(source)));
    }
    Ok(PreparedSetup::new(setup, textures))
}
