//! Measured error of a rendered scene against the CPU reference: every
//! pixel the CPU rasteriser covers (minus triangle-edge pixels, where
//! coverage rules differ) is evaluated by the reference and compared.

use texstage_model::scene::Scene;
use texstage_model::texture::TextureImage;
use texstage_model::MAX_STAGES;
use texstage_reference::{evaluate_pixel_kinds, FloatArith, ReferenceError};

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

/// Compares `rgba8` (the GPU's image of `scene`) with the reference.
pub fn compare_with_reference(
    scene: &Scene,
    prepared: &PreparedSetup,
    rgba8: &[u8],
) -> Result<ErrorStats, ReferenceError> {
    let (vertices, _) = crate::geometry::build(scene);
    // Texgen on the CPU, per vertex, then rasterised like the GPU's.
    let (vertices, setup) = crate::texgen::reference_vertices(&prepared.setup, &vertices);
    let samples = crate::raster::rasterize(&vertices, scene.size);
    // Each stage's mip chain and sampler state, as the GPU samples them.
    let chains: [Option<Vec<TextureImage>>; MAX_STAGES] = std::array::from_fn(|i| prepared.chain(i));
    let textures: [Option<&[TextureImage]>; MAX_STAGES] = std::array::from_fn(|i| chains[i].as_deref());
    let samplers = crate::samplers::reference_samplers(&prepared.setup);
    let mut e = ErrorStats::default();
    let mut sum = 0.0f64;
    for (i, sample) in samples.iter().enumerate() {
        let Some(sample) = sample.filter(|s| s.edge_distance >= 1.0) else {
            continue;
        };
        let derivatives = Some(&sample.texcoord_derivatives);
        let want = evaluate_pixel_kinds::<FloatArith>(
            &setup,
            &textures,
            &prepared.cubes,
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
