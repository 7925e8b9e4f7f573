//! `texstage sweep`: the numerical extremes of issue 13, each a small scene
//! built from a swept parameter ([`cases`]), drawn on lavapipe at every
//! tier on the profiles it concerns, and measured twice: the GPU against
//! the CPU reference on the GPU's own interpolants (the tier's bound:
//! exact, identical bytes), and both against the case's ideal where it
//! has one (an f64 closed form, or the reference at a baseline parameter
//! the swept one cannot change in exact arithmetic). [`report`] writes the
//! tables and plots of `docs/extremes.md`.

pub mod cases;
mod defined;
mod frame_cases;
pub mod report;
mod stage_cases;
mod summary;

use texstage_model::profile::{self, Profile};
use texstage_model::scene::Scene;
use texstage_shadergen::TierKind;

use crate::accuracy::{covered, pass_references, walk_bands, AccuracyError};
use crate::card::{plan_on_card_at, CardError};
use crate::render::PreparedSetup;
use crate::Renderer;

/// What a case's numbers are measured against besides the reference.
#[derive(Debug, Clone, Copy)]
pub enum Ideal {
    /// No ideal: the maths is undefined there (a division by zero); only
    /// the GPU and the reference are compared.
    None,
    /// Every covered pixel's ideal colour, in 8-bit steps (f64), from the
    /// parameter.
    Uniform(fn(f64) -> [f64; 4]),
    /// The reference's own image at this parameter value, where the
    /// swept parameter cannot change the exact result (an integer offset
    /// under WRAP, a direction's length).
    Baseline(f64),
    /// Each pixel's ideal from the parameter and its centre in unit
    /// coordinates ((x + ½)/w, (y + ½)/h), top left (0, 0).
    Pixel(fn(f64, f64, f64) -> [f64; 4]),
}

/// One extreme: how it is built, swept and defined.
#[derive(Debug, Clone)]
pub struct Case {
    /// A short identifier (file names of its plot).
    pub name: &'static str,
    /// The heading in the report.
    pub title: &'static str,
    /// What the swept parameter is.
    pub parameter: &'static str,
    /// The values swept.
    pub values: Vec<f64>,
    /// Whether to plot the parameter on a log axis (|value|, 0 drawn at the smallest).
    pub log_x: bool,
    /// The profiles it is drawn on.
    pub profiles: &'static [&'static str],
    /// The defined behaviour, as the report states it.
    pub behaviour: &'static str,
    /// Where the behaviour comes from.
    pub source: &'static str,
    /// True where the behaviour is texstage's documented choice rather
    /// than what a period card did.
    pub choice: bool,
    /// The files of the scene at a parameter value: (name, contents),
    /// `scene.toml` among them.
    pub files: fn(f64) -> Vec<(&'static str, String)>,
    /// The ideal it is measured against.
    pub ideal: Ideal,
}

/// One measured draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The case's name.
    pub case: &'static str,
    /// The parameter's value.
    pub value: f64,
    /// The tier.
    pub tier: TierKind,
    /// The profile.
    pub profile: String,
    /// The measurement, or why there is none.
    pub outcome: Outcome,
}

/// What a draw measured.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The card or tier refuses the setup (the reason's first line).
    Refused(String),
    /// Drawn and measured.
    Measured(Measured),
}

/// The numbers of one draw, in 8-bit steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Pixels compared (covered by some pass).
    pub compared: usize,
    /// Largest channel difference between the GPU and the reference.
    pub gpu_vs_reference: u8,
    /// Channels (bytes) where they differ.
    pub differing_bytes: usize,
    /// Largest channel difference between the GPU and the reference on
    /// the CPU rasteriser's own interpolants (f64 from the vertices: what
    /// `check` and `render --compare` use), over pixels both cover.
    pub gpu_vs_cpu_raster: u8,
    /// Largest channel difference between the reference and the ideal.
    pub reference_vs_ideal: Option<f64>,
    /// Largest channel difference between the GPU and the ideal.
    pub gpu_vs_ideal: Option<f64>,
    /// The reference's colour at the centre pixel (what the behaviour gives).
    pub centre: [u8; 4],
}

