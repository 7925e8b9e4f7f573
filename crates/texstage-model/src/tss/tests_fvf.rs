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

#[test]
fn object_like_defines_expand_as_the_preprocessor_would() {
    let s = parse_tss(
        "#define D3DFVF_CUSTOMVERTEX (D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_TEX1)\n\
         #define BUMP_STAGE 1\n\
         #define NEXT (BUMP_STAGE + 0)\n\
         #define OP D3DTOP_BUMPENVMAP\n\
         pDevice->SetFVF(D3DFVF_CUSTOMVERTEX);\n\
         pDevice->SetTextureStageState(BUMP_STAGE, D3DTSS_COLOROP, OP);\n\
         #undef OP\n\
         #define OP D3DTOP_MODULATE2X\n\
         pDevice->SetTextureStageState(2, D3DTSS_COLOROP, OP);\n",
        std::path::Path::new("setup.tss"),
    )
    .unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let f = s.vertex_format.expect("the macro expands to the FVF word");
    assert_eq!(
        (f.position, f.diffuse, f.tex_count),
        (FvfPosition::Xyzrhw, true, 1)
    );
    assert_eq!(s.stages[1].color.op, crate::TextureOp::BumpEnvMap);
    assert_eq!(s.stages[2].color.op, crate::TextureOp::Modulate2x);
    // An error inside an expansion points at the name that was expanded.
    let e = parse_tss(
        "#define BAD D3DTOP_MODULAT\n\nSetTextureStageState(0, D3DTSS_COLOROP, BAD);",
        std::path::Path::new("setup.tss"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.starts_with("setup.tss:3:41:") && e.contains("D3DTOP_MODULAT"),
        "{e}"
    );
}

#[test]
fn function_like_and_self_referential_macros_are_not_expanded() {
    // A function-like macro stays an unmodelled preprocessor line.
    let s = parse_tss(
        "#define STAGE(n) (n)\nSetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD);",
        std::path::Path::new("setup.tss"),
    )
    .unwrap();
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    assert!(s.warnings[0].to_string().contains("preprocessor line"));
    // A macro naming itself stops expanding (C's rule) instead of looping.
    let e = parse_tss(
        "#define LOOP LOOP\nSetTextureStageState(0, D3DTSS_COLOROP, LOOP);",
        std::path::Path::new("setup.tss"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("LOOP"), "{e}");
}

/// Issue 12's reproductions: forty lines of `#define Ai (Ai-1|Ai-1)` (under
/// 1 KB) used to expand past 8 GiB, and a chain deeper than 32 stopped
/// silently and then reported an unrelated "unknown texture op". Both are
/// now errors at the use that went over, naming the limit; 32 levels work.
#[test]
fn macro_expansion_is_bounded_in_size_and_depth_with_a_located_error() {
    let path = std::path::Path::new("setup.tss");
    let doubling = |levels: usize| {
        let mut s = String::from("#define A0 D3DTOP_ADD\n");
        for i in 1..=levels {
            s.push_str(&format!("#define A{i} (A{}|A{})\n", i - 1, i - 1));
        }
        s + &format!("SetTextureStageState(0, D3DTSS_COLOROP, A{levels});")
    };
    assert!(doubling(40).len() < 1024);
    let start = std::time::Instant::now();
    // 30 levels stay within the depth and go past the size bound ...
    let e = parse_tss(&doubling(30), path).unwrap_err().to_string();
    assert!(
        e.contains("setup.tss:32:41") && e.contains("past 250000 tokens"),
        "{e}"
    );
    // ... and the forty go past the depth first.
    let e = parse_tss(&doubling(40), path).unwrap_err().to_string();
    assert!(
        e.contains("setup.tss:42:41") && e.contains("more than 32 nested"),
        "{e}"
    );
    // Bounded work: well under the 29 s that 22 levels used to take (a
    // generous bound for a debug build on a loaded machine, not a timing test).
    assert!(start.elapsed() < std::time::Duration::from_secs(20));
    let chain = |levels: usize| {
        let mut s = String::from("#define M0 D3DTOP_ADD\n");
        for i in 1..=levels {
            s.push_str(&format!("#define M{i} M{}\n", i - 1));
        }
        s + &format!("SetTextureStageState(0, D3DTSS_COLOROP, M{levels});")
    };
    let ok = parse_tss(&chain(31), path).unwrap();
    assert_eq!(ok.stages[0].color.op, crate::stage::TextureOp::Add);
    let e = parse_tss(&chain(40), path).unwrap_err().to_string();
    assert!(e.contains("more than 32 nested #defines"), "{e}");
}

#[test]
fn direct3d8_set_vertex_shader_with_an_fvf_code_sets_the_vertex_format() {
    let f = parse_ok("pDevice->SetVertexShader(D3DFVF_XYZ | D3DFVF_DIFFUSE | D3DFVF_TEX2);")
        .vertex_format
        .expect("SetVertexShader(fvf) is Direct3D 8's SetFVF");
    assert_eq!((f.position, f.diffuse, f.tex_count), (FvfPosition::Xyz, true, 2));
    // A Direct3D 9 shader object is no FVF: warned, the format stays unset.
    let s = parse_tss(
        "pDevice->SetVertexShader(NULL);",
        std::path::Path::new("setup.tss"),
    )
    .unwrap();
    assert!(
        s.vertex_format.is_none() && s.warnings.len() == 1,
        "{:?}",
        s.warnings
    );
}
