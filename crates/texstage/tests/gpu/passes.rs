//! Several passes per scene (`[[passes]]`): the first clears, each later
//! one loads the framebuffer and blends into it with its own render state.
//! Oracles: hand-computed blends of constant colours, and the reference's
//! own blend ([`texstage::accuracy::compare_passes_with_reference`]).

use std::path::PathBuf;

use texstage_model::scene::Scene;

use crate::harness::with_renderer;

/// Writes `files` (name, text) into a fresh directory and loads `scene.toml` there.
fn scene_in_dir(tag: &str, files: &[(&str, &str)]) -> Scene {
    let dir: PathBuf = std::env::temp_dir().join(format!("texstage-passes-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (name, text) in files {
        std::fs::write(dir.join(name), text).expect("write file");
    }
    Scene::load(&dir.join("scene.toml")).unwrap_or_else(|e| panic!("scene loads: {e}"))
}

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
    let scene = scene_in_dir(
        "blend",
        &[
            ("scene.toml", scene_text),
            ("p1.tss", p1),
            ("p2.tss", &p2),
            ("p3.tss", &p3),
        ],
    );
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
    let scene = scene_in_dir(
        "own-geometry",
        &[
            ("scene.toml", &text),
            ("p1.tss", DIFFUSE_PASS),
            ("p2.tss", DIFFUSE_PASS),
        ],
    );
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
        // Constant colours: the GPU stores exactly what the reference computes.
        assert!(
            e.compared >= 40 && e.max <= 0.5,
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
    let scene = scene_in_dir(
        "own-textures",
        &[("scene.toml", text), ("p1.tss", DIFFUSE_PASS), ("p2.tss", p2)],
    );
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
    });
}
