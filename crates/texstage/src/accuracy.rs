//! Measured error of a rendered scene against the CPU reference. The
//! reference's per-pixel inputs come either from texstage's CPU rasteriser
//! (triangle-edge pixels skipped, where coverage rules differ) or from the
//! GPU's own captured interpolants ([`crate::capture`]: every covered
//! pixel, edges included). Either way texgen is done per vertex on the CPU
//! by the reference's own formulas ([`crate::texgen`]) before the
//! coordinates are interpolated.

use texstage_model::scene::Scene;
use texstage_model::texture::TextureImage;
use texstage_model::{StageSetup, MAX_STAGES};
use texstage_reference::{evaluate_pixel_kinds, FloatArith, ReferenceError};

use crate::raster::Sample;
use crate::render::PreparedSetup;
use crate::vertices::{DrawGeometry, FormatMismatch};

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

/// Why a comparison could not be made.
#[derive(Debug, thiserror::Error)]
pub enum AccuracyError {
    /// The reference failed.
    #[error(transparent)]
    Reference(#[from] ReferenceError),
    /// The scene's vertices and the setup's vertex format disagree.
    #[error(transparent)]
    Geometry(#[from] FormatMismatch),
    /// Capturing the GPU's interpolants failed.
    #[error(transparent)]
    Capture(#[from] Box<crate::RenderError>),
}

/// What the reference evaluates for one pass: the drawn vertices with
/// texgen done on the CPU, and the setup that reads them (a generating
/// stage n reads set n).
#[derive(Debug, Clone)]
pub struct ReferenceDraw {
    /// The vertices, host layout, as the scene draws them.
    pub geometry: DrawGeometry,
    /// The setup the reference evaluates.
    pub setup: StageSetup,
}

impl ReferenceDraw {
    /// The reference's view of `prepared` drawn over `geometry` (the
    /// pass's own or the scene's: [`Scene::pass_geometry`]) in `scene`.
    pub fn new(
        scene: &Scene,
        geometry: &texstage_model::scene::Geometry,
        prepared: &PreparedSetup,
    ) -> Result<Self, FormatMismatch> {
        let mut geometry =
            crate::vertices::build_for(scene, geometry, prepared.setup.vertex_format.as_ref())?;
        let (data, setup) = crate::texgen::reference_vertices(&prepared.setup, &geometry.data);
        geometry.data = data;
        Ok(Self { geometry, setup })
    }

    /// The coordinate sets the active stages read: what an interpolant
    /// capture must record.
    pub fn sets_read(&self) -> Vec<u8> {
        let setup = &self.setup;
        setup.stages[..setup.active_stage_count()]
            .iter()
            .map(|s| (s.texcoord_index & 7) as u8)
            .collect()
    }

    /// The CPU rasteriser's interpolants for every pixel (primitive,
    /// pixel centres and shade mode as the scene draws).
    pub fn cpu_samples(&self, scene: &Scene) -> Vec<Option<Sample>> {
        let vertices = crate::vertices::as_triangle_list(&self.geometry.data, self.geometry.primitive);
        let options = crate::raster::RasterOptions {
            centre: scene.api.pixel_centre(),
            flat: self.setup.render.shade_mode.is_flat(),
        };
        crate::raster::rasterize_with(&vertices, scene.size, options)
    }

    /// The GPU's own interpolants for every pixel, drawn with the same
    /// vertices, primitive, pixel centres and shade mode.
    pub fn captured_samples(
        &self,
        renderer: &mut crate::Renderer,
        scene: &Scene,
    ) -> Result<Vec<Option<Sample>>, AccuracyError> {
        let options = crate::render::DrawOptions {
            primitive: self.geometry.primitive,
            centre: scene.api.pixel_centre(),
            ..Default::default()
        };
        let flat = self.setup.render.shade_mode.is_flat();
        let captured = renderer
            .capture_interpolants(
                &self.geometry.data,
                self.geometry.count,
                scene.size,
                self.sets_read(),
                options,
                flat,
            )
            .map_err(Box::new)?;
        Ok(captured.samples)
    }
}

/// One pass's pixels and what the reference samples with.
struct PassReference<'p> {
    prepared: &'p PreparedSetup,
    setup: StageSetup,
    samples: Vec<Option<Sample>>,
    chains: [Option<Vec<TextureImage>>; MAX_STAGES],
    samplers: [texstage_reference::SamplerState; MAX_STAGES],
}

impl<'p> PassReference<'p> {
    fn new(prepared: &'p PreparedSetup, setup: StageSetup, samples: Vec<Option<Sample>>) -> Self {
        Self {
            prepared,
            samples,
            // Each stage's levels and sampler state, as the GPU samples them.
            chains: std::array::from_fn(|i| prepared.chain(i)),
            samplers: crate::samplers::reference_samplers(&prepared.setup),
            setup,
        }
    }

    fn evaluate(&self, sample: &Sample) -> Result<texstage_reference::PixelResult, ReferenceError> {
        let textures: [Option<&[TextureImage]>; MAX_STAGES] =
            std::array::from_fn(|i| self.chains[i].as_deref());
        evaluate_pixel_kinds::<FloatArith>(
            &self.setup,
            &textures,
            &self.prepared.cubes,
            &self.samplers,
            &sample.inputs,
            Some(&sample.texcoord_derivatives),
        )
    }
}

/// Compares `rgba8` (the GPU's image of `scene`) with the reference, on
/// the pixels the CPU rasteriser covers, for a scene of one pass.
pub fn compare_with_reference(
    scene: &Scene,
    prepared: &PreparedSetup,
    rgba8: &[u8],
) -> Result<ErrorStats, AccuracyError> {
    compare_passes_with_reference(scene, std::slice::from_ref(prepared), rgba8)
}

/// [`compare_with_reference`] for every pass of a scene ([`crate::render::prepare_passes`]).
/// The reference draws the passes as the GPU does: the target starts as
/// the clear colour, each pass's pixel goes through the reference's own
/// alpha test, blend and write mask ([`texstage_reference::framebuffer`])
/// against the stored value the earlier passes left, and is stored in the
/// target's bits ([`TargetFormat::store`], round to nearest) for the next
/// pass; a target without alpha drops alpha writes and reads destination
/// alpha 1 ([`crate::render::target_render_state`]). Pixels on a
/// CPU-rasterised triangle edge in any pass are skipped.
///
/// [`TargetFormat::store`]: texstage_model::scene::TargetFormat::store
pub fn compare_passes_with_reference(
    scene: &Scene,
    passes: &[PreparedSetup],
    rgba8: &[u8],
) -> Result<ErrorStats, AccuracyError> {
    let refs = pass_references(scene, passes, |draw| Ok(draw.cpu_samples(scene)))?;
    compare_passes_on(scene, &refs, rgba8)
}

/// [`compare_passes_with_reference`] on the GPU's captured interpolants:
/// every pixel the GPU covered in every pass, triangle edges included.
pub fn compare_passes_with_reference_captured(
    renderer: &mut crate::Renderer,
    scene: &Scene,
    passes: &[PreparedSetup],
    rgba8: &[u8],
) -> Result<ErrorStats, AccuracyError> {
    let refs = pass_references(scene, passes, |draw| draw.captured_samples(renderer, scene))?;
    compare_passes_on(scene, &refs, rgba8)
}

/// Each pass's reference view with the samples `samples_of` gives it.
fn pass_references<'p>(
    scene: &Scene,
    passes: &'p [PreparedSetup],
    mut samples_of: impl FnMut(&ReferenceDraw) -> Result<Vec<Option<Sample>>, AccuracyError>,
) -> Result<Vec<PassReference<'p>>, AccuracyError> {
    passes
        .iter()
        .enumerate()
        .map(|(n, p)| {
            // Pass n draws its own geometry, as on the GPU.
            let draw = ReferenceDraw::new(scene, scene.pass_geometry(n), p)?;
            let samples = samples_of(&draw)?;
            Ok(PassReference::new(p, draw.setup, samples))
        })
        .collect()
}