/// Why the sweep could not run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// Writing a case's scene files.
    #[error("writing the scene of {case}: {source}")]
    Io {
        /// The case.
        case: &'static str,
        /// The error.
        source: std::io::Error,
    },
    /// A case's scene did not load.
    #[error("the scene of {case} at {value}: {message}")]
    Scene {
        /// The case.
        case: &'static str,
        /// The parameter.
        value: f64,
        /// The loader's error.
        message: String,
    },
    /// A profile a case names is not built in.
    #[error(transparent)]
    Profile(#[from] profile::ProfileError),
    /// Drawing failed.
    #[error("{case} at {value} on {profile} ({tier}): {message}")]
    Draw {
        /// The case.
        case: &'static str,
        /// The parameter.
        value: f64,
        /// The profile.
        profile: String,
        /// The tier.
        tier: &'static str,
        /// What failed.
        message: String,
    },
}

/// Draws every case at every value, tier and profile and measures it.
pub fn run(renderer: &mut Renderer, cases: &[Case]) -> Result<Vec<Row>, SweepError> {
    let mut rows = Vec::new();
    for case in cases {
        let profiles: Vec<Profile> = case
            .profiles
            .iter()
            .map(|p| profile::find(p))
            .collect::<Result<_, _>>()?;
        for p in &profiles {
            for tier in TierKind::ALL {
                let baseline = match case.ideal {
                    Ideal::Baseline(v) => draw_reference(renderer, case, v, p, tier)?,
                    _ => None,
                };
                for &value in &case.values {
                    let outcome = measure(renderer, case, value, p, tier, baseline.as_deref())?;
                    rows.push(Row {
                        case: case.name,
                        value,
                        tier,
                        profile: p.name.clone(),
                        outcome,
                    });
                }
            }
        }
    }
    Ok(rows)
}

/// A case's scene at `value`, loaded from its files in a fresh directory
/// (kept alive by the returned guard).
fn load(case: &Case, value: f64) -> Result<(tempfile::TempDir, Scene), SweepError> {
    let io = |source| SweepError::Io {
        case: case.name,
        source,
    };
    let dir = tempfile::tempdir().map_err(io)?;
    for (name, text) in (case.files)(value) {
        std::fs::write(dir.path().join(name), text).map_err(io)?;
    }
    let scene = Scene::load(&dir.path().join("scene.toml")).map_err(|e| SweepError::Scene {
        case: case.name,
        value,
        message: e.to_string(),
    })?;
    Ok((dir, scene))
}

type Pixels = Vec<Option<[u8; 4]>>;

/// The GPU's RGBA8 bytes, the reference's pixels on the GPU's
/// interpolants and on the CPU rasteriser's, the target's width.
type Drawn = (Vec<u8>, Pixels, Pixels, u32);

/// The GPU's bytes and the reference's (on the GPU's captured
/// interpolants) of `case` at `value`, or the refusal.
fn draw(
    renderer: &mut Renderer,
    case: &Case,
    value: f64,
    p: &Profile,
    tier: TierKind,
) -> Result<Result<Drawn, String>, SweepError> {
    let (dir, scene) = load(case, value)?;
    // A refusal names the scene's temporary folder: the report keeps the file names.
    let folder = format!("{}/", dir.path().display());
    let local = |s: String| first_line(&s).replace(&folder, "");
    let planned = match plan_on_card_at(&scene, p, tier) {
        Ok(d) => d,
        Err(CardError::Refused { refused, .. }) => {
            let why = refused
                .first()
                .map_or_else(|| "refused".to_string(), |(_, r)| local(r.to_string()));
            return Ok(Err(why));
        }
        Err(CardError::Exact(e)) => return Ok(Err(local(e.to_string()))),
        Err(e) => {
            return Err(SweepError::Draw {
                case: case.name,
                value,
                profile: p.name.clone(),
                tier: tier.name(),
                message: e.to_string(),
            })
        }
    };
    let fail = |message: String| SweepError::Draw {
        case: case.name,
        value,
        profile: p.name.clone(),
        tier: tier.name(),
        message,
    };
    let out = renderer
        .render_passes(&planned.scene, &planned.passes, 1)
        .map_err(|e| fail(e.to_string()))?;
    let (reference, cpu_raster) =
        reference_bytes(renderer, &planned.scene, &planned.passes).map_err(|e| fail(e.to_string()))?;
    Ok(Ok((out.rgba8, reference, cpu_raster, planned.scene.size[0])))
}

fn first_line(s: &str) -> String {
    s.lines().next().unwrap_or("").to_string()
}

fn draw_reference(
    renderer: &mut Renderer,
    case: &Case,
    value: f64,
    p: &Profile,
    tier: TierKind,
) -> Result<Option<Pixels>, SweepError> {
    Ok(draw(renderer, case, value, p, tier)?.ok().map(|(_, r, _, _)| r))
}

