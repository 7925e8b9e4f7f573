//! Tests of sampler state: `SetSamplerState`, the DX7/DX8 sampler states of
//! `SetTextureStageState`, and the native `filter`/`address`/... settings.

use super::tests_d3d::{parse_err, parse_ok, warned};
use crate::sampler::{MipFilter, SamplerState, TextureAddress, TextureFilter};
use crate::setup::StateRef;

fn origin_line(s: &crate::setup::StageSetup, stage: usize, name: &'static str) -> Option<u32> {
    s.origin(StateRef::stage(stage, name)).map(|l| l.line)
}

#[test]
fn set_sampler_state_sets_every_modelled_state() {
    let s = parse_ok(
        "pDevice->SetSamplerState(2, D3DSAMP_ADDRESSU, D3DTADDRESS_MIRROR);
pDevice->SetSamplerState(2, D3DSAMP_ADDRESSV, D3DTADDRESS_BORDER);
pDevice->SetSamplerState(2, D3DSAMP_ADDRESSW, D3DTADDRESS_CLAMP);
pDevice->SetSamplerState(2, D3DSAMP_BORDERCOLOR, D3DCOLOR_ARGB(255, 0, 255, 0));
pDevice->SetSamplerState(2, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR);
pDevice->SetSamplerState(2, D3DSAMP_MINFILTER, D3DTEXF_POINT);
pDevice->SetSamplerState(2, D3DSAMP_MIPFILTER, D3DTEXF_LINEAR);
pDevice->SetSamplerState(2, D3DSAMP_MIPMAPLODBIAS, F2DW(-0.5f));
pDevice->SetSamplerState(2, D3DSAMP_MAXMIPLEVEL, 3);
IDirect3DDevice9_SetSamplerState(pDev, 2, D3DSAMP_MAXANISOTROPY, 1);
",
    );
    assert!(s.warnings.is_empty(), "{:#?}", s.warnings);
    let want = SamplerState {
        address_u: TextureAddress::Mirror,
        address_v: TextureAddress::Border,
        address_w: TextureAddress::Clamp,
        border_color: 0xff00_ff00,
        mag_filter: TextureFilter::Linear,
        min_filter: TextureFilter::Point,
        mip_filter: MipFilter::Linear,
        mip_lod_bias: -0.5,
        max_mip_level: 3,
        max_anisotropy: 1,
    };
    assert_eq!(s.samplers[2], want);
    assert_eq!(s.samplers[0], SamplerState::default());
    for (line, name) in [
        (1, "ADDRESSU"),
        (2, "ADDRESSV"),
        (3, "ADDRESSW"),
        (4, "BORDERCOLOR"),
        (5, "MAGFILTER"),
        (6, "MINFILTER"),
        (7, "MIPFILTER"),
        (8, "MIPMAPLODBIAS"),
        (9, "MAXMIPLEVEL"),
        (10, "MAXANISOTROPY"),
    ] {
        assert_eq!(origin_line(&s, 2, name), Some(line), "{name}");
    }
}

#[test]
fn sampler_state_codes_and_raw_values() {
    let s = parse_ok(
        "SetSamplerState(0, 1, 3);\nSetSamplerState(0, 5, 2);\nSetSamplerState(0, (D3DSAMPLERSTATETYPE)7, 1);\n\
         SetSamplerState(0, 8, 0xbf000000);\nSetSamplerState(0, 4, 0x80ff8040u);",
    );
    let z = &s.samplers[0];
    assert_eq!(z.address_u, TextureAddress::Clamp);
    assert_eq!(z.mag_filter, TextureFilter::Linear);
    assert_eq!(z.mip_filter, MipFilter::Point);
    // A raw DWORD for the bias is the float's bit pattern, as Direct3D reads it.
    assert_eq!(z.mip_lod_bias, -0.5);
    assert_eq!(z.border_color, 0x80ff_8040);
}

