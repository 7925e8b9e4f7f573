//! The Direct3D 5/6 states against the formulas of the Direct3D 6
//! `D3DTEXTUREBLEND` page (cPix, aPix from cTex, aTex and cSrc, aSrc, the
//! colour without texturing: here DIFFUSE D), computed by hand from the
//! fixture's T and D; and source colour keys (docs/sources.md p.1, p.2).
//! The setups are parsed from pasted code and resolved as `prepare` does.

use std::path::Path;

use texstage_model::format::TextureFormat;
use texstage_model::legacy::{format_has_alpha, resolve_color_key, resolve_texture_map_blend};
use texstage_model::tss::parse_tss;
use texstage_model::{TextureImage, MAX_STAGES};

use super::{assert_close, Fixture, D, T};

/// The fixture with stage 0 set by `SetRenderState(TEXTUREMAPBLEND, mode)`,
/// resolved for a stage-0 texture that has alpha or not.
fn blended(mode: &str, texture_has_alpha: bool) -> Fixture {
    let mut f = Fixture::new();
    let src = format!("SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, D3DTBLEND_{mode});");
    let parsed = parse_tss(&src, Path::new("t.tss")).unwrap_or_else(|e| panic!("{e}"));
    f.setup.stages = parsed.stages;
    f.setup.texture_map_blend = parsed.texture_map_blend;
    resolve_texture_map_blend(&mut f.setup, [texture_has_alpha; MAX_STAGES]);
    f
}

#[test]
fn every_mode_gives_the_direct3d_6_formula() {
    // T = (0.8, 0.2, 1.0, 0.4), D = (0.2, 0.4, 0.6, 0.8).
    let cases: [(&str, bool, [f32; 4]); 8] = [
        // cPix = cTex, aPix = aTex
        ("DECAL", true, T),
        ("COPY", true, T),
        // cPix = cSrc·cTex; aPix = aTex (texture with alpha) ...
        ("MODULATE", true, [0.16, 0.08, 0.6, 0.4]),
        // ... else aSrc
        ("MODULATE", false, [0.16, 0.08, 0.6, 0.8]),
        // cPix = cSrc·(1 − aTex) + aTex·cTex, aPix = aSrc:
        // (0.2·0.6 + 0.4·0.8, 0.4·0.6 + 0.4·0.2, 0.6·0.6 + 0.4·1.0)
        ("DECALALPHA", true, [0.44, 0.32, 0.76, 0.8]),
        // cPix = cSrc·cTex, aPix = aSrc·aTex
        ("MODULATEALPHA", true, [0.16, 0.08, 0.6, 0.32]),
        ("MODULATEALPHA", false, [0.16, 0.08, 0.6, 0.32]),
        // cPix = cTex + cSrc (saturated), aPix = aSrc
        ("ADD", true, [1.0, 0.6, 1.0, 0.8]),
    ];
    for (mode, alpha, want) in cases {
        let r = blended(mode, alpha).run();
        assert_close(r.color, want, &format!("{mode} (texture has alpha: {alpha})"));
        assert!(!r.discarded);
    }
}

#[test]
fn modulate_without_a_texture_passes_diffuse() {
    // Nothing bound: MODULATE(TEXTURE, CURRENT) runs as SELECTARG1(CURRENT).
    let mut f = blended("MODULATE", true);
    f.textures[0] = None;
    assert_close(f.run().color, D, "unbound");
}

#[test]
fn texture_alpha_follows_the_format() {
    assert!(format_has_alpha(TextureFormat::A1R5G5B5));
    assert!(format_has_alpha(TextureFormat::Dxt3));
    assert!(!format_has_alpha(TextureFormat::R5G6B5));
    assert!(!format_has_alpha(TextureFormat::X8R8G8B8));
}

const MAGENTA: [u8; 4] = [255, 0, 255, 255];

/// Stage 0 DECAL over a 2×1 texture: texel 0 `left`, texel 1 T; keyed
/// with `key` in `format`, COLORKEYENABLE `enable`.
fn keyed(left: [u8; 4], key: (u32, u32), format: TextureFormat, enable: bool) -> Fixture {
    let mut f = blended("DECAL", true);
    let mut image = TextureImage::solid(2, 1, left);
    image.rgba8[4..8].copy_from_slice(&super::T_BYTES);
    f.textures[0] = Some(image);
    f.setup.render.color_key_enable = enable;
    f.setup.color_keys[0] = Some(texstage_model::legacy::ColorKey {
        low: key.0,
        high: key.1,
    });
    let mut formats = [None; MAX_STAGES];
    formats[0] = Some(format);
    resolve_color_key(&mut f.setup, &formats).unwrap_or_else(|(_, e)| panic!("{e}"));
    f
}

fn at(f: &mut Fixture, u: f32) -> crate::PixelResult {
    f.inputs.texcoords[0] = [u, 0.5, 0.0, 1.0];
    f.run()
}

#[test]
fn a_keyed_texel_discards_the_pixel() {
    let key = (0x00ff_00ff, 0x00ff_00ff);
    let mut f = keyed(MAGENTA, key, TextureFormat::X8R8G8B8, true);
    let r = at(&mut f, 0.25);
    assert!(r.discarded && r.trace.color_keyed, "magenta is keyed");
    let r = at(&mut f, 0.75);
    assert!(!r.discarded && !r.trace.color_keyed, "T is not");
    assert_close(r.color, T, "T drawn");
    // One step off in one channel is not keyed.
    let mut f = keyed([254, 0, 255, 255], key, TextureFormat::X8R8G8B8, true);
    assert!(!at(&mut f, 0.25).discarded, "254 is not 255");
    // COLORKEYENABLE FALSE: nothing is keyed.
    let mut f = keyed(MAGENTA, key, TextureFormat::X8R8G8B8, false);
    assert!(!at(&mut f, 0.25).discarded);
}

#[test]
fn a_range_keys_every_channel_inside_it() {
    // Red 0xF0..0xFF, green 0, blue 0xF0..0xFF.
    let range = (0x00f0_00f0, 0x00ff_00ff);
    for (texel, keyed_want) in [
        ([0xf0, 0, 0xf8, 255], true),
        ([0xff, 0, 0xff, 255], true),
        ([0xef, 0, 0xff, 255], false),
        ([0xf0, 1, 0xf0, 255], false),
    ] {
        let mut f = keyed(texel, range, TextureFormat::X8R8G8B8, true);
        assert_eq!(at(&mut f, 0.25).discarded, keyed_want, "{texel:?}");
    }
}

#[test]
fn keys_compare_the_textures_own_format() {
    // A8R8G8B8 compares alpha too: 0x00FF00FF does not key opaque magenta.
    let mut f = keyed(MAGENTA, (0x00ff_00ff, 0x00ff_00ff), TextureFormat::A8R8G8B8, true);
    assert!(!at(&mut f, 0.25).discarded);
    let mut f = keyed(MAGENTA, (0xffff_00ff, 0xffff_00ff), TextureFormat::A8R8G8B8, true);
    assert!(at(&mut f, 0.25).discarded);
    // R5G6B5 magenta 0xF81F is texstage's decoded (255, 0, 255).
    let mut f = keyed(MAGENTA, (0xf81f, 0xf81f), TextureFormat::R5G6B5, true);
    assert!(at(&mut f, 0.25).discarded);
    // Red 30 of 31 decodes to 247: outside the key.
    let mut f = keyed([247, 0, 255, 255], (0xf81f, 0xf81f), TextureFormat::R5G6B5, true);
    assert!(!at(&mut f, 0.25).discarded);
}
