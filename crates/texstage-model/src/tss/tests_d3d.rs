//! Tests of the pasted Direct3D code syntax.

use std::path::{Path, PathBuf};

use super::parse_tss;
use super::TssError;
use crate::diag::Severity;
use crate::setup::{StageSetup, StateRef};
use crate::stage::{Arg, ArgSource, ResultTarget, TextureOp};

/// Parses `src` as `setup.tss`, panicking with the diagnostic on error.
pub(super) fn parse_ok(src: &str) -> StageSetup {
    parse_at(src, "setup.tss")
}

pub(super) fn parse_at(src: &str, file: &str) -> StageSetup {
    match parse_tss(src, Path::new(file)) {
        Ok(s) => s,
        Err(e) => panic!("{e}\n--- source ---\n{src}"),
    }
}

/// The error `src` gives, as displayed.
pub(super) fn parse_err(src: &str) -> String {
    match parse_tss(src, Path::new("setup.tss")) {
        Err(TssError::Syntax(all)) => {
            for d in all.iter() {
                assert_eq!(d.severity, Severity::Error);
                assert!(d.help.is_some(), "error without help: {d}");
                assert!(d.source_line.is_some(), "error without its line: {d}");
            }
            all.to_string()
        }
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("parsed without error:\n{src}"),
    }
}

/// True when `s` has a warning on `line` whose message contains `needle`.
pub(super) fn warned(s: &StageSetup, line: u32, needle: &str) -> bool {
    s.warnings
        .iter()
        .any(|w| w.severity == Severity::Warning && w.location.line == line && w.message.contains(needle))
}

fn arg(source: ArgSource, complement: bool, alpha_replicate: bool) -> Arg {
    Arg {
        source,
        complement,
        alpha_replicate,
    }
}

#[test]
fn every_receiver_form_sets_the_state() {
    let forms = [
        "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);",
        "pDevice->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);",
        "lpD3DDev->SetTextureStageState( 0, D3DTSS_COLOROP, D3DTOP_ADD );",
        "d3ddev.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);",
        "m_pd3dDevice->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);",
        "g_pApp->m_renderer.m_pDevice->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);",
        "IDirect3DDevice9_SetTextureStageState(pDev, 0, D3DTSS_COLOROP, D3DTOP_ADD);",
        "IDirect3DDevice8_SetTextureStageState(g_dev->x, 0, D3DTSS_COLOROP, D3DTOP_ADD);",
        "hr = pDevice->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);",
        "HRESULT hr = pDevice->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);",
        "V( pd3dDevice->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD) );",
        "V_RETURN(pd3dDevice->SetTextureStageState(0,\n    D3DTSS_COLOROP,\n    D3DTOP_ADD));",
    ];
    for src in forms {
        let s = parse_ok(src);
        assert_eq!(s.stages[0].color.op, TextureOp::Add, "{src}");
        assert!(s.warnings.is_empty(), "{src}: {:?}", s.warnings);
        assert_eq!(
            s.origin(StateRef::stage(0, "COLOROP")).map(|l| l.line),
            Some(if src.contains('\n') { 3 } else { 1 })
        );
    }
}

#[test]
fn if_failed_wrapper_applies_the_call_and_warns() {
    let s = parse_ok(
        "if (FAILED(hr = pDev->SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_ADD)))\n    return hr;\n",
    );
    assert_eq!(s.stages[1].color.op, TextureOp::Add);
    assert!(warned(&s, 1, "`if` is not modelled"));
    assert!(warned(&s, 2, "statement `return hr` is not modelled"));
    let s = parse_ok(
        "switch (n) {\ncase 1:\n    pDev->SetTexture(0, NULL); break;\n}\nHRESULT\nhr = pDev->SetTexture(1, NULL);",
    );
    assert!(warned(&s, 1, "`switch` is not modelled"));
    assert!(warned(&s, 2, "the code around this call is not modelled"));
    assert!(warned(&s, 3, "statement `break` is not modelled"));
    assert!(s.origin(StateRef::stage(1, "TEXTURE")).is_some());
}

