//! A short bounded run of the fuzz targets' entry points (fuzz/, run with
//! cargo-fuzz on nightly) in the normal test command: arbitrary text into
//! the setup parser (both syntaxes, with the preprocessor), the scene and
//! profile loaders, and arbitrary or mutated bytes into the texture
//! decoder. Each must return a value or an error, never panic. Time and
//! memory are bounded by construction: inputs are at most a few KiB (the
//! parsers' own limits then bound what they build: 250 000 tokens of
//! #define expansion, 8192² textures from a header checked first), and
//! the case counts are small.

use std::path::Path;

use proptest::prelude::*;

/// Words the parsers know, so random text reaches past the first token.
const SETUP_WORDS: &[&str] = &[
    "SetTextureStageState",
    "pDev->",
    "SetRenderState",
    "SetTexture",
    "SetSamplerState",
    "(",
    ")",
    ",",
    ";",
    "|",
    "<<",
    "0",
    "1",
    "7",
    "8",
    "0x80ff0000",
    "D3DTSS_COLOROP",
    "D3DTSS_ALPHAARG1",
    "D3DTOP_MODULATE",
    "D3DTOP_DOTPRODUCT3",
    "D3DTA_TEXTURE",
    "D3DTA_DIFFUSE",
    "D3DRS_ALPHABLENDENABLE",
    "TRUE",
    "#define A",
    "#define B (A|A)",
    "#define C (B|B)",
    "#undef A",
    "A",
    "B",
    "C",
    "\n",
    "stage",
    "{",
    "}",
    "=",
    "color",
    "alpha",
    "op",
    "args",
    "modulate",
    "texture",
    "\"a.png\"",
    "D3DCOLOR_ARGB(",
    "1.5f",
    "-",
    "/*",
    "*/",
    "//",
    "#include <d3d9.h>",
];

const SCENE_WORDS: &[&str] = &[
    "setup = \"a.tss\"\n",
    "size = [",
    "]",
    "[",
    ",",
    "16",
    "0",
    "8193",
    "clear = ",
    "\"0xff000000\"",
    "\"0xGG\"",
    "[geometry]\n",
    "shape = \"fullscreen_quad\"\n",
    "divisions = ",
    "[camera]\n",
    "eye = ",
    "[0, 0, -3]",
    "[0, 0, 0]",
    "target = ",
    "[[passes]]\n",
    "[textures.0]\n",
    "file = \"t.png\"\n",
    "format = \"V8U8\"\n",
    "nan",
    "1e40",
    "\n",
    "=",
    "\"",
    "{",
    "}",
    "[light]\n",
    "tfactor = true\n",
];

const PROFILE_WORDS: &[&str] = &[
    "name = \"x\"\n",
    "[limits]\n",
    "max_texture_blend_stages = ",
    "8",
    "0",
    "[precision]\n",
    "bits = ",
    "[dither]\n",
    "side = 4\n",
    "matrix = [",
    "]",
    ",",
    "\n",
    "=",
    "\"",
    "[",
    "true",
    "-1",
];

fn words(vocabulary: &'static [&'static str], max: usize) -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(vocabulary), 0..max).prop_map(|w| w.join(" "))
}

/// Random text: a vocabulary's words, arbitrary characters, or both.
fn text(vocabulary: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop_oneof![
        words(vocabulary, 200),
        any::<String>(),
        (words(vocabulary, 60), any::<String>(), words(vocabulary, 60)).prop_map(|(a, b, c)| a + &b + &c),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn setup_parser_never_panics(text in text(SETUP_WORDS), native in any::<bool>()) {
        let text = if native { format!("stage 0 {{\n{text}\n}}") } else { text };
        let _ = texstage_model::tss::parse_tss(&text, Path::new("fuzz.tss"));
    }

    #[test]
    fn macro_chains_stay_within_the_expansion_bound(depth in 1usize..45, fan in 1usize..4) {
        // Each macro repeats the one before `fan + 1` times: 45 levels of
        // doubling would be 2^45 tokens unbounded.
        let mut text = String::from("#define M0 D3DTOP_MODULATE\n");
        for i in 1..depth {
            let body = vec![format!("M{}", i - 1); fan + 1].join("|");
            text.push_str(&format!("#define M{i} ({body})\n"));
        }
        text.push_str(&format!("SetTextureStageState(0, D3DTSS_COLOROP, M{});\n", depth - 1));
        match texstage_model::tss::parse_tss(&text, Path::new("fuzz.tss")) {
            Ok(_) => {}
            Err(e) => {
                let e = e.to_string();
                prop_assert!(e.contains("fuzz.tss:"), "located: {}", e);
            }
        }
    }

    #[test]
    fn scene_loader_never_panics(text in text(SCENE_WORDS)) {
        let _ = texstage_model::scene::Scene::parse(&text, Path::new("fuzz.toml"));
    }

    #[test]
    fn profile_loader_never_panics(text in text(PROFILE_WORDS)) {
        let _ = texstage_model::profile::Profile::parse(&text, Path::new("fuzz.toml"));
    }
}

/// A valid small PNG to mutate.
fn seed_png() -> Vec<u8> {
    std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/textures/height_half.png"))
        .unwrap()
}

fn decode(bytes: &[u8]) {
    let file = tempfile::Builder::new().suffix(".png").tempfile().unwrap();
    std::fs::write(file.path(), bytes).unwrap();
    if let Ok(t) = texstage::textures::load_texture(file.path(), 0, "fuzz") {
        assert!(t.width >= 1 && t.width <= 8192 && t.height >= 1 && t.height <= 8192);
        assert_eq!(t.rgba8.len(), t.width as usize * t.height as usize * 4);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn texture_decoder_never_panics_on_arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        let mut with_signature = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
        with_signature.extend_from_slice(&bytes);
        decode(&bytes);
        decode(&with_signature);
    }

    #[test]
    fn texture_decoder_never_panics_on_a_mutated_png(
        edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8),
        cut in any::<prop::sample::Index>(),
        truncate in any::<bool>(),
    ) {
        let mut png = seed_png();
        for (at, value) in edits {
            let i = at.index(png.len());
            png[i] = value;
        }
        if truncate {
            png.truncate(cut.index(png.len()));
        }
        decode(&png);
    }
}
