//! Scenes drawn on hardware profiles (`texstage::card`): a setup split
//! into passes on a card with fewer textures matches the one-pass render
//! on `reference`, and every card's render of the showcase scenes matches
//! the CPU reference drawing the same passes, adapted textures and target.

use texstage::accuracy::compare_passes_with_reference;
use texstage::card::plan_on_card;
use texstage_model::profile;
use texstage_model::scene::Scene;

use crate::harness::{with_renderer, ROUNDING};

fn scene(name: &str) -> Scene {
    crate::harness::shipped_scene(name, [128, 128])
}

/// The largest and mean per-channel RGB difference of two RGBA8 images, in 1/255 steps.
fn rgb_difference(a: &[u8], b: &[u8]) -> (u8, f64) {
    let mut max = 0u8;
    let mut sum = 0u64;
    let mut n = 0u64;
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let d = (0..3).map(|c| pa[c].abs_diff(pb[c])).max().unwrap_or(0);
        max = max.max(d);
        sum += u64::from(d);
        n += 1;
    }
    (max, sum as f64 / n as f64)
}

#[test]
fn gpu_three_texture_emboss_in_two_passes_matches_the_one_pass_reference_render() {
    let emboss = scene("emboss.toml");
    with_renderer(|r| {
        let one = plan_on_card(&emboss, &profile::find("reference").unwrap()).unwrap();
        assert_eq!(one.pass_count(), 1);
        let one_pass = r.render_passes(&one.scene, &one.passes, 1).unwrap();
        for card in ["geforce256", "riva_tnt2", "g400", "permedia3"] {
            let split = plan_on_card(&emboss, &profile::find(card).unwrap()).unwrap();
            assert_eq!(
                (split.technique.as_str(), split.pass_count()),
                ("emboss", 2),
                "{card}"
            );
            let two_pass = r.render_passes(&split.scene, &split.passes, 1).unwrap();
            let (max, mean) = rgb_difference(&one_pass.rgba8, &two_pass.rgba8);
            println!("{card}: two passes vs one: max {max}/255, mean {mean:.3}/255");
            // The two-pass result differs only by the framebuffer's 8-bit
            // rounding of the first pass's value before the MODULATE2X blend
            // doubles it: at most one step doubled (2/255), plus one step for
            // the blend's own rounding. Measured: max 2/255, mean 0.58/255.
            assert!(max <= 3, "{card}: max {max}/255");
            assert!(mean < 1.0, "{card}: mean {mean}/255");
            // And the split passes against the CPU reference drawing them.
            let e = compare_passes_with_reference(&split.scene, &split.passes, &two_pass.rgba8).unwrap();
            println!(
                "{card}: vs CPU reference: max {:.2}/255 over {} px",
                e.max, e.compared
            );
            assert!(
                e.compared > 1000 && e.max <= 2.0 * ROUNDING + 1.0,
                "{card}: {e:?}"
            );
        }
    });
}

#[test]
fn gpu_the_lectures_add_emboss_runs_in_three_passes_on_a_one_texture_card() {
    let emboss = scene("emboss_add.toml");
    with_renderer(|r| {
        let one = plan_on_card(&emboss, &profile::find("reference").unwrap()).unwrap();
        let one_pass = r.render_passes(&one.scene, &one.passes, 1).unwrap();
        let neon = plan_on_card(&emboss, &profile::find("neon250").unwrap()).unwrap();
        assert_eq!(neon.pass_count(), 3, "{:?}", neon.pass_notes);
        assert!(
            neon.pass_notes[1].contains("ONE / ONE") && neon.pass_notes[2].contains("DESTCOLOR / SRCCOLOR")
        );
        let three = r.render_passes(&neon.scene, &neon.passes, 1).unwrap();
        let (max, mean) = rgb_difference(&one_pass.rgba8, &three.rgba8);
        println!("neon250: three passes vs one: max {max}/255, mean {mean:.3}/255");
        // Two framebuffer roundings before the doubling blend: at most two
        // steps doubled, plus the blend's own; measured max 2/255.
        assert!(max <= 5 && mean < 1.0, "max {max}/255, mean {mean}/255");
    });
}

