//! Scene texture entries: every form parses, every mistake is located.

use std::path::Path;

use super::*;
use crate::scene::Scene;

fn parse(body: &str) -> Result<Scene, String> {
    let text = format!("setup = \"a.tss\"\n{body}");
    Scene::parse(&text, Path::new("s.toml")).map_err(|e| e.to_string())
}

fn inline(scene: &Scene, stage: usize) -> (TextureFormat, TextureImage) {
    match scene.texture_sources.iter().find(|(s, _)| *s == stage) {
        Some((_, TextureSource::Inline { format, image })) => (*format, image.clone()),
        other => panic!("stage {stage} is not inline: {other:?}"),
    }
}

#[test]
fn string_form_still_names_a_png() {
    let s = parse("[textures]\n0 = \"n.png\"\n").unwrap();
    assert_eq!(s.texture_overrides(), [(0, Path::new("n.png").to_path_buf())]);
    assert_eq!(
        s.texture_sources,
        [(
            0,
            TextureSource::File {
                path: "n.png".into(),
                format: None
            }
        )]
    );
}

#[test]
fn r5g6b5_rows_decode_top_row_first() {
    let s = parse("[textures.0]\nformat = \"R5G6B5\"\nwidth = 2\nheight = 2\ntexels = [[0xF800, 0x07E0], [0x001F, 0xFFFF]]\n").unwrap();
    let (format, img) = inline(&s, 0);
    assert_eq!(format, TextureFormat::R5G6B5);
    assert_eq!((img.width, img.height), (2, 2));
    assert_eq!(img.texel(0, 0), [255, 0, 0, 255]);
    assert_eq!(img.texel(1, 0), [0, 255, 0, 255]);
    assert_eq!(img.texel(0, 1), [0, 0, 255, 255]);
    assert_eq!(img.texel(1, 1), [255, 255, 255, 255]);
}

#[test]
fn p8_reads_the_palette_with_alpha() {
    let s = parse("[textures.2]\nformat = \"d3dfmt_p8\"\npalette = [\"0xFF0000FF\", \"0x80FF0000\"]\ntexels = [[0, 1], [1, 0]]\n").unwrap();
    let (_, img) = inline(&s, 2);
    assert_eq!(img.texel(0, 0), [0, 0, 255, 255]);
    assert_eq!(img.texel(1, 0), [255, 0, 0, 0x80]);
}

#[test]
fn dxt1_blocks_give_width_and_height() {
    // c0 = 0xF800 (red) > c1 = 0x001F (blue), all indices 0: a red 4×4 block.
    let s = parse("[textures.3]\nformat = \"DXT1\"\nblocks = [[\"0x00F81F00 00000000\"]]\n").unwrap();
    let (_, img) = inline(&s, 3);
    assert_eq!((img.width, img.height), (4, 4));
    assert_eq!(img.texel(3, 3), [255, 0, 0, 255]);
}

#[test]
fn file_with_format_is_kept_for_loading() {
    let s = parse("[textures.1]\nfile = \"b.png\"\nformat = \"A4R4G4B4\"\n").unwrap();
    assert_eq!(s.texture_overrides(), [(1, Path::new("b.png").to_path_buf())]);
    assert_eq!(
        s.texture_sources[0].1,
        TextureSource::File {
            path: "b.png".into(),
            format: Some(TextureFormat::A4R4G4B4)
        }
    );
}

#[test]
fn signed_inline_texels_are_float_stored() {
    let s = parse("[textures.0]\nformat = \"V8U8\"\ntexels = [[0x807F]]\n").unwrap();
    let (_, img) = inline(&s, 0);
    assert!(img.is_float());
    assert_eq!(img.texel_f32(0, 0), Some([1.0, -1.0, 1.0, 1.0]));
}

