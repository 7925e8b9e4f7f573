//! A labelled scatter plot drawn on a [`SheetImage`] with the sheet's
//! bitmap font: `texstage bench --plot`, cost (x, optionally log scale)
//! against error (y), one point per measured row.
//!
//! Drawn here rather than with the `plotters` crate: plotters 0.3.7
//! without its `ttf` or `ab_glyph` feature uses the stub font of
//! `src/style/font/naive.rs`, whose `FontData::draw` is the default of
//! `src/style/font/mod.rs` and panics ("The font implementation is unable
//! to draw text"); `ttf` loads system fonts through font-kit (fontconfig,
//! FreeType), and `ab_glyph` needs a font file registered at run time
//! (`register_font`); the CI image has no fonts and the repository ships none. The
//! sheet's font needs nothing.

use super::font::{draw_text, text_width, LINE_HEIGHT};
use super::SheetImage;

/// A point's marker shape (one per precision tier in `bench`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// A filled disc.
    Disc,
    /// A filled square.
    Square,
    /// A filled upward triangle.
    Triangle,
    /// A filled diamond.
    Diamond,
}

impl Marker {
    /// The `n`-th marker, cycling.
    pub fn nth(n: usize) -> Self {
        [Marker::Disc, Marker::Square, Marker::Triangle, Marker::Diamond][n % 4]
    }

    fn covers(self, dx: i32, dy: i32, r: i32) -> bool {
        match self {
            Marker::Disc => dx * dx + dy * dy <= r * r,
            Marker::Square => dx.abs() < r && dy.abs() < r,
            Marker::Triangle => dy >= -r && dy <= r && 2 * dx.abs() <= dy + r,
            Marker::Diamond => dx.abs() + dy.abs() <= r + 1,
        }
    }
}

/// One plotted point.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotPoint {
    /// Position on the x axis (must be > 0 on a log axis).
    pub x: f64,
    /// Position on the y axis.
    pub y: f64,
    /// The text drawn beside it.
    pub label: String,
    /// Its colour: an index into [`ScatterPlot::series`].
    pub series: usize,
    /// Its shape: an index into [`ScatterPlot::markers`].
    pub marker: usize,
}

/// What to draw.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScatterPlot {
    /// The line above the plot.
    pub title: String,
    /// Under the x axis.
    pub x_label: String,
    /// Above the y axis.
    pub y_label: String,
    /// Log scale on x.
    pub log_x: bool,
    /// Log scale on y (a point at or below 0 sits on the x axis).
    pub log_y: bool,
    /// The legend's colour entries, in colour order.
    pub series: Vec<String>,
    /// The legend's marker entries, in [`Marker::nth`] order.
    pub markers: Vec<String>,
    /// The points.
    pub points: Vec<PlotPoint>,
}

/// Width of the plot image.
pub const WIDTH: u32 = 1200;
/// Height of the plot image.
pub const HEIGHT: u32 = 800;

const SCALE: u32 = 2;
const LABEL_SCALE: u32 = 2;
const LEFT: u32 = 120;
const RIGHT: u32 = 330;
const TOP: u32 = 100;
const BOTTOM: u32 = 90;
const INK: [u8; 3] = [20, 20, 20];
const GRID: [u8; 3] = [222, 222, 222];
const PAPER: [u8; 3] = [255, 255, 255];
const RADIUS: i32 = 6;
const LEADER: [u8; 3] = [150, 150, 150];

/// Distinct colours for series, dark enough to read on white.
const PALETTE: [[u8; 3]; 8] = [
    [31, 119, 180],
    [214, 39, 40],
    [44, 160, 44],
    [148, 103, 189],
    [255, 127, 14],
    [140, 86, 75],
    [227, 119, 194],
    [23, 190, 207],
];

/// The colour of series `n`.
pub fn series_colour(n: usize) -> [u8; 3] {
    PALETTE[n % PALETTE.len()]
}

/// An axis: its range and ticks, linear or log.
struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
    ticks: Vec<f64>,
}

