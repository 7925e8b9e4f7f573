//! The per-pass framebuffer walk: one pixel through every pass of a frame
//! as the GPU draws it. The target starts as the clear colour as its
//! format stores it; each pass that covers the pixel evaluates the cascade
//! on its [`Sample`], goes through the alpha test, blend and write mask
//! ([`crate::framebuffer`]) against the value the earlier passes left,
//! and is stored in the target's bits for the next pass ([`stored`]: an
//! 8-bit target rounds to nearest; a channel of fewer bits keeps the high
//! bits of the value rounded to 8 bits, docs/extremes.md "16-bit
//! framebuffers"). A target without alpha drops alpha writes
//! and reads destination alpha 1
//! ([`texstage_model::render_target::target_render_state`]).
//!
//! With a card's dither pattern ([`Frame::with_dither`]), a pass whose
//! setup enables `D3DRS_DITHERENABLE` over a target of fewer than 8 bits
//! per colour channel has its colour dithered to the target's levels
//! ([`crate::dither`]) *before* the blend, as the GPU's shader does ahead
//! of Vulkan's fixed-function blend (docs/render-state.md, "Dither"); the
//! blend result is then stored as [`stored`] says. Without blending that
//! is exactly the card's dither of the written value.
//!
//! A frame with a pass at the exact tier ([`ArithTier::Exact`]) holds the
//! target as integer levels instead and blends in integers
//! ([`crate::exact::framebuffer`], docs/tiers.md "The framebuffer"): the
//! clear colour's levels first, each pass's pixel (0..255) blended over
//! e(L), COLORWRITEENABLE and discards keeping levels, and the dither
//! applied to the blended value as it is stored.

use texstage_model::profile::DitherPattern;
use texstage_model::render_target::{target_clear, target_render_state};
use texstage_model::scene::TargetFormat;
use texstage_model::{Bindings, RenderState, StageSetup};

use super::raster::Sample;
use crate::dither::Threshold;
use crate::exact::framebuffer;
use crate::{ArithTier, PixelResult, ReferenceError};

/// What the reference needs to draw one pass.
#[derive(Debug, Clone, Copy)]
pub struct PassInput<'a> {
    /// The setup the reference evaluates ([`super::ReferenceDraw::setup`]).
    pub setup: &'a StageSetup,
    /// What each stage samples (kind, levels, sampler state): the pass's
    /// bindings as prepared once, the same the GPU draw uploads.
    pub bindings: &'a Bindings,
    /// The pass's interpolants at every pixel (row-major; `None` where it
    /// covers nothing).
    pub samples: &'a [Option<Sample>],
    /// The arithmetic the pass is evaluated with (the tier it is drawn at).
    pub tier: ArithTier,
}

impl PassInput<'_> {
    /// The cascade and post-cascade of this pass at `sample`.
    pub fn evaluate(&self, sample: &Sample) -> Result<PixelResult, ReferenceError> {
        self.tier.evaluate_pixel(
            self.setup,
            self.bindings,
            &sample.inputs,
            Some(&sample.texcoord_derivatives),
        )
    }
}

/// One pass at one pixel it covers.
#[derive(Debug, Clone, PartialEq)]
pub struct PassStep {
    /// The interpolants the pass was evaluated at.
    pub sample: Sample,
    /// What the cascade made of them (with its trace).
    pub result: PixelResult,
    /// The colour after the dither, what the blend received, when the
    /// pass dithers ([`Frame::with_dither`]). In an exact frame, which
    /// dithers after the blend: what the target reads after the pass's
    /// dithered store, e(L)/255 per channel.
    pub dithered: Option<[f32; 4]>,
}

/// One pixel after every pass.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelWalk {
    /// What the target holds after the last pass. Stored in the format's
    /// bits after every pass but the last one of an 8-bit target, which is
    /// left unrounded (the comparison with an RGBA8 readback rounds it).
    /// In an exact frame e(L)/255 per channel (1.0 where the format lacks
    /// the channel), so `(value·255).round()` are the image's bytes.
    pub value: [f32; 4],
    /// Each pass's step, `None` where the pass does not cover the pixel.
    pub steps: Vec<Option<PassStep>>,
}

