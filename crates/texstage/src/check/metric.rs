//! How a render is compared with its golden, by tier (docs/ci-integration.md):
//!
//! - **exact** → bit-identical: the exact tier's integer image is the same
//!   on every conformant driver (docs/tiers.md, "exact"), so any byte that
//!   differs is a change. The hash is compared first.
//! - **quantized** → a per-channel integer threshold and a count of pixels
//!   allowed over it (VK-GL-CTS's threshold comparators, in 8-bit steps).
//! - **fast** → FLIP (NVIDIA's perceptual image difference, through the
//!   maintained `nv-flip` crate): its mean over the image and a percentile
//!   (wgpu's image tests do the same), since float maths may move a pixel
//!   by a step between drivers without anyone seeing it.

use serde::{Deserialize, Serialize};
use texstage_shadergen::TierKind;

/// A comparison and its limits.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Metric {
    /// Every byte equal.
    Exact,
    /// At most `pixels` pixels with a channel more than `channel` steps off.
    Threshold {
        /// The largest per-channel difference that counts as equal, in 8-bit steps.
        channel: u8,
        /// How many pixels may exceed it.
        pixels: usize,
    },
    /// FLIP's mean at most `mean`, and its `percentile` (0..1, unweighted)
    /// at most `at`.
    Flip {
        /// The largest mean FLIP error (0 = identical, 1 = opposite).
        mean: f32,
        /// Which percentile of the per-pixel errors is held to `at`.
        percentile: f32,
        /// The largest value of that percentile.
        at: f32,
    },
}

/// The default FLIP limits of the fast tier: a mean of 0.002 and a 99th
/// percentile of 0.05. Measured (`check` tests, 128² scenes): one pixel one
/// step off gives a mean below 1e-5 and a p99 of 0; a scene with a stage
/// dropped gives a mean above 0.05. The limits sit well between.
pub const FAST_FLIP: Metric = Metric::Flip {
    mean: 0.002,
    percentile: 0.99,
    at: 0.05,
};

/// The default threshold of the quantized tier: one step in any channel,
/// no pixel over it. Same driver, same image; one step absorbs a driver
/// whose float interpolants round a tie the other way.
pub const QUANTIZED_THRESHOLD: Metric = Metric::Threshold {
    channel: 1,
    pixels: 0,
};

impl Metric {
    /// The metric a tier's goldens are compared with unless the manifest says otherwise.
    pub fn for_tier(tier: TierKind) -> Self {
        match tier {
            TierKind::Exact => Metric::Exact,
            TierKind::Quantized => QUANTIZED_THRESHOLD,
            TierKind::Fast => FAST_FLIP,
        }
    }

    /// `exact`, `threshold 1 step, 0 px`, `flip mean ≤ 0.002, p99 ≤ 0.05`.
    pub fn describe(&self) -> String {
        match *self {
            Metric::Exact => "exact (bit-identical)".into(),
            Metric::Threshold { channel, pixels } => format!("threshold {channel} step(s), {pixels} px over"),
            Metric::Flip { mean, percentile, at } => {
                format!("flip mean <= {mean}, p{} <= {at}", (percentile * 100.0).round())
            }
        }
    }
}

/// What a comparison found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MetricOutcome {
    /// Within the metric's limits.
    pub passed: bool,
    /// Every byte equal.
    pub identical: bool,
    /// The largest per-channel difference, in 8-bit steps.
    pub max_channel: u8,
    /// Pixels with some byte different.
    pub differing: usize,
    /// Pixels with a channel more than the threshold off (threshold metric; else those differing).
    pub over: usize,
    /// FLIP's mean (flip metric only).
    pub flip_mean: Option<f32>,
    /// FLIP's percentile value (flip metric only).
    pub flip_percentile: Option<f32>,
    /// The pixel with the largest difference (first in row order), if any differs.
    pub worst: Option<[u32; 2]>,
}

impl MetricOutcome {
    /// `identical`, or the numbers that matter for `metric`.
    pub fn summary(&self, metric: &Metric) -> String {
        if self.identical {
            return "identical".into();
        }
        let base = format!("max {} step(s), {} px differ", self.max_channel, self.differing);
        match (metric, self.flip_mean, self.flip_percentile) {
            (Metric::Flip { percentile, .. }, Some(m), Some(p)) => {
                format!(
                    "{base}, flip mean {m:.5}, p{} {p:.4}",
                    (percentile * 100.0).round()
                )
            }
            (Metric::Threshold { channel, .. }, ..) => format!("{base}, {} px over {channel}", self.over),
            _ => base,
        }
    }
}

