//! The error columns of `texstage bench`: a GPU image against a reference
//! image per pixel, as max and mean absolute error in 8-bit steps, PSNR,
//! the share of pixels whose bytes differ from the reference's rounding,
//! and a heat map of it ([`crate::sheet::Difference`]).
//!
//! The reference image is the CPU reference's frame walk
//! ([`texstage_reference::frame`]) over the pixels
//! [`crate::accuracy::compare_passes_with_reference`] compares (covered by
//! some pass, no pass sampling near a triangle edge), so `max` and `mean`
//! here are that comparison's numbers; PSNR and the differing share are
//! what it does not give.

use texstage_model::scene::Scene;

use crate::accuracy::{covered, near_edge, pass_references, walk_bands, AccuracyError};
use crate::render::PreparedSetup;
use crate::sheet::Difference;

/// The CPU reference's value of each pixel of a frame, unrounded (unit
/// floats, clamped to [0, 1]); `None` where it is not compared.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major, top row first.
    pub values: Vec<Option<[f32; 4]>>,
}

impl ReferenceImage {
    /// The float reference (`texstage_reference::FloatArith`) of `passes`
    /// drawn over `scene`, with the CPU rasteriser's interpolants and the
    /// passes' dither, as [`crate::accuracy::compare_passes_with_reference`]
    /// draws it.
    pub fn float_reference(scene: &Scene, passes: &[PreparedSetup]) -> Result<Self, AccuracyError> {
        let refs = pass_references(scene, passes)?;
        let pixels = scene.size[0] as usize * scene.size[1] as usize;
        let mut values = Vec::with_capacity(pixels);
        let band = |n: usize, rows| refs[n].cpu_samples_rows(scene, rows);
        walk_bands(scene, &refs, band, |frame, i, at| {
            if !covered(at) || near_edge(at) {
                values.push(None);
            } else {
                let v = frame.walk_samples(i, at)?.value;
                values.push(Some(v.map(|c| c.clamp(0.0, 1.0))));
            }
            Ok(())
        })?;
        Ok(Self {
            width: scene.size[0],
            height: scene.size[1],
            values,
        })
    }
}

/// How far an RGBA8 image is from a [`ReferenceImage`], per channel
/// |byte − 255·reference| over the compared pixels, all four channels
/// (as [`crate::accuracy::ErrorStats`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ImageError {
    /// Pixels compared.
    pub compared: usize,
    /// Largest channel error, in 8-bit steps.
    pub max: f64,
    /// Mean of each pixel's largest channel error, in 8-bit steps.
    pub mean: f64,
    /// Mean of the squared channel errors (all four channels), in steps².
    pub mse: f64,
    /// Pixels with some channel byte unlike the reference rounded to 8 bits.
    pub differing: usize,
    /// Pixels whose largest channel error exceeds one step.
    pub over_one: usize,
    /// Each pixel's largest channel error, in steps (0 where not compared).
    pub per_pixel: Vec<f32>,
    /// Width of the image.
    pub width: u32,
    /// Height of the image.
    pub height: u32,
}

impl ImageError {
    /// Measures `rgba8` (`reference.width × height × 4` bytes) against `reference`.
    pub fn of(reference: &ReferenceImage, rgba8: &[u8]) -> Self {
        let mut e = Self {
            compared: 0,
            max: 0.0,
            mean: 0.0,
            mse: 0.0,
            differing: 0,
            over_one: 0,
            per_pixel: vec![0.0; reference.values.len()],
            width: reference.width,
            height: reference.height,
        };
        let (mut sum, mut sum_sq) = (0.0f64, 0.0f64);
        for (i, value) in reference.values.iter().enumerate() {
            let (Some(v), Some(px)) = (value, rgba8.get(i * 4..i * 4 + 4)) else {
                continue;
            };
            let mut worst = 0.0f32;
            let mut differs = false;
            for c in 0..4 {
                let want = v[c] * 255.0;
                let err = (f32::from(px[c]) - want).abs();
                worst = worst.max(err);
                sum_sq += f64::from(err) * f64::from(err);
                differs |= want.round() != f32::from(px[c]);
            }
            e.compared += 1;
            e.per_pixel[i] = worst;
            sum += f64::from(worst);
            e.max = e.max.max(f64::from(worst));
            e.differing += usize::from(differs);
            e.over_one += usize::from(worst > 1.0);
        }
        let n = e.compared.max(1) as f64;
        e.mean = sum / n;
        e.mse = sum_sq / (4.0 * n);
        e
    }