#[test]
fn states_by_name_and_by_number_agree() {
    let names = "\
        SetTextureStageState(2, D3DTSS_COLOROP, D3DTOP_LERP);
        SetTextureStageState(2, D3DTSS_COLORARG0, D3DTA_TFACTOR);
        SetTextureStageState(2, D3DTSS_COLORARG1, D3DTA_SPECULAR);
        SetTextureStageState(2, D3DTSS_COLORARG2, D3DTA_DIFFUSE);
        SetTextureStageState(2, D3DTSS_ALPHAOP, D3DTOP_MULTIPLYADD);
        SetTextureStageState(2, D3DTSS_ALPHAARG0, D3DTA_CONSTANT);
        SetTextureStageState(2, D3DTSS_ALPHAARG1, D3DTA_TEMP);
        SetTextureStageState(2, D3DTSS_ALPHAARG2, D3DTA_CURRENT);
        SetTextureStageState(2, D3DTSS_RESULTARG, D3DTA_TEMP);
        SetTextureStageState(2, D3DTSS_TEXCOORDINDEX, 5);
        SetTextureStageState(2, D3DTSS_BUMPENVMAT00, F2DW(1.5f));
        SetTextureStageState(2, D3DTSS_BUMPENVMAT01, F2DW(-0.5f));
        SetTextureStageState(2, D3DTSS_BUMPENVMAT10, F2DW(0.25f));
        SetTextureStageState(2, D3DTSS_BUMPENVMAT11, F2DW(2.0f));
        SetTextureStageState(2, D3DTSS_BUMPENVLSCALE, F2DW(4.0f));
        SetTextureStageState(2, D3DTSS_BUMPENVLOFFSET, F2DW(0.125f));
        SetTextureStageState(2, D3DTSS_CONSTANT, 0x11223344);
    ";
    let numbers = "\
        SetTextureStageState(2, 1, 26); SetTextureStageState(2, 26, 3); SetTextureStageState(2, 2, 4);
        SetTextureStageState(2, 3, 0); SetTextureStageState(2, 4, 25); SetTextureStageState(2, 27, 6);
        SetTextureStageState(2, 5, 5); SetTextureStageState(2, 6, 1); SetTextureStageState(2, 28, 5);
        SetTextureStageState(2, 11, 5);
        SetTextureStageState(2, 7, 0x3fc00000); SetTextureStageState(2, 8, 0xbf000000);
        SetTextureStageState(2, 9, 0x3e800000); SetTextureStageState(2, 10, 0x40000000);
        SetTextureStageState(2, 22, 0x40800000); SetTextureStageState(2, 23, 0x3e000000);
        SetTextureStageState(2, 32, 287454020);
    ";
    let a = parse_ok(names);
    let b = parse_ok(numbers);
    assert!(a.same_state(&b));
    let st = &a.stages[2];
    assert_eq!(st.color.op, TextureOp::Lerp);
    assert_eq!(
        st.color.args,
        [
            Arg::plain(ArgSource::TFactor),
            Arg::plain(ArgSource::Specular),
            Arg::plain(ArgSource::Diffuse)
        ]
    );
    assert_eq!(st.alpha.args[0], Arg::plain(ArgSource::Constant));
    assert_eq!(st.result, ResultTarget::Temp);
    assert_eq!(st.texcoord_index, 5);
    assert_eq!(st.bump_env_mat, [1.5, -0.5, 0.25, 2.0]);
    assert_eq!((st.bump_env_lscale, st.bump_env_loffset), (4.0, 0.125));
    assert_eq!(st.constant, 0x1122_3344);
    assert_eq!(a.origins.len(), 17);
}

#[test]
fn numbers_hex_decimal_suffixes_casts_and_parentheses() {
    for v in [
        "0x80ff8040",
        "0X80FF8040",
        "0x80ff8040UL",
        "0x80ff8040u",
        "2164228160",
        "2164228160L",
        "(DWORD)0x80ff8040",
        "((DWORD)(0x80ff8040))",
        "0x80000000 | 0x00ff0000 | 0x8040",
        "020077700100",
    ] {
        let s = parse_ok(&format!("pDev->SetRenderState(D3DRS_TEXTUREFACTOR, {v});"));
        assert_eq!(s.render.texture_factor, 0x80ff_8040, "{v}");
    }
}

