//! Tests of the post-cascade render states in both syntaxes: every state
//! name (D3D9 and DX7 spellings, codes), every value name, origins, and
//! the located errors for out-of-range values.

use super::tests_d3d::{parse_err, parse_ok, warned};
use crate::post_cascade::{Blend, BlendOp, CompareFunc, FogMode};
use crate::setup::{RenderState, StateRef};

fn d3d(state: &str, value: &str) -> RenderState {
    parse_ok(&format!("pDev->SetRenderState({state}, {value});")).render
}

#[test]
fn every_state_name_and_code_is_read() {
    type Case = (&'static str, &'static str, fn(&RenderState) -> bool);
    let cases: &[Case] = &[
        ("D3DRS_SPECULARENABLE", "TRUE", |r| r.specular_enable),
        ("D3DRENDERSTATE_SPECULARENABLE", "true", |r| r.specular_enable),
        ("29", "1", |r| r.specular_enable),
        ("D3DRS_ALPHATESTENABLE", "TRUE", |r| r.alpha_test_enable),
        ("D3DRENDERSTATE_ALPHATESTENABLE", "TRUE", |r| r.alpha_test_enable),
        ("D3DRS_ALPHAREF", "0x80", |r| r.alpha_ref == 128),
        ("D3DRENDERSTATE_ALPHAREF", "(DWORD)255", |r| r.alpha_ref == 255),
        ("D3DRS_ALPHAFUNC", "D3DCMP_GREATEREQUAL", |r| {
            r.alpha_func == CompareFunc::GreaterEqual
        }),
        ("D3DRENDERSTATE_ALPHAFUNC", "D3DCMP_LESS", |r| {
            r.alpha_func == CompareFunc::Less
        }),
        ("D3DRS_ALPHABLENDENABLE", "TRUE", |r| r.alpha_blend_enable),
        ("D3DRENDERSTATE_ALPHABLENDENABLE", "TRUE", |r| {
            r.alpha_blend_enable
        }),
        ("D3DRS_SRCBLEND", "D3DBLEND_SRCALPHA", |r| {
            r.src_blend == Blend::SrcAlpha
        }),
        ("D3DRENDERSTATE_SRCBLEND", "D3DBLEND_BOTHSRCALPHA", |r| {
            r.src_blend == Blend::BothSrcAlpha
        }),
        ("D3DRS_DESTBLEND", "D3DBLEND_INVSRCALPHA", |r| {
            r.dest_blend == Blend::InvSrcAlpha
        }),
        ("D3DRENDERSTATE_DESTBLEND", "D3DBLEND_ONE", |r| {
            r.dest_blend == Blend::One
        }),
        ("D3DRS_BLENDOP", "D3DBLENDOP_REVSUBTRACT", |r| {
            r.blend_op == BlendOp::RevSubtract
        }),
        ("171", "4", |r| r.blend_op == BlendOp::Min),
        ("D3DRS_BLENDFACTOR", "D3DCOLOR_ARGB(1, 2, 3, 4)", |r| {
            r.blend_factor == 0x0102_0304
        }),
        (
            "D3DRS_COLORWRITEENABLE",
            "D3DCOLORWRITEENABLE_RED | D3DCOLORWRITEENABLE_ALPHA",
            |r| r.color_write_enable == 9,
        ),
        ("D3DRENDERSTATE_COLORWRITEENABLE", "0x7", |r| {
            r.color_write_enable == 7
        }),
        ("D3DRS_FOGENABLE", "TRUE", |r| r.fog_enable),
        ("D3DRENDERSTATE_FOGENABLE", "TRUE", |r| r.fog_enable),
        ("D3DRS_FOGCOLOR", "0xff808080", |r| r.fog_color == 0xff80_8080),
        ("D3DRENDERSTATE_FOGCOLOR", "D3DCOLOR_XRGB(1, 2, 3)", |r| {
            r.fog_color == 0xff01_0203
        }),
        ("D3DRS_FOGTABLEMODE", "D3DFOG_LINEAR", |r| {
            r.fog_table_mode == FogMode::Linear
        }),
        ("D3DRENDERSTATE_FOGTABLEMODE", "D3DFOG_EXP2", |r| {
            r.fog_table_mode == FogMode::Exp2
        }),
        ("D3DRS_FOGVERTEXMODE", "D3DFOG_EXP", |r| {
            r.fog_vertex_mode == FogMode::Exp
        }),
        ("D3DRENDERSTATE_FOGVERTEXMODE", "D3DFOG_NONE", |r| {
            r.fog_vertex_mode == FogMode::None
        }),
        ("D3DRS_FOGSTART", "F2DW(0.25f)", |r| r.fog_start == 0.25),
        ("D3DRENDERSTATE_FOGTABLESTART", "F2DW(0.5f)", |r| {
            r.fog_start == 0.5
        }),
        ("D3DRS_FOGEND", "*(DWORD*)&fEnd", |r| r.fog_end == 0.75),
        ("D3DRENDERSTATE_FOGTABLEEND", "0x3f000000", |r| r.fog_end == 0.5),
        ("D3DRS_FOGDENSITY", "F2DW(0.125f)", |r| r.fog_density == 0.125),
        ("D3DRENDERSTATE_FOGTABLEDENSITY", "FtoDW(2.0f)", |r| {
            r.fog_density == 2.0
        }),
        ("38", "F2DW(3.0f)", |r| r.fog_density == 3.0),
    ];
    for (state, value, ok) in cases {
        let src = format!("float fEnd = 0.75f;\npDev->SetRenderState({state}, {value});");
        let s = parse_ok(&src);
        assert!(ok(&s.render), "{state} = {value}: {:?}", s.render);
        assert!(s.warnings.is_empty(), "{state}: {:?}", s.warnings);
        assert_eq!(s.origins.len(), 1, "{state}");
        let (at, loc) = s.origins.iter().next().unwrap();
        assert_eq!(at.stage, None);
        assert_eq!(loc.line, 2);
    }
    // Origins use the D3D9 name, whatever the spelling.
    let s = parse_ok("SetRenderState(D3DRENDERSTATE_FOGTABLEDENSITY, F2DW(0.5f));");
    assert!(s.origin(StateRef::render("FOGDENSITY")).is_some());
}

