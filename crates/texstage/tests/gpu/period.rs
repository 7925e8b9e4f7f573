//! The Direct3D 5/6 states through the GPU path against the reference,
//! pixel by pixel: `D3DRENDERSTATE_TEXTUREMAPBLEND` MODULATE over textures
//! with and without alpha (the alpha op resolved from the format at
//! prepare time), and a DirectDraw source colour key with COLORKEYENABLE
//! (keyed pixels keep the clear colour; docs/sources.md p.1, p.2).

use std::path::{Path, PathBuf};

use texstage::accuracy::compare_passes_with_reference_captured;
use texstage_model::scene::Scene;
use texstage_model::TextureOp;

use crate::harness::with_renderer;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/gpu/data")
        .join(name)
}

/// Renders `name`, checks it against the reference on the GPU's
/// interpolants, and returns the key's text, the stage-0 alpha op and
/// the pixels.
fn render_checked(name: &str) -> (String, Option<TextureOp>, Vec<u8>) {
    with_renderer(|r| {
        let scene = Scene::load(&data(name)).expect("scene loads");
        let passes = texstage::render::prepare_passes(&scene).expect("scene prepares");
        let out = r.render_passes(&scene, &passes, 1).expect("scene renders");
        let e = compare_passes_with_reference_captured(r, &scene, &passes, &out.rgba8).expect("reference");
        // The fullscreen quad covers all 32×32 pixels. Measured at most
        // 0.44/255 over the three scenes (lavapipe; the target's rounding of
        // the same float: under 0.5); 0.1 margin for interpolant bits.
        assert!(e.compared > 900, "{name}: {} pixels compared", e.compared);
        assert!(e.max <= 0.6, "{name}: max {:.2}/255 at {:?}", e.max, e.worst);
        let alpha_op = out.key.stages.first().and_then(|s| s.alpha).map(|a| a.op);
        (out.key.to_string(), alpha_op, out.rgba8.clone())
    })
}

#[test]
fn gpu_texturemapblend_modulate_takes_alpha_from_the_texture_format() {
    let (key, op, with_alpha) = render_checked("tmb_modulate_a4r4g4b4.toml");
    assert_eq!(op, Some(TextureOp::SelectArg1), "A4R4G4B4 has alpha: {key}");
    let (key, op, opaque) = render_checked("tmb_modulate_r5g6b5.toml");
    assert_eq!(op, Some(TextureOp::SelectArg2), "R5G6B5 has none: {key}");
    // Without texture alpha every pixel has the diffuse alpha 0x80; with
    // it, the texture's alphas (several distinct values) show.
    assert!(opaque.chunks(4).all(|p| p[3] == 0x80));
    let mut alphas: Vec<u8> = with_alpha.chunks(4).map(|p| p[3]).collect();
    alphas.sort_unstable();
    alphas.dedup();
    assert!(alphas.len() >= 8, "texture alphas {alphas:?}");
}

#[test]
fn gpu_color_key_leaves_keyed_texels_undrawn() {
    let (key, _, rgba8) = render_checked("colorkey.toml");
    assert!(key.ends_with("| colorkey"), "{key}");
    // The 4×4 texture on 32×32 pixels: each texel covers 8×8 pixels. The
    // seven magenta texels keep the clear colour 0xff203040; the near
    // misses (0x00FE00FF, 0x00FF01FF) and the rest are drawn.
    let clear = [0x20, 0x30, 0x40, 0xff];
    let keyed: [[bool; 4]; 4] = [
        [true, true, false, false],
        [true, false, false, true],
        [false, false, true, false],
        [false, true, true, false],
    ];
    for (ty, row) in keyed.iter().enumerate() {
        for (tx, &want) in row.iter().enumerate() {
            // The texel's centre pixel.
            let (x, y) = (tx * 8 + 4, ty * 8 + 4);
            let p = &rgba8[(y * 32 + x) * 4..][..4];
            assert_eq!(p == clear, want, "texel ({tx}, {ty}) at pixel ({x}, {y}): {p:?}");
        }
    }
}

#[test]
fn gpu_a_scene_entrys_color_key_keys_as_set_color_key_does() {
    let (key, _, from_setup) = render_checked("colorkey.toml");
    let (table_key, _, from_table) = render_checked("colorkey_table.toml");
    assert!(table_key.ends_with("| colorkey"), "{table_key}");
    assert_eq!(table_key, key);
    assert!(from_table == from_setup, "the two keys draw the same image");
}
