//! Tests of the Direct3D 5/6 states in pasted code: every
//! `D3DTBLEND_*` mode's stage-0 states (Wine's `d3d_device3_SetRenderState`),
//! mixing with explicit stage states, `COLORKEYENABLE`, `SetColorKey`, and
//! their located errors.

use super::tests_d3d::{parse_err, parse_ok, warned};
use crate::legacy::{ColorKey, LegacyBlend, TextureMapBlend};
use crate::setup::StateRef;
use crate::stage::{Arg, ArgSource, Combiner, TextureOp};

fn stage0(src: &str) -> (Combiner, Combiner) {
    let s = parse_ok(src);
    (s.stages[0].color, s.stages[0].alpha)
}

fn tex() -> Arg {
    Arg::plain(ArgSource::Texture)
}

fn cur() -> Arg {
    Arg::plain(ArgSource::Current)
}

#[test]
fn every_mode_writes_wines_stage_zero_states() {
    use TextureOp::*;
    // (mode, colour op, its ARG1, ARG2; alpha op, its ARG1, ARG2), from
    // Wine's d3d_device3_SetRenderState; unwritten arguments keep stage 0's
    // defaults (COLORARG2 and ALPHAARG2 = CURRENT, ALPHAARG1 = TEXTURE).
    let cases = [
        ("D3DTBLEND_DECAL", SelectArg1, SelectArg1),
        ("D3DTBLEND_COPY", SelectArg1, SelectArg1),
        ("D3DTBLEND_MODULATE", Modulate, SelectArg1),
        ("D3DTBLEND_MODULATEALPHA", Modulate, Modulate),
        ("D3DTBLEND_DECALALPHA", BlendTextureAlpha, SelectArg2),
        ("D3DTBLEND_ADD", Add, SelectArg2),
    ];
    for (mode, cop, aop) in cases {
        for call in [
            format!("SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, {mode});"),
            format!("lpDev->SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, {mode});"),
            format!("pDevice->SetRenderState((D3DRENDERSTATETYPE)21, {mode});"),
        ] {
            let (c, a) = stage0(&call);
            assert_eq!((c.op, a.op), (cop, aop), "{call}");
            assert_eq!((c.args[1], c.args[2]), (tex(), cur()), "{call}");
            assert_eq!((a.args[1], a.args[2]), (tex(), cur()), "{call}");
        }
    }
}

#[test]
fn the_mode_and_its_states_are_located_and_modulate_waits_for_the_texture() {
    let s = parse_ok("\n  lpDev->SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, D3DTBLEND_MODULATE);");
    assert_eq!(
        s.texture_map_blend,
        Some(LegacyBlend {
            mode: TextureMapBlend::Modulate,
            alpha_op_pending: true
        })
    );
    for state in [
        StateRef::render("TEXTUREMAPBLEND"),
        StateRef::stage(0, "COLOROP"),
        StateRef::stage(0, "ALPHAOP"),
    ] {
        let at = s.origin(state).unwrap_or_else(|| panic!("{state} has no origin"));
        assert_eq!((at.line, at.col), (2, 57), "{state}");
    }
    let by_code = parse_ok("SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, 2);");
    assert!(by_code.same_state(&s));
}

