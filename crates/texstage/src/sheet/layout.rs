//! The contact sheet: a grid with one column per card, each cell the card's
//! name and notes, its render, its heat map against the first (reference)
//! panel and that difference's mean and max; many cards wrap onto several
//! rows of at most [`MAX_COLUMNS`]. A legend for the heat maps closes it.
//!
//! [`Layout`] is the geometry alone (where each part of each cell goes, how
//! big the sheet is), [`contact_sheet`] draws into it.

use super::font::{self, draw_text, wrap};
use super::heatmap::{self, difference, Difference};
use super::{Panel, SheetError, SheetImage};

/// Scale of all text on the sheet: the 5×9 font at ×2 gives capitals
/// 14 pixels tall, readable at a glance on a screen.
pub const TEXT_SCALE: u32 = 2;
/// Empty border around the whole sheet, in pixels.
pub const MARGIN: u32 = 24;
/// Space between two columns.
pub const COLUMN_GAP: u32 = 24;
/// Space between two rows of cells.
pub const ROW_GAP: u32 = 36;
/// Space between the parts of one cell (text, render, heat map, caption).
pub const PAD: u32 = 8;
/// Most columns in a row of cells: five 256-pixel renders fit a 1600-pixel
/// screen, and 13 cards plus a reference make three rows.
pub const MAX_COLUMNS: u32 = 5;
/// Narrowest column: wide enough for a card name of 25 characters or a
/// caption such as "mean 12.34 max 255 (1/255)" on one line.
pub const MIN_COLUMN_WIDTH: u32 = 312;
/// Height of the colour ramp bar in the legend.
pub const LEGEND_BAR_HEIGHT: u32 = 16;
/// Width of the colour ramp bar in the legend.
pub const LEGEND_BAR_WIDTH: u32 = 256;

const BACKGROUND: [u8; 3] = [24, 26, 30];
const TITLE: [u8; 3] = [236, 236, 236];
const NOTE: [u8; 3] = [165, 176, 190];
const REFUSED_NOTE: [u8; 3] = [240, 170, 90];
const CAPTION: [u8; 3] = [210, 210, 210];
const IMAGE_FRAME: [u8; 3] = [96, 98, 108];
const PLACEHOLDER: [u8; 3] = [50, 52, 58];
const PLACEHOLDER_STRIPE: [u8; 3] = [62, 64, 72];
const PLACEHOLDER_TEXT: [u8; 3] = [190, 190, 196];

/// Height of one line of sheet text.
const LINE: u32 = font::LINE_HEIGHT * TEXT_SCALE;

/// Where everything on a contact sheet goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// Number of panels.
    pub panels: u32,
    /// Cells per row.
    pub columns: u32,
    /// Rows of cells.
    pub rows: u32,
    /// Width of a column: the widest render plus its frame, at least
    /// [`MIN_COLUMN_WIDTH`]; text wraps to it.
    pub column_width: u32,
    /// Size every render and heat map gets (the largest panel's).
    pub image_size: (u32, u32),
    /// Lines of title and notes above each render (the most any panel has).
    pub header_lines: u32,
    /// Lines of caption under each heat map (the most any panel has).
    pub caption_lines: u32,
    /// Lines of legend text under the ramp bar.
    pub legend_lines: u32,
    /// Width of the sheet.
    pub width: u32,
    /// Height of the sheet.
    pub height: u32,
}

