//! Measured error of a rendered scene against the CPU reference. The
//! reference draws the frame itself ([`texstage_reference::frame`]:
//! per-vertex texgen, rasteriser, per-pass framebuffer walk); its per-pixel
//! inputs come either from that CPU rasteriser (triangle-edge pixels
//! skipped, where coverage rules differ) or from the GPU's own captured
//! interpolants ([`crate::capture`]: every covered pixel, edges included).
//! This module only builds each pass's reference inputs from the prepared
//! scene and counts the differences.

use texstage_model::scene::{Geometry, Scene};
use texstage_reference::frame::{Frame, PassInput, ReferenceDraw, Sample};
use texstage_reference::ReferenceError;

use crate::render::PreparedSetup;
use crate::vertices::FormatMismatch;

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

/// One pass of a prepared scene as the reference draws it: the drawn
/// vertices with texgen done on the CPU, and the pass's stage bindings
/// (built once by `prepare`, the same the GPU draw uploads).
#[derive(Debug, Clone)]
pub struct PassReference<'p> {
    prepared: &'p PreparedSetup,
    /// The vertices and setup the reference evaluates.
    pub draw: ReferenceDraw,
}

impl<'p> PassReference<'p> {
    /// The reference's view of `prepared` drawn over `geometry` (the
    /// pass's own or the scene's: [`texstage_model::scene::PassSpec::geometry`])
    /// in `scene`.
    pub fn new(
        scene: &Scene,
        geometry: &Geometry,
        prepared: &'p PreparedSetup,
    ) -> Result<Self, FormatMismatch> {
        let geometry = crate::vertices::build_for(scene, geometry, prepared.setup.vertex_format.as_ref())?;
        Ok(Self {
            prepared,
            draw: ReferenceDraw::new(&prepared.setup, &geometry.data, geometry.primitive),
        })
    }

    /// The CPU rasteriser's interpolants for every pixel (primitive,
    /// pixel centres and shade mode as the scene draws).
    pub fn cpu_samples(&self, scene: &Scene) -> Vec<Option<Sample>> {
        self.draw.rasterize(scene.size, scene.api.pixel_centre())
    }

    /// The GPU's own interpolants for every pixel, drawn with the same
    /// vertices, primitive, pixel centres and shade mode.
    pub fn captured_samples(
        &self,
        renderer: &mut crate::Renderer,
        scene: &Scene,
    ) -> Result<Vec<Option<Sample>>, AccuracyError> {
        let draw = &self.draw;
        let options = crate::render::DrawOptions {
            primitive: draw.primitive,
            centre: scene.api.pixel_centre(),
            ..Default::default()
        };
        let flat = draw.setup.render.shade_mode.is_flat();
        let captured = renderer
            .capture_interpolants(&draw.vertices, scene.size, draw.sets_read(), options, flat)
            .map_err(Box::new)?;
        Ok(captured.samples)
    }

    /// The card's dither pattern this pass draws with, if any.
    pub fn dither(&self) -> Option<&'p texstage_model::profile::DitherPattern> {
        self.prepared.dither.as_ref()
    }

    /// The reference's input for this pass with the interpolants `samples`.
    pub fn input<'a>(&'a self, samples: &'a [Option<Sample>]) -> PassInput<'a> {
        PassInput {
            setup: &self.draw.setup,
            bindings: &self.prepared.bindings,
            samples,
            tier: self.prepared.reference_tier(),
        }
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

/// [`compare_with_reference`] for every pass of a scene
/// ([`crate::render::prepare_passes`]), the reference drawing the passes as
/// the GPU does ([`texstage_reference::frame::walk`]). Pixels on a
/// CPU-rasterised triangle edge in any pass are skipped.
pub fn compare_passes_with_reference(
    scene: &Scene,
    passes: &[PreparedSetup],
    rgba8: &[u8],
) -> Result<ErrorStats, AccuracyError> {
    let refs = pass_references(scene, passes)?;
    let samples: Vec<_> = refs.iter().map(|r| r.cpu_samples(scene)).collect();
    compare_passes_on(scene, &refs, &samples, rgba8)
}

/// [`compare_passes_with_reference`] on the GPU's captured interpolants:
/// every pixel the GPU covered in every pass, triangle edges included.
pub fn compare_passes_with_reference_captured(
    renderer: &mut crate::Renderer,
    scene: &Scene,
    passes: &[PreparedSetup],
    rgba8: &[u8],
) -> Result<ErrorStats, AccuracyError> {
    let refs = pass_references(scene, passes)?;
    let samples = refs
        .iter()
        .map(|r| r.captured_samples(renderer, scene))
        .collect::<Result<Vec<_>, _>>()?;
    compare_passes_on(scene, &refs, &samples, rgba8)
}

/// One pixel where the GPU's bytes and the reference's differ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PixelDifference {
    /// The pixel.
    pub at: (u32, u32),
    /// The GPU's RGBA8 bytes.
    pub gpu: [u8; 4],
    /// The reference's.
    pub reference: [u8; 4],
}