#[test]
fn complement_and_alpha_replicate() {
    let s = parse_ok(
        "SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE | D3DTA_COMPLEMENT);
         SetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_ALPHAREPLICATE | D3DTA_CURRENT);
         SetTextureStageState(0, D3DTSS_ALPHAARG1, (D3DTA_TFACTOR | D3DTA_COMPLEMENT | D3DTA_ALPHAREPLICATE));
         SetTextureStageState(0, D3DTSS_ALPHAARG2, 0x32);",
    );
    assert_eq!(s.stages[0].color.args[1], arg(ArgSource::Texture, true, false));
    assert_eq!(s.stages[0].color.args[2], arg(ArgSource::Current, false, true));
    assert_eq!(s.stages[0].alpha.args[1], arg(ArgSource::TFactor, true, true));
    assert_eq!(s.stages[0].alpha.args[2], arg(ArgSource::Texture, true, true));
}

#[test]
fn texcoordindex_flags() {
    let s = parse_ok(
        "SetTextureStageState(1, D3DTSS_TEXCOORDINDEX, 0 | D3DTSS_TCI_PASSTHRU);
         SetTextureStageState(2, D3DTSS_TEXCOORDINDEX, D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR | 3);
         SetTextureStageState(3, D3DTSS_TEXCOORDINDEX, 0x40001);",
    );
    assert_eq!(
        [
            s.stages[1].texcoord_index,
            s.stages[2].texcoord_index,
            s.stages[3].texcoord_index
        ],
        [0, 3, 1]
    );
    use crate::texgen::TexGen;
    assert_eq!(s.stages[1].texgen, TexGen::PassThru);
    assert_eq!(s.stages[2].texgen, TexGen::CameraSpaceReflectionVector);
    // SPHEREMAP is not generated: it warns and stays PASSTHRU.
    assert_eq!(s.stages[3].texgen, TexGen::PassThru);
    assert!(warned(&s, 3, "texgen (D3DTSS_TCI_SPHEREMAP) not modelled yet"));
    assert_eq!(s.warnings.len(), 1);
}

#[test]
fn texgen_flags_of_every_camera_space_mode() {
    let s = parse_ok(
        "SetTextureStageState(0, D3DTSS_TEXCOORDINDEX, D3DTSS_TCI_CAMERASPACENORMAL);
         SetTextureStageState(1, D3DTSS_TEXCOORDINDEX, 0x20001);",
    );
    use crate::texgen::TexGen;
    assert_eq!(s.stages[0].texgen, TexGen::CameraSpaceNormal);
    assert_eq!(
        (s.stages[1].texgen, s.stages[1].texcoord_index),
        (TexGen::CameraSpacePosition, 1)
    );
    assert!(s.warnings.is_empty());
}