impl Axis {
    fn linear(min: f64, max: f64) -> Self {
        let (min, max) = if max > min { (min, max) } else { (min, min + 1.0) };
        let step = nice_step((max - min) / 5.0);
        let lo = (min / step).floor() * step;
        let hi = (max / step).ceil() * step;
        let ticks = (0..=((hi - lo) / step).round() as i64)
            .map(|i| lo + i as f64 * step)
            .collect();
        Self {
            lo,
            hi,
            log: false,
            ticks,
        }
    }

    fn log(min: f64, max: f64) -> Self {
        let min = min.max(1e-9);
        let max = max.max(min);
        let (lo, hi) = (min / 1.3, max * 1.3);
        let mut ticks = Vec::new();
        for mantissas in [
            &[1.0][..],
            &[1.0, 2.0, 5.0],
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
        ] {
            ticks.clear();
            for e in (lo.log10().floor() as i32)..=(hi.log10().ceil() as i32) {
                for m in mantissas {
                    let t = m * 10f64.powi(e);
                    if t >= lo && t <= hi {
                        ticks.push(t);
                    }
                }
            }
            if ticks.len() >= 3 {
                break;
            }
        }
        Self {
            lo,
            hi,
            log: true,
            ticks,
        }
    }

    /// `v`'s place along the axis, 0 at `lo` to 1 at `hi` (clamped).
    fn unit(&self, v: f64) -> f64 {
        let u = if self.log {
            (v.max(1e-9).ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        u.clamp(0.0, 1.0)
    }
}

/// 1, 2 or 5 × 10^k at or above `raw`.
fn nice_step(raw: f64) -> f64 {
    let raw = if raw > 0.0 { raw } else { 1.0 };
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw * 0.999)
        .unwrap_or(10.0 * p)
}

/// A tick's text: as few decimals as tell the ticks apart.
fn tick_text(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}").trim_end_matches(".0").to_string()
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// A one-pixel line from `a` to `b` (Bresenham).
fn draw_line(image: &mut SheetImage, a: (u32, u32), b: (u32, u32), colour: [u8; 3]) {
    let (mut x, mut y) = (a.0 as i64, a.1 as i64);
    let (x1, y1) = (b.0 as i64, b.1 as i64);
    let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
    let (sx, sy) = (if x < x1 { 1 } else { -1 }, if y < y1 { 1 } else { -1 });
    let mut err = dx + dy;
    loop {
        image.set_pixel(x as u32, y as u32, colour);
        if x == x1 && y == y1 {
            break;
        }
        let e2 = 2 * err;
        if e2 >= dy {
            err += dy;
            x += sx;
        }
        if e2 <= dx {
            err += dx;
            y += sy;
        }
    }
}

fn fill_marker(image: &mut SheetImage, marker: Marker, cx: i32, cy: i32, r: i32, colour: [u8; 3]) {
    for dy in -r - 1..=r + 1 {
        for dx in -r - 1..=r + 1 {
            if marker.covers(dx, dy, r) && cx + dx >= 0 && cy + dy >= 0 {
                image.set_pixel((cx + dx) as u32, (cy + dy) as u32, colour);
            }
        }
    }
}

/// Draws `plot` as a [`WIDTH`] × [`HEIGHT`] image.
pub fn draw(plot: &ScatterPlot) -> SheetImage {
    let mut image = SheetImage::new(WIDTH, HEIGHT, PAPER);
    let (pw, ph) = (WIDTH - LEFT - RIGHT, HEIGHT - TOP - BOTTOM);
    let finite: Vec<&PlotPoint> = plot
        .points
        .iter()
        .filter(|p| p.x.is_finite() && p.y.is_finite() && (!plot.log_x || p.x > 0.0))
        .collect();
    let fold = |f: fn(&PlotPoint) -> f64, init: f64, pick: fn(f64, f64) -> f64| {
        finite.iter().map(|p| f(p)).fold(init, pick)
    };
    let (xmin, xmax) = (
        fold(|p| p.x, f64::INFINITY, f64::min),
        fold(|p| p.x, 0.0, f64::max),
    );
    let ymax = fold(|p| p.y, 0.0, f64::max);
    let ymin_positive = finite
        .iter()
        .map(|p| p.y)
        .filter(|y| *y > 0.0)
        .fold(f64::INFINITY, f64::min);
    let (xmin, xmax) = if finite.is_empty() {
        (1.0, 10.0)
    } else {
        (xmin, xmax)
    };
    let x_axis = if plot.log_x {
        Axis::log(xmin, xmax)
    } else {
        Axis::linear(xmin.min(0.0), xmax * 1.1)
    };
    let y_axis = if plot.log_y && ymin_positive.is_finite() {
        Axis::log(ymin_positive, ymax)
    } else {
        Axis::linear(0.0, if ymax > 0.0 { ymax * 1.15 } else { 1.0 })
    };
    let px = |v: f64| LEFT as f64 + x_axis.unit(v) * f64::from(pw);
    let py = |v: f64| f64::from(TOP + ph) - y_axis.unit(v) * f64::from(ph);

    draw_text(&mut image, LEFT, 16, SCALE, INK, &plot.title);
    let y_label = if plot.log_y && y_axis.log {
        format!("{} (log scale)", plot.y_label)
    } else {
        plot.y_label.clone()
    };
    draw_text(&mut image, 16, TOP - 46, SCALE, INK, &y_label);
    let char_h = LINE_HEIGHT * SCALE;
    // Grid and ticks.
    for &t in &y_axis.ticks {
        let y = py(t).round() as u32;
        image.fill_rect(LEFT, y, pw, 1, GRID);
        image.fill_rect(LEFT - 8, y, 8, 1, INK);
        let text = tick_text(t);
        let w = text_width(&text, SCALE);
        draw_text(
            &mut image,
            LEFT - 14 - w,
            y.saturating_sub(char_h / 2 - 2),
            SCALE,
            INK,
            &text,
        );
    }
    for &t in &x_axis.ticks {
        let x = px(t).round() as u32;
        image.fill_rect(x, TOP, 1, ph, GRID);
        image.fill_rect(x, TOP + ph, 1, 8, INK);
        let text = tick_text(t);
        let w = text_width(&text, SCALE);
        draw_text(
            &mut image,
            x.saturating_sub(w / 2),
            TOP + ph + 14,
            SCALE,
            INK,
            &text,
        );
    }
    let x_label = if plot.log_x {
        format!("{} (log scale)", plot.x_label)
    } else {
        plot.x_label.clone()
    };
    let w = text_width(&x_label, SCALE);
    draw_text(
        &mut image,
        LEFT + pw / 2 - w.min(pw) / 2,
        TOP + ph + 50,
        SCALE,
        INK,
        &x_label,
    );
    // Axes over the grid.
    image.fill_rect(LEFT, TOP, 2, ph + 1, INK);
    image.fill_rect(LEFT, TOP + ph, pw, 2, INK);

    // Points, then labels beside them, each moved down past the markers
    // and earlier labels it would overlap.
    let mut placed: Vec<(u32, u32, u32, u32)> = Vec::new();
    for p in &finite {
        let (x, y) = (px(p.x).round() as i32, py(p.y).round() as i32);
        let r = RADIUS as u32 + 1;
        placed.push((
            (x as u32).saturating_sub(r),
            (y as u32).saturating_sub(r),
            2 * r + 1,
            2 * r + 1,
        ));
        fill_marker(&mut image, Marker::nth(p.marker), x, y, RADIUS + 1, INK);
        fill_marker(
            &mut image,
            Marker::nth(p.marker),
            x,
            y,
            RADIUS,
            series_colour(p.series),
        );
    }
    for p in &finite {
        let (x, y) = (px(p.x).round() as u32, py(p.y).round() as u32);
        let w = text_width(&p.label, LABEL_SCALE);
        let h = LINE_HEIGHT * LABEL_SCALE;
        let gap = RADIUS as u32 + 4;
        // Right of the point, left of it, then above or below on either
        // side, then further down on the right: the first place free of
        // markers, earlier labels and the legend. A label away from its
        // point gets a leader line.
        let right = x + gap;
        let left = x.saturating_sub(gap + w);
        let middle = y.saturating_sub(h / 2);
        let mut candidates = vec![(right, middle), (left, middle)];
        for k in 1..=12 {
            let up = middle.saturating_sub(k * h);
            let down = middle + k * h;
            candidates.extend([(right, up), (right, down), (left, up), (left, down)]);
        }
        let free = |&(lx, ly): &(u32, u32)| {
            lx >= LEFT
                && lx + w <= LEFT + pw + 30
                && ly >= TOP.saturating_sub(h)
                && ly + h <= TOP + ph
                && !placed
                    .iter()
                    .any(|&(ax, ay, aw, ah)| lx < ax + aw && ax < lx + w && ly < ay + ah && ay < ly + h)
        };
        let (lx, ly) = candidates.iter().copied().find(free).unwrap_or((right, middle));
        if ly != middle {
            let end_x = if lx >= x { lx } else { lx + w };
            draw_line(&mut image, (x, y), (end_x, ly + h / 2), LEADER);
        }
        placed.push((lx, ly, w, h));
        draw_text(&mut image, lx, ly, LABEL_SCALE, series_colour(p.series), &p.label);
    }

    // Legend: colours, then markers.
    let lx = LEFT + pw + 40;
    let mut ly = TOP;
    for (n, name) in plot.series.iter().enumerate() {
        fill_marker(
            &mut image,
            Marker::Square,
            (lx + 8) as i32,
            (ly + char_h / 2 - 2) as i32,
            RADIUS,
            series_colour(n),
        );
        draw_text(&mut image, lx + 24, ly, SCALE, INK, name);
        ly += char_h + 6;
    }
    ly += char_h;
    for (n, name) in plot.markers.iter().enumerate() {
        fill_marker(
            &mut image,
            Marker::nth(n),
            (lx + 8) as i32,
            (ly + char_h / 2 - 2) as i32,
            RADIUS,
            INK,
        );
        draw_text(&mut image, lx + 24, ly, SCALE, INK, name);
        ly += char_h + 6;
    }
    image
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(x: f64, y: f64, series: usize) -> PlotPoint {
        PlotPoint {
            x,
            y,
            label: format!("p{series}"),
            series,
            marker: 0,
        }
    }

    #[test]
    fn nice_steps_and_tick_text() {
        assert_eq!(nice_step(0.07), 0.1);
        assert_eq!(nice_step(0.3), 0.5);
        assert_eq!(nice_step(1.0), 1.0);
        assert_eq!(nice_step(13.0), 20.0);
        assert_eq!(tick_text(0.25), "0.25");
        assert_eq!(tick_text(2.0), "2");
        assert_eq!(tick_text(20.0), "20");
    }

    #[test]
    fn log_axis_ticks_fall_inside_and_span_the_points() {
        let a = Axis::log(6.0, 10.0);
        assert!(a.lo < 6.0 && a.hi > 10.0);
        assert!(a.ticks.len() >= 3, "{:?}", a.ticks);
        assert!(a.ticks.iter().all(|t| *t >= a.lo && *t <= a.hi));
        assert!((a.unit(a.lo)).abs() < 1e-12 && (a.unit(a.hi) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn each_point_is_drawn_in_its_series_colour_where_it_lies() {
        let plot = ScatterPlot {
            log_x: true,
            series: vec!["a".into(), "b".into()],
            markers: vec!["fast".into()],
            points: vec![point(2.0, 0.1, 0), point(20.0, 0.4, 1)],
            ..Default::default()
        };
        let image = draw(&plot);
        assert_eq!((image.width, image.height), (WIDTH, HEIGHT));
        let x_axis = Axis::log(2.0, 20.0);
        let y_axis = Axis::linear(0.0, 0.4 * 1.15);
        let (pw, ph) = (f64::from(WIDTH - LEFT - RIGHT), f64::from(HEIGHT - TOP - BOTTOM));
        for p in &plot.points {
            let x = (f64::from(LEFT) + x_axis.unit(p.x) * pw).round() as u32;
            let y = (f64::from(TOP) + ph - y_axis.unit(p.y) * ph).round() as u32;
            let [r, g, b, _] = image.pixel(x, y);
            assert_eq!([r, g, b], series_colour(p.series), "point at {x},{y}");
        }
        // The larger cost is further right, the larger error higher up.
        assert!(x_axis.unit(20.0) > x_axis.unit(2.0));
    }
}
