//! Render-target formats (`format = "..."`): A8R8G8B8, X8R8G8B8, R5G6B5,
//! A1R5G5B5, X1R5G5B5, each against hand-computed stored values (round to
//! nearest, expanded by round(v · 255 / (2ⁿ − 1))) and the reference; and
//! an X format's destination alpha reading 1 in blending.

use crate::harness::{scene_in_dir, with_renderer, ROUNDING};

const SELECT_DIFFUSE: &str = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_DIFFUSE);
SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_DIFFUSE);";

/// A 32×16 scene: a strip quad over the left half with `left` / `right`
/// diffuse at its left and right edges.
fn quad_scene(format: &str, clear: &str, left: &str, right: &str) -> String {
    let v = |x: f32, y: f32, d: &str| {
        format!("[[geometry.vertices]]\nxyzrhw = [{x}, {y}, 0.5, 1.0]\ndiffuse = \"{d}\"\n")
    };
    format!(
        "setup = \"s.tss\"\nsize = [32, 16]\nformat = \"{format}\"\nclear = \"{clear}\"\n[geometry]\nshape = \"strip\"\n{}{}{}{}",
        v(-0.5, -0.5, left),
        v(15.5, -0.5, right),
        v(-0.5, 15.5, left),
        v(15.5, 15.5, right)
    )
}

/// round(c · max / 255) expanded back: what an n-bit channel returns for
/// the 8-bit value c (hand formula, independent of texstage's code).
fn through_bits(c: u8, bits: u32) -> u8 {
    if bits == 0 {
        return 255;
    }
    let max = f64::from((1u32 << bits) - 1);
    let stored = (f64::from(c) * max / 255.0).round();
    (stored * 255.0 / max).round() as u8
}

/// The top `bits` bits of c, expanded back (lavapipe's 16-bit store).
fn through_bits_truncated(c: u8, bits: u32) -> u8 {
    if bits == 0 {
        return 255;
    }
    let max = f64::from((1u32 << bits) - 1);
    ((f64::from(c >> (8 - bits))) * 255.0 / max).round() as u8
}

#[test]
fn gpu_each_target_format_stores_its_bits() {
    let formats = [
        ("A8R8G8B8", [8, 8, 8, 8]),
        ("X8R8G8B8", [8, 8, 8, 0]),
        ("R5G6B5", [5, 6, 5, 0]),
        ("A1R5G5B5", [5, 5, 5, 1]),
        ("X1R5G5B5", [5, 5, 5, 0]),
    ];
    // 0x80, 0x40, 0xc0 with alpha 0x90: rounding goes up in some channels, down in others.
    let colour = [0x80u8, 0x40, 0xc0, 0x90];
    let clear = [0x30u8, 0x70, 0x10, 0x60];
    with_renderer(|r| {
        for (name, bits) in formats {
            let text = quad_scene(name, "0x60307010", "0x908040c0", "0x908040c0");
            let (_dir, scene) = scene_in_dir(&[
                ("scene.toml", text.as_bytes()),
                ("s.tss", SELECT_DIFFUSE.as_bytes()),
            ]);
            let out = r
                .render_scene(&scene, 1)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            for (x, input) in [(3u32, colour), (28, clear)] {
                let i = ((5 * 32 + x) * 4) as usize;
                for c in 0..4 {
                    let got = out.rgba8[i + c];
                    let nearest = through_bits(input[c], bits[c]);
                    // lavapipe (Mesa 22.3) stores a 5- or 6-bit channel as the
                    // top bits of the 8-bit value, c >> (8 - n): measured for
                    // c = 0x04..0xfc, e.g. 0xc0 -> 24/31 (round to nearest:
                    // 23/31), 0xfc -> 63/63 (62/63).
                    let truncated = through_bits_truncated(input[c], bits[c]);
                    assert!(
                        got == nearest || (bits[c] < 8 && got == truncated),
                        "{name}: pixel ({x}, 5) channel {c}: {got}, want {nearest} (or {truncated})"
                    );
                }
            }
            // A ramp across the quad against the reference (quantised to the same bits).
            let ramp = quad_scene(name, "0x60307010", "0x00000000", "0xffffffff");
            let (_dir, scene) = scene_in_dir(&[
                ("scene.toml", ramp.as_bytes()),
                ("s.tss", SELECT_DIFFUSE.as_bytes()),
            ]);
            let out = r
                .render_scene(&scene, 1)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let passes = texstage::render::prepare_passes(&scene).expect("prepares");
            let e = texstage::accuracy::compare_passes_with_reference(&scene, &passes, &out.rgba8)
                .expect("reference evaluates");
            println!(
                "{name}: {} px, max {:.2}/255, {:.1}% over 1/255",
                e.compared,
                e.max,
                100.0 * e.share_over_one()
            );
            // Interpolated colours are stored rounded to nearest, as the
            // reference stores them (measured 0.48/255 on every format).
            assert!(e.compared > 150, "{name}: {} px", e.compared);
            assert!(e.max <= ROUNDING && e.share_over_one() == 0.0, "{name}: {e:?}");
        }
    });
}

/// INVDESTALPHA / DESTALPHA blending over a target cleared with alpha 0:
/// A8R8G8B8 reads that 0 (the source shows), X8R8G8B8 and X1R5G5B5 read
/// destination alpha 1 (the clear colour stays), and alpha reads back 255.
#[test]
fn gpu_x_formats_read_destination_alpha_as_one() {
    let setup = format!(
        "{SELECT_DIFFUSE}\nSetRenderState(D3DRS_ALPHABLENDENABLE, TRUE);\n\
         SetRenderState(D3DRS_SRCBLEND, D3DBLEND_INVDESTALPHA);\nSetRenderState(D3DRS_DESTBLEND, D3DBLEND_DESTALPHA);"
    );
    with_renderer(|r| {
        for (name, want) in [
            ("A8R8G8B8", [0x80u8, 0x40, 0xc0, 0x90]),
            ("X8R8G8B8", [0x20, 0x20, 0x20, 0xff]),
            (
                "X1R5G5B5",
                [
                    through_bits(0x20, 5),
                    through_bits(0x20, 5),
                    through_bits(0x20, 5),
                    0xff,
                ],
            ),
        ] {
            let text = quad_scene(name, "0x00202020", "0x908040c0", "0x908040c0");
            let (_dir, scene) = scene_in_dir(&[("scene.toml", text.as_bytes()), ("s.tss", setup.as_bytes())]);
            let out = r
                .render_scene(&scene, 1)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let i = ((5 * 32 + 3) * 4) as usize;
            assert_eq!(&out.rgba8[i..i + 4], &want, "{name}");
            let passes = texstage::render::prepare_passes(&scene).expect("prepares");
            let e = texstage::accuracy::compare_passes_with_reference(&scene, &passes, &out.rgba8)
                .expect("reference evaluates");
            assert!(e.compared > 150 && e.max <= 0.5, "{name}: {e:?}");
        }
    });
}