#[test]
fn gpu_every_card_matches_the_cpu_reference_on_the_showcase_scenes() {
    with_renderer(|r| {
        for name in [
            "dot3.toml",
            "emboss.toml",
            "emboss_add.toml",
            "embm.toml",
            "dot3_stage1.toml",
        ] {
            let s = scene(name);
            for p in profile::builtin() {
                let draw = match plan_on_card(&s, &p) {
                    Ok(d) => d,
                    Err(e) => {
                        println!("{name} on {}: refused ({e})", p.name);
                        continue;
                    }
                };
                let out = r.render_passes(&draw.scene, &draw.passes, 1).unwrap();
                let e = compare_passes_with_reference(&draw.scene, &draw.passes, &out.rgba8).unwrap();
                println!(
                    "{name} on {}: {} in {} passes, max {:.2}/255 over {} px",
                    p.name,
                    draw.technique,
                    draw.pass_count(),
                    e.max,
                    e.compared
                );
                // 8-bit targets: the GPU's rounding in each of up to two
                // stored passes plus one step (measured up to 1.62/255).
                // R5G6B5 (Voodoo3): a value the GPU's rounding (ROUNDING)
                // puts on the other side of a 5-bit boundary stores one
                // 5-bit step (255/31 ≈ 8.23) apart; measured 8.71/255.
                let bound = if draw.scene.format.bits()[0] < 8 {
                    255.0 / 31.0 + ROUNDING
                } else {
                    2.0 * ROUNDING + 1.0
                };
                assert!(e.compared > 1000 && e.max <= bound, "{name} on {}: {e:?}", p.name);
            }
        }
    });
}

#[test]
fn gpu_a_card_shrinks_and_converts_what_it_cannot_store_and_the_reference_agrees() {
    // A 512x16 RGBA gradient: past the Voodoo3's 256 texels and its aspect of 8.
    let mut png = Vec::new();
    let img = image::RgbaImage::from_fn(512, 16, |x, y| {
        image::Rgba([(x / 2) as u8, (y * 16) as u8, 128, 200])
    });
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let setup = "SetTexture(0, \"wide.png\");\nSetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);\n\
        SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE);\n\
        SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR);\nSetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_LINEAR);\n";
    let (_dir, s) = crate::harness::scene_in_dir(&[
        ("scene.toml", b"setup = \"s.tss\"\nsize = [64, 64]\n"),
        ("s.tss", setup.as_bytes()),
        ("wide.png", &png),
    ]);
    with_renderer(|r| {
        let v3 = plan_on_card(&s, &profile::find("voodoo3").unwrap()).unwrap();
        let notes = v3.adapted.join("\n");
        assert!(notes.contains("texture A8R8G8B8 -> A4R4G4B4"), "{notes}");
        assert!(
            notes.contains("512x16 -> 256x8 (MaxTextureWidth/Height = 256)"),
            "{notes}"
        );
        assert!(notes.contains("256x8 -> 64x8 (max aspect 8)"), "{notes}");
        assert_eq!(v3.passes[0].bindings.get(0).unwrap().extent(), [64, 8]);
        let out = r.render_passes(&v3.scene, &v3.passes, 1).unwrap();
        let e = compare_passes_with_reference(&v3.scene, &v3.passes, &out.rgba8).unwrap();
        println!(
            "adapted texture on voodoo3: max {:.2}/255 over {} px",
            e.max, e.compared
        );
        // R5G6B5 target: one 5-bit step plus the GPU's rounding, as above
        // (measured 8.68/255); pixels by the quad's diagonal edge are skipped.
        assert!(e.compared > 3000 && e.max <= 255.0 / 31.0 + ROUNDING, "{e:?}");
        let full = plan_on_card(&s, &profile::find("geforce256").unwrap()).unwrap();
        assert!(full.adapted.is_empty(), "{:?}", full.adapted);
        let sharp = r.render_passes(&full.scene, &full.passes, 1).unwrap();
        assert_ne!(
            sharp.rgba8, out.rgba8,
            "the Voodoo3's picture is the shrunk, 16-bit one"
        );
    });
}
