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
    assert_eq!(scene.passes.len(), 2);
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
