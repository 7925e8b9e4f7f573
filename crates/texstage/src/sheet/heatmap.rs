//! How far one card's render is from the reference card's: per pixel the
//! largest RGB channel difference in 1/255 steps (alpha is left out, as a
//! monitor never showed it), its mean and maximum, and a heat map of it.
//!
//! The heat map's colour ramp runs black → blue → red → yellow → white,
//! each stop brighter than the last (luma: Rec. 709 weights on the stored
//! values),
//! so brighter always means a larger difference. Full scale (white) is the
//! card's own largest difference, so the worst pixels stand out however
//! small they are; the sheet prints that maximum under each map.

use super::{Panel, SheetError, SheetImage};

/// One panel measured against the reference panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    /// Width of both panels.
    pub width: u32,
    /// Height of both panels.
    pub height: u32,
    /// Per pixel, row by row: the largest of |Δr|, |Δg|, |Δb| in 1/255 steps.
    pub per_pixel: Vec<u8>,
    /// Mean of `per_pixel` over every pixel, in 1/255 steps.
    pub mean: f64,
    /// Largest of `per_pixel`, in 1/255 steps.
    pub max: u8,
    /// How many pixels differ at all.
    pub differing_pixels: usize,
}

/// Measures `other` against `reference`: both need pixels of the same size.
pub fn difference(reference: &Panel, other: &Panel) -> Result<Difference, SheetError> {
    let (a, b) = (reference.pixels()?, other.pixels()?);
    if (reference.width, reference.height) != (other.width, other.height) {
        return Err(SheetError::SizeMismatch {
            reference: reference.title.clone(),
            reference_size: (reference.width, reference.height),
            other: other.title.clone(),
            other_size: (other.width, other.height),
        });
    }
    let per_pixel: Vec<u8> = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0))
        .collect();
    let sum: u64 = per_pixel.iter().map(|&d| u64::from(d)).sum();
    let mean = if per_pixel.is_empty() {
        0.0
    } else {
        sum as f64 / per_pixel.len() as f64
    };
    Ok(Difference {
        width: reference.width,
        height: reference.height,
        max: per_pixel.iter().copied().max().unwrap_or(0),
        differing_pixels: per_pixel.iter().filter(|&&d| d != 0).count(),
        mean,
        per_pixel,
    })
}

impl Difference {
    /// The heat map with full scale at this difference's own maximum.
    pub fn heat_map(&self) -> SheetImage {
        self.heat_map_scaled(self.max)
    }

    /// The heat map with white at `full_scale` (1/255 steps; larger
    /// differences are clipped to white). A zero difference is black
    /// whatever the scale.
    pub fn heat_map_scaled(&self, full_scale: u8) -> SheetImage {
        let mut image = SheetImage::new(self.width, self.height, [0, 0, 0]);
        let full = f64::from(full_scale.max(1));
        for (i, &d) in self.per_pixel.iter().enumerate() {
            let colour = ramp((f64::from(d) / full).min(1.0));
            let (x, y) = (i as u32 % self.width, i as u32 / self.width);
            image.set_pixel(x, y, colour);
        }
        image
    }

    /// The line the sheet prints under the heat map.
    pub fn caption(&self) -> String {
        format!("mean {:.2} max {} (1/255)", self.mean, self.max)
    }
}

/// What the heat maps' colours mean, for the sheet's legend.
pub const LEGEND: &str = "heat map: per pixel the largest RGB channel difference from the reference \
     (first panel); black = none, white = that card's max (printed under its map), in 1/255 steps";

/// The ramp's stops: black, blue, red, yellow, white, evenly spaced.
const STOPS: [[f64; 3]; 5] = [
    [0.0, 0.0, 0.0],
    [40.0, 40.0, 230.0],
    [230.0, 30.0, 30.0],
    [255.0, 215.0, 0.0],
    [255.0, 255.0, 255.0],
];

/// The colour for `t` in `[0, 1]` (clamped): linear between the stops.
pub fn ramp(t: f64) -> [u8; 3] {
    ramp_exact(t).map(|c| c.round() as u8)
}

