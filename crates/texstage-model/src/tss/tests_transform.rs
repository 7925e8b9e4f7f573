//! Tests of `D3DTSS_TEXTURETRANSFORMFLAGS` and texture matrices in both
//! syntaxes (`SetTransform(D3DTS_TEXTUREn, &m)`, `texmatrix = [...]`).

use super::tests_d3d::{parse_err, parse_ok};
use crate::setup::StateRef;
use crate::stage::IDENTITY;

const SCALE: [f32; 16] = [
    2.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.25, 0.5, 0.0, 1.0,
];

#[test]
fn flags_parse_in_d3d_code() {
    let s = parse_ok(
        "pDevice->SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT3 | D3DTTFF_PROJECTED);
pDevice->SetTextureStageState(1, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT2);
pDevice->SetTextureStageState(2, D3DTSS_TEXTURETRANSFORMFLAGS, 260);",
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert_eq!(s.stages[0].transform.flags, 3 | 256);
    assert!(s.stages[0].transform.projected());
    assert_eq!(s.stages[1].transform.count(), 2);
    assert_eq!(s.stages[2].transform.flags, 260);
    assert_eq!(s.stages[3].transform.flags, 0);
    assert!(s.origin(StateRef::stage(0, "TEXTURETRANSFORMFLAGS")).is_some());
}

#[test]
fn bad_flags_are_located_errors() {
    let e = parse_err("SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, 5);");
    assert!(e.contains("unknown texture-transform flags 0x5"), "{e}");
    let e = parse_err("SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTOP_ADD);");
    assert!(e.contains("not texture-transform flags"), "{e}");
}

#[test]
fn d3dxmatrix_constructor_and_set_transform() {
    let s = parse_ok(
        "D3DXMATRIX m(2.0f, 0, 0, 0,
             0, 3.0f, 0, 0,
             0, 0, 1, 0,
             0.25f, 0.5f, 0, 1);
pDevice->SetTransform(D3DTS_TEXTURE1, &m);",
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert_eq!(s.stages[1].transform.matrix, SCALE);
    assert_eq!(s.stages[0].transform.matrix, IDENTITY);
    let at = s.origin(StateRef::stage(1, "TEXTURETRANSFORM")).map(|l| l.line);
    assert_eq!(at, Some(5));
}

#[test]
fn d3dmatrix_initialiser_with_inner_braces() {
    let s = parse_ok(
        "const D3DMATRIX m = { { 2, 0, 0, 0 }, { 0, 3, 0, 0 }, { 0, 0, 1, 0 }, { 0.25f, 0.5f, 0, 1 } };
D3DMATRIX flat = { 2,0,0,0, 0,3,0,0, 0,0,1,0, 0.25f,0.5f,0,1 };
IDirect3DDevice9_SetTransform(dev, D3DTS_TEXTURE0, &m);
d->SetTransform(D3DTRANSFORMSTATE_TEXTURE2, &flat);
d->SetTransform((D3DTRANSFORMSTATETYPE)19, &flat);",
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    for n in [0, 2, 3] {
        assert_eq!(s.stages[n].transform.matrix, SCALE, "stage {n}");
    }
}

#[test]
fn other_transforms_warn_and_bad_matrices_error() {
    let s = parse_ok("D3DXMATRIX m(1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1);\nd->SetTransform(D3DTS_WORLD, &m);");
    assert!(s
        .warnings
        .iter()
        .any(|w| w.location.line == 2 && w.message.contains("SetTransform(D3DTS_WORLD) is not modelled")));
    let e = parse_err("D3DXMATRIX m(1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,NAN,1);");
    assert!(e.contains("1:") && e.contains("finite"), "{e}");
    let e = parse_err("D3DXMATRIX m(1,0,0,0);");
    assert!(e.contains("4 entries, not 16"), "{e}");
    let e = parse_err("d->SetTransform(D3DTS_TEXTURE0, &nowhere);");
    assert!(e.contains("`nowhere` is not a matrix"), "{e}");
    let e =
        parse_err("D3DXMATRIX m(1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1);\nd->SetTransform(D3DTS_TEXTURE9, &m);");
    assert!(e.contains("2:"), "{e}");
}

#[test]
fn native_transform_and_texmatrix() {
    let s = parse_ok(
        "stage 0 {
    transform = count3 | projected
    texmatrix = [2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 1, 0, 0.25, 0.5, 0, 1]
}
stage 1 {
    texturetransformflags = D3DTTFF_COUNT2
}",
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    assert_eq!(s.stages[0].transform.flags, 259);
    assert_eq!(s.stages[0].transform.matrix, SCALE);
    assert_eq!(s.stages[1].transform.flags, 2);
    let e = parse_err("stage 0 {\n    transform = count5\n}");
    assert!(e.contains("unknown transform flag `count5`"), "{e}");
    let e = parse_err("stage 0 {\n    texmatrix = [1, 2]\n}");
    assert!(e.contains("16 numbers, found 2"), "{e}");
    let e = parse_err("stage 0 {\n    texmatrix = [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,nan]\n}");
    assert!(e.contains("finite"), "{e}");
}