#[test]
fn float_forms() {
    let s = parse_ok(
        "float fHalf = 0.5f;
         FLOAT fScale = 1e-3f, fNeg = -0.25f;
         const float one = 1;
         pDev->SetTextureStageState(0, D3DTSS_BUMPENVMAT00, F2DW(0.5f));
         pDev->SetTextureStageState(0, D3DTSS_BUMPENVMAT01, FtoDW(-0.25f));
         pDev->SetTextureStageState(0, D3DTSS_BUMPENVMAT10, *(DWORD*)&fScale);
         pDev->SetTextureStageState(0, D3DTSS_BUMPENVMAT11, *((DWORD*)&fNeg));
         pDev->SetTextureStageState(0, D3DTSS_BUMPENVLSCALE, 0.5);
         pDev->SetTextureStageState(0, D3DTSS_BUMPENVLOFFSET, -0.25f);
         pDev->SetTextureStageState(1, D3DTSS_BUMPENVMAT00, 0x3f800000);
         pDev->SetTextureStageState(1, D3DTSS_BUMPENVMAT01, *(DWORD *)(&fHalf));
         pDev->SetTextureStageState(1, D3DTSS_BUMPENVMAT10, F2DW(one));
         pDev->SetTextureStageState(1, D3DTSS_BUMPENVMAT11, F2DW(2));
         pDev->SetTextureStageState(1, D3DTSS_BUMPENVLSCALE, (DWORD)F2DW(fHalf));
         pDev->SetTextureStageState(1, D3DTSS_BUMPENVLOFFSET, 0);",
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let [s0, s1] = [&s.stages[0], &s.stages[1]];
    assert_eq!(s0.bump_env_mat, [0.5, -0.25, 1e-3, -0.25]);
    assert_eq!((s0.bump_env_lscale, s0.bump_env_loffset), (0.5, -0.25));
    assert_eq!(s1.bump_env_mat, [1.0, 0.5, 1.0, 2.0]);
    assert_eq!((s1.bump_env_lscale, s1.bump_env_loffset), (0.5, 0.0));
}

#[test]
fn render_states_and_colour_macros() {
    let cases = [
        (
            "pDev->SetRenderState(D3DRS_TEXTUREFACTOR, D3DCOLOR_ARGB(0x80, 255, 128, 64));",
            0x80ff_8040,
        ),
        (
            "lpDev->SetRenderState(D3DRENDERSTATE_TEXTUREFACTOR, D3DCOLOR_RGBA(255, 128, 64, 128));",
            0x80ff_8040,
        ),
        (
            "SetRenderState(D3DRS_TEXTUREFACTOR, D3DCOLOR_XRGB(255, 128, 64));",
            0xffff_8040,
        ),
        (
            "SetRenderState(60, D3DCOLOR_COLORVALUE(1.0f, 0.5f, 0.25f, 0.5));",
            0x7fff_7f3f,
        ),
    ];
    for (src, want) in cases {
        let s = parse_ok(src);
        assert_eq!(s.render.texture_factor, want, "{src}");
        assert_eq!(
            s.origin(StateRef::render("TEXTUREFACTOR")).map(|l| l.col),
            Some(src.find("D3DCOLOR").map_or(0, |c| c as u32 + 1))
        );
    }
    let s = parse_ok("SetTextureStageState(3, D3DTSS_CONSTANT, D3DCOLOR_ARGB(1, 2, 3, 4));\nSetRenderState(D3DRS_LIGHTING, FALSE);\nSetRenderState(137, 0);");
    assert_eq!(s.stages[3].constant, 0x0102_0304);
    assert!(warned(&s, 2, "render state D3DRS_LIGHTING is not modelled yet"));
    assert!(warned(&s, 3, "render state 137 is not modelled yet"));
}

#[test]
fn set_texture_binds_resolves_and_clears() {
    let s = parse_at(
        "SetTexture(0, \"bricks.png\");\nSetTexture(1, \"maps/n.png\");\nSetTexture(1, NULL);\nSetTexture(2, \"a.png\");\nSetTexture(2, 0);\nSetTexture(3, \"b.png\"); SetTexture(3, nullptr);\npDev->SetTexture(4, m_pNormalMap);",
        "scenes/dot3/setup.tss",
    );
    assert_eq!(
        s.textures[0].as_ref().map(|t| t.path.clone()),
        Some(PathBuf::from("scenes/dot3/bricks.png"))
    );
    assert!(s.textures[1..].iter().all(Option::is_none));
    assert!(warned(
        &s,
        7,
        "cannot tell which file `m_pNormalMap` holds; stage 4 is left unbound"
    ));
    let origin = s.origin(StateRef::stage(4, "TEXTURE")).cloned();
    assert_eq!(
        origin.map(|l| (l.file, l.line, l.col)),
        Some((PathBuf::from("scenes/dot3/setup.tss"), 7, 21))
    );
    let plain = parse_ok("SetTexture(5, \"x.png\");");
    assert_eq!(
        plain.textures[5].as_ref().map(|t| t.path.clone()),
        Some(PathBuf::from("x.png"))
    );
}

#[test]
fn comments_and_blank_lines() {
    let s = parse_ok(
        "// line comment\n\n/* a block\n   comment */ SetTextureStageState(0, /* inline */ D3DTSS_COLOROP, // trailing\n    D3DTOP_SUBTRACT);\n\n",
    );
    assert_eq!(s.stages[0].color.op, TextureOp::Subtract);
    let at = s.origin(StateRef::stage(0, "COLOROP")).map(|l| (l.line, l.col));
    assert_eq!(at, Some((5, 5)));
    assert!(s.warnings.is_empty());
}

#[test]
fn unmodelled_code_warns_on_its_line() {
    let s = parse_ok(
        "#include <d3d9.h>
LPDIRECT3DTEXTURE9 pTex = NULL;
pDevice->SetSamplerState(0, D3DSAMP_SRGBTEXTURE, TRUE);
pDevice->DrawPrimitive(D3DPT_TRIANGLESTRIP, 0, 2);
hr = S_OK;
pDevice->SetSamplerState(9, D3DSAMP_MINFILTER, D3DTEXF_LINEAR);
pDevice->SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT2);
pDevice->SetTextureStageState(0, 24, 1);
for (int i = 0; i < 8; i++) {
    pDevice->SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_DISABLE);
}
void Setup(IDirect3DDevice9* d) {
}
",
    );
    for (line, needle) in [
        (1, "preprocessor line `#include <d3d9.h>`"),
        (
            2,
            "statement `LPDIRECT3DTEXTURE9 pTex = NULL` is not modelled; ignored",
        ),
        (
            3,
            "sampler state D3DSAMP_SRGBTEXTURE is not modelled yet; ignored",
        ),
        (4, "call to `DrawPrimitive` is not modelled; ignored"),
        (5, "statement `hr = S_OK` is not modelled"),
        (6, "sampler 9 is read by pixel shaders only; ignored"),
        (9, "`for` is not modelled"),
        (12, "`void Setup(IDirect3DDevice9* d)` is not modelled"),
    ] {
        assert!(
            warned(&s, line, needle),
            "line {line}: {needle}\n{:#?}",
            s.warnings
        );
    }
    assert!(s
        .warnings
        .iter()
        .all(|w| w.location.file == Path::new("setup.tss")));
    // Lines 7 and 8 are modelled: the later COUNT1 (by code 24) wins.
    assert_eq!(s.stages[0].transform.flags, 1);
    assert!(!s
        .warnings
        .iter()
        .any(|w| w.message.contains("TEXTURETRANSFORMFLAGS")));
}