#[test]
fn dx7_texture_stage_sampler_states() {
    let s = parse_ok(
        "float bias = 0.25f;
lpDev->SetTextureStageState(1, D3DTSS_ADDRESS, D3DTADDRESS_CLAMP);
lpDev->SetTextureStageState(1, D3DTSS_MAGFILTER, D3DTFG_LINEAR);
lpDev->SetTextureStageState(1, D3DTSS_MINFILTER, D3DTFN_LINEAR);
lpDev->SetTextureStageState(1, D3DTSS_MIPFILTER, D3DTFP_LINEAR);
lpDev->SetTextureStageState(1, D3DTSS_MIPMAPLODBIAS, *(DWORD*)&bias);
lpDev->SetTextureStageState(1, D3DTSS_MAXMIPLEVEL, 1);
lpDev->SetTextureStageState(1, D3DTSS_BORDERCOLOR, 0xffffffff);
lpDev->SetTextureStageState(1, D3DTSS_ADDRESSW, D3DTADDRESS_MIRRORONCE);
lpDev->SetTextureStageState(1, D3DTSS_MAXANISOTROPY, 1);
lpDev->SetTextureStageState(2, D3DTSS_MIPFILTER, D3DTFP_POINT);
lpDev->SetTextureStageState(3, D3DTSS_MIPFILTER, D3DTFP_NONE);
lpDev->SetTextureStageState(4, D3DTSS_MIPFILTER, 2);
lpDev->SetTextureStageState(4, 13, D3DTADDRESS_MIRROR);
lpDev->SetTextureStageState(4, D3DTSS_ADDRESSV, 5);
",
    );
    assert!(s.warnings.is_empty(), "{:#?}", s.warnings);
    let one = &s.samplers[1];
    assert_eq!(
        (one.address_u, one.address_v),
        (TextureAddress::Clamp, TextureAddress::Clamp)
    );
    assert_eq!(one.address_w, TextureAddress::MirrorOnce);
    assert_eq!(
        (one.mag_filter, one.min_filter),
        (TextureFilter::Linear, TextureFilter::Linear)
    );
    assert_eq!(one.mip_filter, MipFilter::Linear);
    assert_eq!(
        (one.mip_lod_bias, one.max_mip_level, one.border_color),
        (0.25, 1, 0xffff_ffff)
    );
    // D3DTSS_ADDRESS records the two states it sets.
    assert_eq!(origin_line(&s, 1, "ADDRESSU"), Some(2));
    assert_eq!(origin_line(&s, 1, "ADDRESSV"), Some(2));
    assert_eq!(origin_line(&s, 1, "ADDRESS"), None);
    // DX7's D3DTFP_* numbering differs from D3DTEXF_*: decoded by name.
    assert_eq!(s.samplers[2].mip_filter, MipFilter::Point);
    assert_eq!(s.samplers[3].mip_filter, MipFilter::None);
    // A raw number on a TSS filter state is read as D3DTEXF_* (2 = LINEAR).
    assert_eq!(s.samplers[4].mip_filter, MipFilter::Linear);
    assert_eq!(s.samplers[4].address_u, TextureAddress::Mirror);
    assert_eq!(s.samplers[4].address_v, TextureAddress::MirrorOnce);
}

#[test]
fn unmodelled_filters_and_samplers_warn() {
    let s = parse_ok(
        "SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_ANISOTROPIC);
SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_GAUSSIANQUAD);
SetSamplerState(0, D3DSAMP_MAXANISOTROPY, 8);
SetSamplerState(1, D3DSAMP_MAGFILTER, D3DTEXF_NONE);
SetSamplerState(12, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR);
SetSamplerState(D3DDMAPSAMPLER, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR);
SetSamplerState(D3DVERTEXTEXTURESAMPLER1, D3DSAMP_MINFILTER, D3DTEXF_LINEAR);
SetSamplerState(0, D3DSAMP_SRGBTEXTURE, TRUE);
SetTextureStageState(2, D3DTSS_MAGFILTER, D3DTFG_FLATCUBIC);
SetSamplerState(0, D3DSAMP_MIPFILTER, D3DTEXF_ANISOTROPIC);
",
    );
    for (line, needle) in [
        (1, "MAGFILTER ANISOTROPIC is not modelled; read as LINEAR"),
        (2, "MINFILTER GAUSSIANQUAD is not modelled; read as LINEAR"),
        (3, "MAXANISOTROPY 8 has no effect"),
        (4, "MAGFILTER = NONE is read as POINT"),
        (5, "sampler 12 is read by pixel shaders only; ignored"),
        (6, "displacement-map sampler"),
        (7, "vertex texture sampler 1 is not modelled; ignored"),
        (8, "D3DSAMP_SRGBTEXTURE is not modelled yet; ignored"),
        (9, "MAGFILTER FLATCUBIC is not modelled; read as LINEAR"),
        (10, "MIPFILTER ANISOTROPIC is read as LINEAR"),
    ] {
        assert!(
            warned(&s, line, needle),
            "line {line}: {needle}\n{:#?}",
            s.warnings
        );
    }
    assert_eq!(s.warnings.len(), 10, "{:#?}", s.warnings);
    assert_eq!(s.samplers[0].mag_filter, TextureFilter::Linear);
    assert_eq!(s.samplers[0].min_filter, TextureFilter::Linear);
    assert_eq!(s.samplers[0].max_anisotropy, 8);
    assert_eq!(s.samplers[1].mag_filter, TextureFilter::Point);
    assert_eq!(s.samplers[2].mag_filter, TextureFilter::Linear);
}