    /// Peak signal-to-noise ratio in dB, 10·log10(255² / MSE); infinite
    /// when the image equals the reference exactly.
    pub fn psnr_db(&self) -> f64 {
        if self.mse == 0.0 {
            f64::INFINITY
        } else {
            10.0 * (255.0 * 255.0 / self.mse).log10()
        }
    }

    /// The share of compared pixels that differ ([`ImageError::differing`]).
    pub fn differing_share(&self) -> f64 {
        self.differing as f64 / self.compared.max(1) as f64
    }

    /// The share of compared pixels more than one step off.
    pub fn over_one_share(&self) -> f64 {
        self.over_one as f64 / self.compared.max(1) as f64
    }

    /// The error as a sheet [`Difference`] (each pixel's error rounded to
    /// whole steps, so the 8-bit store's own rounding, under half a step,
    /// is black), for its heat map: white is this image's own maximum.
    pub fn difference(&self) -> Difference {
        let per_pixel: Vec<u8> = self
            .per_pixel
            .iter()
            .map(|&e| e.round().clamp(0.0, 255.0) as u8)
            .collect();
        Difference {
            width: self.width,
            height: self.height,
            max: per_pixel.iter().copied().max().unwrap_or(0),
            differing_pixels: self.differing,
            mean: self.mean,
            per_pixel,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(values: Vec<Option<[f32; 4]>>) -> ReferenceImage {
        ReferenceImage {
            width: values.len() as u32,
            height: 1,
            values,
        }
    }

    #[test]
    fn an_exact_image_has_no_error_and_infinite_psnr() {
        let r = image(vec![Some([0.0, 1.0, 0.2, 1.0]), None]);
        let e = ImageError::of(&r, &[0, 255, 51, 255, 9, 9, 9, 9]);
        assert_eq!((e.compared, e.max, e.mean, e.differing), (1, 0.0, 0.0, 0));
        assert_eq!(e.psnr_db(), f64::INFINITY);
        assert_eq!(e.difference().max, 0);
    }

    #[test]
    fn one_channel_off_by_two_steps() {
        // Pixel 0 exact; pixel 1 green 2 steps high: per pixel max 2,
        // mean 1 over two pixels, MSE 4 / 8 channels = 0.5.
        let r = image(vec![Some([0.0; 4]), Some([0.0; 4])]);
        let e = ImageError::of(&r, &[0, 0, 0, 0, 0, 2, 0, 0]);
        assert_eq!((e.max, e.mean, e.mse), (2.0, 1.0, 0.5));
        assert_eq!((e.differing, e.over_one), (1, 1));
        assert_eq!(e.differing_share(), 0.5);
        let want = 10.0 * (255.0f64 * 255.0 / 0.5).log10();
        assert!((e.psnr_db() - want).abs() < 1e-9);
        assert_eq!(e.difference().per_pixel, vec![0, 2]);
    }

    #[test]
    fn rounding_the_reference_is_not_a_difference() {
        // 0.3 steps off is the 8-bit store rounding: it counts in the
        // mean, not as a differing pixel.
        let r = image(vec![Some([0.3 / 255.0, 0.0, 0.0, 0.0])]);
        let e = ImageError::of(&r, &[0, 0, 0, 0]);
        assert_eq!(e.differing, 0);
        assert!((e.max - 0.3).abs() < 1e-6);
        assert_eq!(
            e.difference().per_pixel,
            vec![0],
            "within the store's rounding: black"
        );
    }
}
