//! The picture side of `texstage compare`: one scene rendered on several
//! virtual cards, shown side by side.
//!
//! A [`Panel`] is one card's render (or its refusal) with its label;
//! [`difference`] measures a panel against the reference panel and draws a
//! heat map ([`heatmap`]); [`contact_sheet`] lays every panel and its heat
//! map out in a labelled grid ([`layout`]) with text in the module's own
//! bitmap font ([`font`]); [`html_report`] writes the page that goes with
//! the sheet; [`plot`] draws `bench`'s cost-against-error scatter plot;
//! [`progress`] is the bar `compare` and `bench` show while they render.
//! Everything here runs on the CPU.

pub mod font;
pub mod heatmap;
pub mod html;
pub mod layout;
pub mod plot;

use std::io::IsTerminal;

pub use heatmap::{difference, Difference};
pub use html::{html_report, CardReport, DifferenceSummary, HtmlReport};
pub use layout::{contact_sheet, Layout};

/// Why a panel could not be compared or laid out.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SheetError {
    /// Two panels that are compared pixel by pixel differ in size.
    #[error("panel '{other}' is {other_size:?} but the reference '{reference}' is {reference_size:?}")]
    SizeMismatch {
        /// The reference panel's title.
        reference: String,
        /// The reference panel's (width, height).
        reference_size: (u32, u32),
        /// The other panel's title.
        other: String,
        /// The other panel's (width, height).
        other_size: (u32, u32),
    },
    /// A panel's pixels are not `width × height × 4` bytes.
    #[error("panel '{title}' has {actual} bytes of RGBA8 but {width}×{height} needs {expected}")]
    PixelCount {
        /// The panel's title.
        title: String,
        /// The panel's width.
        width: u32,
        /// The panel's height.
        height: u32,
        /// `width × height × 4`.
        expected: usize,
        /// The length of its `rgba8`.
        actual: usize,
    },
    /// A refused panel has no pixels to compare.
    #[error("panel '{title}' was refused and has no image to compare")]
    Refused {
        /// The panel's title.
        title: String,
    },
    /// A contact sheet needs at least one panel.
    #[error("a contact sheet needs at least one panel")]
    NoPanels,
    /// A row of the report's cap table has a value count unlike its card count.
    #[error("cap '{cap}' has {actual} values for {expected} cards")]
    CapValueCount {
        /// The cap's name.
        cap: String,
        /// How many cards the report has.
        expected: usize,
        /// How many values the row has.
        actual: usize,
    },
}

/// One card's render with its label.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Panel {
    /// The card's name.
    pub title: String,
    /// What to print under the title: technique, passes, a refusal's reason.
    pub lines: Vec<String>,
    /// Width of the render (of the placeholder, for a refused card).
    pub width: u32,
    /// Height of the render (of the placeholder, for a refused card).
    pub height: u32,
    /// The render as RGBA8 rows, top row first; `None` for a card that
    /// refused the scene (the sheet draws a placeholder).
    pub rgba8: Option<Vec<u8>>,
}

impl Panel {
    /// A card that rendered the scene.
    pub fn rendered(
        title: impl Into<String>,
        lines: Vec<String>,
        width: u32,
        height: u32,
        rgba8: Vec<u8>,
    ) -> Self {
        Self {
            title: title.into(),
            lines,
            width,
            height,
            rgba8: Some(rgba8),
        }
    }

    /// A card that refused the scene; `lines` should say why (for example
    /// `"refused: D3DERR_UNSUPPORTEDCOLOROPERATION"`). The sheet draws a
    /// neutral `width × height` placeholder where its render would be.
    pub fn refused(title: impl Into<String>, lines: Vec<String>, width: u32, height: u32) -> Self {
        Self {
            title: title.into(),
            lines,
            width,
            height,
            rgba8: None,
        }
    }

    /// The pixels, checked against the size; `Refused` for a refused card.
    pub fn pixels(&self) -> Result<&[u8], SheetError> {
        let rgba8 = self.rgba8.as_deref().ok_or_else(|| SheetError::Refused {
            title: self.title.clone(),
        })?;
        let expected = self.width as usize * self.height as usize * 4;
        if rgba8.len() != expected {
            return Err(SheetError::PixelCount {
                title: self.title.clone(),
                width: self.width,
                height: self.height,
                expected,
                actual: rgba8.len(),
            });
        }
        Ok(rgba8)
    }
}

/// An opaque RGBA8 picture: the contact sheet, a heat map.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SheetImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA8 rows, top row first; alpha is always 255.
    pub rgba8: Vec<u8>,
}

impl SheetImage {
    /// A `width × height` image filled with `colour`.
    pub fn new(width: u32, height: u32, colour: [u8; 3]) -> Self {
        let [r, g, b] = colour;
        let rgba8 = [r, g, b, 255].repeat(width as usize * height as usize);
        Self { width, height, rgba8 }
    }

