//! Tests of the native syntax, of syntax detection, and that both
//! syntaxes give the same model for the same setup.

use std::path::PathBuf;

use super::tests_d3d::{parse_at, parse_ok, warned};
use super::{detect_syntax, Syntax};
use crate::setup::StateRef;
use crate::stage::{Arg, ArgSource, ResultTarget, TextureOp};

/// The `n`th code block of `docs/tss-format.md`, the module documentation
/// (0: the Direct3D example, 1: the native one, 6: native render state).
pub(super) fn doc_block(n: usize) -> String {
    let blocks = crate::doc_blocks::fenced_blocks(include_str!("../../../../docs/tss-format.md"));
    blocks.get(n).map(|(.., body)| body.clone()).unwrap_or_default()
}

#[test]
fn documented_example_parses() {
    let doc = doc_block(1);
    assert_eq!(detect_syntax(&doc), Syntax::Native);
    let s = parse_at(&doc, "scenes/a.tss");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert_eq!(s.render.texture_factor, 0x80ff_8040);
    let s0 = &s.stages[0];
    assert_eq!(
        s.textures[0].as_ref().map(|t| t.path.clone()),
        Some(PathBuf::from("scenes/normal.png"))
    );
    assert_eq!(s0.color.op, TextureOp::DotProduct3);
    assert_eq!(
        s0.color.args[1..],
        [Arg::plain(ArgSource::Texture), Arg::plain(ArgSource::TFactor)]
    );
    assert_eq!(
        (s0.alpha.op, s0.alpha.args[1]),
        (TextureOp::SelectArg1, Arg::plain(ArgSource::Texture))
    );
    assert_eq!(s0.result, ResultTarget::Temp);
    assert_eq!(s0.texcoord_index, 1);
    assert_eq!(s0.bump_env_mat, [1.0, 0.0, 0.0, 1.0]);
    assert_eq!(
        (s0.bump_env_lscale, s0.bump_env_loffset, s0.constant),
        (1.0, 0.0, 0xffff_ffff)
    );
    let s1 = &s.stages[1];
    assert_eq!(s1.color.op, TextureOp::AddSigned);
    assert_eq!(
        s1.color.args[1],
        Arg {
            source: ArgSource::Texture,
            complement: true,
            alpha_replicate: false
        }
    );
    assert_eq!(s1.color.args[0], Arg::plain(ArgSource::Temp));
    assert_eq!(s1.alpha.op, TextureOp::Lerp);
    assert_eq!(
        s1.alpha.args,
        [
            Arg {
                source: ArgSource::TFactor,
                complement: false,
                alpha_replicate: true
            },
            Arg::plain(ArgSource::Texture),
            Arg::plain(ArgSource::Current)
        ]
    );
    assert_eq!(
        s.origin(StateRef::stage(1, "ALPHAARG0")).map(|l| (l.line, l.col)),
        Some((17, 18))
    );
    assert_eq!(
        s.origin(StateRef::stage(1, "COLORARG0")).map(|l| (l.line, l.col)),
        Some((18, 17))
    );
    assert_eq!(
        s.origin(StateRef::stage(0, "BUMPENVMAT10"))
            .map(|l| (l.line, l.col)),
        Some((10, 29))
    );
    assert_eq!(
        s.origin(StateRef::render("TEXTUREFACTOR"))
            .map(|l| (l.line, l.col)),
        Some((2, 11))
    );
}

