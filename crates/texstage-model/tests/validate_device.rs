//! ValidateDevice answers of the shipped profiles for the lecture's
//! scenes: what the cards' sources say each could run.

use std::path::{Path, PathBuf};

use texstage_model::binding::TextureKind;
use texstage_model::format::TextureFormat;
use texstage_model::profile::{self, Profile};
use texstage_model::tss::load_tss;
use texstage_model::validate_device::{validate_device, D3dError, StageTexture};
use texstage_model::{StageSetup, MAX_STAGES};

fn scene_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
}

/// The setup's `SetTexture` PNGs as validation sees them (a bump stage's
/// PNG read as V8U8, as texstage reads it).
fn textures_of(setup: &StageSetup) -> [Option<StageTexture>; MAX_STAGES] {
    std::array::from_fn(|i| {
        setup.textures[i].as_ref().map(|_| StageTexture {
            format: if setup.stages[i].color.op.is_bump() {
                TextureFormat::V8U8
            } else {
                TextureFormat::A8R8G8B8
            },
            kind: TextureKind::Flat,
            size: [256, 256],
        })
    })
}

fn answer(setup_file: &str, card: &str) -> Result<u32, texstage_model::validate_device::Refusal> {
    let setup = load_tss(&scene_file(setup_file)).unwrap();
    let profile: Profile = profile::find(card).unwrap();
    validate_device(&setup, &textures_of(&setup), &profile).map(|v| v.passes)
}

#[test]
fn dot3_validates_on_geforce_and_radeon_and_fails_on_tnt2_g400_voodoo3_naming_dotproduct3() {
    for card in [
        "geforce256",
        "geforce2_gts",
        "geforce3",
        "radeon7500",
        "radeon8500",
        "reference",
    ] {
        assert_eq!(
            answer("dot3.tss", card).map_err(|r| r.to_string()),
            Ok(1),
            "{card}"
        );
    }
    for card in ["riva_tnt2", "g400", "voodoo3"] {
        let r = answer("dot3.tss", card).unwrap_err();
        assert_eq!(r.error, D3dError::UnsupportedColorOperation, "{card}");
        assert_eq!(r.stage, Some(0));
        let text = r.to_string();
        assert!(
            text.contains("DOTPRODUCT3") && text.contains("D3DERR_UNSUPPORTEDCOLOROPERATION"),
            "{text}"
        );
        let at = r.at.expect("located");
        let text = std::fs::read_to_string(scene_file("dot3.tss")).unwrap();
        let line = text
            .lines()
            .position(|l| l.contains("D3DTOP_DOTPRODUCT3"))
            .unwrap()
            + 1;
        assert!(at.file.ends_with("dot3.tss") && at.line as usize == line, "{at}");
    }
}

#[test]
fn dot3_in_stage_one_fails_on_permedia3_only() {
    assert_eq!(answer("dot3.tss", "permedia3").map_err(|r| r.to_string()), Ok(1));
    let r = answer("dot3_stage1.tss", "permedia3").unwrap_err();
    assert_eq!((r.error, r.stage), (D3dError::UnsupportedColorOperation, Some(1)));
    assert!(
        r.to_string().contains("stage 0 only") && r.instead.contains("move"),
        "{r}"
    );
    let dot3_cards = profile::builtin()
        .into_iter()
        .filter(|p| answer("dot3.tss", &p.name).is_ok());
    for p in dot3_cards {
        let got = answer("dot3_stage1.tss", &p.name);
        assert_eq!(got.is_err(), p.name == "permedia3", "{}: {got:?}", p.name);
    }
}

#[test]
fn embm_validates_on_g400_radeons_geforce3_and_fails_on_geforce2_naming_bumpenvmap() {
    for card in [
        "g400",
        "radeon7500",
        "radeon8500",
        "geforce3",
        "kyro2",
        "reference",
    ] {
        assert_eq!(
            answer("embm.tss", card).map_err(|r| r.to_string()),
            Ok(1),
            "{card}"
        );
    }
    for card in ["geforce2_gts", "geforce256", "riva_tnt2", "permedia3", "voodoo3"] {
        let r = answer("embm.tss", card).unwrap_err();
        assert_eq!(r.error, D3dError::UnsupportedColorOperation, "{card}");
        assert!(r.missing.contains("BUMPENVMAP"), "{card}: {r}");
    }
}

#[test]
fn three_texture_emboss_is_too_many_operations_on_two_texture_cards() {
    let r = answer("emboss.tss", "geforce256").unwrap_err();
    assert_eq!((r.error, r.stage), (D3dError::TooManyOperations, Some(2)));
    assert!(r.missing.contains("MaxSimultaneousTextures = 2"), "{r}");
    assert_eq!(
        answer("emboss.tss", "radeon7500").map_err(|r| r.to_string()),
        Ok(1)
    );
    // Voodoo3 has neither ADDSIGNED nor MODULATE2X.
    let r = answer("emboss.tss", "voodoo3").unwrap_err();
    assert_eq!((r.error, r.stage), (D3dError::UnsupportedColorOperation, Some(1)));
}

fn parse(text: &str) -> StageSetup {
    texstage_model::tss::parse_tss(text, Path::new("t.tss")).unwrap()
}