/// Compares two RGBA8 images of `width`×`height` by `metric`.
pub fn compare(metric: &Metric, actual: &[u8], golden: &[u8], width: u32, height: u32) -> MetricOutcome {
    let threshold = match metric {
        Metric::Threshold { channel, .. } => *channel,
        _ => 0,
    };
    let (mut max_channel, mut differing, mut over, mut worst) = (0u8, 0usize, 0usize, None);
    for (i, (a, g)) in actual.chunks_exact(4).zip(golden.chunks_exact(4)).enumerate() {
        let d = (0..4).map(|c| a[c].abs_diff(g[c])).max().unwrap_or(0);
        if d > 0 {
            differing += 1;
        }
        if d > threshold {
            over += 1;
        }
        if d > max_channel {
            max_channel = d;
            let i = i as u32;
            worst = Some([i % width.max(1), i / width.max(1)]);
        }
    }
    let identical = differing == 0 && actual.len() == golden.len();
    let (flip_mean, flip_percentile) = match metric {
        Metric::Flip { percentile, .. } if !identical => {
            let (m, p) = flip(actual, golden, width, height, *percentile);
            (Some(m), Some(p))
        }
        Metric::Flip { .. } => (Some(0.0), Some(0.0)),
        _ => (None, None),
    };
    let passed = match *metric {
        Metric::Exact => identical,
        Metric::Threshold { pixels, .. } => over <= pixels,
        Metric::Flip { mean, at, .. } => {
            flip_mean.unwrap_or(f32::INFINITY) <= mean && flip_percentile.unwrap_or(f32::INFINITY) <= at
        }
    };
    MetricOutcome {
        passed,
        identical,
        max_channel,
        differing,
        over: if matches!(metric, Metric::Threshold { .. }) {
            over
        } else {
            differing
        },
        flip_mean,
        flip_percentile,
        worst,
    }
}

/// FLIP of `test` against `reference` (alpha dropped: FLIP compares
/// colour), at nv-flip's default viewing conditions (0.7 m from a 0.7 m
/// wide 3840-pixel monitor): the mean and the `percentile` of the
/// per-pixel error.
pub fn flip(test: &[u8], reference: &[u8], width: u32, height: u32, percentile: f32) -> (f32, f32) {
    let rgb = |px: &[u8]| -> Vec<u8> { px.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect() };
    let r = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(reference));
    let t = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(test));
    let error = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mut pool = nv_flip::FlipPool::from_image(&error);
    (
        pool.mean(),
        pool.get_percentile(percentile.clamp(0.0, 1.0), false),
    )
}

/// A heat map of the per-pixel largest channel difference: black where
/// equal, then dark red up to white at `max_channel` (so one step shows).
pub fn difference_image(actual: &[u8], golden: &[u8]) -> Vec<u8> {
    let diffs: Vec<u8> = actual
        .chunks_exact(4)
        .zip(golden.chunks_exact(4))
        .map(|(a, g)| (0..4).map(|c| a[c].abs_diff(g[c])).max().unwrap_or(0))
        .collect();
    let max = f32::from(diffs.iter().copied().max().unwrap_or(0).max(1));
    diffs
        .iter()
        .flat_map(|&d| {
            if d == 0 {
                return [0, 0, 0, 255];
            }
            // 64..255 red from the first step, then green and blue towards white.
            let t = f32::from(d) / max;
            let r = (64.0 + 191.0 * t.min(0.5) * 2.0) as u8;
            let gb = (255.0 * ((t - 0.5).max(0.0) * 2.0)) as u8;
            [r, gb, gb, 255]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
        (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .flat_map(|(x, y)| f(x, y))
            .collect()
    }

    #[test]
    fn one_step_in_one_pixel_passes_quantized_and_fast_and_fails_exact() {
        let g = image(64, 64, |x, y| [(x * 4) as u8, (y * 4) as u8, 128, 255]);
        let mut a = g.clone();
        a[(10 * 64 + 20) * 4] += 1;
        let exact = compare(&Metric::Exact, &a, &g, 64, 64);
        assert!(!exact.passed && exact.differing == 1 && exact.worst == Some([20, 10]));
        assert!(compare(&QUANTIZED_THRESHOLD, &a, &g, 64, 64).passed);
        let fast = compare(&FAST_FLIP, &a, &g, 64, 64);
        assert!(fast.passed, "{fast:?}");
        // Equal images are equal under every metric.
        for m in [Metric::Exact, QUANTIZED_THRESHOLD, FAST_FLIP] {
            assert!(compare(&m, &g, &g, 64, 64).identical);
        }
    }

    #[test]
    fn a_visibly_different_image_fails_every_metric() {
        let g = image(64, 64, |x, y| [(x * 4) as u8, (y * 4) as u8, 128, 255]);
        // What dropping a modulate stage does: a darker, flatter image.
        let a = image(64, 64, |x, _| [(x * 2) as u8, 40, 64, 255]);
        for m in [Metric::Exact, QUANTIZED_THRESHOLD, FAST_FLIP] {
            let o = compare(&m, &a, &g, 64, 64);
            assert!(!o.passed, "{m:?}: {o:?}");
        }
    }

    #[test]
    fn the_difference_image_is_black_where_equal_and_bright_at_the_worst_pixel() {
        let g = vec![10u8; 4 * 4];
        let mut a = g.clone();
        a[4] = 20;
        let d = difference_image(&a, &g);
        assert_eq!(&d[0..4], &[0, 0, 0, 255]);
        assert_eq!(&d[4..8], &[255, 255, 255, 255]);
    }
}