#[test]
fn ternary_stage_is_an_error_not_a_guess() {
    let e = parse_err("pDevice->SetTextureStageState(i == 0 ? 1 : 1, D3DTSS_COLOROP, D3DTOP_DISABLE);");
    assert!(e.starts_with("setup.tss:1:31: error: unknown name `i`"), "{e}");
}

#[test]
fn later_writes_win_and_origins_follow() {
    let s = parse_ok("SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);\nSetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SUBTRACT);");
    assert_eq!(s.stages[0].color.op, TextureOp::Subtract);
    assert_eq!(
        s.origin(StateRef::stage(0, "COLOROP")).map(|l| (l.line, l.col)),
        Some((2, 41))
    );
}

/// The DX8 SDK BumpEarth-style setup, pasted as it stood in the sample.
pub(super) const BUMP_EARTH: &str = r#"
    // Set up the textures
    m_pd3dDevice->SetTexture( 0, m_pEarthTexture );
    m_pd3dDevice->SetTexture( 1, m_psBumpMap );
    m_pd3dDevice->SetTexture( 2, m_pEnvMapTexture );

    m_pd3dDevice->SetTextureStageState( 0, D3DTSS_COLOROP,   D3DTOP_MODULATE );
    m_pd3dDevice->SetTextureStageState( 0, D3DTSS_COLORARG1, D3DTA_TEXTURE );
    m_pd3dDevice->SetTextureStageState( 0, D3DTSS_COLORARG2, D3DTA_DIFFUSE );
    m_pd3dDevice->SetTextureStageState( 0, D3DTSS_MINFILTER, D3DTEXF_LINEAR );
    m_pd3dDevice->SetTextureStageState( 0, D3DTSS_MAGFILTER, D3DTEXF_LINEAR );

    m_pd3dDevice->SetTextureStageState( 1, D3DTSS_TEXCOORDINDEX, 1 );
    m_pd3dDevice->SetTextureStageState( 1, D3DTSS_COLOROP,   D3DTOP_BUMPENVMAPLUMINANCE );
    m_pd3dDevice->SetTextureStageState( 1, D3DTSS_COLORARG1, D3DTA_TEXTURE );
    m_pd3dDevice->SetTextureStageState( 1, D3DTSS_COLORARG2, D3DTA_CURRENT );
    m_pd3dDevice->SetTextureStageState( 1, D3DTSS_BUMPENVMAT00, F2DW(0.5f) );
    m_pd3dDevice->SetTextureStageState( 1, D3DTSS_BUMPENVMAT01, F2DW(0.0f) );
    m_pd3dDevice->SetTextureStageState( 1, D3DTSS_BUMPENVMAT10, F2DW(0.0f) );
    m_pd3dDevice->SetTextureStageState( 1, D3DTSS_BUMPENVMAT11, F2DW(0.5f) );
    m_pd3dDevice->SetTextureStageState( 1, D3DTSS_BUMPENVLSCALE, F2DW(4.0f) );
    m_pd3dDevice->SetTextureStageState( 1, D3DTSS_BUMPENVLOFFSET, F2DW(0.0f) );

    m_pd3dDevice->SetTextureStageState( 2, D3DTSS_TEXCOORDINDEX, 0 );
    m_pd3dDevice->SetTextureStageState( 2, D3DTSS_COLOROP,   D3DTOP_ADD );
    m_pd3dDevice->SetTextureStageState( 2, D3DTSS_COLORARG1, D3DTA_TEXTURE );
    m_pd3dDevice->SetTextureStageState( 2, D3DTSS_COLORARG2, D3DTA_CURRENT );
    m_pd3dDevice->SetTextureStageState( 3, D3DTSS_COLOROP,   D3DTOP_DISABLE );

    m_pd3dDevice->SetRenderState( D3DRS_TEXTUREFACTOR, 0xff808080 );
    m_pd3dDevice->SetRenderState( D3DRS_WRAP0, D3DWRAP_U | D3DWRAP_V );
