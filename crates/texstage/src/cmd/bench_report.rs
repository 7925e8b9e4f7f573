//! What `texstage bench` reports per scene × profile × tier × shader-kind row: the
//! markdown table on stdout, the JSON for tools (written by hand: one
//! object per row, no serialisation crate) and the points of the plot.

use std::fmt::Write as _;
use std::path::PathBuf;

use texstage::measure::ImageError;
use texstage::sheet::plot::{PlotPoint, ScatterPlot};

/// One error column group: an image against one reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ErrorSummary {
    pub compared: usize,
    pub max: f64,
    pub mean: f64,
    pub psnr_db: f64,
    pub differing_share: f64,
    pub over_one_share: f64,
}

impl From<&ImageError> for ErrorSummary {
    fn from(e: &ImageError) -> Self {
        Self {
            compared: e.compared,
            max: e.max,
            mean: e.mean,
            psnr_db: e.psnr_db(),
            differing_share: e.differing_share(),
            over_one_share: e.over_one_share(),
        }
    }
}

/// A row that was drawn and measured.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Measured {
    pub technique: String,
    pub passes: usize,
    pub size: [u32; 2],
    /// Wall time of the row's first `render_passes` call (one frame).
    pub first_frame_ms: f64,
    /// The first call built its pipeline (false: every pass's pipeline was
    /// already cached in this process, so no generation or compile ran).
    pub fresh_key: bool,
    pub compile_ms: f64,
    pub pipeline_ms: f64,
    pub ms_per_frame: f64,
    pub mpix_per_s: f64,
    pub vs_reference: ErrorSummary,
    pub vs_ideal: ErrorSummary,
    pub yardstick: Option<(String, f64)>,
}

/// Why a card refused a scene.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RefusedRow {
    /// One line per technique tried: its Direct3D error and missing cap.
    pub short: String,
    /// The whole located error with its help.
    pub full: String,
}

/// One scene × profile × tier.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BenchRow {
    pub scene: PathBuf,
    /// The profile's name; `None`: the scene as written.
    pub profile: Option<String>,
    pub tier: &'static str,
    /// The shader kind (`specialised`, `uber`).
    pub shaders: &'static str,
    /// The measurement, or why the card refused the scene.
    pub outcome: Result<Measured, RefusedRow>,
}

impl BenchRow {
    /// The profile column: its name, or "as written".
    pub fn profile_label(&self) -> &str {
        self.profile.as_deref().unwrap_or("as written")
    }

    /// The scene's file stem.
    pub fn scene_stem(&self) -> String {
        self.scene
            .file_stem()
            .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned())
    }
}

fn psnr_text(db: f64) -> String {
    if db.is_finite() {
        format!("{db:.1}")
    } else {
        "inf".into()
    }
}

fn error_cells(e: &ErrorSummary) -> String {
    format!(
        "{:.2} | {:.3} | {} | {:.2} %",
        e.max,
        e.mean,
        psnr_text(e.psnr_db),
        100.0 * e.differing_share
    )
}

/// The markdown table, header first; a `shaders` column after the tier
/// when `with_shaders` (the run measured a kind besides the specialised).
pub(crate) fn table(rows: &[BenchRow], frames: u32, with_yardstick: bool, with_shaders: bool) -> Vec<String> {
    let shaders = if with_shaders { " shaders |" } else { "" };
    let mut header = format!(
        "| scene | profile | tier |{shaders} draws | size | new setup to first frame ms | glslang ms | pipeline ms \
         | ms/frame (median of {frames}) | Mpix/s | vs reference: max /255 | mean /255 | PSNR dB | differing \
         | vs ideal: max /255 | mean /255 | PSNR dB | differing |"
    );
    let columns = 18 + usize::from(with_shaders) + if with_yardstick { 2 } else { 0 };
    if with_yardstick {
        header.push_str(" yardstick ms/frame | yardstick / texstage |");
    }
    let mut lines = vec![header, format!("|{}", "---|".repeat(columns))];
    for row in rows {
        let mut line = format!(
            "| {} | {} | {} | ",
            row.scene.display(),
            row.profile_label(),
            row.tier
        );
        if with_shaders {
            let _ = write!(line, "{} | ", row.shaders);
        }
        match &row.outcome {
            Ok(m) => {
                // A warm ubershader compiles nothing for a new setup: its
                // first frame is never a cached key's.
                let first = match (m.fresh_key, row.shaders) {
                    (true, _) => format!("{:.1}", m.first_frame_ms),
                    (false, "uber") => format!("{:.1} (nothing compiled)", m.first_frame_ms),
                    (false, _) => format!("{:.1} (cached key)", m.first_frame_ms),
                };
                let _ = write!(
                    line,
                    "{}, {} pass{} | {}x{} | {first} | {:.1} | {:.1} | {:.2} | {:.0} | {} | {} |",
                    m.technique,
                    m.passes,
                    if m.passes == 1 { "" } else { "es" },
                    m.size[0],
                    m.size[1],
                    m.compile_ms,
                    m.pipeline_ms,
                    m.ms_per_frame,
                    m.mpix_per_s,
                    error_cells(&m.vs_reference),
                    error_cells(&m.vs_ideal),
                );
                if with_yardstick {
                    match &m.yardstick {
                        Some((what, ms)) => {
                            let _ =
                                write!(line, " {ms:.2} ({what}) | {:.0} % |", 100.0 * ms / m.ms_per_frame);
                        }
                        None => line.push_str(" - | - |"),
                    }
                }
            }
            Err(why) => {
                let _ = write!(
                    line,
                    "refused: {} |{}",
                    why.short.replace('|', "/"),
                    " - |".repeat(columns - 4 - usize::from(with_shaders))
                );
            }
        }
        lines.push(line);
    }
    lines
}