impl Layout {
    /// The geometry for `panels` cells of `image_size` renders with the
    /// given line counts. Columns are balanced: 6 panels are 2 rows of 3,
    /// not 5 and 1.
    pub fn new(
        panels: u32,
        image_size: (u32, u32),
        header_lines: u32,
        caption_lines: u32,
        legend_lines: u32,
    ) -> Self {
        let rows = panels.max(1).div_ceil(MAX_COLUMNS);
        let columns = panels.max(1).div_ceil(rows);
        let column_width = (image_size.0 + 2).max(MIN_COLUMN_WIDTH);
        let mut layout = Self {
            panels,
            columns,
            rows,
            column_width,
            image_size,
            header_lines,
            caption_lines,
            legend_lines,
            width: 2 * MARGIN + columns * column_width + (columns - 1) * COLUMN_GAP,
            height: 0,
        };
        let (_, legend_y) = layout.legend_origin();
        layout.height = legend_y + LEGEND_BAR_HEIGHT + PAD + legend_lines * LINE + MARGIN;
        layout
    }

    /// Height of one row of cells.
    pub fn cell_height(&self) -> u32 {
        self.header_lines * LINE + PAD + 2 * (self.image_size.1 + 2) + PAD + PAD + self.caption_lines * LINE
    }

    /// Top-left corner of cell `i` (the first line of its title).
    pub fn cell_origin(&self, i: u32) -> (u32, u32) {
        let (col, row) = (i % self.columns, i / self.columns);
        (
            MARGIN + col * (self.column_width + COLUMN_GAP),
            MARGIN + row * (self.cell_height() + ROW_GAP),
        )
    }

    /// Top-left pixel of cell `i`'s render (its frame is one pixel outside).
    pub fn render_origin(&self, i: u32) -> (u32, u32) {
        let (x, y) = self.cell_origin(i);
        (x + 1, y + self.header_lines * LINE + PAD + 1)
    }

    /// Top-left pixel of cell `i`'s heat map (its frame is one pixel outside).
    pub fn heat_origin(&self, i: u32) -> (u32, u32) {
        let (x, y) = self.render_origin(i);
        (x, y + self.image_size.1 + 2 + PAD)
    }

    /// Top-left corner of cell `i`'s caption under the heat map.
    pub fn caption_origin(&self, i: u32) -> (u32, u32) {
        let (x, y) = self.heat_origin(i);
        (x - 1, y + self.image_size.1 + 1 + PAD)
    }

    /// Top-left corner of the legend's ramp bar.
    pub fn legend_origin(&self) -> (u32, u32) {
        (
            MARGIN,
            MARGIN + self.rows * self.cell_height() + self.rows * ROW_GAP,
        )
    }

    /// Width the legend's text may take: the sheet's inside the margins.
    pub fn legend_text_width(&self) -> u32 {
        self.width - 2 * MARGIN
    }
}