"#;

#[test]
fn sdk_sample_block_parses() {
    let s = parse_ok(BUMP_EARTH);
    assert_eq!(s.active_stage_count(), 3);
    assert_eq!(s.stages[1].color.op, TextureOp::BumpEnvMapLuminance);
    assert_eq!(s.stages[1].bump_env_mat, [0.5, 0.0, 0.0, 0.5]);
    assert_eq!(s.stages[1].bump_env_lscale, 4.0);
    assert_eq!(s.stages[1].texcoord_index, 1);
    assert_eq!(s.stages[2].color.op, TextureOp::Add);
    assert_eq!(s.render.texture_factor, 0xff80_8080);
    // Three texture variables and one render state; the filter states are modelled.
    assert_eq!(s.warnings.len(), 4, "{:#?}", s.warnings);
    let linear = crate::sampler::TextureFilter::Linear;
    assert_eq!(
        (s.samplers[0].min_filter, s.samplers[0].mag_filter),
        (linear, linear)
    );
    assert!(s
        .origin(StateRef::stage(0, "MINFILTER"))
        .is_some_and(|l| l.line == 10));
    assert!(warned(&s, 31, "D3DRS_WRAP0"));
}

#[test]
fn documented_direct3d_example_parses() {
    let doc = super::tests_native::doc_block(0);
    assert_eq!(super::detect_syntax(&doc), super::Syntax::Direct3D);
    let s = parse_ok(&doc);
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert_eq!(s.stages[0].color.op, TextureOp::DotProduct3);
    assert_eq!(s.stages[1].color.args[1], arg(ArgSource::Texture, true, false));
    assert_eq!(
        (s.stages[1].bump_env_lscale, s.stages[1].bump_env_mat[0]),
        (4.0, 0.5)
    );
    assert_eq!(s.render.texture_factor, 0xff80_80ff);
}

#[test]
fn crlf_line_endings_count_like_lf() {
    let s = parse_ok("SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);\r\n// c\r\nSetTextureStageState(0,\r\n D3DTSS_ALPHAOP, D3DTOP_ADD);\r\n");
    assert_eq!(
        s.origin(StateRef::stage(0, "ALPHAOP")).map(|l| (l.line, l.col)),
        Some((4, 18))
    );
}

#[test]
fn small_integer_for_a_float_state_is_a_bit_pattern_with_a_warning() {
    let s = parse_ok("SetTextureStageState(0, D3DTSS_BUMPENVLSCALE, 1);");
    assert_eq!(s.stages[0].bump_env_lscale, f32::from_bits(1));
    assert!(warned(
        &s,
        1,
        "the DWORD 1 is read as the bit pattern of the float"
    ));
    assert!(s.warnings[0]
        .help
        .as_deref()
        .is_some_and(|h| h.contains("F2DW(1.0f)")));
}