/// `s` as a JSON string literal.
pub(crate) fn json_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if u32::from(c) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A JSON number; `null` for a non-finite value (an infinite PSNR).
fn json_number(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        "null".into()
    }
}

fn json_error(e: &ErrorSummary) -> String {
    format!(
        "{{\"compared\": {}, \"max\": {}, \"mean\": {}, \"psnr_db\": {}, \"differing_share\": {}, \"over_one_share\": {}}}",
        e.compared,
        json_number(e.max),
        json_number(e.mean),
        json_number(e.psnr_db),
        json_number(e.differing_share),
        json_number(e.over_one_share)
    )
}

fn json_row(row: &BenchRow) -> String {
    let profile = row
        .profile
        .as_deref()
        .map_or_else(|| "null".to_string(), json_string);
    let mut out = format!(
        "{{\"scene\": {}, \"profile\": {profile}, \"tier\": {}, \"shaders\": {}",
        json_string(&row.scene.display().to_string()),
        json_string(row.tier),
        json_string(row.shaders)
    );
    match &row.outcome {
        Ok(m) => {
            let yard = m.yardstick.as_ref().map_or_else(
                || "null".to_string(),
                |(what, ms)| {
                    format!(
                        "{{\"what\": {}, \"ms_per_frame\": {}}}",
                        json_string(what),
                        json_number(*ms)
                    )
                },
            );
            let _ = write!(
                out,
                ", \"refused\": null, \"technique\": {}, \"passes\": {}, \"width\": {}, \"height\": {}, \
                 \"first_frame_ms\": {}, \"fresh_key\": {}, \"compile_ms\": {}, \"pipeline_ms\": {}, \
                 \"ms_per_frame\": {}, \"mpix_per_s\": {}, \"vs_reference\": {}, \"vs_ideal\": {}, \"yardstick\": {yard}}}",
                json_string(&m.technique),
                m.passes,
                m.size[0],
                m.size[1],
                json_number(m.first_frame_ms),
                m.fresh_key,
                json_number(m.compile_ms),
                json_number(m.pipeline_ms),
                json_number(m.ms_per_frame),
                json_number(m.mpix_per_s),
                json_error(&m.vs_reference),
                json_error(&m.vs_ideal),
            );
        }
        Err(why) => {
            let _ = write!(
                out,
                ", \"refused\": {}, \"refused_detail\": {}}}",
                json_string(&why.short),
                json_string(&why.full)
            );
        }
    }
    out
}

/// What the run was made on, for the JSON's header fields.
pub(crate) struct RunInfo<'a> {
    pub device: &'a str,
    pub driver: &'a str,
    pub sampling: Option<&'a str>,
    pub frames: u32,
}

/// The whole JSON document: the run's device and frame count, then `rows`,
/// one object per row.
pub(crate) fn json(info: &RunInfo<'_>, rows: &[BenchRow]) -> String {
    let sampling = info.sampling.map_or_else(|| "null".to_string(), json_string);
    let mut out = format!(
        "{{\n  \"device\": {},\n  \"driver\": {},\n  \"sampling\": {sampling},\n  \"frames\": {},\n  \"ideal\": {},\n  \"rows\": [\n",
        json_string(info.device),
        json_string(info.driver),
        info.frames,
        json_string(IDEAL_NOTE),
    );
    for (i, row) in rows.iter().enumerate() {
        out.push_str("    ");
        out.push_str(&json_row(row));
        out.push_str(if i + 1 < rows.len() { ",\n" } else { "\n" });
    }
    out.push_str("  ]\n}\n");
    out
}

/// What "ideal" means in the report.
pub(crate) const IDEAL_NOTE: &str = "the CPU float reference of the scene as written (no profile: \
     its own technique, textures and an 8-bit target, no dither); today the float reference is the ideal";

