//! Measured error of a rendered scene against the CPU reference: every
//! pixel the CPU rasteriser covers (minus triangle-edge pixels, where
//! coverage rules differ) is evaluated by the reference and compared.

use texstage_model::scene::Scene;
use texstage_model::texture::TextureImage;
use texstage_model::MAX_STAGES;
use texstage_reference::{evaluate_pixel_lod, framebuffer, FloatArith, ReferenceError};

use crate::raster::Sample;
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

/// Compares `rgba8` (the GPU's image of `scene`) with the reference fed by
/// texstage's CPU rasteriser; pixels within one pixel of a triangle edge
/// are skipped (the rasteriser follows no fill rule).
pub fn compare_with_reference(
    scene: &Scene,
    prepared: &PreparedSetup,
    rgba8: &[u8],
) -> Result<ErrorStats, ReferenceError> {
    let (vertices, _) = crate::geometry::build(scene);
    let samples = crate::raster::rasterize(&vertices, scene.size);
    compare_samples(scene, prepared, &samples, rgba8)
}

/// The coordinate sets the active stages of `prepared` read: what an
/// interpolant capture must record for the reference.
pub fn sets_read(prepared: &PreparedSetup) -> Vec<u8> {
    let setup = &prepared.setup;
    setup.stages[..setup.active_stage_count()]
        .iter()
        .map(|s| (s.texcoord_index & 7) as u8)
        .collect()
}

/// Compares `rgba8` with the reference evaluated on the GPU's own
/// interpolants ([`crate::capture`]): every pixel the GPU covered, edges
/// included.
pub fn compare_with_reference_captured(
    renderer: &mut crate::Renderer,
    scene: &Scene,
    prepared: &PreparedSetup,
    rgba8: &[u8],
) -> Result<ErrorStats, crate::RenderError> {
    let (vertices, count) = crate::geometry::build(scene);
    let captured = renderer.capture_interpolants(&vertices, count, scene.size, sets_read(prepared))?;
    compare_samples(scene, prepared, &captured.samples, rgba8).map_err(crate::RenderError::Reference)
}

/// The comparison itself: each sample (edge pixels of CPU-rasterised
/// samples skipped) through the reference, then into the target over the
/// clear colour as the GPU stores it (blending, alpha test, write mask).
pub fn compare_samples(
    scene: &Scene,
    prepared: &PreparedSetup,
    samples: &[Option<Sample>],
    rgba8: &[u8],
) -> Result<ErrorStats, ReferenceError> {
    // Each stage's mip chain and sampler state, as the GPU samples them.
    let chains: [Option<Vec<TextureImage>>; MAX_STAGES] = std::array::from_fn(|i| {
        let image = prepared.textures[i].as_ref()?;
        Some(crate::samplers::reference_chain(&prepared.setup, i, image))
    });
    let textures: [Option<&[TextureImage]>; MAX_STAGES] = std::array::from_fn(|i| chains[i].as_deref());
    let samplers = crate::samplers::reference_samplers(&prepared.setup);
    // The target holds the clear colour at 8 bits before the draw.
    let clear = scene
        .clear
        .to_unit()
        .map(|c| (c.clamp(0.0, 1.0) * 255.0).round() / 255.0);
    let mut e = ErrorStats::default();
    let mut sum = 0.0f64;
    for (i, sample) in samples.iter().enumerate() {
        let Some(sample) = sample.filter(|s| s.edge_distance >= 1.0) else {
            continue;
        };
        let derivatives = Some(&sample.texcoord_derivatives);
        let result = evaluate_pixel_lod::<FloatArith>(
            &prepared.setup,
            &textures,
            &samplers,
            &sample.inputs,
            derivatives,
        )?;
        let want = framebuffer(&result, clear, &prepared.setup.render);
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
