//! Several passes per scene (`[[passes]]`): the first clears, each later
//! one loads the framebuffer and blends into it with its own render state.
//! Oracles: hand-computed blends of constant colours, and the reference's
//! own blend ([`texstage::accuracy::compare_passes_with_reference`]).

use crate::harness::{scene_in_dir, with_renderer};

const TFACTOR_PASS: &str = "SetRenderState(D3DRS_TEXTUREFACTOR, 0xff80c040);
SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TFACTOR);
SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_TFACTOR);
SetRenderState(D3DRS_ALPHABLENDENABLE, TRUE);";

/// Pass 1 writes diffuse (0x40, 0x80, 0xff) over a quad covering the left
/// half; pass 2 modulates TFACTOR (0x80, 0xc0, 0x40) into it with
/// DESTCOLOR/ZERO, and pass 3 adds it again with ONE/ONE. Pixels nothing
/// covers keep the clear colour through every pass.
#[test]
fn gpu_passes_blend_in_order_into_one_framebuffer() {
    let scene_text = "setup = \"p1.tss\"\nsize = [16, 8]\nclear = \"0xff202020\"\n\
        [geometry]\nshape = \"strip\"\n\
        [[geometry.vertices]]\nxyzrhw = [-0.5, -0.5, 0.5, 1.0]\ndiffuse = \"0xff4080ff\"\n\
        [[geometry.vertices]]\nxyzrhw = [7.5, -0.5, 0.5, 1.0]\ndiffuse = \"0xff4080ff\"\n\
        [[geometry.vertices]]\nxyzrhw = [-0.5, 7.5, 0.5, 1.0]\ndiffuse = \"0xff4080ff\"\n\
        [[geometry.vertices]]\nxyzrhw = [7.5, 7.5, 0.5, 1.0]\ndiffuse = \"0xff4080ff\"\n\
        [[passes]]\nsetup = \"p2.tss\"\n[[passes]]\nsetup = \"p3.tss\"\n";
    let p1 = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_DIFFUSE);";
    let p2 = format!("{TFACTOR_PASS}\nSetRenderState(D3DRS_SRCBLEND, D3DBLEND_DESTCOLOR);\nSetRenderState(D3DRS_DESTBLEND, D3DBLEND_ZERO);");
    let p3 = format!("{TFACTOR_PASS}\nSetRenderState(D3DRS_SRCBLEND, D3DBLEND_ONE);\nSetRenderState(D3DRS_DESTBLEND, D3DBLEND_ONE);");
    let (_dir, scene) = scene_in_dir(&[
        ("scene.toml", scene_text.as_bytes()),
        ("p1.tss", p1.as_bytes()),
        ("p2.tss", p2.as_bytes()),
        ("p3.tss", p3.as_bytes()),
    ]);
    assert_eq!(scene.further_passes.len(), 2);
    // By hand: 8-bit stores between passes, round to nearest.
    let store = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round();
    let modulate = |d: u8, t: u8| store(f64::from(d) / 255.0 * f64::from(t) / 255.0);
    let (diffuse, tf) = ([0x40u8, 0x80, 0xff, 0xff], [0x80u8, 0xc0, 0x40, 0xff]);
    let covered: Vec<u8> = (0..4)
        .map(|c| {
            let after2 = modulate(diffuse[c], tf[c]);
            store((after2 + f64::from(tf[c])) / 255.0) as u8
        })
        .collect();
    let clear = [0x20u8, 0x20, 0x20, 0xff];
    with_renderer(|r| {
        let out = r
            .render_scene(&scene, 1)
            .unwrap_or_else(|e| panic!("renders: {e}"));
        for y in 0..8u32 {
            for x in 0..16u32 {
                let i = ((y * 16 + x) * 4) as usize;
                // Pass 2 and 3 draw the same quad: outside it, the clear colour stays.
                let want: &[u8] = if x < 8 { &covered } else { &clear };
                assert_eq!(&out.rgba8[i..i + 4], want, "pixel ({x}, {y})");
            }
        }
        let passes = texstage::render::prepare_passes(&scene).expect("prepares");
        let e = texstage::accuracy::compare_passes_with_reference(&scene, &passes, &out.rgba8)
            .expect("reference evaluates");
        println!("three passes: {} pixels, max {:.2}/255", e.compared, e.max);
        assert!(
            e.compared >= 10 && e.max <= 0.5,
            "max {}/255 over {} px",
            e.max,
            e.compared
        );
    });
}

const DIFFUSE_PASS: &str = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_DIFFUSE);";

/// A vertex line of a scene: pre-transformed at (x, y), diffuse `color`.
fn xyzrhw(table: &str, x: f32, y: f32, color: &str) -> String {
    format!("[[{table}]]\nxyzrhw = [{x:?}, {y:?}, 0.5, 1.0]\ndiffuse = \"{color}\"\n")
}