/// The plot: ms/frame against mean error vs the ideal, one point per
/// measured row, a colour per profile and a marker per tier and shader
/// kind (the specialised kind's marker named by its tier alone).
pub(crate) fn plot(rows: &[BenchRow], frames: u32, title: String) -> ScatterPlot {
    let mut series: Vec<String> = Vec::new();
    let mut markers: Vec<String> = Vec::new();
    let mut points = Vec::new();
    for row in rows {
        let Ok(m) = &row.outcome else { continue };
        let index = |list: &mut Vec<String>, name: &str| {
            list.iter().position(|s| s == name).unwrap_or_else(|| {
                list.push(name.to_string());
                list.len() - 1
            })
        };
        let s = index(&mut series, row.profile_label());
        let marker = match row.shaders {
            "specialised" => row.tier.to_string(),
            kind => format!("{}, {kind}", row.tier),
        };
        let k = index(&mut markers, &marker);
        points.push(PlotPoint {
            x: m.ms_per_frame,
            y: m.vs_ideal.mean,
            label: format!("{} ({:.2})", row.scene_stem(), m.vs_ideal.mean),
            series: s,
            marker: k,
        });
    }
    // A log axis where the values span more than a factor of 4 (x) or 8 (y).
    let span = |v: &dyn Fn(&PlotPoint) -> f64| {
        let (lo, hi) = points
            .iter()
            .map(v)
            .filter(|x| *x > 0.0)
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
        hi / lo
    };
    ScatterPlot {
        title,
        x_label: format!("ms/frame (median of {frames})"),
        y_label: "mean error vs ideal (1/255)".into(),
        log_x: span(&|p| p.x) > 4.0,
        log_y: span(&|p| p.y) > 8.0,
        series,
        markers: markers.into_iter().map(|t| format!("tier {t}")).collect(),
        points,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(max: f64) -> ErrorSummary {
        ErrorSummary {
            compared: 4,
            max,
            mean: max / 2.0,
            psnr_db: f64::INFINITY,
            differing_share: 0.0,
            over_one_share: 0.0,
        }
    }

    fn rows() -> Vec<BenchRow> {
        vec![
            BenchRow {
                scene: "scenes/a \"q\".toml".into(),
                profile: None,
                tier: "fast",
                shaders: "specialised",
                outcome: Ok(Measured {
                    technique: "as written".into(),
                    passes: 1,
                    size: [8, 8],
                    first_frame_ms: 12.0,
                    fresh_key: true,
                    compile_ms: 6.0,
                    pipeline_ms: 3.0,
                    ms_per_frame: 0.5,
                    mpix_per_s: 0.128,
                    vs_reference: summary(0.5),
                    vs_ideal: summary(1.5),
                    yardstick: None,
                }),
            },
            BenchRow {
                scene: "scenes/b.toml".into(),
                profile: Some("riva_tnt2".into()),
                tier: "fast",
                shaders: "uber",
                outcome: Err(RefusedRow {
                    short: "D3DERR_UNSUPPORTEDCOLOROPERATION | x".into(),
                    full: "line one\nline \"two\"".into(),
                }),
            },
        ]
    }

    #[test]
    fn json_escapes_and_writes_null_for_an_infinite_psnr() {
        assert_eq!(json_string("a\"b\\c\n\u{1}"), "\"a\\\"b\\\\c\\n\\u0001\"");
        let info = RunInfo {
            device: "llvmpipe",
            driver: "Mesa",
            sampling: None,
            frames: 3,
        };
        let text = json(&info, &rows());
        assert!(text.contains("\"scene\": \"scenes/a \\\"q\\\".toml\""), "{text}");
        assert!(text.contains("\"psnr_db\": null"), "{text}");
        assert!(
            text.contains("\"profile\": null") && text.contains("\"profile\": \"riva_tnt2\""),
            "{text}"
        );
        assert!(
            text.contains(
                "\"refused\": \"D3DERR_UNSUPPORTEDCOLOROPERATION | x\", \"refused_detail\": \"line one\\nline \\\"two\\\"\"}"
            ),
            "{text}"
        );
        assert_eq!(text.matches("{\"scene\"").count(), 2);
    }

    #[test]
    fn table_rows_have_as_many_cells_as_the_header() {
        for with_shaders in [false, true] {
            let lines = table(&rows(), 3, true, with_shaders);
            let cells = |l: &str| l.matches('|').count();
            assert!(lines.iter().all(|l| cells(l) == cells(&lines[0])), "{lines:#?}");
            assert_eq!(lines[3].contains("| uber |"), with_shaders, "{}", lines[3]);
        }
        let lines = table(&rows(), 3, true, false);
        let cells = |l: &str| l.matches('|').count();
        assert!(lines.iter().all(|l| cells(l) == cells(&lines[0])), "{lines:#?}");
        assert!(lines[2].contains("| inf |"), "{}", lines[2]);
        assert!(
            lines[3].contains("refused: D3DERR_UNSUPPORTEDCOLOROPERATION / x"),
            "{}",
            lines[3]
        );
    }

    #[test]
    fn plot_has_a_point_per_measured_row() {
        let p = plot(&rows(), 3, "t".into());
        assert_eq!(p.points.len(), 1);
        assert_eq!(
            (p.series.clone(), p.markers.clone()),
            (vec!["as written".to_string()], vec!["tier fast".to_string()])
        );
        assert_eq!(p.points[0].y, 0.75);
    }
}
