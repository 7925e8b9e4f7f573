//! Measured error of a rendered scene against the CPU reference: every
//! pixel the CPU rasteriser covers (minus triangle-edge pixels, where
//! coverage rules differ) is evaluated by the reference and compared.

use texstage_model::scene::Scene;
use texstage_model::texture::TextureImage;
use texstage_model::MAX_STAGES;
use texstage_reference::{evaluate_pixel_lod, FloatArith, ReferenceError};

use crate::render::PreparedSetup;

/// How far a GPU image is from the reference, in 1/255 steps.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ErrorStats {
    /// Pixels compared.
    pub compared: usize,
    /// Largest per-channel difference.
    pub max: f32,
    /// Mean of the per-pixel largest channel difference.
    pub mean: f64,
    /// Pixels whose largest channel difference exceeds 1/255.
    pub over_one: usize,
    /// The first pixel reaching `max`.
    pub worst: (u32, u32),
}

impl ErrorStats {
    /// The share of compared pixels over 1/255.
    pub fn share_over_one(&self) -> f64 {
        self.over_one as f64 / self.compared.max(1) as f64
    }
}

/// The CPU rasteriser's interpolants for every pixel of `scene` as
/// `prepared` draws it (primitive, vertex format, pixel centres, shade mode).
pub fn scene_samples(
    scene: &Scene,
    prepared: &PreparedSetup,
) -> Result<Vec<Option<crate::raster::Sample>>, crate::vertices::FormatMismatch> {
    let drawn = crate::vertices::build(scene, prepared.setup.vertex_format.as_ref())?;
    let vertices = crate::vertices::as_triangle_list(&drawn.data, drawn.primitive);
    let options = crate::raster::RasterOptions {
        centre: scene.api.pixel_centre(),
        flat: prepared.setup.render.shade_mode.is_flat(),
    };
    Ok(crate::raster::rasterize_with(&vertices, scene.size, options))
}

/// Why a comparison could not be made.
#[derive(Debug, thiserror::Error)]
pub enum AccuracyError {
    /// The reference failed.
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    /// The scene's vertices and the setup's vertex format disagree.
    #[error(transparent)]
    Geometry(#[from] crate::vertices::FormatMismatch),
}

/// Compares `rgba8` (the GPU's image of `scene`) with the reference, on
/// the pixels the CPU rasteriser covers with the scene's primitive,
/// pixel-centre convention and shade mode.
pub fn compare_with_reference(
    scene: &Scene,
    prepared: &PreparedSetup,
    rgba8: &[u8],
) -> Result<ErrorStats, AccuracyError> {
    let samples = scene_samples(scene, prepared)?;
    // Each stage's mip chain and sampler state, as the GPU samples them.
    let chains: [Option<Vec<TextureImage>>; MAX_STAGES] = std::array::from_fn(|i| {
        let image = prepared.textures[i].as_ref()?;
        Some(crate::samplers::reference_chain(&prepared.setup, i, image))
    });
    let textures: [Option<&[TextureImage]>; MAX_STAGES] = std::array::from_fn(|i| chains[i].as_deref());
    let samplers = crate::samplers::reference_samplers(&prepared.setup);
    let mut e = ErrorStats::default();
    let mut sum = 0.0f64;
    for (i, sample) in samples.iter().enumerate() {
        let Some(sample) = sample.filter(|s| s.edge_distance >= 1.0) else {
            continue;
        };
        let derivatives = Some(&sample.texcoord_derivatives);
        let want = evaluate_pixel_lod::<FloatArith>(
            &prepared.setup,
            &textures,
            &samplers,
            &sample.inputs,
            derivatives,
        )?
        .color;
        let err = (0..4)
            .map(|c| (f32::from(rgba8[i * 4 + c]) - want[c].clamp(0.0, 1.0) * 255.0).abs())
            .fold(0.0f32, f32::max);
        e.compared += 1;
        sum += f64::from(err);
        if err > 1.0 {
            e.over_one += 1;
        }
        if err > e.max {
            e.max = err;
            let w = scene.size[0] as usize;
            e.worst = ((i % w) as u32, (i / w) as u32);
        }
    }
    e.mean = sum / e.compared.max(1) as f64;
    Ok(e)
}