/// A byte-for-byte comparison of a GPU image with the reference: the
/// exact tier's (docs/tiers.md, "exact"), which must agree on every byte.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ByteDifference {
    /// Pixels compared (every pixel of the target).
    pub compared: usize,
    /// Pixels some pass covers.
    pub covered: usize,
    /// Bytes that differ.
    pub differing_bytes: usize,
    /// Pixels with a differing byte.
    pub differing_pixels: usize,
    /// The first few differing pixels, in row order.
    pub first: Vec<PixelDifference>,
}

/// How many differing pixels [`ByteDifference::first`] keeps.
const FIRST_DIFFERENCES: usize = 8;

/// `rgba8` (the GPU's image of `scene` drawn as `passes`) against the
/// reference's frame walk on the GPU's captured interpolants, byte for
/// byte at every pixel (covered or not: an uncovered pixel holds the clear
/// colour as the target stores it). The reference's value is rounded to
/// bytes as an RGBA8 readback is; an exact frame's value is e(L)/255, so
/// that rounding recovers e(L).
pub fn compare_bytes_with_reference_captured(
    renderer: &mut crate::Renderer,
    scene: &Scene,
    passes: &[PreparedSetup],
    rgba8: &[u8],
) -> Result<ByteDifference, AccuracyError> {
    let refs = pass_references(scene, passes)?;
    let samples = refs
        .iter()
        .map(|r| r.captured_samples(renderer, scene))
        .collect::<Result<Vec<_>, _>>()?;
    let inputs: Vec<PassInput<'_>> = refs.iter().zip(&samples).map(|(r, s)| r.input(s)).collect();
    let frame = Frame::new(&inputs, scene.clear.to_unit(), scene.format)
        .with_dither(refs.first().and_then(|r| r.dither()), scene.size[0]);
    let width = scene.size[0] as usize;
    let pixels = width * scene.size[1] as usize;
    let mut d = ByteDifference::default();
    for i in 0..pixels {
        let value = frame.walk_pixel(i)?.value;
        let reference = value.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
        let gpu: [u8; 4] = std::array::from_fn(|c| rgba8[i * 4 + c]);
        d.compared += 1;
        d.covered += usize::from(frame.covered(i));
        let bytes = (0..4).filter(|&c| gpu[c] != reference[c]).count();
        if bytes > 0 {
            d.differing_bytes += bytes;
            d.differing_pixels += 1;
            if d.first.len() < FIRST_DIFFERENCES {
                d.first.push(PixelDifference {
                    at: ((i % width) as u32, (i / width) as u32),
                    gpu,
                    reference,
                });
            }
        }
    }
    Ok(d)
}

/// Each pass's reference view.
pub fn pass_references<'p>(
    scene: &Scene,
    passes: &'p [PreparedSetup],
) -> Result<Vec<PassReference<'p>>, FormatMismatch> {
    // Each pass draws its own geometry (or the scene's), as on the GPU
    // (`Renderer::render_passes`).
    // A pass split on a card draws the geometry of the pass it came from.
    passes
        .iter()
        .map(|p| PassReference::new(scene, scene.pass_geometry(p.pass), p))
        .collect()
}

/// The comparison itself: the reference's frame walk at every pixel some
/// pass covers and none samples near a triangle edge.
fn compare_passes_on(
    scene: &Scene,
    refs: &[PassReference<'_>],
    samples: &[Vec<Option<Sample>>],
    rgba8: &[u8],
) -> Result<ErrorStats, AccuracyError> {
    let inputs: Vec<PassInput<'_>> = refs.iter().zip(samples).map(|(r, s)| r.input(s)).collect();
    let frame = Frame::new(&inputs, scene.clear.to_unit(), scene.format)
        .with_dither(refs.first().and_then(|r| r.dither()), scene.size[0]);
    let mut e = ErrorStats::default();
    let mut sum = 0.0f64;
    let pixels = scene.size[0] as usize * scene.size[1] as usize;
    for i in 0..pixels {
        if !frame.covered(i) || frame.near_edge(i) {
            continue;
        }
        let dst = frame.walk_pixel(i)?.value;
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