/// Each mistake, the `line:col` it must be reported at, and a word of the message.
#[test]
fn mistakes_are_located() {
    let cases = [
        // Unknown key (deny_unknown_fields).
        (
            "[textures.0]\nformat = \"L8\"\ncolour = 1\ntexels = [[0]]\n",
            "4:1",
            "unknown field",
        ),
        // Unknown format name.
        (
            "[textures.0]\nformat = \"R5G5B5\"\ntexels = [[0]]\n",
            "3:10",
            "unknown texture format",
        ),
        // Value too large for the format.
        (
            "[textures.0]\nformat = \"L8\"\ntexels = [[0, 256]]\n",
            "4:15",
            "does not fit",
        ),
        // Negative value.
        (
            "[textures.0]\nformat = \"R5G6B5\"\ntexels = [[-1]]\n",
            "4:12",
            "does not fit",
        ),
        // Ragged row.
        (
            "[textures.0]\nformat = \"L8\"\ntexels = [[0, 1], [2]]\n",
            "4:19",
            "row has 1",
        ),
        // Width disagrees with the rows.
        (
            "[textures.0]\nformat = \"L8\"\nwidth = 3\ntexels = [[0, 1]]\n",
            "4:9",
            "does not match",
        ),
        // Height too large.
        (
            "[textures.0]\nformat = \"L8\"\nheight = 9000\ntexels = [[0]]\n",
            "4:10",
            "out of range",
        ),
        // Texels without a format.
        ("[textures.0]\ntexels = [[0]]\n", "3:10", "need a format"),
        // P8 without a palette.
        (
            "[textures.0]\nformat = \"P8\"\ntexels = [[0]]\n",
            "3:10",
            "needs a palette",
        ),
        // P8 index past the palette.
        (
            "[textures.0]\nformat = \"P8\"\npalette = [\"0xFFFFFFFF\"]\ntexels = [[0, 1]]\n",
            "5:15",
            "past the palette",
        ),
        // A palette for a format without one.
        (
            "[textures.0]\nformat = \"L8\"\npalette = [\"0xFFFFFFFF\"]\ntexels = [[0]]\n",
            "4:11",
            "only read by P8",
        ),
        // Too many palette entries.
        (
            &format!(
                "[textures.0]\nformat = \"P8\"\npalette = [{}]\ntexels = [[0]]\n",
                vec!["\"0x0\""; 257].join(", ")
            ),
            "4:11",
            "257 entries",
        ),
        // DXT data as texels.
        (
            "[textures.0]\nformat = \"DXT1\"\ntexels = [[0]]\n",
            "4:10",
            "blocks",
        ),
        // Blocks for a non-DXT format.
        (
            "[textures.0]\nformat = \"L8\"\nblocks = [[\"00\"]]\n",
            "3:10",
            "only read by DXT",
        ),
        // A DXT5 block of 8 bytes.
        (
            "[textures.0]\nformat = \"DXT5\"\nblocks = [[\"0011223344556677\"]]\n",
            "4:12",
            "not 16 bytes",
        ),
        // Width that needs more blocks than given.
        (
            "[textures.0]\nformat = \"DXT1\"\nwidth = 5\nblocks = [[\"0011223344556677\"]]\n",
            "4:9",
            "does not match",
        ),
        // File and texels together.
        (
            "[textures.0]\nfile = \"a.png\"\nformat = \"L8\"\ntexels = [[0]]\n",
            "3:8",
            "more than one",
        ),
        // Nothing to read.
        (
            "[textures.0]\nformat = \"L8\"\n",
            "3:10",
            "no file, texels or blocks",
        ),
        // A PNG cannot become DXT.
        (
            "[textures.0]\nfile = \"a.png\"\nformat = \"DXT1\"\n",
            "4:10",
            "does not convert",
        ),
        // Width on a file texture.
        (
            "[textures.0]\nfile = \"a.png\"\nwidth = 4\n",
            "4:9",
            "come from the PNG",
        ),
        // Palette entry that is not a colour.
        (
            "[textures.0]\nformat = \"P8\"\npalette = [\"red\"]\ntexels = [[0]]\n",
            "4:11",
            "colour",
        ),
        // Stage key out of range (table form).
        (
            "[textures.9]\nformat = \"L8\"\ntexels = [[0]]\n",
            "2:1",
            "stage index",
        ),
    ];
    let mut wrong = Vec::new();
    for (body, at, needle) in cases {
        let e = parse(body).expect_err(body);
        let want = format!("s.toml:{at}: error:");
        if !e.starts_with(&want) || !e.contains(needle) || !e.contains("help:") {
            wrong.push(format!("{body}wanted {want} … {needle:?}, got: {e}"));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n\n"));
}

#[test]
fn a_color_key_is_read_with_its_location() {
    let s = parse("[textures.0]\nfile = \"s.png\"\ncolor_key = [\"0x00ff00ff\"]\n").unwrap();
    let k = &s.texture_color_keys[0];
    assert_eq!((k.stage, k.key.low, k.key.high), (0, 0x00ff_00ff, 0x00ff_00ff));
    assert_eq!((k.location.line, k.location.col), (4, 13));
    let s = parse(
        "[textures.1]\nformat = \"R5G6B5\"\ntexels = [[0xF81F]]\ncolor_key = [\"0xF000\", \"0xF81F\"]\n",
    )
    .unwrap();
    let k = &s.texture_color_keys[0];
    assert_eq!((k.stage, k.key.low, k.key.high), (1, 0xf000, 0xf81f));
    assert!(parse("[textures]\n0 = \"n.png\"\n")
        .unwrap()
        .texture_color_keys
        .is_empty());
}

#[test]
fn bad_color_keys_are_located() {
    let e =
        parse("[textures.0]\nfile = \"s.png\"\ncolor_key = [\"0x00ff00ff\", \"0x000000ff\"]\n").unwrap_err();
    assert!(e.contains("s.toml:4:28"), "{e}");
    assert!(e.contains("below its low value"), "{e}");
    let e = parse("[textures.0]\nfile = \"s.png\"\ncolor_key = []\n").unwrap_err();
    assert!(
        e.contains("s.toml:4:13") && e.contains("one or two values"),
        "{e}"
    );
    let e =
        parse("[textures.0]\nkind = \"cube\"\ngenerate = \"normalization_cube\"\ncolor_key = [\"0x0\"]\n")
            .unwrap_err();
    assert!(e.contains("s.toml:3:8") && e.contains("no colour key"), "{e}");
}