#[test]
fn positional_args_fill_what_the_op_reads() {
    let s = parse_ok(
        "stage 0 { color = selectarg2(diffuse)  alpha = multiplyadd(specular, temp, constant) }
         stage 1 { color = disable  alpha = bumpenvmap() }
         stage 2 { color = modulate  alpha = premodulate(tfactor) }
         stage 3 { color = texture.alpha  alpha = 1-current.a }",
    );
    let st = &s.stages;
    assert_eq!(
        (st[0].color.op, st[0].color.args[2]),
        (TextureOp::SelectArg2, Arg::plain(ArgSource::Diffuse))
    );
    assert_eq!(
        st[0].color.args[1],
        Arg::plain(ArgSource::Texture),
        "untouched args keep their defaults"
    );
    assert_eq!(
        st[0].alpha.args,
        [ArgSource::Specular, ArgSource::Temp, ArgSource::Constant].map(Arg::plain)
    );
    assert_eq!(
        (st[1].color.op, st[1].alpha.op),
        (TextureOp::Disable, TextureOp::BumpEnvMap)
    );
    assert_eq!(st[2].color.op, TextureOp::Modulate);
    assert_eq!(
        st[2].color.args,
        crate::stage::Stage::default_for(2).color.args,
        "an op alone keeps the args"
    );
    assert_eq!(
        (st[2].alpha.op, st[2].alpha.args[1]),
        (TextureOp::PreModulate, Arg::plain(ArgSource::TFactor))
    );
    assert_eq!(st[3].color.op, TextureOp::SelectArg1);
    assert_eq!(
        st[3].color.args[1],
        Arg {
            source: ArgSource::Texture,
            complement: false,
            alpha_replicate: true
        }
    );
    assert_eq!(
        st[3].alpha.args[1],
        Arg {
            source: ArgSource::Current,
            complement: true,
            alpha_replicate: true
        }
    );
    assert!(s.origin(StateRef::stage(1, "COLORARG1")).is_none());
}

#[test]
fn names_are_case_insensitive_and_accept_d3d_spellings() {
    let a = parse_ok(
        "STAGE 0 { Color = MODULATE2X(Texture, D3DTA_DIFFUSE); ColorOp = d3dtop_modulate4x; TEXTURE = NONE }",
    );
    assert_eq!(a.stages[0].color.op, TextureOp::Modulate4x);
    assert_eq!(a.stages[0].color.args[2], Arg::plain(ArgSource::Diffuse));
    assert_eq!(a.origin(StateRef::stage(0, "TEXTURE")).map(|l| l.col), Some(94));
}

#[test]
fn colours_floats_and_single_settings() {
    let s = parse_ok(
        "texturefactor = argb(128, 255, 128, 64)
         stage 4 { constant = rgba(1, 2, 3, 4); bumpenvmat01 = -0.5; bumpenvmat11 = 2; lscale = 1e-3; loffset = -1 }
         stage 5 { constant = xrgb(1, 2, 3), constant = colorvalue(1.0, 0.5, 0.25, 0.5) }
         stage 6 { alphaarg2 = 1-tfactor  resultarg = current  texcoordindex = 7 }",
    );
    assert_eq!(s.render.texture_factor, 0x80ff_8040);
    assert_eq!(s.stages[4].constant, 0x0401_0203);
    assert_eq!(s.stages[4].bump_env_mat, [0.0, -0.5, 0.0, 2.0]);
    assert_eq!(
        (s.stages[4].bump_env_lscale, s.stages[4].bump_env_loffset),
        (1e-3, -1.0)
    );
    assert_eq!(s.stages[5].constant, 0x7fff_7f3f);
    assert_eq!(
        s.stages[6].alpha.args[2],
        Arg {
            source: ArgSource::TFactor,
            complement: true,
            alpha_replicate: false
        }
    );
    assert_eq!(s.stages[6].texcoord_index, 7);
    assert!(s.origin(StateRef::stage(6, "RESULTARG")).is_some());
}

#[test]
fn syntax_detection() {
    for (src, want) in [
        ("stage 0 { }", Syntax::Native),
        ("# comment\n\n// more\n/* block */ tfactor = 1", Syntax::Native),
        ("color = texture", Syntax::Native),
        ("Stage\n 3 {}", Syntax::Native),
        (
            "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);",
            Syntax::Direct3D,
        ),
        ("#include <d3d9.h>\npDev->SetTexture(0, NULL);", Syntax::Direct3D),
        ("stage = 1;", Syntax::Direct3D),
        ("texture == 1;", Syntax::Direct3D),
        ("", Syntax::Direct3D),
        ("/* unterminated", Syntax::Direct3D),
    ] {
        assert_eq!(detect_syntax(src), want, "{src:?}");
    }
    assert!(parse_ok("").same_state(&crate::setup::StageSetup::default()));
    assert!(parse_ok("# only a comment\n").warnings.is_empty());
}