/// As a Direct3D program's passes are separate draw calls, pass 2 draws a
/// primitive of its own: pass 1 a strip over the left half, pass 2 (no
/// blending) a triangle list over the right half. Each half holds its own
/// pass's diffuse colour; drawn over the scene's geometry, pass 2 would
/// have covered the left half instead.
#[test]
fn gpu_a_pass_with_its_own_geometry_draws_it_and_matches_the_reference() {
    let v = "geometry.vertices";
    let w = "passes.geometry.vertices";
    let (left, right) = ("0xff4080ff", "0xffc04020");
    let mut text = String::from(
        "setup = \"p1.tss\"\nsize = [16, 8]\nclear = \"0xff202020\"\n[geometry]\nshape = \"strip\"\n",
    );
    for (x, y) in [(-0.5, -0.5), (7.5, -0.5), (-0.5, 7.5), (7.5, 7.5)] {
        text += &xyzrhw(v, x, y, left);
    }
    text += "[[passes]]\nsetup = \"p2.tss\"\n[passes.geometry]\nshape = \"triangles\"\n";
    for (x, y) in [
        (7.5, -0.5),
        (15.5, -0.5),
        (7.5, 7.5),
        (15.5, -0.5),
        (15.5, 7.5),
        (7.5, 7.5),
    ] {
        text += &xyzrhw(w, x, y, right);
    }
    let (_dir, scene) = scene_in_dir(&[
        ("scene.toml", text.as_bytes()),
        ("p1.tss", DIFFUSE_PASS.as_bytes()),
        ("p2.tss", DIFFUSE_PASS.as_bytes()),
    ]);
    with_renderer(|r| {
        let passes = texstage::render::prepare_passes(&scene).expect("prepares");
        let out = r
            .render_passes(&scene, &passes, 1)
            .unwrap_or_else(|e| panic!("renders: {e}"));
        for y in 0..8u32 {
            for x in 0..16u32 {
                let i = ((y * 16 + x) * 4) as usize;
                let want: &[u8] = if x < 8 {
                    &[0x40, 0x80, 0xff, 0xff]
                } else {
                    &[0xc0, 0x40, 0x20, 0xff]
                };
                assert_eq!(&out.rgba8[i..i + 4], want, "pixel ({x}, {y})");
            }
        }
        let e = texstage::accuracy::compare_passes_with_reference(&scene, &passes, &out.rgba8)
            .expect("reference evaluates");
        println!("own geometry: {} pixels, max {:.2}/255", e.compared, e.max);
        // Constant colours: measured 0.00/255; under half a step means every
        // byte is the reference's value rounded, the bound for exact stores.
        assert!(
            e.compared >= 40 && e.max <= 0.5,
            "max {}/255 over {} px",
            e.max,
            e.compared
        );
        // On the GPU's own interpolants every pixel is compared, the shared
        // edge included: each is covered by exactly one pass's triangles
        // (measured 0.00/255; the same half-step bound).
        let e = texstage::accuracy::compare_passes_with_reference_captured(r, &scene, &passes, &out.rgba8)
            .expect("capture and reference evaluate");
        println!(
            "own geometry (captured): {} pixels, max {:.2}/255",
            e.compared, e.max
        );
        assert!(
            e.compared == 16 * 8 && e.max <= 0.5,
            "max {}/255 over {} px",
            e.max,
            e.compared
        );
    });
}

/// Pass 2 of a DOT3-style normalisation-cube scene binds its own textures
/// in the scene, in the forms the scene's `[textures]` take: an inline
/// R5G6B5 texture on stage 0 and a generated normalisation cube on stage
/// 1, modulated (stage 1 reads the tangent-space light vector in set 1),
/// then multiplied into pass 1's white with DESTCOLOR / ZERO. Where the
/// inline texel is pure red, green or blue, the other channels are 0 by
/// hand; everywhere, the reference's own blend of its own sampling of both
/// textures.
#[test]
fn gpu_a_pass_with_an_inline_and_a_cube_texture_samples_them_and_matches_the_reference() {
    let text = "setup = \"p1.tss\"\nsize = [16, 16]\nclear = \"0xff000000\"\n\
        [geometry]\nlight_in_texcoord = 1\n[light]\nposition = [0.3, -0.2, 0.8]\n\
        [[passes]]\nsetup = \"p2.tss\"\n\
        [passes.textures.0]\nformat = \"R5G6B5\"\ntexels = [[0xF800, 0x07E0], [0x001F, 0xFFFF]]\n\
        [passes.textures.1]\nkind = \"cube\"\ngenerate = \"normalization_cube\"\nsize = 8\n";
    let p2 = "stage 0 {\n  color = texture\n  alpha = texture\n  filter = linear\n}\n\
        stage 1 {\n  texcoord = 1\n  color = modulate(texture, current)\n  filter = linear\n}\n\
        blend = add(destcolor, zero)\n";
    let (_dir, scene) = scene_in_dir(&[
        ("scene.toml", text.as_bytes()),
        ("p1.tss", DIFFUSE_PASS.as_bytes()),
        ("p2.tss", p2.as_bytes()),
    ]);
    with_renderer(|r| {
        let passes = texstage::render::prepare_passes(&scene).expect("prepares");
        let out = r
            .render_passes(&scene, &passes, 1)
            .unwrap_or_else(|e| panic!("renders: {e}"));
        let at = |x: u32, y: u32| {
            let i = ((y * 16 + x) * 4) as usize;
            [out.rgba8[i], out.rgba8[i + 1], out.rgba8[i + 2]]
        };
        // Pixel (4, 4) samples texel (0, 0)'s centre (Direct3D 9 centres, u = 4/16): red.
        for (x, y, zero) in [(4, 4, [1, 2]), (12, 4, [0, 2]), (4, 12, [0, 1])] {
            let px = at(x, y);
            assert!(zero.iter().all(|&c| px[c] == 0), "pixel ({x}, {y}): {px:?}");
            assert!(
                px.iter().any(|&c| c > 40),
                "pixel ({x}, {y}) is lit by the cube: {px:?}"
            );
        }
        let e = texstage::accuracy::compare_passes_with_reference(&scene, &passes, &out.rgba8)
            .expect("reference evaluates");
        println!(
            "inline + cube pass: {} pixels, max {:.2}/255, mean {:.3}",
            e.compared, e.max, e.mean
        );
        // Measured 0.50/255 (lavapipe, Mesa 22.3.6, 182 pixels): the GPU's
        // 8-bit store of the reference's value, rounded; 0.1/255 margin.
        assert!(
            e.compared >= 150 && e.max <= 0.6,
            "max {}/255 over {} px",
            e.max,
            e.compared
        );
        // Every pixel, on the GPU's own interpolants: measured 0.50/255 too.
        let e = texstage::accuracy::compare_passes_with_reference_captured(r, &scene, &passes, &out.rgba8)
            .expect("capture and reference evaluate");
        println!(
            "inline + cube pass (captured): {} pixels, max {:.2}/255",
            e.compared, e.max
        );
        assert!(
            e.compared == 16 * 16 && e.max <= 0.6,
            "max {}/255 over {} px",
            e.max,
            e.compared
        );
    });
}

