//! Measured error of a rendered scene against the CPU reference. The
//! reference draws the frame itself ([`texstage_reference::frame`]:
//! per-vertex texgen, rasteriser, per-pass framebuffer walk); its per-pixel
//! inputs come either from that CPU rasteriser (triangle-edge pixels
//! skipped, where coverage rules differ) or from the GPU's own captured
//! interpolants ([`crate::capture`]: every covered pixel, edges included).
//! This module only builds each pass's reference inputs from the prepared
//! scene and counts the differences.

use std::ops::Range;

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
    /// A whole-target comparison on captured interpolants was asked of a
    /// target over [`MAX_CAPTURED_PIXELS`].
    #[error(
        "a {width}x{height} target is too large to compare on the GPU's captured interpolants \
         (at most {MAX_CAPTURED_PIXELS} pixels, 2048x2048: every pixel's capture is held); \
         compare on the CPU rasteriser's interpolants, which go band by band"
    )]
    TooLargeToCapture {
        /// Target width.
        width: u32,
        /// Target height.
        height: u32,
    },
}

/// About how many pixels' interpolants the CPU side of a comparison holds
/// at once per pass: targets are walked in bands of rows of this many
/// pixels (a [`Sample`] is about 430 bytes, so ~28 MB per pass), whatever
/// the target's size.
const BAND_PIXELS: usize = 1 << 16;

/// The largest target (in pixels) compared whole on the GPU's captured
/// interpolants: the capture holds one [`Sample`] per pixel per pass
/// (~430 bytes: 1.8 GB per pass at 2048x2048). Tracing one pixel
/// ([`PassReference::captured_sample_at`]) has no such limit.
pub const MAX_CAPTURED_PIXELS: u64 = 2048 * 2048;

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

    /// The CPU rasteriser's interpolants at pixel (x, y) alone: one
    /// pixel's work whatever the target's size.
    pub fn cpu_sample_at(&self, scene: &Scene, x: u32, y: u32) -> Option<Sample> {
        self.draw.sample_at(scene.size, scene.api.pixel_centre(), x, y)
    }

    /// The CPU rasteriser's interpolants for the rows `rows` only.
    pub fn cpu_samples_rows(&self, scene: &Scene, rows: Range<u32>) -> Vec<Option<Sample>> {
        self.draw
            .rasterize_rows(scene.size, scene.api.pixel_centre(), rows)
    }

    /// The GPU's own interpolants for every pixel, drawn with the same
    /// vertices, primitive, pixel centres and shade mode. Refused above
    /// [`MAX_CAPTURED_PIXELS`].
    pub fn captured_samples(
        &self,
        renderer: &mut crate::Renderer,
        scene: &Scene,
    ) -> Result<Vec<Option<Sample>>, AccuracyError> {
        let [width, height] = scene.size;
        if u64::from(width) * u64::from(height) > MAX_CAPTURED_PIXELS {
            return Err(AccuracyError::TooLargeToCapture { width, height });
        }
        let draw = &self.draw;
        let flat = draw.setup.render.shade_mode.is_flat();
        let captured = renderer
            .capture_interpolants(
                &draw.vertices,
                scene.size,
                draw.sets_read(),
                self.draw_options(scene),
                flat,
            )
            .map_err(Box::new)?;
        Ok(captured.samples)
    }

    /// The GPU's own interpolants at pixel (x, y) alone
    /// ([`crate::Renderer::capture_interpolants_at`]): the capture draws
    /// are the target's size, but only that pixel is kept.
    pub fn captured_sample_at(
        &self,
        renderer: &mut crate::Renderer,
        scene: &Scene,
        x: u32,
        y: u32,
    ) -> Result<Option<Sample>, AccuracyError> {
        let draw = &self.draw;
        let flat = draw.setup.render.shade_mode.is_flat();
        Ok(renderer
            .capture_interpolants_at(
                &draw.vertices,
                scene.size,
                draw.sets_read(),
                self.draw_options(scene),
                flat,
                [x, y],
            )
            .map_err(Box::new)?)
    }

    fn draw_options(&self, scene: &Scene) -> crate::render::DrawOptions<'static> {
        crate::render::DrawOptions {
            primitive: self.draw.primitive,
            centre: scene.api.pixel_centre(),
            ..Default::default()
        }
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
    compare_passes_on(
        scene,
        &refs,
        |n, rows| refs[n].cpu_samples_rows(scene, rows),
        rgba8,
    )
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
    compare_passes_on(scene, &refs, |n, rows| band_of(&samples[n], scene, rows), rgba8)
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
    let width = scene.size[0] as usize;
    let mut d = ByteDifference::default();
    let band = |n: usize, rows| band_of(&samples[n], scene, rows);
    walk_bands(scene, &refs, band, |frame, i, at| {
        let value = frame.walk_samples(i, at)?.value;
        let reference = value.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
        let gpu: [u8; 4] = std::array::from_fn(|c| rgba8[i * 4 + c]);
        d.compared += 1;
        d.covered += usize::from(covered(at));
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
        Ok(())
    })?;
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

