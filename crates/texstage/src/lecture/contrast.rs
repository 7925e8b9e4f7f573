//! A contrast sheet: the lecture's side-by-side pictures in one PNG. A
//! title, then one row of labelled figures (each a picture with its title
//! above and its notes below), typically the two sides of the contrast,
//! the heat map of their difference ([`difference_figure`]) and any
//! measurement drawn as a picture ([`value_heat_map`]); notes close it.
//! Text is the sheet module's bitmap font ([`crate::sheet::font`]).

use crate::sheet::font::{self, draw_text, wrap};
use crate::sheet::heatmap::{difference, ramp};
use crate::sheet::{Panel, SheetError, SheetImage};

/// Text scale (the 5×9 font at ×2, as on the contact sheets).
const SCALE: u32 = 2;
/// Border, and the gap between figures.
const GAP: u32 = 20;
/// Narrowest column, so a note line of ~20 characters fits.
const MIN_COLUMN: u32 = 256;
const BACKGROUND: [u8; 3] = [24, 26, 30];
const TITLE: [u8; 3] = [240, 240, 240];
const NOTE: [u8; 3] = [180, 190, 204];
const FRAME: [u8; 3] = [96, 98, 108];
/// Height of one line of text.
const LINE: u32 = font::LINE_HEIGHT * SCALE;

/// One picture on a contrast sheet with its label.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Figure {
    /// Printed above the picture.
    pub title: String,
    /// Printed under it (what it shows, its numbers).
    pub notes: Vec<String>,
    /// The picture.
    pub image: SheetImage,
}

/// The heat map of `b` against `a` (per pixel the largest RGB difference,
/// full scale at its own maximum), with the numbers as its notes.
pub fn difference_figure(a: &Figure, b: &Figure) -> Result<Figure, SheetError> {
    let panel = |f: &Figure| {
        Panel::rendered(
            f.title.clone(),
            Vec::new(),
            f.image.width,
            f.image.height,
            f.image.rgba8.clone(),
        )
    };
    let d = difference(&panel(a), &panel(b))?;
    let share = 100.0 * d.differing_pixels as f64 / (d.width as f64 * d.height as f64).max(1.0);
    Ok(Figure {
        title: "difference".into(),
        notes: vec![
            format!("max {} mean {:.2} (1/255)", d.max, d.mean),
            format!("{share:.1} % of pixels differ"),
            "black: equal; white: the max".into(),
        ],
        image: d.heat_map(),
    })
}

/// A heat map of a per-pixel value (`None`: not covered, drawn as the
/// background), black at `lo` through the sheets' ramp to white at `hi`.
pub fn value_heat_map(values: &[Option<f32>], width: u32, height: u32, lo: f32, hi: f32) -> SheetImage {
    let mut image = SheetImage::new(width, height, BACKGROUND);
    let span = (hi - lo).max(f32::EPSILON);
    for (i, v) in values.iter().enumerate() {
        if let Some(v) = v {
            let t = f64::from(((v - lo) / span).clamp(0.0, 1.0));
            image.set_pixel(i as u32 % width, i as u32 / width, ramp(t));
        }
    }
    image
}

/// The part of `image` at (x, y, width, height), fractions of its size,
/// magnified `factor` times (each pixel a `factor`² square).
pub fn zoomed(image: &SheetImage, part: [f32; 4], factor: u32) -> SheetImage {
    let at = |f: f32, n: u32| ((f.clamp(0.0, 1.0) * n as f32) as u32).min(n.saturating_sub(1));
    let (x0, y0) = (at(part[0], image.width), at(part[1], image.height));
    let w = ((part[2] * image.width as f32) as u32).clamp(1, image.width - x0);
    let h = ((part[3] * image.height as f32) as u32).clamp(1, image.height - y0);
    let factor = factor.max(1);
    let mut out = SheetImage::new(w * factor, h * factor, BACKGROUND);
    for y in 0..h * factor {
        for x in 0..w * factor {
            let p = image.pixel(x0 + x / factor, y0 + y / factor);
            out.set_pixel(x, y, [p[0], p[1], p[2]]);
        }
    }
    out
}