    /// The RGBA of pixel (`x`, `y`); panics outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        assert!(
            x < self.width && y < self.height,
            "({x}, {y}) is outside {}×{}",
            self.width,
            self.height
        );
        let i = (y as usize * self.width as usize + x as usize) * 4;
        [
            self.rgba8[i],
            self.rgba8[i + 1],
            self.rgba8[i + 2],
            self.rgba8[i + 3],
        ]
    }

    /// Sets pixel (`x`, `y`) to `colour`; nothing outside the image.
    pub fn set_pixel(&mut self, x: u32, y: u32, colour: [u8; 3]) {
        if x < self.width && y < self.height {
            let i = (y as usize * self.width as usize + x as usize) * 4;
            self.rgba8[i..i + 3].copy_from_slice(&colour);
            self.rgba8[i + 3] = 255;
        }
    }

    /// Fills the rectangle at (`x`, `y`) of `w × h` with `colour`, clipped
    /// to the image.
    pub fn fill_rect(&mut self, x: u32, y: u32, w: u32, h: u32, colour: [u8; 3]) {
        let (x1, y1) = (
            x.saturating_add(w).min(self.width),
            y.saturating_add(h).min(self.height),
        );
        for yy in y..y1 {
            for xx in x..x1 {
                self.set_pixel(xx, yy, colour);
            }
        }
    }

    /// A one-pixel outline just outside the `w × h` rectangle at (`x`, `y`)
    /// (so the rectangle itself is left as drawn); needs `x, y ≥ 1`.
    pub fn frame(&mut self, x: u32, y: u32, w: u32, h: u32, colour: [u8; 3]) {
        self.fill_rect(x - 1, y - 1, w + 2, 1, colour);
        self.fill_rect(x - 1, y + h, w + 2, 1, colour);
        self.fill_rect(x - 1, y, 1, h, colour);
        self.fill_rect(x + w, y, 1, h, colour);
    }

    /// Copies `rgba8` (`w × h`, RGBA8) with its top-left at (`x`, `y`),
    /// opaque: alpha is dropped, as a monitor showed the framebuffer.
    pub fn blit_rgb(&mut self, x: u32, y: u32, w: u32, h: u32, rgba8: &[u8]) {
        for (row, line) in rgba8.chunks_exact(w as usize * 4).take(h as usize).enumerate() {
            for (col, p) in line.chunks_exact(4).enumerate() {
                self.set_pixel(x + col as u32, y + row as u32, [p[0], p[1], p[2]]);
            }
        }
    }
}

/// A progress bar of `len` steps on stderr, hidden when stderr is not a
/// terminal (a CI log, a redirect), so only a person watching sees it.
pub fn progress(len: u64) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    let style = indicatif::ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {msg}")
        .map(|s| s.progress_chars("=> "))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_checks_the_length_and_refusal() {
        let ok = Panel::rendered("a", vec![], 2, 1, vec![0; 8]);
        assert_eq!(ok.pixels().map(<[u8]>::len), Ok(8));
        let short = Panel::rendered("b", vec![], 2, 2, vec![0; 8]);
        assert!(matches!(
            short.pixels(),
            Err(SheetError::PixelCount {
                expected: 16,
                actual: 8,
                ..
            })
        ));
        let refused = Panel::refused("c", vec!["refused: X".into()], 2, 2);
        assert_eq!(refused.pixels(), Err(SheetError::Refused { title: "c".into() }));
    }

    #[test]
    fn blit_rgb_drops_alpha_and_clips() {
        let mut image = SheetImage::new(3, 3, [0, 0, 0]);
        let src = [10, 20, 30, 0, 40, 50, 60, 128];
        image.blit_rgb(2, 1, 2, 1, &src);
        assert_eq!(image.pixel(2, 1), [10, 20, 30, 255]);
        assert_eq!(image.pixel(1, 1), [0, 0, 0, 255]);
        assert_eq!(image.rgba8.len(), 36);
    }

    #[test]
    fn frame_surrounds_without_covering() {
        let mut image = SheetImage::new(5, 5, [0, 0, 0]);
        image.frame(1, 1, 3, 3, [7, 7, 7]);
        for y in 0..5 {
            for x in 0..5 {
                let inside = (1..4).contains(&x) && (1..4).contains(&y);
                assert_eq!(image.pixel(x, y)[0], if inside { 0 } else { 7 }, "({x}, {y})");
            }
        }
    }

    #[test]
    fn progress_is_hidden_off_a_terminal() {
        // Under CI (and any redirected run) stderr is a pipe or a file; on a
        // person's terminal the bar is shown and there is nothing to check.
        if !std::io::stderr().is_terminal() {
            assert!(progress(3).is_hidden());
        }
    }
}