#[test]
fn bad_sampler_values_are_located_errors() {
    for (src, want) in [
        (
            "SetSamplerState(0, D3DSAMP_ADDRESSU, 6);",
            "1:38: error: 6 is not a texture address mode",
        ),
        (
            "SetSamplerState(0, D3DSAMP_ADDRESSU, D3DTEXF_LINEAR);",
            "1:38: error: `D3DTEXF_LINEAR` is not a value of ADDRESSU",
        ),
        (
            "SetTextureStageState(0, D3DTSS_MINFILTER, D3DTFG_LINEAR);",
            "`D3DTFG_LINEAR` is not a value of MINFILTER",
        ),
        (
            "SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_LINEER);",
            "unknown texture filter `D3DTEXF_LINEER`",
        ),
        (
            "SetSamplerState(0, D3DSAMP_ADDRESSV, D3DTADDRESS_CLAMB);",
            "unknown texture address mode `D3DTADDRESS_CLAMB`",
        ),
        (
            "SetSamplerState(0, D3DSAMP_MAGFILTR, D3DTEXF_LINEAR);",
            "unknown sampler state `D3DSAMP_MAGFILTR`",
        ),
        (
            "SetSamplerState(0, D3DTSS_MAGFILTER, D3DTEXF_LINEAR);",
            "expected a sampler state (D3DSAMP_*), found `D3DTSS_MAGFILTER`",
        ),
        ("SetSamplerState(0, 14, 0);", "unknown sampler state 14"),
        (
            "SetSamplerState(300, D3DSAMP_MAGFILTER, 1);",
            "sampler 300 is out of range",
        ),
        (
            "SetSamplerState(0, D3DSAMP_MAGFILTER, 5);",
            "5 is not a texture filter for MAGFILTER",
        ),
        (
            "SetSamplerState(0, D3DSAMP_MIPFILTER, 9);",
            "9 is not a mip filter",
        ),
        (
            "SetSamplerState(0, D3DSAMP_MAXANISOTROPY, 0);",
            "MAXANISOTROPY must be at least 1",
        ),
        (
            "SetSamplerState(0, D3DSAMP_ADDRESSU, 1.5f);",
            "found the float 1.5",
        ),
        (
            "SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTA_TEXTURE);",
            "`D3DTA_TEXTURE` is an argument (D3DTA_*), not a texture filter",
        ),
        (
            "SetSamplerState(0, D3DSAMP_MIPMAPLODBIAS, F2DW(INFINITY));",
            "MIPMAPLODBIAS must be finite",
        ),
        (
            "SetSamplerState(0, D3DSAMP_BORDERCOLOR, D3DTADDRESS_WRAP);",
            "`D3DTADDRESS_WRAP` is not a D3DCOLOR",
        ),
        (
            "SetSamplerState(0, D3DSAMP_MAXMIPLEVEL, D3DTEXF_POINT);",
            "MAXMIPLEVEL takes a level number",
        ),
        (
            "SetSamplerState(0, D3DSAMP_MAGFILTER);",
            "`SetSamplerState` takes (sampler, state, value)",
        ),
        (
            "SetSamplerState(0, D3DSAMP_MAGFILTER, 1, 2);",
            "too many arguments",
        ),
    ] {
        let e = parse_err(src);
        assert!(e.contains(want), "{src}: want {want:?}, got {e}");
    }
}

