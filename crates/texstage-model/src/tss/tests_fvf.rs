//! Tests of `SetFVF` in pasted Direct3D code.

use super::parse_tss;
use super::tests_d3d::{parse_err, parse_ok};
use crate::fvf::FvfPosition;
use crate::setup::StateRef;

#[test]
fn set_fvf_reads_names_sizes_and_numbers() {
    let s = parse_ok(
        "pDevice->SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_TEX2 | D3DFVF_TEXCOORDSIZE3(0) | D3DFVF_TEXCOORDSIZE1(1));",
    );
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let f = s.vertex_format.expect("SetFVF sets the vertex format");
    assert_eq!(f.position, FvfPosition::Xyzrhw);
    assert!(f.diffuse && !f.specular);
    assert_eq!(f.tex_count, 2);
    assert_eq!(&f.tex_sizes[..2], &[3, 1]);
    assert!(s.origin(StateRef::render("FVF")).is_some());
    // 0x142 = XYZ | DIFFUSE | TEX1, written as a number.
    let n = parse_ok("IDirect3DDevice9_SetFVF(dev, 0x142);")
        .vertex_format
        .unwrap();
    assert_eq!((n.position, n.diffuse, n.tex_count), (FvfPosition::Xyz, true, 1));
    let p = parse_ok("d->SetFVF((D3DFVF_XYZW | D3DFVF_SPECULAR));")
        .vertex_format
        .unwrap();
    assert_eq!((p.position, p.specular), (FvfPosition::Xyzw, true));
}

#[test]
fn bad_fvf_words_are_located_errors_and_unknown_names_warnings() {
    // An unknown name (a #define, a misspelling) warns, located, and sets nothing.
    let s = parse_tss(
        "\n  SetFVF(D3DFVF_XYZ | D3DFVF_DIFUSE);",
        std::path::Path::new("setup.tss"),
    )
    .unwrap();
    assert!(s.vertex_format.is_none());
    let w = s
        .warnings
        .iter()
        .map(|w| w.to_string())
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        w.contains("setup.tss:2:23: warning:") && w.contains("D3DFVF_DIFFUSE"),
        "{w}"
    );
    let s = parse_tss("SetFVF(D3DFVF_CUSTOMVERTEX);", std::path::Path::new("setup.tss")).unwrap();
    assert!(
        s.vertex_format.is_none() && s.warnings.len() == 1,
        "{:?}",
        s.warnings
    );
    let e = parse_err("SetFVF(D3DFVF_DIFFUSE);");
    assert!(e.contains("no position"), "{e}");
    let e = parse_err("SetFVF(D3DFVF_XYZ | D3DFVF_TEXCOORDSIZE5(0));");
    assert!(e.contains("TEXCOORDSIZE5"), "{e}");
    let e = parse_err("SetFVF(D3DFVF_XYZ, 1);");
    assert!(e.contains("too many arguments"), "{e}");
}