/// Lays `figures` out in one row under `title`, `notes` at the bottom.
pub fn contrast_sheet(title: &str, figures: &[Figure], notes: &[String]) -> Result<SheetImage, SheetError> {
    if figures.is_empty() {
        return Err(SheetError::NoPanels);
    }
    let column = figures
        .iter()
        .map(|f| f.image.width)
        .max()
        .unwrap_or(0)
        .max(MIN_COLUMN);
    let image_h = figures.iter().map(|f| f.image.height).max().unwrap_or(0);
    let n = figures.len() as u32;
    let width = GAP + n * (column + GAP);
    let text_w = width - 2 * GAP;
    let title_lines = wrap(title, text_w, SCALE);
    let heads: Vec<Vec<String>> = figures.iter().map(|f| wrap(&f.title, column, SCALE)).collect();
    let bodies: Vec<Vec<String>> = figures
        .iter()
        .map(|f| f.notes.iter().flat_map(|l| wrap(l, column, SCALE)).collect())
        .collect();
    let foot: Vec<String> = notes.iter().flat_map(|l| wrap(l, text_w, SCALE)).collect();
    let head_lines = heads.iter().map(Vec::len).max().unwrap_or(0) as u32;
    let body_lines = bodies.iter().map(Vec::len).max().unwrap_or(0) as u32;
    let row_y = GAP + title_lines.len() as u32 * LINE + GAP / 2;
    let image_y = row_y + head_lines * LINE + 6;
    let body_y = image_y + image_h + 8;
    let foot_y = body_y + body_lines * LINE + GAP / 2;
    let height = foot_y + foot.len() as u32 * LINE + GAP;
    let mut sheet = SheetImage::new(width, height, BACKGROUND);
    for (i, line) in title_lines.iter().enumerate() {
        draw_text(&mut sheet, GAP, GAP + i as u32 * LINE, SCALE, TITLE, line);
    }
    for (i, f) in figures.iter().enumerate() {
        let x = GAP + i as u32 * (column + GAP);
        for (k, line) in heads[i].iter().enumerate() {
            draw_text(&mut sheet, x, row_y + k as u32 * LINE, SCALE, TITLE, line);
        }
        sheet.frame(x, image_y, f.image.width, f.image.height, FRAME);
        sheet.blit_rgb(x, image_y, f.image.width, f.image.height, &f.image.rgba8);
        for (k, line) in bodies[i].iter().enumerate() {
            draw_text(&mut sheet, x, body_y + k as u32 * LINE, SCALE, NOTE, line);
        }
    }
    for (i, line) in foot.iter().enumerate() {
        draw_text(&mut sheet, GAP, foot_y + i as u32 * LINE, SCALE, NOTE, line);
    }
    Ok(sheet)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure(title: &str, colour: [u8; 3]) -> Figure {
        Figure {
            title: title.into(),
            notes: vec!["a note".into()],
            image: SheetImage::new(32, 24, colour),
        }
    }

    #[test]
    fn the_difference_of_two_flat_pictures_is_their_step_everywhere() {
        let (a, b) = (figure("a", [10, 20, 30]), figure("b", [13, 20, 30]));
        let d = difference_figure(&a, &b).unwrap();
        assert_eq!(d.notes[0], "max 3 mean 3.00 (1/255)");
        assert_eq!(d.notes[1], "100.0 % of pixels differ");
        // Every pixel at full scale: white.
        assert_eq!(d.image.pixel(5, 5), [255, 255, 255, 255]);
    }

    #[test]
    fn figures_sit_side_by_side_under_the_title() {
        let figures = [figure("a", [200, 0, 0]), figure("b", [0, 200, 0])];
        let sheet = contrast_sheet("t", &figures, &["n".into()]).unwrap();
        assert_eq!(sheet.width, GAP + 2 * (MIN_COLUMN + GAP));
        // The two pictures' first pixels are where the layout puts them.
        let image_y = GAP + LINE + GAP / 2 + LINE + 6;
        assert_eq!(sheet.pixel(GAP, image_y), [200, 0, 0, 255]);
        assert_eq!(sheet.pixel(2 * GAP + MIN_COLUMN, image_y), [0, 200, 0, 255]);
        assert!(contrast_sheet("t", &[], &[]).is_err());
    }

    #[test]
    fn a_zoom_repeats_each_pixel_of_its_part() {
        let mut image = SheetImage::new(4, 4, [0, 0, 0]);
        image.set_pixel(2, 2, [9, 8, 7]);
        let z = zoomed(&image, [0.5, 0.5, 0.5, 0.5], 3);
        assert_eq!((z.width, z.height), (6, 6));
        assert_eq!(z.pixel(2, 2), [9, 8, 7, 255]);
        assert_eq!(z.pixel(3, 3), [0, 0, 0, 255]);
    }

    #[test]
    fn value_heat_maps_run_black_to_white() {
        let v = [Some(0.5), Some(1.0), None];
        let m = value_heat_map(&v, 3, 1, 0.5, 1.0);
        assert_eq!(m.pixel(0, 0), [0, 0, 0, 255]);
        assert_eq!(m.pixel(1, 0), [255, 255, 255, 255]);
        assert_eq!(m.pixel(2, 0), [BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 255]);
    }
}