/// Rows `rows` of a whole-target sample list.
fn band_of(samples: &[Option<Sample>], scene: &Scene, rows: Range<u32>) -> Vec<Option<Sample>> {
    let w = scene.size[0] as usize;
    let (a, b) = (rows.start as usize * w, rows.end as usize * w);
    samples.get(a..b).map(<[_]>::to_vec).unwrap_or_default()
}

/// True when some pass's sample is present.
pub(crate) fn covered(at: &[Option<Sample>]) -> bool {
    at.iter().any(Option::is_some)
}

/// True when some pass samples within a pixel of a triangle edge.
pub(crate) fn near_edge(at: &[Option<Sample>]) -> bool {
    at.iter().any(|s| s.is_some_and(|s| s.is_near_edge()))
}

/// Walks every pixel of `scene`'s target (row-major) through the passes
/// `refs`, in bands of about [`BAND_PIXELS`] pixels: `band(n, rows)`
/// gives pass n's interpolants for those rows, and `visit(frame, pixel,
/// at)` sees each pixel with each pass's sample there (`at[n]`), for
/// [`Frame::walk_samples`]. No more than a band of samples per pass is
/// held at once.
pub(crate) fn walk_bands(
    scene: &Scene,
    refs: &[PassReference<'_>],
    mut band: impl FnMut(usize, Range<u32>) -> Vec<Option<Sample>>,
    mut visit: impl FnMut(&Frame<'_>, usize, &[Option<Sample>]) -> Result<(), AccuracyError>,
) -> Result<(), AccuracyError> {
    let inputs: Vec<PassInput<'_>> = refs.iter().map(|r| r.input(&[])).collect();
    let frame = Frame::new(&inputs, scene.clear.to_unit(), scene.format)
        .with_dither(refs.first().and_then(|r| r.dither()), scene.size[0]);
    let [w, h] = scene.size;
    let width = w as usize;
    let rows_per_band = (BAND_PIXELS / width.max(1)).max(1) as u32;
    let mut at = vec![None; refs.len()];
    let mut y0 = 0;
    while y0 < h {
        let rows = y0..y0.saturating_add(rows_per_band).min(h);
        let bands: Vec<Vec<Option<Sample>>> = (0..refs.len()).map(|n| band(n, rows.clone())).collect();
        for local in 0..rows.len() * width {
            for (slot, b) in at.iter_mut().zip(&bands) {
                *slot = b.get(local).copied().flatten();
            }
            visit(&frame, y0 as usize * width + local, &at)?;
        }
        y0 = rows.end;
    }
    Ok(())
}

/// The comparison itself: the reference's frame walk at every pixel some
/// pass covers and none samples near a triangle edge, band by band.
fn compare_passes_on(
    scene: &Scene,
    refs: &[PassReference<'_>],
    band: impl FnMut(usize, Range<u32>) -> Vec<Option<Sample>>,
    rgba8: &[u8],
) -> Result<ErrorStats, AccuracyError> {
    let mut e = ErrorStats::default();
    let mut sum = 0.0f64;
    let w = scene.size[0] as usize;
    walk_bands(scene, refs, band, |frame, i, at| {
        if !covered(at) || near_edge(at) {
            return Ok(());
        }
        let dst = frame.walk_samples(i, at)?.value;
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
            e.worst = ((i % w) as u32, (i / w) as u32);
        }
        Ok(())
    })?;
    e.mean = sum / e.compared.max(1) as f64;
    Ok(e)
}