/// [`ramp`] before rounding to 8 bits.
fn ramp_exact(t: f64) -> [f64; 3] {
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [0, 1, 2].map(|c| a[c] + (b[c] - a[c]) * f)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel(title: &str, w: u32, h: u32, rgba8: Vec<u8>) -> Panel {
        Panel::rendered(title, vec![], w, h, rgba8)
    }

    fn gradient(w: u32, h: u32) -> Vec<u8> {
        (0..w * h)
            .flat_map(|i| [(i * 7) as u8, (i * 13) as u8, (i * 31) as u8, 255])
            .collect()
    }

    #[test]
    fn identical_panels_differ_by_nothing_and_map_to_black() {
        let a = panel("a", 8, 4, gradient(8, 4));
        let d = difference(&a, &a.clone()).unwrap();
        assert_eq!((d.mean, d.max, d.differing_pixels), (0.0, 0, 0));
        let heat = d.heat_map();
        assert_eq!((heat.width, heat.height), (8, 4));
        assert!(heat.rgba8.chunks_exact(4).all(|p| p == [0, 0, 0, 255]));
    }

    #[test]
    fn one_pixel_off_by_17_gives_max_17_and_mean_17_over_n() {
        let (w, h) = (8u32, 4u32);
        let a = panel("a", w, h, gradient(w, h));
        let mut other = gradient(w, h);
        let i = (2 * w as usize + 5) * 4;
        // Green up by 17, red down by 3: the largest channel counts.
        other[i] -= 3;
        other[i + 1] += 17;
        let d = difference(&a, &panel("b", w, h, other)).unwrap();
        assert_eq!(d.max, 17);
        assert_eq!(d.mean, 17.0 / f64::from(w * h));
        assert_eq!(d.differing_pixels, 1);
        assert_eq!(d.caption(), "mean 0.53 max 17 (1/255)");
        let heat = d.heat_map();
        assert_eq!(heat.pixel(5, 2), [255, 255, 255, 255], "the max is full scale");
        assert_eq!(heat.pixel(4, 2), [0, 0, 0, 255]);
    }

    #[test]
    fn alpha_is_not_compared() {
        let a = panel("a", 1, 1, vec![1, 2, 3, 0]);
        let b = panel("b", 1, 1, vec![1, 2, 3, 255]);
        assert_eq!(difference(&a, &b).unwrap().max, 0);
    }

    #[test]
    fn sizes_must_match() {
        let a = panel("ref", 2, 2, vec![0; 16]);
        let b = panel("wide", 4, 1, vec![0; 16]);
        assert_eq!(
            difference(&a, &b),
            Err(SheetError::SizeMismatch {
                reference: "ref".into(),
                reference_size: (2, 2),
                other: "wide".into(),
                other_size: (4, 1),
            })
        );
    }

    #[test]
    fn a_refused_panel_cannot_be_compared() {
        let a = panel("ref", 2, 2, vec![0; 16]);
        let r = Panel::refused("old card", vec![], 2, 2);
        assert!(matches!(difference(&a, &r), Err(SheetError::Refused { .. })));
        assert!(matches!(difference(&r, &a), Err(SheetError::Refused { .. })));
    }

    #[test]
    fn heat_map_scaled_clips_above_full_scale() {
        let a = panel("a", 3, 1, vec![0; 12]);
        let b = panel("b", 3, 1, vec![0, 0, 0, 255, 10, 0, 0, 255, 200, 0, 0, 255]);
        let heat = difference(&a, &b).unwrap().heat_map_scaled(20);
        assert_eq!(heat.pixel(0, 0), [0, 0, 0, 255]);
        assert_eq!(
            heat.pixel(1, 0),
            [230, 30, 30, 255],
            "10/20 is half way: the red stop"
        );
        assert_eq!(heat.pixel(2, 0), [255, 255, 255, 255]);
    }

    #[test]
    fn ramp_ends_are_black_and_white_and_it_gets_brighter() {
        assert_eq!(ramp(0.0), [0, 0, 0]);
        assert_eq!(ramp(1.0), [255, 255, 255]);
        let luma = |[r, g, b]: [f64; 3]| 0.2126 * r + 0.7152 * g + 0.0722 * b;
        let mut last = -1.0;
        for i in 0..=1000 {
            let t = f64::from(i) / 1000.0;
            let l = luma(ramp_exact(t));
            assert!(l > last, "luma falls at t = {t}");
            last = l;
            // Rounding moves each channel by at most half a step, so the
            // drawn colour's luma is within half a step of the exact one
            // (the weights sum to 1); it may dip that much between stops.
            let drawn = luma(ramp(t).map(f64::from));
            assert!((drawn - l).abs() <= 0.5, "t = {t}: {drawn} against {l}");
        }
    }
}
