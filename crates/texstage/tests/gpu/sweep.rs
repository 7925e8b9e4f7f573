//! Every shipped scene on every profile at every tier: each card either
//! refuses it with a Direct3D answer or draws it, and what it draws matches
//! the CPU reference drawing the same technique, passes, adapted textures,
//! framebuffer, dither and tier (the exact tier byte for byte, on the GPU's
//! captured interpolants).

use std::path::Path;

use texstage::accuracy::{compare_bytes_with_reference_captured, compare_passes_with_reference};
use texstage::card::{plan_on_card_at, CardError};
use texstage_model::profile;
use texstage_model::scene::Scene;
use texstage_shadergen::TierKind;

use crate::harness::{with_renderer, ROUNDING};

fn shipped_scenes() -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn gpu_every_shipped_scene_on_every_profile_at_every_tier_is_refused_or_matches_the_reference() {
    let profiles = profile::builtin();
    let mut drawn = 0;
    let mut refused = 0;
    let mut worst: Vec<String> = Vec::new();
    with_renderer(|r| {
        for path in shipped_scenes() {
            let mut scene = Scene::load(&path).unwrap();
            scene.size = [48, 48];
            for p in &profiles {
                for tier in TierKind::ALL {
                    let name = format!(
                        "{} on {} at {}",
                        path.file_name().unwrap().to_string_lossy(),
                        p.name,
                        tier.name()
                    );
                    let draw = match plan_on_card_at(&scene, p, tier) {
                        Ok(d) => d,
                        Err(CardError::Refused { refused: why, .. }) => {
                            assert!(!why.is_empty(), "{name}: a refusal names its techniques");
                            refused += 1;
                            continue;
                        }
                        // A state the exact tier has no integer model of.
                        Err(CardError::Exact(_)) if tier == TierKind::Exact => {
                            refused += 1;
                            continue;
                        }
                        Err(e) => panic!("{name}: {e}"),
                    };
                    let out = r
                        .render_passes(&draw.scene, &draw.passes, 1)
                        .unwrap_or_else(|e| panic!("{name}: {e}"));
                    if tier == TierKind::Exact {
                        // Bit for bit on the GPU's own interpolants (tests/gpu/exact.rs).
                        let d =
                            compare_bytes_with_reference_captured(r, &draw.scene, &draw.passes, &out.rgba8)
                                .unwrap_or_else(|e| panic!("{name}: {e}"));
                        drawn += 1;
                        if d.differing_bytes > 0 {
                            worst.push(format!(
                                "{name}: {} differing bytes ({:?})",
                                d.differing_bytes, d.first
                            ));
                        }
                        continue;
                    }
                    let e = compare_passes_with_reference(&draw.scene, &draw.passes, &out.rgba8)
                        .unwrap_or_else(|e| panic!("{name}: {e}"));
                    drawn += 1;
                    // The bounds of cards.rs and tiers.rs: 8-bit targets, the
                    // GPU's rounding in each stored pass plus a step (the
                    // quantized tier's ties: measured 1.93/255 split in two
                    // passes, plus 2 steps); a target of fewer bits, one of
                    // its steps plus the GPU's rounding.
                    let bits = draw.scene.format.bits()[0].min(draw.scene.format.bits()[1]);
                    let bound = if bits < 8 {
                        255.0 / ((1u32 << bits) - 1) as f32 + ROUNDING
                    } else if tier == TierKind::Quantized {
                        1.93 + 2.0
                    } else {
                        2.0 * ROUNDING + 1.0
                    };
                    if e.max > bound {
                        worst.push(format!("{name}: max {:.2}/255 > {bound:.2} ({e:?})", e.max));
                    }
                }
            }
        }
    });
    println!("drawn {drawn}, refused {refused}");
    assert!(drawn > 100 && refused > 20, "drawn {drawn}, refused {refused}");
    assert!(
        worst.is_empty(),
        "{} draws off the reference:\n{}",
        worst.len(),
        worst.join("\n")
    );
}