#[test]
fn native_sampler_settings() {
    let s = parse_ok(
        "stage 0 {
    filter = linear
    address = clamp
    addressw = mirror
    border = argb(255, 0, 255, 0)
    mipfilter = linear
    lodbias = -0.5
    maxmiplevel = 2
    maxanisotropy = 1
}
stage 1 {
    magfilter = point; minfilter = D3DTEXF_LINEAR
    addressu = mirroronce, addressv = border
    bordercolor = 0xffffffff
    mipmaplodbias = 1
}
",
    );
    assert!(s.warnings.is_empty(), "{:#?}", s.warnings);
    let z = &s.samplers[0];
    assert_eq!(
        (z.mag_filter, z.min_filter),
        (TextureFilter::Linear, TextureFilter::Linear)
    );
    assert_eq!(
        (z.address_u, z.address_v, z.address_w),
        (
            TextureAddress::Clamp,
            TextureAddress::Clamp,
            TextureAddress::Mirror
        )
    );
    assert_eq!(
        (z.border_color, z.mip_filter, z.mip_lod_bias, z.max_mip_level),
        (0xff00_ff00, MipFilter::Linear, -0.5, 2)
    );
    assert_eq!(origin_line(&s, 0, "MAGFILTER"), Some(2));
    assert_eq!(origin_line(&s, 0, "MINFILTER"), Some(2));
    assert_eq!(origin_line(&s, 0, "ADDRESSV"), Some(3));
    let one = &s.samplers[1];
    assert_eq!(
        (one.mag_filter, one.min_filter),
        (TextureFilter::Point, TextureFilter::Linear)
    );
    assert_eq!(
        (one.address_u, one.address_v),
        (TextureAddress::MirrorOnce, TextureAddress::Border)
    );
    // A native number is the number, not a bit pattern.
    assert_eq!((one.border_color, one.mip_lod_bias), (0xffff_ffff, 1.0));
}

#[test]
fn native_sampler_warnings_and_errors() {
    let s = parse_ok("stage 0 {\n  filter = anisotropic\n  maxanisotropy = 16\n}");
    assert!(warned(&s, 2, "read as LINEAR"), "{:#?}", s.warnings);
    assert!(warned(&s, 3, "MAXANISOTROPY 16 has no effect"));
    for (src, want) in [
        ("stage 0 { filter = lineer }", "unknown value `lineer` for filter"),
        ("stage 0 { address = clamb }", "did you mean `clamp`?"),
        (
            "stage 0 { mipfilter = anisotropic }",
            "unknown value `anisotropic` for mipfilter",
        ),
        (
            "stage 0 { address = 3 }",
            "expected one of wrap, mirror, clamp, border, mirroronce",
        ),
        (
            "stage 0 { address = D3DTEXF_LINEAR }",
            "is not a value of ADDRESS",
        ),
        ("stage 0 { lodbias = inf }", "MIPMAPLODBIAS must be finite"),
        (
            "stage 0 { maxanisotropy = 0 }",
            "MAXANISOTROPY must be at least 1",
        ),
        ("stage 0 { magfiltr = point }", "did you mean `magfilter`?"),
        (
            "tfactor = 0\nfilter = linear",
            "`filter` must be inside a `stage N { ... }` block",
        ),
    ] {
        let e = parse_err(src);
        assert!(e.contains(want), "{src}: want {want:?}, got {e}");
    }
}

#[test]
fn both_syntaxes_give_the_same_samplers() {
    let d3d = parse_ok(
        "SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR);
SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_LINEAR);
SetSamplerState(0, D3DSAMP_ADDRESSU, D3DTADDRESS_BORDER);
SetSamplerState(0, D3DSAMP_ADDRESSV, D3DTADDRESS_BORDER);
SetSamplerState(0, D3DSAMP_BORDERCOLOR, 0x80ff0000);
SetSamplerState(0, D3DSAMP_MIPFILTER, D3DTEXF_POINT);
SetSamplerState(0, D3DSAMP_MIPMAPLODBIAS, F2DW(0.75f));",
    );
    let native = parse_ok(
        "stage 0 { filter = linear  address = border  border = 0x80ff0000  mipfilter = point  lodbias = 0.75 }",
    );
    assert!(d3d.same_state(&native));
    assert!(!d3d.same_state(&parse_ok("stage 0 { filter = linear }")));
}

#[test]
fn documented_sampler_examples_parse() {
    let native = parse_ok(&super::tests_native::doc_block(1));
    let z = &native.samplers[2];
    assert_eq!(
        (z.mag_filter, z.min_filter),
        (TextureFilter::Linear, TextureFilter::Linear)
    );
    assert_eq!(
        (z.address_u, z.address_v),
        (TextureAddress::Wrap, TextureAddress::Clamp)
    );
    assert_eq!(
        (z.border_color, z.mip_filter, z.mip_lod_bias),
        (0xff00_ff00, MipFilter::Linear, -0.5)
    );
    let d3d = parse_ok(&super::tests_native::doc_block(0));
    assert_eq!(d3d.samplers[0].mag_filter, TextureFilter::Linear);
    assert_eq!(d3d.samplers[1].address_v, TextureAddress::Clamp);
}