/// The comparison itself.
fn compare_passes_on(
    scene: &Scene,
    refs: &[PassReference<'_>],
    rgba8: &[u8],
) -> Result<ErrorStats, AccuracyError> {
    let mut e = ErrorStats::default();
    let mut sum = 0.0f64;
    let pixels = scene.size[0] as usize * scene.size[1] as usize;
    let format = scene.format;
    // What the target holds before the first pass, and the pass render
    // states as the target format applies them: the same for every pixel.
    let cleared = format.store(crate::render::target_clear(scene.clear.to_unit(), format));
    let eight_bit = format.bits()[0] == 8;
    let renders: Vec<_> = refs
        .iter()
        .map(|pass| crate::render::target_render_state(&pass.prepared.setup.render, format))
        .collect();
    'pixel: for i in 0..pixels {
        let mut dst = cleared;
        let mut covered = false;
        for (n, pass) in refs.iter().enumerate() {
            let Some(sample) = pass.samples[i] else { continue };
            if sample.edge_distance < 1.0 {
                continue 'pixel;
            }
            covered = true;
            let px = pass.evaluate(&sample)?;
            let out = texstage_reference::framebuffer(&px, dst, &renders[n]);
            // The last pass of an 8-bit target is compared unrounded.
            dst = if n + 1 == refs.len() && eight_bit {
                out
            } else {
                format.store(out)
            };
        }
        if !covered {
            continue;
        }
        let err = (0..4)
            .map(|c| (f32::from(rgba8[i * 4 + c]) - dst[c].clamp(0.0, 1.0) * 255.0).abs())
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