/// The passes of one frame over a target of one format.
#[derive(Debug, Clone)]
pub struct Frame<'a> {
    passes: &'a [PassInput<'a>],
    format: TargetFormat,
    cleared: [f32; 4],
    /// Each pass's render state as the target format applies it: the same
    /// for every pixel, so computed once.
    renders: Vec<RenderState>,
    /// The card's dither pattern and the target's width (to find a
    /// pixel's (x, y)), when one is given.
    dither: Option<(&'a DitherPattern, u32)>,
    /// Some pass is at the exact tier: the target is held as levels.
    integer: bool,
}

impl<'a> Frame<'a> {
    /// `passes` drawn in order into a target of `format` cleared to `clear`
    /// (unit RGBA).
    pub fn new(passes: &'a [PassInput<'a>], clear: [f32; 4], format: TargetFormat) -> Self {
        Self {
            passes,
            format,
            cleared: format.store(target_clear(clear, format)),
            renders: passes
                .iter()
                .map(|p| target_render_state(&p.setup.render, format))
                .collect(),
            dither: None,
            integer: passes.iter().any(|p| p.tier.is_exact()),
        }
    }

    /// The same frame drawn by a card with the ordered-dither `pattern`
    /// (`None`: no dither, as [`Frame::new`]) on a target `width` pixels
    /// wide. Passes whose setup leaves `D3DRS_DITHERENABLE` FALSE, and
    /// every pass into an 8-bit target, are unchanged
    /// ([`crate::dither::dither_applies`]).
    pub fn with_dither(mut self, pattern: Option<&'a DitherPattern>, width: u32) -> Self {
        self.dither = pattern.map(|p| (p, width));
        self
    }

    /// The colour pass `n` hands the blend at `pixel`: `color` dithered
    /// when the pass dithers, else `None`.
    fn dithered(&self, n: usize, pixel: usize, color: [f32; 4]) -> Option<[f32; 4]> {
        let (pattern, width) = self.dither?;
        if !crate::dither::dither_applies(
            self.passes[n].setup.render.dither_enable,
            Some(pattern),
            self.format,
        ) {
            return None;
        }
        let (x, y) = (pixel as u32 % width, pixel as u32 / width);
        Some(crate::dither::dither_color(color, self.format, pattern, x, y))
    }

    /// The card's dither threshold at `pixel` when pass `n` dithers its
    /// writes ([`crate::dither::dither_applies`]).
    fn threshold(&self, n: usize, pixel: usize) -> Option<Threshold> {
        let (pattern, width) = self.dither?;
        let applies = crate::dither::dither_applies(
            self.passes[n].setup.render.dither_enable,
            Some(pattern),
            self.format,
        );
        let (x, y) = (pixel as u32 % width.max(1), pixel as u32 / width.max(1));
        applies.then(|| Threshold::at(pattern, x, y))
    }

    /// True when the frame holds the target as integer levels (some pass
    /// is at the exact tier).
    pub fn is_integer(&self) -> bool {
        self.integer
    }

    /// What the target holds before the first pass.
    pub fn cleared(&self) -> [f32; 4] {
        self.cleared
    }

    /// True when some pass covers `pixel` (row-major index).
    pub fn covered(&self, pixel: usize) -> bool {
        self.passes.iter().any(|p| p.samples[pixel].is_some())
    }

    /// True when some pass samples `pixel` within a pixel of a triangle
    /// edge ([`Sample::is_near_edge`]), where coverage rules may differ.
    pub fn near_edge(&self, pixel: usize) -> bool {
        self.passes
            .iter()
            .any(|p| p.samples[pixel].is_some_and(|s| s.is_near_edge()))
    }

    /// `pixel` (row-major index) through every pass.
    pub fn walk_pixel(&self, pixel: usize) -> Result<PixelWalk, ReferenceError> {
        let samples: Vec<Option<Sample>> = self.passes.iter().map(|p| p.samples[pixel]).collect();
        self.walk_samples(pixel, &samples)
    }

    /// `pixel` (row-major index, for the dither's position) through every
    /// pass, pass `n` at `samples[n]` instead of its
    /// [`PassInput::samples`]: how one pixel, or one band of rows, is
    /// walked without holding every pixel's interpolants (the passes'
    /// `samples` may then be empty). A pass without an entry covers nothing.
    pub fn walk_samples(
        &self,
        pixel: usize,
        samples: &[Option<Sample>],
    ) -> Result<PixelWalk, ReferenceError> {
        let sample_of = |n: usize| samples.get(n).copied().flatten();
        if self.integer {
            return self.walk_pixel_levels(pixel, sample_of);
        }
        let mut dst = self.cleared;
        let eight_bit = self.format.bits()[0] == 8;
        let mut steps = Vec::with_capacity(self.passes.len());
        for (n, pass) in self.passes.iter().enumerate() {
            let Some(sample) = sample_of(n) else {
                steps.push(None);
                continue;
            };
            let mut result = pass.evaluate(&sample)?;
            let dithered = if result.discarded {
                None
            } else {
                self.dithered(n, pixel, result.color)
            };
            // The blend sees the dithered colour; the step keeps the cascade's.
            let shaded = result.color;
            result.color = dithered.unwrap_or(shaded);
            let out = crate::framebuffer(&result, dst, &self.renders[n]);
            result.color = shaded;
            dst = if n + 1 == self.passes.len() && eight_bit {
                out
            } else {
                stored(self.format, out)
            };
            steps.push(Some(PassStep {
                sample,
                result,
                dithered,
            }));
        }
        Ok(PixelWalk { value: dst, steps })
    }

    /// [`Frame::walk_pixel`] of an exact frame: the target's levels in
    /// integers (docs/tiers.md, "The framebuffer"). The first pass's
    /// destination is the clear colour's levels. A pass's pixel is its
    /// colour as bytes: an exact pass's colour is k/255, which this
    /// recovers exactly; a float-tier pass in the same frame (no drawing
    /// mixes tiers) is saturated and rounded to nearest.
    fn walk_pixel_levels(
        &self,
        pixel: usize,
        sample_of: impl Fn(usize) -> Option<Sample>,
    ) -> Result<PixelWalk, ReferenceError> {
        let byte = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as i32;
        let mut levels = framebuffer::clear_levels(self.cleared, self.format);
        let mut steps = Vec::with_capacity(self.passes.len());
        for (n, pass) in self.passes.iter().enumerate() {
            let Some(sample) = sample_of(n) else {
                steps.push(None);
                continue;
            };
            let result = pass.evaluate(&sample)?;
            let shaded = (!result.discarded).then(|| result.color.map(byte));
            let threshold = shaded.and(self.threshold(n, pixel));
            levels = framebuffer::write(levels, shaded, &self.renders[n], self.format, threshold);
            let dithered = threshold.map(|_| self.levels_value(levels));
            steps.push(Some(PassStep {
                sample,
                result,
                dithered,
            }));
        }
        Ok(PixelWalk {
            value: self.levels_value(levels),
            steps,
        })
    }

    /// The target's `levels` as unit floats: e(L)/255 per channel.
    fn levels_value(&self, levels: [i32; 4]) -> [f32; 4] {
        framebuffer::read(levels, self.format).map(|v| v as f32 / 255.0)
    }
}