/// A pass's textures are loaded as the scene's own are, bump decoding
/// included: EMBM (`scenes/embm.tss`, BUMPENVMAP on stage 0) over a PNG
/// stored as `A8R8G8B8` (an unsigned format, so the bump stage reads du,
/// dv in 0..1, `samplers::bump_view`) drawn as pass 2 without blending
/// over a pass 1 of the same geometry gives exactly the image of the same
/// setup and texture as the scene's only pass.
#[test]
fn gpu_a_pass_texture_is_bump_decoded_as_a_scene_texture_is() {
    let scenes = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let embm = scenes.join("embm.tss");
    let bump = scenes.join("textures/bump.png");
    let view = "size = [64, 64]\nclear = \"0xff101020\"\n\
        [geometry]\nshape = \"tessellated_quad\"\ndivisions = 8\nextent = 2.0\n\
        [camera]\neye = [0.0, -1.6, 1.9]\ntarget = [0.0, 0.0, 0.0]\nfov_y_deg = 50.0\n";
    let texture = |table: &str| {
        format!(
            "[{table}.0]\nfile = '{}'\nformat = \"A8R8G8B8\"\n",
            bump.display()
        )
    };
    let single = format!("setup = '{}'\n{view}{}", embm.display(), texture("textures"));
    let two = format!(
        "setup = \"p1.tss\"\n{view}[[passes]]\nsetup = '{}'\n{}",
        embm.display(),
        texture("passes.textures")
    );
    // The same PNG without a format is read X8L8V8U8-like (signed du, dv):
    // another image, so the equality below depends on the decoding.
    let signed = single.replace("format = \"A8R8G8B8\"\n", "");
    let (_single_dir, single) = scene_in_dir(&[("scene.toml", single.as_bytes())]);
    let (_signed_dir, signed) = scene_in_dir(&[("scene.toml", signed.as_bytes())]);
    let (_two_dir, two) = scene_in_dir(&[
        ("scene.toml", two.as_bytes()),
        ("p1.tss", DIFFUSE_PASS.as_bytes()),
    ]);
    with_renderer(|r| {
        let want = r
            .render_scene(&single, 1)
            .unwrap_or_else(|e| panic!("renders: {e}"));
        let other = r
            .render_scene(&signed, 1)
            .unwrap_or_else(|e| panic!("renders: {e}"));
        assert!(
            other.rgba8 != want.rgba8,
            "the format changes how the bump stage reads the PNG"
        );
        let passes = texstage::render::prepare_passes(&two).expect("prepares");
        let got = r
            .render_passes(&two, &passes, 1)
            .unwrap_or_else(|e| panic!("renders: {e}"));
        assert!(
            got.rgba8 == want.rgba8,
            "pass 2 differs from the same setup as the scene's pass"
        );
        let e = texstage::accuracy::compare_passes_with_reference(&two, &passes, &got.rgba8)
            .expect("reference evaluates");
        println!("bump pass: {} pixels, max {:.2}/255", e.compared, e.max);
        // Measured 0.49/255 over 657 pixels (lavapipe, Mesa 22.3.6): the
        // 8-bit store of the reference's value; 0.1/255 margin.
        assert!(
            e.compared >= 600 && e.max <= 0.6,
            "max {}/255 over {} px",
            e.max,
            e.compared
        );
    });
}