#[test]
fn mixing_with_stage_states_lets_the_later_line_win_and_warns() {
    // Stage states after the mode override it; ALPHAOP written later is no
    // longer the texture's to decide.
    let s = parse_ok(
        "SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, D3DTBLEND_MODULATE);\n\
         SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_MODULATE);\n\
         SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);",
    );
    assert_eq!(s.stages[0].color.op, TextureOp::Add);
    assert_eq!(s.stages[0].alpha.op, TextureOp::Modulate);
    assert_eq!(s.texture_map_blend.map(|b| b.alpha_op_pending), Some(false));
    assert!(warned(&s, 2, "mixed"), "{:?}", s.warnings);
    assert_eq!(s.warnings.len(), 1, "warned once: {:?}", s.warnings);
    // The mode after the stage states overrides them.
    let s = parse_ok(
        "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);\n\
         SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, D3DTBLEND_DECAL);",
    );
    assert_eq!(s.stages[0].color.op, TextureOp::SelectArg1);
    assert!(warned(&s, 2, "the later line wins"));
    // Other stages are not stage 0's: no warning.
    let s = parse_ok(
        "SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, D3DTBLEND_ADD);\n\
         SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_MODULATE);",
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
}

#[test]
fn the_mask_modes_are_read_but_not_modelled() {
    for mode in ["D3DTBLEND_DECALMASK", "D3DTBLEND_MODULATEMASK"] {
        let s = parse_ok(&format!(
            "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SUBTRACT);\n\
             SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, {mode});"
        ));
        assert_eq!(
            s.stages[0].color.op,
            TextureOp::Subtract,
            "{mode} leaves stage 0 alone"
        );
        assert!(warned(&s, 2, "is not modelled"), "{mode}: {:?}", s.warnings);
        assert_eq!(s.texture_map_blend.map(|b| b.alpha_op_pending), Some(false));
    }
}

#[test]
fn bad_blend_modes_are_located_errors() {
    let e = parse_err("SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, D3DTBLEND_MODULTE);");
    assert!(e.starts_with("setup.tss:1:48:"), "{e}");
    assert!(
        e.contains("unknown texture blend mode `D3DTBLEND_MODULTE`"),
        "{e}"
    );
    assert!(e.contains("D3DTBLEND_MODULATE"), "{e}");
    let e = parse_err("SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, 9);");
    assert!(e.contains("9 is not a texture blend mode"), "{e}");
    assert!(e.contains("D3DTBLEND_ADD = 8"), "{e}");
    let e = parse_err("SetRenderState(D3DRENDERSTATE_TEXTUREMAPBLEND, D3DCMP_LESS);");
    assert!(e.starts_with("setup.tss:1:48:"), "{e}");
}

#[test]
fn colorkeyenable_is_a_modelled_bool() {
    let s = parse_ok("lpDev->SetRenderState(D3DRENDERSTATE_COLORKEYENABLE, TRUE);");
    assert!(s.render.color_key_enable);
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert!(s.origin(StateRef::render("COLORKEYENABLE")).is_some());
    assert!(
        parse_ok("SetRenderState((D3DRENDERSTATETYPE)41, 1);")
            .render
            .color_key_enable
    );
}

#[test]
fn set_color_key_keys_the_stages_texture() {
    let s = parse_ok("SetColorKey(0, DDCKEY_SRCBLT, 0x00ff00ff);");
    assert_eq!(
        s.color_keys[0],
        Some(ColorKey {
            low: 0x00ff_00ff,
            high: 0x00ff_00ff
        })
    );
    let s = parse_ok("\nSetColorKey(2, DDCKEY_SRCBLT | DDCKEY_COLORSPACE, 0x00f000f0, 0x00ff00ff);");
    assert_eq!(
        s.color_keys[2],
        Some(ColorKey {
            low: 0x00f0_00f0,
            high: 0x00ff_00ff
        })
    );
    let at = s.origin(StateRef::stage(2, "COLORKEY")).unwrap();
    assert_eq!((at.line, at.col), (2, 51));
    // Without COLORSPACE, DirectDraw keys the low value only.
    let s = parse_ok("SetColorKey(1, 8, 0x10, 0x20);");
    assert_eq!(
        s.color_keys[1],
        Some(ColorKey {
            low: 0x10,
            high: 0x10
        })
    );
    assert!(warned(&s, 1, "is ignored"));
}

#[test]
fn bad_color_keys_are_located_errors() {
    let cases = [
        (
            "SetColorKey(0, DDCKEY_SRCBLT | DDCKEY_COLORSPACE, 0x00ff00ff, 0x000000ff);",
            "setup.tss:1:63:",
            "below its low value",
        ),
        (
            "SetColorKey(8, DDCKEY_SRCBLT, 0);",
            "setup.tss:1:13:",
            "stage 8 is out of range",
        ),
        (
            "SetColorKey(0, DDCKEY_DESTBLT, 0);",
            "setup.tss:1:16:",
            "not a source blit key",
        ),
        (
            "SetColorKey(0, DDCKEY_SRCBLIT, 0);",
            "setup.tss:1:16:",
            "unknown colour key flag",
        ),
        ("SetColorKey(0, DDCKEY_SRCBLT |, 0);", "setup.tss:1:", "after `|`"),
        (
            "SetColorKey(0, DDCKEY_SRCBLT);",
            "setup.tss:1:",
            "after the flags",
        ),
        (
            "SetColorKey(0, DDCKEY_SRCBLT, 1, 2, 3);",
            "setup.tss:1:",
            "too many arguments",
        ),
    ];
    for (src, at, needle) in cases {
        let e = parse_err(src);
        assert!(e.starts_with(at), "{src}: {e}");
        assert!(e.contains(needle), "{src}: {e}");
    }
}

#[test]
fn directdraws_own_set_color_key_warns() {
    let s = parse_ok("lpDDSTexture->SetColorKey(DDCKEY_SRCBLT, &ddck);");
    assert_eq!(s.color_keys, [None; 8]);
    assert!(warned(&s, 1, "is not modelled"), "{:?}", s.warnings);
}

#[test]
fn the_native_syntax_has_both_keys() {
    let s = parse_ok("texturemapblend = decalalpha\ncolorkeyenable = on\n");
    assert_eq!(s.stages[0].color.op, TextureOp::BlendTextureAlpha);
    assert_eq!(s.stages[0].alpha.op, TextureOp::SelectArg2);
    assert!(s.render.color_key_enable);
    let at = s.origin(StateRef::render("TEXTUREMAPBLEND")).unwrap();
    assert_eq!((at.line, at.col), (1, 19));
    let e = parse_err("texturemapblend = modulte\n");
    assert!(e.starts_with("setup.tss:1:19:"), "{e}");
    assert!(e.contains("did you mean `modulate`"), "{e}");
    let s = parse_ok("texturemapblend = modulatemask\n");
    assert!(warned(&s, 1, "is not modelled"));
}