/// A float-tier pass's colour as a target of `format` stores it for the
/// next pass (docs/extremes.md, "16-bit framebuffers over several
/// passes"): each channel is rounded to 8 bits, and a channel of b < 8
/// bits keeps the high b of them, `byte >> (8 − b)`, read back as that
/// level over 2^b − 1. Vulkan's conversion to a normalized fixed-point
/// format lets an implementation return either of the two nearest levels
/// (Vulkan specification, "Conversion from Floating-Point to Normalized
/// Fixed-Point": "should round to nearest"); this is the truncating
/// choice, the one Mesa's lavapipe makes (measured: 7/255 stores as red
/// level 0, 8/255 as 1) and the one a period card made without dither:
/// MAME's Voodoo renderer writes the 8-bit colour's high bits when
/// dithering is off (its `APPLY_DITHER` macro: `r >>= 3; g >>= 2;
/// b >>= 3`, kept in 86Box's vid_voodoo_render.h). A channel the format lacks reads 1.
pub fn stored(format: TargetFormat, c: [f32; 4]) -> [f32; 4] {
    let bits = format.bits();
    std::array::from_fn(|i| {
        let b = bits[i];
        if b == 0 {
            return 1.0;
        }
        let byte = (c[i].clamp(0.0, 1.0) * 255.0).round() as u32;
        if b >= 8 {
            return byte as f32 / 255.0;
        }
        let level = byte >> (8 - b);
        level as f32 / ((1u32 << b) - 1) as f32
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Derivatives, PixelInputs};
    use texstage_model::post_cascade::Blend;
    use texstage_model::stage::{Arg, ArgSource, TextureOp};
    use texstage_model::MAX_STAGES;

    /// Colour and alpha SELECTARG1(DIFFUSE) under `render`.
    fn diffuse_setup(render: RenderState) -> StageSetup {
        let mut s = StageSetup {
            render,
            ..StageSetup::default()
        };
        s.stages[0].color.op = TextureOp::SelectArg1;
        s.stages[0].color.args[1] = Arg::plain(ArgSource::Diffuse);
        s.stages[0].alpha = s.stages[0].color;
        s
    }

    fn sample(diffuse: [f32; 4], edge_distance: f32) -> Option<Sample> {
        Some(Sample {
            inputs: PixelInputs {
                diffuse,
                specular: [0.0; 4],
                texcoords: [[0.0; 4]; MAX_STAGES],
                depth: 0.5,
            },
            edge_distance,
            texcoord_derivatives: [Derivatives::default(); MAX_STAGES],
        })
    }

    fn input<'a>(setup: &'a StageSetup, samples: &'a [Option<Sample>]) -> PassInput<'a> {
        const UNBOUND: &Bindings = &Bindings([const { None }; MAX_STAGES]);
        PassInput {
            setup,
            bindings: UNBOUND,
            samples,
            tier: ArithTier::Float,
        }
    }

    #[test]
    fn later_passes_blend_into_what_earlier_ones_stored() {
        let opaque = diffuse_setup(RenderState::default());
        let blended = diffuse_setup(RenderState {
            alpha_blend_enable: true,
            src_blend: Blend::SrcAlpha,
            dest_blend: Blend::InvSrcAlpha,
            ..RenderState::default()
        });
        // Pixel 0: both passes; pixel 1: the first only, near an edge; pixel 2: neither.
        let first = [
            sample([0.2, 0.4, 0.6, 0.25], 4.0),
            sample([0.2, 0.4, 0.6, 0.25], 0.5),
            None,
        ];
        let second = [sample([1.0, 0.0, 0.5, 0.5], 4.0), None, None];
        let passes = [input(&opaque, &first), input(&blended, &second)];
        // X8R8G8B8: alpha writes dropped, destination alpha reads 1.
        let frame = Frame::new(&passes, [0.0, 1.0, 0.0, 0.0], TargetFormat::X8R8G8B8);
        assert_eq!(frame.cleared(), [0.0, 1.0, 0.0, 1.0]);
        let close = |a: [f32; 4], b: [f32; 4]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6);
        // 0.5 · (1, 0, 0.5) + 0.5 · (0.2, 0.4, 0.6) over the stored first pass.
        let both = frame.walk_pixel(0).unwrap();
        assert!(close(both.value, [0.6, 0.2, 0.55, 1.0]), "{:?}", both.value);
        assert!(both.steps.iter().all(Option::is_some));
        assert!(!frame.near_edge(0) && frame.covered(0));
        // The first pass alone is stored in 8 bits (it is not the last pass).
        let one = frame.walk_pixel(1).unwrap();
        assert!(
            close(one.value, [51.0 / 255.0, 102.0 / 255.0, 153.0 / 255.0, 1.0]),
            "{:?}",
            one.value
        );
        assert!(one.steps[1].is_none() && frame.near_edge(1));
        assert!(!frame.covered(2));
        assert_eq!(frame.walk_pixel(2).unwrap().value, frame.cleared());
    }

    /// MAME's Voodoo matrix (voodoo_render.cpp, dither_helper::s_dither_matrix_4x4).
    fn bayer4() -> DitherPattern {
        DitherPattern {
            side: 4,
            matrix: vec![0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5],
        }
    }

    #[test]
    fn dithered_passes_store_the_threshold_level_at_their_pixel() {
        let dithering = diffuse_setup(RenderState {
            dither_enable: true,
            ..RenderState::default()
        });
        // A 4x4 target, every pixel grey 0.5: c·31 = 15.5, c·63 = 31.5.
        let grey = vec![sample([0.5, 0.5, 0.5, 1.0], 4.0); 16];
        let passes = [input(&dithering, &grey)];
        let p = bayer4();
        let frame = Frame::new(&passes, [0.0; 4], TargetFormat::R5G6B5).with_dither(Some(&p), 4);
        let red: Vec<f32> = (0..16)
            .map(|i| frame.walk_pixel(i).unwrap().value[0] * 31.0)
            .collect();
        // Level 16 where m >= 8 (m + 1/2 >= 8), else 15.
        let want: Vec<f32> = p
            .matrix
            .iter()
            .map(|&m| if m >= 8 { 16.0 } else { 15.0 })
            .collect();
        assert!(
            red.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-4),
            "{red:?}"
        );
        let walk = frame.walk_pixel(1).unwrap();
        let step = walk.steps[0].as_ref().unwrap();
        assert_eq!(
            step.result.color,
            [0.5, 0.5, 0.5, 1.0],
            "the step keeps the shaded colour"
        );
        assert_eq!(step.dithered, Some([16.0 / 31.0, 32.0 / 63.0, 16.0 / 31.0, 1.0]));
        // Without the pattern, without DITHERENABLE, or on 8 bits: round to nearest.
        let plain = Frame::new(&passes, [0.0; 4], TargetFormat::R5G6B5);
        assert!((0..16).all(|i| (plain.walk_pixel(i).unwrap().value[0] * 31.0 - 16.0).abs() < 1e-4));
        let off = diffuse_setup(RenderState::default());
        let off_passes = [input(&off, &grey)];
        let off_frame = Frame::new(&off_passes, [0.0; 4], TargetFormat::R5G6B5).with_dither(Some(&p), 4);
        assert_eq!(
            off_frame.walk_pixel(0).unwrap().steps[0]
                .as_ref()
                .unwrap()
                .dithered,
            None
        );
        let wide = Frame::new(&passes, [0.0; 4], TargetFormat::A8R8G8B8).with_dither(Some(&p), 4);
        assert_eq!(wide.walk_pixel(0).unwrap().value, [0.5, 0.5, 0.5, 1.0]);
    }

    #[test]
    fn a_blended_pass_dithers_its_colour_before_the_blend() {
        // SRCALPHA/INVSRCALPHA at alpha 0.75 over black: 0.75 · dithered, rounded.
        let blended = diffuse_setup(RenderState {
            dither_enable: true,
            alpha_blend_enable: true,
            src_blend: Blend::SrcAlpha,
            dest_blend: Blend::InvSrcAlpha,
            ..RenderState::default()
        });
        let px = vec![sample([0.5, 0.5, 0.5, 0.75], 4.0); 2];
        let passes = [input(&blended, &px)];
        let p = bayer4();
        let frame = Frame::new(&passes, [0.0; 4], TargetFormat::X1R5G5B5).with_dither(Some(&p), 2);
        // Pixel 0 (m = 0): 15/31 · 0.75 = 11.25/31, stored 11; pixel 1
        // (m = 8): 16/31 · 0.75 = 12/31. Undithered both would store
        // round(0.375 · 31) = round(11.625) = 12.
        for (i, level) in [(0, 11.0), (1, 12.0)] {
            let v = frame.walk_pixel(i).unwrap().value[0] * 31.0;
            assert!((v - level).abs() < 1e-4, "pixel {i}: {v}");
        }
    }
}