#[test]
fn args_filters_and_formats_give_their_own_errors() {
    let p = |n: &str| profile::find(n).unwrap();
    let temp = parse("SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULATE);\nSetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_TEMP);\n");
    let r = validate_device(&temp, &Default::default(), &p("geforce256")).unwrap_err();
    assert_eq!(r.error, D3dError::UnsupportedColorArg);
    assert_eq!(r.at.map(|a| a.line), Some(2));
    assert!(validate_device(&temp, &Default::default(), &p("geforce3")).is_ok());

    let alpha = parse("SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_LERP);\n");
    let r = validate_device(&alpha, &Default::default(), &p("permedia3")).unwrap_err();
    assert_eq!(r.error, D3dError::UnsupportedAlphaOperation);

    let g400 = parse(
        "SetTexture(0, \"a.png\");\nSetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULATEALPHA_ADDCOLOR);\nSetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_DIFFUSE);\nSetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_TEXTURE);\n",
    );
    let r = validate_device(&g400, &textures_of(&g400), &p("g400")).unwrap_err();
    assert_eq!(r.error, D3dError::UnsupportedColorArg);
    assert_eq!(r.state.map(|s| s.name), Some("COLORARG2"));

    let trilinear = parse(
        "SetTexture(0, \"a.png\");\nSetTexture(1, \"b.png\");\nSetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_MODULATE);\nSetSamplerState(1, D3DSAMP_MIPFILTER, D3DTEXF_LINEAR);\n",
    );
    let r = validate_device(&trilinear, &textures_of(&trilinear), &p("riva_tnt2")).unwrap_err();
    assert_eq!(r.error, D3dError::ConflictingTextureFilter);
    assert!(validate_device(&trilinear, &textures_of(&trilinear), &p("geforce256")).is_ok());

    let one = parse("SetTexture(0, \"a.png\");\n");
    let mut cube = textures_of(&one);
    cube[0].as_mut().unwrap().kind = TextureKind::Cube;
    assert_eq!(
        validate_device(&one, &cube, &p("g400")).unwrap_err().error,
        D3dError::NotAvailable
    );
    let mut signed = textures_of(&one);
    signed[0].as_mut().unwrap().format = TextureFormat::L6V5U5;
    assert_eq!(
        validate_device(&one, &signed, &p("geforce3")).unwrap_err().error,
        D3dError::WrongTextureFormat
    );
    assert!(validate_device(&one, &signed, &p("radeon7500")).is_ok());
}

#[test]
fn hresults_are_make_d3dhresult_codes() {
    assert_eq!(D3dError::UnsupportedColorOperation.hresult(), 0x8876_0819);
    assert_eq!(D3dError::TooManyOperations.hresult(), 0x8876_081D);
    assert_eq!(D3dError::WrongTextureFormat.hresult(), 0x8876_0818);
}

#[test]
fn three_texture_emboss_splits_into_two_passes_on_two_texture_cards() {
    use texstage_model::multipass::plan_passes;
    use texstage_model::post_cascade::Blend;
    let setup = load_tss(&scene_file("emboss.tss")).unwrap();
    for card in ["geforce256", "riva_tnt2", "g400", "permedia3"] {
        let plan = plan_passes(&setup, &textures_of(&setup), &profile::find(card).unwrap()).unwrap();
        assert_eq!(plan.passes.len(), 2, "{card}");
        assert_eq!(
            plan.single_pass_refusal.as_ref().map(|r| r.error),
            Some(D3dError::TooManyOperations)
        );
        let [first, second] = &plan.passes[..] else {
            unreachable!()
        };
        assert_eq!(first.stage_of, vec![0, 1]);
        assert_eq!(first.setup.active_stage_count(), 2);
        assert_eq!(second.stage_of, vec![2]);
        let r = &second.setup.render;
        assert!(r.alpha_blend_enable);
        assert_eq!(
            (r.src_blend, r.dest_blend),
            (Blend::DestColor, Blend::SrcColor),
            "MODULATE2X"
        );
        assert_eq!(r.color_write_enable, 0x7);
        assert_eq!(second.setup.textures[0], setup.textures[2]);
    }
    // One pass where three textures fit.
    let plan = plan_passes(
        &setup,
        &textures_of(&setup),
        &profile::find("radeon7500").unwrap(),
    )
    .unwrap();
    assert!(!plan.is_split());
}

#[test]
fn a_split_is_refused_naming_why_where_blending_cannot_give_the_same_result() {
    use texstage_model::multipass::plan_passes;
    let three = "SetTexture(0, \"a.png\");\nSetTexture(1, \"b.png\");\nSetTexture(2, \"c.png\");\n\
        SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_MODULATE);\n\
        SetTextureStageState(2, D3DTSS_COLOROP, D3DTOP_ADDSIGNED);\n";
    let setup = parse(three);
    let r = plan_passes(
        &setup,
        &textures_of(&setup),
        &profile::find("geforce256").unwrap(),
    )
    .unwrap_err();
    assert_eq!(r.error, D3dError::TooManyOperations);
    assert!(
        r.instead.contains("cannot split") && r.instead.contains("ADDSIGNED"),
        "{r}"
    );
    let blended = format!("{three}SetRenderState(D3DRS_ALPHABLENDENABLE, TRUE);\n");
    let setup = parse(&blended.replace("D3DTOP_ADDSIGNED", "D3DTOP_MODULATE"));
    let r = plan_passes(
        &setup,
        &textures_of(&setup),
        &profile::find("geforce256").unwrap(),
    )
    .unwrap_err();
    assert!(r.instead.contains("ALPHABLENDENABLE"), "{r}");
}
