//! The quantized tier (docs/tiers.md) on the GPU against the CPU
//! reference's own quantized arithmetic (`texstage_reference::quantized`,
//! written apart from the generator): every showcase scene on cards of
//! each kind of combiner ([0, 1] 8-bit, signed 9-bit [-1, 1], 12-bit
//! [-8, 8]), and a signed chain whose image differs between a signed and
//! an unsigned card.

use texstage::accuracy::compare_passes_with_reference;
use texstage::card::plan_on_card_at;
use texstage_model::profile;
use texstage_model::scene::Scene;
use texstage_shadergen::TierKind;

use crate::harness::with_renderer;

fn scene(name: &str) -> Scene {
    crate::harness::shipped_scene(name, [128, 128])
}

/// The largest per-channel RGB difference of two RGBA8 images and the
/// share of pixels where it is at least `at_least`.
fn rgb_difference(a: &[u8], b: &[u8], at_least: u8) -> (u8, f64) {
    let (mut max, mut over, mut n) = (0u8, 0usize, 0usize);
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let d = (0..3).map(|c| pa[c].abs_diff(pb[c])).max().unwrap_or(0);
        max = max.max(d);
        over += usize::from(d >= at_least);
        n += 1;
    }
    (max, over as f64 / n.max(1) as f64)
}

#[test]
fn gpu_the_quantized_tier_matches_the_cpu_quantized_reference_on_every_showcase_scene() {
    with_renderer(|r| {
        for name in [
            "dot3.toml",
            "emboss.toml",
            "embm.toml",
            "dot3_stage1.toml",
            "signed_chain.toml",
        ] {
            let s = scene(name);
            for card in ["riva_tnt2", "geforce256", "radeon8500"] {
                let p = profile::find(card).unwrap();
                let draw = match plan_on_card_at(&s, &p, TierKind::Quantized) {
                    Ok(d) => d,
                    Err(e) => {
                        println!("{name} on {card}: refused ({e})");
                        continue;
                    }
                };
                assert!(draw.passes.iter().all(|p| p.tier.kind() == TierKind::Quantized));
                let out = r.render_passes(&draw.scene, &draw.passes, 1).unwrap();
                assert!(out.key.to_string().starts_with("tier=quantized("), "{}", out.key);
                let e = compare_passes_with_reference(&draw.scene, &draw.passes, &out.rgba8).unwrap();
                println!(
                    "{name} on {card} quantized: {} in {} passes, max {:.2}/255, mean {:.4}/255, {} of {} px over 1/255",
                    draw.technique,
                    draw.pass_count(),
                    e.max,
                    e.mean,
                    e.over_one,
                    e.compared
                );
                // The fast tier's error on the same draw, for comparison.
                let fast = plan_on_card_at(&s, &p, TierKind::Fast).unwrap();
                let fast_out = r.render_passes(&fast.scene, &fast.passes, 1).unwrap();
                let f = compare_passes_with_reference(&fast.scene, &fast.passes, &fast_out.rgba8).unwrap();
                println!("  fast: max {:.2}/255, mean {:.4}/255", f.max, f.mean);
                assert!(e.compared > 1000, "{name} on {card}: {e:?}");
                assert!(e.max <= QUANTIZED_MAX, "{name} on {card}: {e:?}");
                assert!(
                    e.share_over_one() <= QUANTIZED_SHARE_OVER_ONE,
                    "{name} on {card}: {e:?}"
                );
            }
        }
    });
}

/// The largest error of the GPU's quantized image against the CPU's.
/// Both compute each op in f32 and round to the 1/255 grid (ties up), so a
/// one-pass draw agrees on all but a few pixels, where the GPU's bilinear
/// filter or interpolation lands a hair on the other side of a rounding
/// boundary than the CPU's: one step (measured 1.00/255, mean 0.0023/255
/// at most). A draw split into two passes adds the framebuffer's rounding
/// between them, as the fast tier's does (tests/gpu/cards.rs): measured
/// 1.93/255 (emboss on the TNT2; the fast tier's 1.62/255 there). Mesa
/// 22.3.6 lavapipe. The margin of two steps: one more input across a
/// boundary under another LLVM's evaluation order, scaled by at most 2
/// through DOTPRODUCT3 (4·(b − 0.5) ≤ 2 per step of a).
const QUANTIZED_MAX: f32 = 1.93 + 2.0;
/// The share of pixels more than one step apart: measured at most 4 of
/// 2617 (0.0015, the two-pass emboss); about three times that, for the
/// same reason.
const QUANTIZED_SHARE_OVER_ONE: f64 = 0.005;

#[test]
fn gpu_a_signed_chain_keeps_its_negative_intermediate_on_a_geforce_and_not_on_a_tnt2() {
    with_renderer(|r| {
        let s = scene("signed_chain.toml");
        let mut draw = |card: &str, tier| {
            let d = plan_on_card_at(&s, &profile::find(card).unwrap(), tier).unwrap();
            r.render_passes(&d.scene, &d.passes, 1).unwrap().rgba8
        };
        let gf = draw("geforce256", TierKind::Quantized);
        let tnt = draw("riva_tnt2", TierKind::Quantized);
        // The TNT2 lifts every texel darker than 0.5 - 48/255 to TFACTOR's
        // 96/255; the GeForce keeps t + 16/255 there: up to 80/255 apart
        // on the darkest texels of the bricks' green and blue.
        let (max, share) = rgb_difference(&gf, &tnt, 16);
        println!(
            "signed_chain geforce256 vs riva_tnt2 quantized: max {max}/255, {:.1}% of pixels >= 16/255",
            100.0 * share
        );
        assert!(max >= 32, "max {max}");
        assert!(share > 0.1, "share {share}");
        // The fast tier saturates inside each op whatever the card: both
        // cards draw the same image, the TNT2's but for its 8-bit inputs.
        let gf_fast = draw("geforce256", TierKind::Fast);
        assert_eq!(gf_fast, draw("riva_tnt2", TierKind::Fast));
        let (max, _) = rgb_difference(&gf_fast, &tnt, 2);
        println!("signed_chain fast vs riva_tnt2 quantized: max {max}/255");
        // One step: the quantized tier's rounding of the texel and diffuse
        // to 8 bits (the [0, 1] chain is otherwise the fast tier's).
        assert!(max <= 1, "max {max}");
    });
}
