//! Property tests: the parser never panics, on arbitrary text, on token
//! soup, and on random mutations of valid files; every diagnostic it gives
//! is located inside the input and every error carries help.

use std::path::Path;

use proptest::prelude::*;

use super::tests_d3d::{parse_ok, BUMP_EARTH};
use super::{parse_tss, TssError};

fn check_locations(src: &str) {
    let lines = u32::try_from(src.split('\n').count()).unwrap_or(u32::MAX);
    match parse_tss(src, Path::new("p.tss")) {
        Ok(setup) => {
            for w in &setup.warnings {
                assert!(
                    w.location.line >= 1 && w.location.line <= lines && w.location.col >= 1,
                    "{w}"
                );
            }
        }
        Err(TssError::Syntax(all)) => {
            for d in all.iter() {
                assert!(
                    d.location.line >= 1 && d.location.line <= lines && d.location.col >= 1,
                    "{d}"
                );
                assert!(d.help.is_some(), "{d}");
            }
        }
        Err(e) => panic!("{e}"),
    }
}

const NATIVE_SEED: &str = "tfactor = argb(255, 128, 128, 255) # light\nstage 0 {\n  texture = \"n.png\"\n  color = dotproduct3(texture, tfactor)\n  bumpenvmat = [1.0, -0.5, 0, 1e-3]\n}\nstage 1 { color = lerp(1-texture.a, current, diffuse); result = temp }\n";
const D3D_SEED: &str = "/* emboss */\nfloat f = 0.5f;\nV(p->SetTextureStageState(1, D3DTSS_COLORARG1, D3DTA_TEXTURE | D3DTA_COMPLEMENT));\nIDirect3DDevice9_SetTextureStageState(d, 1, D3DTSS_BUMPENVMAT00, *(DWORD*)&f);\nif (x) { SetRenderState(D3DRS_TEXTUREFACTOR, D3DCOLOR_COLORVALUE(1, .5, 0, 1)); }\n#define X 1\nSetTexture(1, \"a\\\\b.png\");\n";

fn interesting_char() -> impl Strategy<Value = char> {
    prop_oneof![
        any::<char>(),
        proptest::sample::select(vec![
            '(', ')', ';', '|', '"', '/', '*', '#', '{', '}', ',', '.', '-', '0', '9', 'x', '\n', 'e', '&',
            '[', ']', '=', '\\', '\'', 'f', 'é',
        ]),
    ]
}

fn mutate(seed: &str, edits: &[(usize, u8, char)]) -> String {
    let mut cs: Vec<char> = seed.chars().collect();
    for &(at, kind, ch) in edits {
        let i = at % (cs.len() + 1);
        match kind {
            0 => cs.insert(i, ch),
            1 if i < cs.len() => {
                cs.remove(i);
            }
            _ if i < cs.len() => cs[i] = ch,
            _ => cs.push(ch),
        }
    }
    cs.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn never_panics_on_arbitrary_strings(s in any::<String>()) {
        check_locations(&s);
    }

    #[test]
    fn never_panics_on_token_soup(parts in proptest::collection::vec(proptest::sample::select(vec![
        "SetTextureStageState", "(", ")", ",", ";", "0", "9", "D3DTSS_COLOROP", "D3DTOP_ADD", "D3DTA_TEXTURE", "|",
        "*", "&", "(DWORD*)", "F2DW", "0.5f", "-", "float", "f", "=", "stage", "{", "}", "color", "modulate",
        "texture", "1-", ".a", "[", "]", "\"x.png\"", "\n", "/*", "*/", "//", "#", "if", "for", "V", "->", "p",
        "0xffffffff", "1e39", "NAN", "D3DCOLOR_ARGB", "tfactor", "SetTexture", "NULL", "IDirect3DDevice9_SetTexture",
    ]), 0..48)) {
        check_locations(&parts.join(" "));
        check_locations(&parts.concat());
    }

    #[test]
    fn never_panics_on_mutated_files(
        which in 0usize..3,
        edits in proptest::collection::vec((any::<usize>(), 0u8..3, interesting_char()), 1..10),
    ) {
        let seed = [NATIVE_SEED, D3D_SEED, BUMP_EARTH][which];
        check_locations(&mutate(seed, &edits));
    }
}

#[test]
fn seeds_are_valid() {
    for seed in [NATIVE_SEED, D3D_SEED, BUMP_EARTH] {
        parse_ok(seed);
    }
}
