//! How far the CPU reference's exact tier (docs/tiers.md, "exact") draws
//! shipped scenes from its float tier, on the same CPU-rasterised
//! interpolants: every pixel some pass covers and none samples within a
//! pixel of a triangle edge, each frame walked through the reference's
//! per-pass framebuffer ([`texstage_reference::frame::Frame`]), the two
//! images' bytes compared. No GPU is used.
//!
//! `cargo run -p texstage --example exact_distance [-- scene.toml ...]`
//! (default: dot3, emboss, embm and signed_chain), on the reference
//! profile (the scene as written) and on the RIVA TNT2, GeForce 256 and
//! Radeon 8500 (the technique each card draws).

use std::path::{Path, PathBuf};

use texstage::accuracy::pass_references;
use texstage::PreparedSetup;
use texstage_model::profile::{find, Profile};
use texstage_model::scene::Scene;
use texstage_reference::frame::{Frame, PassInput};
use texstage_reference::{ArithTier, ExactParams};
use texstage_shadergen::TierKind;

/// Byte distance of the exact image from the float image.
#[derive(Debug, Default)]
struct Distance {
    compared: usize,
    /// Largest per-channel difference, in 8-bit steps.
    max: u8,
    /// Sum of each pixel's largest channel difference.
    sum: u64,
    /// Pixels whose largest channel difference is at least one step.
    differing: usize,
}

fn distance(scene: &Scene, passes: &[PreparedSetup], exact: ExactParams) -> Result<Distance, String> {
    let refs = pass_references(scene, passes).map_err(|e| e.to_string())?;
    let samples: Vec<_> = refs.iter().map(|r| r.cpu_samples(scene)).collect();
    let float: Vec<PassInput<'_>> = refs
        .iter()
        .zip(&samples)
        .map(|(r, s)| PassInput {
            tier: ArithTier::Float,
            ..r.input(s)
        })
        .collect();
    let integer: Vec<PassInput<'_>> = float
        .iter()
        .map(|p| PassInput {
            tier: ArithTier::Exact(exact),
            ..*p
        })
        .collect();
    let dither = refs.first().and_then(|r| r.dither());
    let width = scene.size[0];
    let frame = |inputs| Frame::new(inputs, scene.clear.to_unit(), scene.format).with_dither(dither, width);
    let (float_frame, exact_frame) = (frame(&float), frame(&integer));
    let bytes = |v: [f32; 4]| v.map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
    let mut d = Distance::default();
    for i in 0..(scene.size[0] * scene.size[1]) as usize {
        if !float_frame.covered(i) || float_frame.near_edge(i) {
            continue;
        }
        let f = bytes(float_frame.walk_pixel(i).map_err(|e| e.to_string())?.value);
        let e = bytes(exact_frame.walk_pixel(i).map_err(|e| e.to_string())?.value);
        let worst = (0..4).map(|c| f[c].abs_diff(e[c])).max().unwrap_or(0);
        d.compared += 1;
        d.max = d.max.max(worst);
        d.sum += u64::from(worst);
        d.differing += usize::from(worst > 0);
    }
    Ok(d)
}

/// The scene's passes on `profile` (`None`: as written) and the exact
/// tier's parameters there.
fn drawn(
    scene: &Scene,
    profile: Option<&Profile>,
) -> Result<(Scene, Vec<PreparedSetup>, ExactParams), String> {
    match profile {
        None => {
            let passes = texstage::render::prepare_passes(scene).map_err(|e| e.to_string())?;
            let reference = find("reference").map_err(|e| e.to_string())?;
            Ok((scene.clone(), passes, ExactParams::of_profile(&reference)))
        }
        Some(p) => {
            let draw =
                texstage::card::plan_on_card_at(scene, p, TierKind::Fast).map_err(|e| e.to_string())?;
            Ok((draw.scene, draw.passes, ExactParams::of_profile(p)))
        }
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let args: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    let scenes = if args.is_empty() {
        ["dot3", "emboss", "embm", "signed_chain"]
            .map(|s| root.join(format!("{s}.toml")))
            .to_vec()
    } else {
        args
    };
    let cards: Vec<Option<Profile>> = std::iter::once(None)
        .chain(
            ["riva_tnt2", "geforce256", "radeon8500"]
                .iter()
                .map(|n| Some(find(n).expect("shipped profile"))),
        )
        .collect();
    println!("exact against float, CPU interpolants, in 8-bit steps (max, mean, pixels differing)");
    for path in &scenes {
        let scene = match Scene::load(path) {
            Ok(s) => s,
            Err(e) => {
                println!("{}: {e}", path.display());
                continue;
            }
        };
        for card in &cards {
            let name = card.as_ref().map_or("reference", |p| p.name.as_str());
            let line = drawn(&scene, card.as_ref())
                .and_then(|(scene, passes, exact)| distance(&scene, &passes, exact));
            match line {
                Ok(d) => println!(
                    "{:<14} {:<11} max {:>3}  mean {:.4}  differing {:>5.1} % of {} pixels",
                    path.file_stem().unwrap_or_default().to_string_lossy(),
                    name,
                    d.max,
                    d.sum as f64 / d.compared.max(1) as f64,
                    100.0 * d.differing as f64 / d.compared.max(1) as f64,
                    d.compared
                ),
                Err(e) => println!(
                    "{:<14} {:<11} {e}",
                    path.file_stem().unwrap_or_default().to_string_lossy(),
                    name
                ),
            }
        }
    }
}