#[test]
fn every_value_name_is_read() {
    for &f in CompareFunc::ALL {
        let r = d3d("D3DRS_ALPHAFUNC", &format!("D3DCMP_{}", f.d3d_name()));
        assert_eq!(r.alpha_func, f);
        assert_eq!(d3d("D3DRS_ALPHAFUNC", &f.code().to_string()).alpha_func, f);
    }
    for &b in Blend::ALL {
        assert_eq!(
            d3d("D3DRS_SRCBLEND", &format!("D3DBLEND_{}", b.d3d_name())).src_blend,
            b
        );
        assert_eq!(d3d("D3DRS_DESTBLEND", &b.code().to_string()).dest_blend, b);
    }
    for &op in BlendOp::ALL {
        assert_eq!(
            d3d("D3DRS_BLENDOP", &format!("D3DBLENDOP_{}", op.d3d_name())).blend_op,
            op
        );
    }
    for &m in FogMode::ALL {
        assert_eq!(
            d3d("D3DRS_FOGTABLEMODE", &format!("D3DFOG_{}", m.d3d_name())).fog_table_mode,
            m
        );
        assert_eq!(
            d3d("D3DRS_FOGVERTEXMODE", &m.code().to_string()).fog_vertex_mode,
            m
        );
    }
    let all = "D3DCOLORWRITEENABLE_RED | D3DCOLORWRITEENABLE_GREEN | D3DCOLORWRITEENABLE_BLUE | D3DCOLORWRITEENABLE_ALPHA";
    assert_eq!(d3d("D3DRS_COLORWRITEENABLE", all).color_write_enable, 0xf);
    assert_eq!(d3d("D3DRS_COLORWRITEENABLE", "0").color_write_enable, 0);
    assert!(!d3d("D3DRS_FOGENABLE", "FALSE").fog_enable);
    assert!(!d3d("D3DRS_FOGENABLE", "false").fog_enable);
}

#[test]
fn questionable_values_warn() {
    let s = parse_ok("SetRenderState(D3DRS_FOGENABLE, 2);");
    assert!(s.render.fog_enable);
    assert!(warned(&s, 1, "read as TRUE"));
    let s = parse_ok("SetRenderState(D3DRS_DESTBLEND, D3DBLEND_BOTHSRCALPHA);");
    assert_eq!(s.render.dest_blend, Blend::BothSrcAlpha);
    assert!(warned(&s, 1, "only defined for D3DRS_SRCBLEND"));
    let s = parse_ok(
        "SetRenderState(D3DRS_SEPARATEALPHABLENDENABLE, TRUE);\nSetRenderState(D3DRS_ZENABLE, TRUE);",
    );
    assert!(warned(
        &s,
        1,
        "D3DRS_SEPARATEALPHABLENDENABLE is not modelled yet"
    ));
    assert!(s.warnings[1]
        .help
        .as_deref()
        .is_some_and(|h| !h.contains("did you mean")));
    let s = parse_ok("SetRenderState(D3DRS_ALPHAFUNK, D3DCMP_LESS);");
    assert!(s.warnings[0]
        .help
        .as_deref()
        .is_some_and(|h| h.contains("did you mean `D3DRS_ALPHAFUNC`?")));
}