/// What a cell shows under its heat map.
enum Compared {
    Reference,
    Measured(Difference),
    /// This panel or the reference was refused; the text says which.
    Nothing(&'static str),
}

impl Compared {
    fn caption(&self) -> String {
        match self {
            Self::Reference => "reference".to_owned(),
            Self::Measured(d) => d.caption(),
            Self::Nothing(why) => (*why).to_owned(),
        }
    }
}

/// Draws `panels` side by side: the first is the reference every other
/// one's heat map is measured against. Every rendered panel must be the
/// reference's size; refused panels get a placeholder.
pub fn contact_sheet(panels: &[Panel]) -> Result<SheetImage, SheetError> {
    let reference = panels.first().ok_or(SheetError::NoPanels)?;
    for panel in panels.iter().filter(|p| p.rgba8.is_some()) {
        panel.pixels()?;
    }
    let compared = panels
        .iter()
        .enumerate()
        .map(|(i, panel)| match (i, &reference.rgba8, &panel.rgba8) {
            (0, ..) => Ok(Compared::Reference),
            (_, _, None) => Ok(Compared::Nothing("no image to compare")),
            (_, None, Some(_)) => Ok(Compared::Nothing("no reference image")),
            (_, Some(_), Some(_)) => difference(reference, panel).map(Compared::Measured),
        })
        .collect::<Result<Vec<_>, _>>()?;

    let image_size = (
        panels.iter().map(|p| p.width).max().unwrap_or(0),
        panels.iter().map(|p| p.height).max().unwrap_or(0),
    );
    let probe = Layout::new(panels.len() as u32, image_size, 0, 0, 0);
    let text_width = probe.column_width;
    let headers: Vec<Vec<String>> = panels.iter().map(|p| header(p, text_width)).collect();
    let captions: Vec<Vec<String>> = compared
        .iter()
        .map(|c| wrap(&c.caption(), text_width, TEXT_SCALE))
        .collect();
    let legend = wrap(heatmap::LEGEND, probe.legend_text_width(), TEXT_SCALE);
    let layout = Layout::new(
        panels.len() as u32,
        image_size,
        headers.iter().map(Vec::len).max().unwrap_or(0) as u32,
        captions.iter().map(Vec::len).max().unwrap_or(0) as u32,
        legend.len() as u32,
    );

    let mut sheet = SheetImage::new(layout.width, layout.height, BACKGROUND);
    for (i, panel) in panels.iter().enumerate() {
        let i = i as u32;
        let (x, y) = layout.cell_origin(i);
        for (n, line) in headers[i as usize].iter().enumerate() {
            let colour = match (n, &panel.rgba8) {
                (0, _) => TITLE,
                (_, None) => REFUSED_NOTE,
                _ => NOTE,
            };
            draw_text(&mut sheet, x, y + n as u32 * LINE, TEXT_SCALE, colour, line);
        }
        let (rx, ry) = layout.render_origin(i);
        sheet.frame(rx, ry, panel.width, panel.height, IMAGE_FRAME);
        match &panel.rgba8 {
            Some(rgba8) => sheet.blit_rgb(rx, ry, panel.width, panel.height, rgba8),
            None => placeholder(&mut sheet, (rx, ry), (panel.width, panel.height), "refused"),
        }
        let (hx, hy) = layout.heat_origin(i);
        sheet.frame(hx, hy, panel.width, panel.height, IMAGE_FRAME);
        match &compared[i as usize] {
            Compared::Measured(d) => {
                let heat = d.heat_map();
                sheet.blit_rgb(hx, hy, heat.width, heat.height, &heat.rgba8);
            }
            Compared::Reference => {
                placeholder(&mut sheet, (hx, hy), (panel.width, panel.height), "reference")
            }
            Compared::Nothing(_) => {
                placeholder(&mut sheet, (hx, hy), (panel.width, panel.height), "no image")
            }
        }
        let (cx, cy) = layout.caption_origin(i);
        for (n, line) in captions[i as usize].iter().enumerate() {
            draw_text(&mut sheet, cx, cy + n as u32 * LINE, TEXT_SCALE, CAPTION, line);
        }
    }
    draw_legend(&mut sheet, &layout, &legend);
    Ok(sheet)
}

/// A panel's title and notes, wrapped to `width`.
fn header(panel: &Panel, width: u32) -> Vec<String> {
    std::iter::once(&panel.title)
        .chain(&panel.lines)
        .flat_map(|text| wrap(text, width, TEXT_SCALE))
        .collect()
}

/// A neutral striped box with `word` in its middle, where an image is not.
fn placeholder(sheet: &mut SheetImage, (x, y): (u32, u32), (w, h): (u32, u32), word: &str) {
    for yy in 0..h {
        for xx in 0..w {
            let stripe = (xx + yy) % 16 < 4;
            sheet.set_pixel(
                x + xx,
                y + yy,
                if stripe { PLACEHOLDER_STRIPE } else { PLACEHOLDER },
            );
        }
    }
    // The sheet's text size where the word fits, else the font's own.
    let fits = |scale| font::text_width(word, scale) + 2 * scale <= w && font::GLYPH_HEIGHT * scale <= h;
    if let Some(scale) = [TEXT_SCALE, 1].into_iter().find(|&s| fits(s)) {
        let (text_w, text_h) = (font::text_width(word, scale), font::GLYPH_HEIGHT * scale);
        let (tx, ty) = (x + (w - text_w) / 2, y + (h - text_h) / 2);
        sheet.fill_rect(
            tx.saturating_sub(scale),
            ty,
            text_w + 2 * scale,
            text_h,
            PLACEHOLDER,
        );
        draw_text(sheet, tx, ty, scale, PLACEHOLDER_TEXT, word);
    }
}

/// The ramp bar with its ends labelled, then the legend text.
fn draw_legend(sheet: &mut SheetImage, layout: &Layout, legend: &[String]) {
    let (x, y) = layout.legend_origin();
    let bar_w = LEGEND_BAR_WIDTH.min(layout.legend_text_width());
    for i in 0..bar_w {
        let colour = heatmap::ramp(f64::from(i) / f64::from((bar_w - 1).max(1)));
        sheet.fill_rect(x + i, y, 1, LEGEND_BAR_HEIGHT, colour);
    }
    let label_y = y + (LEGEND_BAR_HEIGHT.saturating_sub(font::GLYPH_HEIGHT * TEXT_SCALE)) / 2;
    draw_text(sheet, x + bar_w + PAD, label_y, TEXT_SCALE, CAPTION, "0 .. max");
    for (n, line) in legend.iter().enumerate() {
        draw_text(
            sheet,
            x,
            y + LEGEND_BAR_HEIGHT + PAD + n as u32 * LINE,
            TEXT_SCALE,
            NOTE,
            line,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(title: &str, w: u32, h: u32, rgb: [u8; 3]) -> Panel {
        Panel::rendered(
            title,
            vec!["2 passes".into()],
            w,
            h,
            [rgb[0], rgb[1], rgb[2], 255].repeat((w * h) as usize),
        )
    }

    #[test]
    fn columns_are_at_most_five_and_balanced() {
        let grid = |n| {
            let l = Layout::new(n, (64, 64), 1, 1, 1);
            (l.columns, l.rows)
        };
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(3), (3, 1));
        assert_eq!(grid(5), (5, 1));
        assert_eq!(grid(6), (3, 2));
        assert_eq!(grid(14), (5, 3));
    }

    #[test]
    fn sheet_size_follows_the_layout() {
        // Three 64×48 renders, two header lines, one caption, one legend line.
        let l = Layout::new(3, (64, 48), 2, 1, 1);
        assert_eq!(
            l.column_width, 312,
            "a 66-pixel framed render is narrower than the minimum"
        );
        assert_eq!(l.width, 24 + 3 * 312 + 2 * 24 + 24);
        // cell: 2·22 header + 8 + 2·(48+2) render and heat map + 8 + 8 + 22 caption
        assert_eq!(l.cell_height(), 44 + 8 + 100 + 16 + 22);
        // margin, one row, row gap, bar, pad, one legend line, margin
        assert_eq!(l.height, 24 + 190 + 36 + 16 + 8 + 22 + 24);
        assert_eq!(l.cell_origin(2), (24 + 2 * 336, 24));
        assert_eq!(l.render_origin(1), (24 + 336 + 1, 24 + 44 + 8 + 1));
        assert_eq!(l.heat_origin(1), (24 + 336 + 1, 24 + 44 + 8 + 1 + 50 + 8));
    }

    #[test]
    fn a_wide_render_widens_the_column_and_rows_stack() {
        let l = Layout::new(7, (400, 300), 1, 1, 1);
        assert_eq!((l.columns, l.rows, l.column_width), (4, 2, 402));
        assert_eq!(l.cell_origin(4), (24, 24 + l.cell_height() + 36));
    }

    #[test]
    fn sheet_holds_renders_and_heat_maps_where_the_layout_says() {
        let panels = [
            solid("reference", 32, 16, [200, 100, 50]),
            solid("same", 32, 16, [200, 100, 50]),
            solid("off", 32, 16, [200, 117, 50]),
        ];
        let sheet = contact_sheet(&panels).unwrap();
        let layout = Layout::new(3, (32, 16), 2, 1, 1);
        assert_eq!(sheet.width, layout.width);
        for i in 0..3 {
            let (rx, ry) = layout.render_origin(i);
            let rgb = if i == 2 {
                [200, 117, 50, 255]
            } else {
                [200, 100, 50, 255]
            };
            assert_eq!(sheet.pixel(rx, ry), rgb, "render {i}");
            assert_eq!(sheet.pixel(rx + 31, ry + 15), rgb, "render {i}");
            assert_eq!(sheet.pixel(rx - 1, ry - 1), [96, 98, 108, 255], "frame {i}");
        }
        let (hx, hy) = layout.heat_origin(1);
        assert_eq!(sheet.pixel(hx + 5, hy + 5), [0, 0, 0, 255], "identical: black");
        let (hx, hy) = layout.heat_origin(2);
        assert_eq!(
            sheet.pixel(hx + 5, hy + 5),
            [255, 255, 255, 255],
            "uniform difference: all at max"
        );
    }

    #[test]
    fn sheet_height_grows_with_wrapped_text() {
        let short = contact_sheet(&[solid("a", 8, 8, [0; 3])]).unwrap();
        let mut long = solid("a", 8, 8, [0; 3]);
        long.lines.push("x ".repeat(60));
        let long = contact_sheet(&[long]).unwrap();
        // 312 pixels hold 26 characters: 13 "x" and their spaces, so 60 take 5 lines.
        assert_eq!(long.height - short.height, 5 * 22);
    }

    #[test]
    fn refused_panels_get_placeholders_and_no_difference() {
        let panels = [
            solid("reference", 64, 40, [10, 20, 30]),
            Panel::refused(
                "Rage 128",
                vec!["refused: D3DERR_UNSUPPORTEDCOLOROPERATION".into()],
                64,
                40,
            ),
        ];
        let sheet = contact_sheet(&panels).unwrap();
        // Header: "Rage 128", "refused: D3DERR_", "UNSUPPORTEDCOLOROPERATION".
        let layout = Layout::new(2, (64, 40), 3, 1, 1);
        let (rx, ry) = layout.render_origin(1);
        assert_eq!(
            sheet.pixel(rx + 4, ry),
            [50, 52, 58, 255],
            "placeholder background"
        );
        assert_eq!(sheet.pixel(rx, ry), [62, 64, 72, 255], "placeholder stripe");
    }

    #[test]
    fn a_refused_reference_leaves_every_heat_map_empty() {
        let panels = [
            Panel::refused("ref", vec![], 16, 16),
            solid("a", 16, 16, [255; 3]),
        ];
        let sheet = contact_sheet(&panels).unwrap();
        let layout = Layout::new(2, (16, 16), 2, 1, 1);
        let (hx, hy) = layout.heat_origin(1);
        assert_eq!(
            sheet.pixel(hx + 4, hy),
            [50, 52, 58, 255],
            "placeholder, not a heat map"
        );
    }

    #[test]
    fn mismatched_renders_are_an_error() {
        let panels = [solid("reference", 8, 8, [0; 3]), solid("small", 4, 4, [0; 3])];
        assert!(matches!(
            contact_sheet(&panels),
            Err(SheetError::SizeMismatch { .. })
        ));
        assert_eq!(contact_sheet(&[]), Err(SheetError::NoPanels));
    }

    #[test]
    fn text_is_drawn_in_the_header() {
        let sheet = contact_sheet(&[solid("I", 8, 8, [0; 3])]).unwrap();
        // 'I' has ink in font column 1 of row 0: image pixels (2..4, 0..2) of the cell.
        assert_eq!(sheet.pixel(MARGIN + 2, MARGIN), [236, 236, 236, 255]);
        assert_eq!(sheet.pixel(MARGIN, MARGIN), [24, 26, 30, 255]);
    }
}