fn measure(
    renderer: &mut Renderer,
    case: &Case,
    value: f64,
    p: &Profile,
    tier: TierKind,
    baseline: Option<&[Option<[u8; 4]>]>,
) -> Result<Outcome, SweepError> {
    let (gpu, reference, cpu_raster, width) = match draw(renderer, case, value, p, tier)? {
        Ok(d) => d,
        Err(why) => return Ok(Outcome::Refused(why)),
    };
    let mut m = Measured {
        compared: 0,
        gpu_vs_reference: 0,
        differing_bytes: 0,
        gpu_vs_cpu_raster: 0,
        reference_vs_ideal: None,
        gpu_vs_ideal: None,
        centre: [0; 4],
    };
    let width = width as usize;
    let height = reference.len() / width.max(1);
    let centre = (height / 2) * width + width / 2;
    let ideal_at = |i: usize| -> Option<[f64; 4]> {
        match case.ideal {
            Ideal::None => None,
            Ideal::Uniform(f) => Some(f(value)),
            Ideal::Pixel(f) => {
                let (x, y) = ((i % width) as f64, (i / width) as f64);
                Some(f(value, (x + 0.5) / width as f64, (y + 0.5) / height as f64))
            }
            Ideal::Baseline(_) => baseline
                .and_then(|b| b.get(i).copied().flatten())
                .map(|b| b.map(f64::from)),
        }
    };
    for (i, r) in reference.iter().enumerate() {
        let Some(r) = r else { continue };
        let g: [u8; 4] = std::array::from_fn(|c| gpu[i * 4 + c]);
        m.compared += 1;
        for c in 0..4 {
            let d = g[c].abs_diff(r[c]);
            m.gpu_vs_reference = m.gpu_vs_reference.max(d);
            m.differing_bytes += usize::from(d > 0);
        }
        if let Some(ideal) = ideal_at(i) {
            let worst = |v: [u8; 4]| {
                (0..4)
                    .map(|c| (f64::from(v[c]) - ideal[c]).abs())
                    .fold(0.0, f64::max)
            };
            m.reference_vs_ideal = Some(m.reference_vs_ideal.unwrap_or(0.0).max(worst(*r)));
            m.gpu_vs_ideal = Some(m.gpu_vs_ideal.unwrap_or(0.0).max(worst(g)));
        }
    }
    for (i, r) in cpu_raster.iter().enumerate() {
        let Some(r) = r else { continue };
        for (c, &want) in r.iter().enumerate() {
            let g = gpu.get(i * 4 + c).copied().unwrap_or(0);
            m.gpu_vs_cpu_raster = m.gpu_vs_cpu_raster.max(g.abs_diff(want));
        }
    }
    m.centre = reference.get(centre).copied().flatten().unwrap_or([0; 4]);
    Ok(Outcome::Measured(m))
}

/// The reference's bytes of every pixel some pass covers, as an RGBA8
/// readback rounds them, walked twice over the same passes: on the GPU's
/// captured interpolants (every covered pixel, edges included), then on
/// the CPU rasteriser's own.
pub fn reference_bytes(
    renderer: &mut Renderer,
    scene: &Scene,
    passes: &[PreparedSetup],
) -> Result<(Pixels, Pixels), AccuracyError> {
    let refs = pass_references(scene, passes)?;
    let captured = refs
        .iter()
        .map(|r| r.captured_samples(renderer, scene))
        .collect::<Result<Vec<_>, _>>()?;
    let cpu: Vec<_> = refs.iter().map(|r| r.cpu_samples(scene)).collect();
    Ok((
        walk_bytes(scene, &refs, &captured)?,
        walk_bytes(scene, &refs, &cpu)?,
    ))
}

/// The reference's bytes of every covered pixel, each pass walked on its
/// `samples`.
fn walk_bytes(
    scene: &Scene,
    refs: &[crate::accuracy::PassReference<'_>],
    samples: &[Vec<Option<texstage_reference::frame::Sample>>],
) -> Result<Pixels, AccuracyError> {
    let width = scene.size[0] as usize;
    let mut out = Vec::with_capacity(width * scene.size[1] as usize);
    let band = |n: usize, rows: std::ops::Range<u32>| {
        let s = &samples[n];
        s[rows.start as usize * width..(rows.end as usize * width).min(s.len())].to_vec()
    };
    walk_bands(scene, refs, band, |frame, i, at| {
        if !covered(at) {
            out.push(None);
            return Ok(());
        }
        let value = frame.walk_samples(i, at)?.value;
        out.push(Some(value.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8)));
        Ok(())
    })?;
    Ok(out)
}