#[test]
fn out_of_range_values_are_located_errors() {
    for (src, at, msg) in [
        (
            "SetRenderState(D3DRS_ALPHAFUNC, 9);",
            "1:33",
            "9 is not a compare function",
        ),
        (
            "SetRenderState(D3DRS_ALPHAFUNC, 0);",
            "1:33",
            "0 is not a compare function",
        ),
        (
            "SetRenderState(D3DRS_SRCBLEND, 16);",
            "1:32",
            "16 is not a blend factor",
        ),
        ("SetRenderState(D3DRS_BLENDOP, 6);", "1:31", "6 is not a blend op"),
        (
            "SetRenderState(D3DRS_FOGTABLEMODE, 4);",
            "1:36",
            "4 is not a fog mode",
        ),
        (
            "SetRenderState(D3DRS_ALPHAREF, 256);",
            "1:32",
            "ALPHAREF 0x100 is out of range",
        ),
        (
            "SetRenderState(D3DRS_COLORWRITEENABLE, 0x10);",
            "1:40",
            "unknown bits 0x10",
        ),
        (
            "SetRenderState(D3DRS_ALPHAFUNC, D3DBLEND_ONE);",
            "1:33",
            "is a blend factor",
        ),
        (
            "SetRenderState(D3DRS_SRCBLEND, D3DBLEND_SRCALPA);",
            "1:32",
            "unknown blend factor",
        ),
        (
            "SetRenderState(D3DRS_FOGSTART, F2DW(INFINITY));",
            "1:32",
            "must be finite",
        ),
        (
            "SetRenderState(D3DRS_FOGENABLE, D3DFOG_LINEAR);",
            "1:33",
            "is a fog mode",
        ),
    ] {
        let e = parse_err(src);
        assert!(e.starts_with(&format!("setup.tss:{at}: error: ")), "{src}: {e}");
        assert!(e.contains(msg), "{src}: want {msg:?}, got {e}");
    }
    let e = parse_err("SetRenderState(D3DRS_SRCBLEND, D3DBLEND_SRCALPA);");
    assert!(e.contains("did you mean `D3DBLEND_SRCALPHA`?"), "{e}");
}

#[test]
fn native_render_settings() {
    let s = parse_ok(
        "# post-cascade state
specular = true
alphatest = greater(128)
blend = add(srcalpha, invsrcalpha)
blendfactor = 0x80808080
colorwrite = rgb
fog = linear(0.2, 0.9)
fogcolor = 0xff808080
stage 0 { color = diffuse }
",
    );
    let r = &s.render;
    assert!(r.specular_enable && r.alpha_test_enable && r.alpha_blend_enable && r.fog_enable);
    assert_eq!((r.alpha_func, r.alpha_ref), (CompareFunc::Greater, 128));
    assert_eq!(
        (r.src_blend, r.dest_blend, r.blend_op),
        (Blend::SrcAlpha, Blend::InvSrcAlpha, BlendOp::Add)
    );
    assert_eq!((r.blend_factor, r.color_write_enable), (0x8080_8080, 7));
    assert_eq!(
        (r.fog_table_mode, r.fog_start, r.fog_end),
        (FogMode::Linear, 0.2, 0.9)
    );
    assert_eq!(r.fog_color, 0xff80_8080);
    let at = |n: &'static str| s.origin(StateRef::render(n)).map(|l| (l.line, l.col));
    assert_eq!(at("ALPHAREF"), Some((3, 21)));
    assert_eq!(at("DESTBLEND"), Some((4, 23)));
    assert_eq!(at("FOGEND"), Some((7, 19)));

    let s = parse_ok(
        "specularenable = on\nalphatestenable = 1\nalpharef = 0x40\nalphafunc = lessequal\n\
         alphablendenable = true\nsrcblend = destcolor\ndestblend = zero\nblendop = max\n\
         colorwriteenable = 9\nfogenable = true\nfogtablemode = exp2\nfogvertexmode = linear\n\
         fogstart = 1\nfogend = 2\nfogdensity = 0.5\n",
    );
    let r = &s.render;
    assert!(r.specular_enable && r.alpha_test_enable && r.alpha_blend_enable && r.fog_enable);
    assert_eq!((r.alpha_func, r.alpha_ref), (CompareFunc::LessEqual, 0x40));
    assert_eq!(
        (r.src_blend, r.dest_blend, r.blend_op),
        (Blend::DestColor, Blend::Zero, BlendOp::Max)
    );
    assert_eq!(r.color_write_enable, 9);
    assert_eq!(
        (r.fog_table_mode, r.fog_vertex_mode),
        (FogMode::Exp2, FogMode::Linear)
    );
    assert_eq!((r.fog_start, r.fog_end, r.fog_density), (1.0, 2.0, 0.5));

    let s = parse_ok("fog = vertex\nblend = add(bothsrcalpha)\nalphatest = off\ncolorwrite = none");
    assert!(s.render.fog_enable && s.render.fog_table_mode == FogMode::None);
    assert_eq!(s.render.src_blend, Blend::BothSrcAlpha);
    assert!(!s.render.alpha_test_enable);
    assert_eq!(s.render.color_write_enable, 0);
    let s = parse_ok("fog = exp(0.5)\nblend = off");
    assert_eq!(
        (s.render.fog_table_mode, s.render.fog_density),
        (FogMode::Exp, 0.5)
    );
    assert!(!s.render.alpha_blend_enable);
    assert!(s.origin(StateRef::render("ALPHABLENDENABLE")).is_some());
}