#[test]
fn dot3_then_modulate_is_the_same_in_both_syntaxes() {
    let d3d = parse_at(
        r#"
        pDevice->SetRenderState(D3DRS_TEXTUREFACTOR, D3DCOLOR_ARGB(255, 128, 128, 255));
        pDevice->SetTexture(0, "normal.png");
        pDevice->SetTextureStageState(0, D3DTSS_COLOROP,   D3DTOP_DOTPRODUCT3);
        pDevice->SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE);
        pDevice->SetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_TFACTOR);
        pDevice->SetTextureStageState(0, D3DTSS_ALPHAOP,   D3DTOP_SELECTARG1);
        pDevice->SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_TEXTURE);
        pDevice->SetTexture(1, "base.png");
        pDevice->SetTextureStageState(1, D3DTSS_COLOROP,   D3DTOP_MODULATE);
        pDevice->SetTextureStageState(1, D3DTSS_COLORARG1, D3DTA_TEXTURE);
        pDevice->SetTextureStageState(1, D3DTSS_COLORARG2, D3DTA_CURRENT);
        pDevice->SetTextureStageState(2, D3DTSS_COLOROP,   D3DTOP_DISABLE);
        "#,
        "dot3/setup.tss",
    );
    let native = parse_at(
        r#"
        tfactor = argb(255, 128, 128, 255)
        stage 0 {
            texture = "normal.png"
            color = dotproduct3(texture, tfactor)
            alpha = texture
        }
        stage 1 {
            texture = "base.png"
            color = modulate(texture, current)
        }
        stage 2 { color = disable }
        "#,
        "dot3/setup.tss",
    );
    assert!(
        d3d.same_state(&native),
        "{:#?}\n{:#?}",
        d3d.stages[..2].to_vec(),
        native.stages[..2].to_vec()
    );
    assert_eq!(d3d.active_stage_count(), 2);
    assert!(d3d.warnings.is_empty() && native.warnings.is_empty());
    assert!(
        d3d.origins.keys().eq(native.origins.keys()),
        "both record the same states"
    );
}

#[test]
fn emboss_is_the_same_in_both_syntaxes() {
    let d3d = parse_ok(
        "lpDev->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
         lpDev->SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE);
         lpDev->SetTextureStageState(0, D3DTSS_TEXCOORDINDEX, 0);
         lpDev->SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_ADDSIGNED);
         lpDev->SetTextureStageState(1, D3DTSS_COLORARG1, D3DTA_TEXTURE | D3DTA_COMPLEMENT);
         lpDev->SetTextureStageState(1, D3DTSS_COLORARG2, D3DTA_CURRENT);
         lpDev->SetTextureStageState(1, D3DTSS_TEXCOORDINDEX, 1);
         lpDev->SetTextureStageState(2, D3DTSS_COLOROP, D3DTOP_MODULATE);
         lpDev->SetTextureStageState(2, D3DTSS_COLORARG1, D3DTA_CURRENT);
         lpDev->SetTextureStageState(2, D3DTSS_COLORARG2, D3DTA_DIFFUSE);",
    );
    let native = parse_ok(
        "stage 0 { color = texture; texcoord = 0 }
         stage 1 { color = addsigned(1-texture, current); texcoord = 1 }
         stage 2 { color = modulate(current, diffuse) }",
    );
    assert!(d3d.same_state(&native));
    assert_eq!(
        native.stages[1].color.args[1],
        Arg {
            source: ArgSource::Texture,
            complement: true,
            alpha_replicate: false
        }
    );
    assert_eq!(native.active_stage_count(), 3);
    let changed = parse_ok("stage 0 { color = texture; texcoord = 0 }\nstage 1 { color = addsigned(texture, current); texcoord = 1 }");
    assert!(!d3d.same_state(&changed));
}

#[test]
fn native_texgen_flag_warns() {
    let s = parse_ok("stage 0 {\n  texcoord = 1 | D3DTSS_TCI_SPHEREMAP\n}");
    assert_eq!(s.stages[0].texcoord_index, 1);
    assert!(warned(&s, 2, "texgen (D3DTSS_TCI_SPHEREMAP) not modelled yet"));
}

#[test]
fn native_texgen_flag_sets_the_mode() {
    let s = parse_ok("stage 0 {\n  texcoord = 2 | D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR\n}");
    assert_eq!(
        s.stages[0].texgen,
        crate::texgen::TexGen::CameraSpaceReflectionVector
    );
    assert_eq!(s.stages[0].texcoord_index, 2);
    assert!(s.warnings.is_empty());
}