#[test]
fn the_documented_render_state_example_parses() {
    let doc = super::tests_native::doc_block(6);
    assert!(doc.contains("alphatest"), "{doc}");
    let s = parse_ok(&doc);
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert!(s.render.specular_enable && s.render.alpha_blend_enable && s.render.fog_enable);
    assert_eq!(s.render.color_write_enable, 7);
}

#[test]
fn native_render_errors() {
    for (src, at, msg) in [
        (
            "alphatest = grater(1)",
            "1:13",
            "unknown compare function `grater`",
        ),
        (
            "alphatest = greater(300)",
            "1:21",
            "ALPHAREF 0x12c is out of range",
        ),
        (
            "blend = add(srcalpha)",
            "1:12",
            "takes (source factor, destination factor)",
        ),
        ("blend = add(one, bothsrcalpha)", "1:18", "only a source factor"),
        ("colorwrite = rgbx", "1:14", "unknown colour-write mask"),
        ("colorwrite = 16", "1:14", "unknown bits"),
        ("fog = fast", "1:7", "unknown fog `fast`"),
        ("specular = maybe", "1:12", "expected true or false"),
        ("stage 0 { fog = off }", "1:11", "`fog` is render state"),
        ("fogstart = inf", "1:12", "must be finite"),
    ] {
        let e = parse_err(src);
        assert!(e.starts_with(&format!("setup.tss:{at}: error: ")), "{src}: {e}");
        assert!(e.contains(msg), "{src}: want {msg:?}, got {e}");
    }
}

#[test]
fn shade_mode_and_dither_parse_in_both_syntaxes() {
    use crate::post_cascade::ShadeMode;
    assert_eq!(RenderState::default().shade_mode, ShadeMode::Gouraud);
    assert!(!RenderState::default().dither_enable);
    assert_eq!(
        d3d("D3DRS_SHADEMODE", "D3DSHADE_FLAT").shade_mode,
        ShadeMode::Flat
    );
    assert_eq!(d3d("D3DRENDERSTATE_SHADEMODE", "3").shade_mode, ShadeMode::Phong);
    assert!(!ShadeMode::Phong.is_flat() && ShadeMode::Flat.is_flat());
    assert_eq!(d3d("9", "D3DSHADE_GOURAUD").shade_mode, ShadeMode::Gouraud);
    assert!(d3d("D3DRS_DITHERENABLE", "TRUE").dither_enable);
    assert!(d3d("26", "1").dither_enable);
    let n = parse_ok("shademode = flat\ndither = on\n");
    assert_eq!(n.render.shade_mode, ShadeMode::Flat);
    assert!(n.render.dither_enable);
    assert!(n.origin(StateRef::render("SHADEMODE")).is_some());
    let e = parse_err("SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLET);");
    assert!(e.contains("D3DSHADE_FLAT"), "{e}");
    let e = parse_err("SetRenderState(D3DRS_SHADEMODE, 4);");
    assert!(e.starts_with("setup.tss:1:33: error:"), "{e}");
    let e = parse_err("shademode = smooth\n");
    assert!(e.contains("gouraud") || e.contains("shade mode"), "{e}");
}
