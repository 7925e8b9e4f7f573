//! Tests of scene parsing: defaults, located errors, the spans of
//! values that share a key's name, passes, and every example block of
//! `docs/scene-format.md`.

use std::path::Path;

use super::*;

#[test]
fn minimal_scene_takes_defaults() {
    let s = Scene::parse("setup = \"a.tss\"\n", Path::new("scenes/x.toml")).unwrap();
    assert_eq!(s.size, [256, 256]);
    assert_eq!(s.geometry.shape, Shape::FullscreenQuad);
    assert_eq!(s.setup_path(), Path::new("scenes/a.tss"));
}

#[test]
fn unknown_key_is_a_located_error() {
    let text = "setup = \"a.tss\"\n[geometry]\nshape = \"fullscreen_quad\"\ncolour = 1\n";
    let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
    assert!(e.starts_with("s.toml:4:1: error:"), "{e}");
    assert!(e.contains("colour"), "{e}");
}

#[test]
fn colours_accept_hex_and_unit_floats() {
    let text = "setup = \"a.tss\"\nclear = [0.0, 0.5, 1.0, 1.0]\n[geometry]\ndiffuse = \"0x80ff0000\"\n";
    let s = Scene::parse(text, Path::new("s.toml")).unwrap();
    assert_eq!(s.clear.to_unit(), [0.0, 0.5, 1.0, 1.0]);
    assert_eq!(s.geometry.diffuse.to_unit()[0], 1.0);
    let bad = Scene::parse("setup = \"a.tss\"\nclear = \"red\"\n", Path::new("s.toml")).unwrap_err();
    assert!(bad.to_string().starts_with("s.toml:2:9: error:"), "{bad}");
}

#[test]
fn out_of_range_values_are_rejected() {
    for (text, needle) in [
        ("setup = \"a.tss\"\nsize = [100000, 100000]\n", "size"),
        ("setup = \"a.tss\"\n[geometry]\ndivisions = 0\n", "divisions"),
        ("setup = \"a.tss\"\n[geometry]\nextent = nan\n", "non-finite"),
        ("setup = \"a.tss\"\n[textures]\n9 = \"x.png\"\n", "stage index"),
    ] {
        let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
        assert!(e.contains(needle), "{e}");
    }
}

#[test]
fn vertex_errors_are_located_at_the_vertex() {
    let v = |body: &str| format!("[[geometry.vertices]]\n{body}\n");
    let good = v("xyzrhw = [0.0, 0.0, 0.5, 1.0]");
    let head = "setup = \"a.tss\"\n[geometry]\nshape = \"triangles\"\n";
    let cases = [
        // Vertex 2 (line 8) has rhw 0.
        (
            format!("{head}{good}{good}{}", v("xyzrhw = [1.0, 0.0, 0.5, 0.0]")),
            "s.toml:8:1:",
            "rhw",
        ),
        (
            format!("{head}{good}{good}{}", v("position = [0.0, 0.0, 0.5]")),
            "s.toml:8:1:",
            "mixes",
        ),
        (
            format!("{head}{good}{good}{}", v("xyzrhw = [nan, 0.0, 0.5, 1.0]")),
            "s.toml:8:1:",
            "non-finite",
        ),
        (
            format!(
                "{head}{good}{}",
                v("position = [0.0, 0.0, 0.5]\nxyzrhw = [0.0, 0.0, 0.5, 1.0]")
            ),
            "s.toml:6:1:",
            "both",
        ),
        (format!("{head}{good}{good}"), "s.toml:3:1:", "multiple of 3"),
        (
            format!("setup = \"a.tss\"\n[geometry]\nshape = \"strip\"\n{good}{good}"),
            "s.toml:3:1:",
            "at least 3",
        ),
        (
            format!("setup = \"a.tss\"\n[geometry]\n{good}"),
            "s.toml:3:1:",
            "shape is",
        ),
        (
            format!("{head}emboss = {{ set = 1, scale = 0.1 }}\n{good}{good}{good}"),
            "s.toml:4:1:",
            "generated quads",
        ),
        (
            "setup = \"a.tss\"\napi = \"d3d11\"\n".to_string(),
            "s.toml:2:7:",
            "unknown variant",
        ),
    ];
    for (text, at, needle) in cases {
        let e = Scene::parse(&text, Path::new("s.toml")).unwrap_err().to_string();
        assert!(e.starts_with(at) && e.contains(needle), "{e}\n---\n{text}");
        assert!(e.contains("help:"), "{e}");
    }
    let ok = Scene::parse(
        &format!("api = \"vulkan\"\n{head}{good}{good}{good}"),
        Path::new("s.toml"),
    )
    .unwrap();
    assert_eq!(ok.api.pixel_centre(), PixelCentre::HalfIntegers);
    assert_eq!(ok.geometry.vertices.len(), 3);
}

#[test]
fn cube_entries_parse_and_bad_ones_are_located() {
    let ok = "setup = \"a.tss\"\n[geometry]\nlight_in_texcoord = 1\n[textures.0]\nkind = \"cube\"\ngenerate = \"normalization_cube\"\nsize = 8\n[textures.2]\nkind = \"cube\"\nfaces = [\"a\", \"b\", \"c\", \"d\", \"e\", \"f\"]\n[textures.3]\nkind = \"2d\"\nfile = \"x.png\"\n";
    let s = Scene::parse(ok, Path::new("scenes/c.toml")).unwrap();
    assert_eq!(s.geometry.light_in_texcoord, Some(1));
    let c = s.cube_sources();
    assert_eq!(c.len(), 2);
    assert_eq!(c[0], (0, crate::scene_cube::CubeSource::Normalization(8)));
    match &c[1] {
        (2, crate::scene_cube::CubeSource::Files(f)) => assert_eq!(f[5], Path::new("f")),
        other => panic!("{other:?}"),
    }
    let cube = "[textures.0]\nkind = \"cube\"\n";
    let bad = [
        (format!("{cube}size = 4\n"), "needs faces or generate", 3),
        (format!("{cube}generate = \"sky\"\n"), "unknown generated cube", 4),
        (format!("{cube}faces = [\"a\"]\n"), "six faces, found 1", 4),
        (
            format!("{cube}generate = \"normalization_cube\"\nsize = 0\n"),
            "size 0",
            5,
        ),
        (
            format!("{cube}faces = [\"a\",\"b\",\"c\",\"d\",\"e\",\"f\"]\nsize = 4\n"),
            "only applies to a generated",
            5,
        ),
        (
            format!("{cube}file = \"x.png\"\ngenerate = \"normalization_cube\"\n"),
            "not 2D texture keys",
            4,
        ),
        (
            "[textures.0]\ngenerate = \"normalization_cube\"\n".to_string(),
            "add kind",
            3,
        ),
        (
            "[textures.0]\nkind = \"volume\"\nfile = \"x.png\"\n".to_string(),
            "unknown texture kind",
            3,
        ),
        (
            "[geometry]\nlight_in_texcoord = 8\n".to_string(),
            "not a coordinate set",
            3,
        ),
    ];
    for (tail, want, line) in bad {
        let text = format!("setup = \"a.tss\"\n{tail}");
        let e = Scene::parse(&text, Path::new("c.toml")).unwrap_err().to_string();
        assert!(
            e.contains(want) && e.contains(&format!("c.toml:{line}:")),
            "{tail}: {e}"
        );
    }
}

/// `file:line:col` of the first `needle` at or after `after` in `text`.
fn location_of(text: &str, after: &str, needle: &str) -> String {
    let start = text.find(after).expect("anchor in text");
    let offset = start + text[start..].find(needle).expect("needle after anchor");
    let (line, col) = line_col(text, offset);
    format!("s.toml:{line}:{col}:")
}

#[test]
fn an_emboss_scale_error_points_at_scale_not_at_uv_scale() {
    let text = "setup = \"a.tss\"\n[geometry]\nshape = \"tessellated_quad\"\nuv_scale = [1.0, 1.0]\nemboss = { set = 1, scale = nan }\n";
    let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
    let at = location_of(text, "emboss", "nan");
    assert_eq!(at, "s.toml:5:29:");
    assert!(
        e.starts_with(&at) && e.contains("scale holds a non-finite value"),
        "{e}"
    );
    assert!(e.contains("help:"), "{e}");
    // An out-of-range set points at the set, inside the same table.
    let text = "setup = \"a.tss\"\n[geometry]\nuv_scale = [2.0, 2.0]\nemboss = { set = 9, scale = 0.1 }\n";
    let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
    assert!(e.starts_with(&location_of(text, "emboss", "9")), "{e}");
}

#[test]
fn a_light_error_points_at_the_light_table_not_light_in_diffuse() {
    let head = "setup = \"a.tss\"\n[geometry]\nlight_in_diffuse = true\n";
    // Both a position and a direction: the [light] table.
    let text = format!("{head}[light]\nposition = [0.0, 0.0, 1.0]\ndirection = [0.0, 0.0, 1.0]\n");
    let e = Scene::parse(&text, Path::new("s.toml")).unwrap_err().to_string();
    assert!(
        e.starts_with("s.toml:4:1:") && e.contains("both a position"),
        "{e}"
    );
    // A non-finite position: the value itself.
    let text = format!("{head}[light]\nposition = [0.0, inf, 1.0]\n");
    let e = Scene::parse(&text, Path::new("s.toml")).unwrap_err().to_string();
    assert!(e.starts_with("s.toml:5:12:") && e.contains("non-finite"), "{e}");
    // An inline light table is located at its own braces.
    let text = format!("light = {{ position = [0.0, 0.0, 1.0], direction = [1.0, 0.0, 0.0] }}\n{head}");
    let e = Scene::parse(&text, Path::new("s.toml")).unwrap_err().to_string();
    assert!(
        e.starts_with("s.toml:1:9:") && e.contains("both a position"),
        "{e}"
    );
}

#[test]
fn errors_name_the_value_not_the_first_key_of_that_name() {
    // Each case: text, the anchor the bad value follows, the bad value.
    let cases = [
        // `size` also starts `[textures.0] size` and is searched for by name.
        (
            "setup = \"a.tss\"\n[textures.0]\nkind = \"cube\"\ngenerate = \"normalization_cube\"\nsize = 4\n[camera]\neye = [0.0, 0.0, 2.0]\nfov_y_deg = 200.0\n",
            "fov_y_deg",
            "200",
        ),
        (
            "setup = \"a.tss\"\n# the size of the clear: none\nsize = [0, 4]\n",
            "size =",
            "[0",
        ),
        (
            "setup = \"a.tss\"\n[geometry]\nshape = \"tessellated_quad\"\n# divisions of the quad below\ndivisions = 0\n",
            "divisions =",
            "0",
        ),
        (
            "setup = \"a.tss\"\n[geometry]\ndiffuse = [1.0, 1.0, 1.0, 1.0]\nspecular = [nan, 0.0, 0.0, 0.0]\n",
            "specular",
            "[nan",
        ),
        (
            "setup = \"a.tss\"\n[camera]\neye = [0.0, 0.0, 2.0]\nup = [0.0, inf, 0.0]\n",
            "up =",
            "[0.0, inf",
        ),
    ];
    for (text, after, bad) in cases {
        let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
        let at = location_of(text, after, bad);
        assert!(
            e.starts_with(&at) && e.contains("help:"),
            "wanted {at}: {e}\n---\n{text}"
        );
    }
}

#[test]
fn passes_carry_their_own_geometry_and_textures() {
    let text = r#"setup = "a.tss"
[geometry]
shape = "tessellated_quad"
[textures]
0 = "bump.png"
[[passes]]
setup = "b.tss"
[[passes]]
setup = "c.tss"
[passes.geometry]
shape = "triangles"
[[passes.geometry.vertices]]
xyzrhw = [0.0, 0.0, 0.5, 1.0]
[[passes.geometry.vertices]]
xyzrhw = [4.0, 0.0, 0.5, 1.0]
[[passes.geometry.vertices]]
xyzrhw = [0.0, 4.0, 0.5, 1.0]
[passes.textures.0]
format = "L8"
texels = [[0, 255]]
[passes.textures.1]
kind = "cube"
generate = "normalization_cube"
size = 4
"#;
    let s = Scene::parse(text, Path::new("scenes/p.toml")).unwrap_or_else(|e| panic!("{e}"));
    let passes: Vec<_> = s.passes().collect();
    assert_eq!(passes.len(), 3);
    assert_eq!(passes[0].index, 0);
    assert_eq!(passes[0].setup_path, Path::new("scenes/a.tss"));
    assert_eq!(passes[0].geometry.shape, Shape::TessellatedQuad);
    assert!(matches!(
        passes[0].texture_sources,
        [(0, TextureSource::File { .. })]
    ));
    // No geometry of its own: the scene's; no textures: none.
    assert_eq!(passes[1].setup_path, Path::new("scenes/b.tss"));
    assert_eq!(passes[1].geometry, &s.geometry);
    assert!(passes[1].texture_sources.is_empty());
    // Its own vertices, an inline texture and a cube.
    assert_eq!(passes[2].geometry.shape, Shape::Triangles);
    assert_eq!(passes[2].geometry.vertices.len(), 3);
    match passes[2].texture_sources {
        [(0, TextureSource::Inline { image, .. }), (1, TextureSource::Cube(c))] => {
            assert_eq!((image.width, image.height), (2, 1));
            assert_eq!(*c, crate::scene_cube::CubeSource::Normalization(4));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn pass_errors_are_located_like_the_scenes() {
    let head = "setup = \"a.tss\"\n[[passes]]\nsetup = \"b.tss\"\n";
    let cases = [
        // A pass geometry of explicit vertices with an emboss key: at the key.
        (
            format!("{head}[passes.geometry]\nshape = \"strip\"\nemboss = {{ set = 1, scale = 0.1 }}\n"),
            "s.toml:6:1:",
            "generated quads",
        ),
        // A pass vertex with rhw 0: at the vertex.
        (
            format!("{head}[passes.geometry]\nshape = \"triangles\"\n[[passes.geometry.vertices]]\nxyzrhw = [0.0, 0.0, 0.5, 0.0]\n"),
            "s.toml:6:1:",
            "rhw",
        ),
        // A bad inline texel in a pass: at the texel.
        (
            format!("{head}[passes.textures.2]\nformat = \"R5G6B5\"\ntexels = [[0x10000]]\n"),
            "s.toml:6:12:",
            "does not fit",
        ),
        // A stage key out of range in a pass: at the entry.
        (
            format!("{head}textures = {{ 8 = \"x.png\" }}\n"),
            "s.toml:4:18:",
            "stage index",
        ),
        // A cube entry without faces: at its kind.
        (
            format!("{head}[passes.textures.0]\nkind = \"cube\"\n"),
            "s.toml:5:8:",
            "needs faces or generate",
        ),
    ];
    for (text, at, needle) in cases {
        let e = Scene::parse(&text, Path::new("s.toml")).unwrap_err().to_string();
        assert!(
            e.starts_with(at) && e.contains(needle) && e.contains("help:"),
            "{e}\n---\n{text}"
        );
    }
    let nine = "[[passes]]\nsetup = \"b.tss\"\n".repeat(MAX_PASSES + 1);
    let e = Scene::parse(&format!("setup = \"a.tss\"\n{nine}"), Path::new("s.toml"))
        .unwrap_err()
        .to_string();
    // The first pass past the limit, at line 2 + 2·8.
    assert!(e.starts_with("s.toml:18:1:") && e.contains("at most 8"), "{e}");
}

#[test]
fn every_example_in_scene_format_md_parses() {
    let doc = include_str!("../../../../docs/scene-format.md");
    let blocks = crate::doc_blocks::fenced_blocks(doc);
    assert!(blocks.len() >= 5, "{} blocks", blocks.len());
    for (line, info, body) in blocks {
        assert_eq!(
            info, "toml",
            "docs/scene-format.md:{line}: every example is a ```toml scene"
        );
        // A fragment without a setup (a [textures] or [geometry] table) is
        // parsed as part of a scene of one setup.
        let has_setup = body.lines().any(|l| l.trim_start().starts_with("setup ="));
        let text = if has_setup {
            body
        } else {
            format!("setup = \"doc.tss\"\n{body}")
        };
        if let Err(e) = Scene::parse(&text, Path::new("docs/scene-format.md")) {
            panic!("docs/scene-format.md: the block at line {line} does not parse: {e}\n{text}");
        }
    }
}

#[test]
fn fallbacks_are_techniques_in_order_with_the_scenes_parts_where_they_say_nothing() {
    let s = parse(
        "setup = \"dot3.tss\"\ntechnique = \"DOT3\"\n[geometry]\nshape = \"tessellated_quad\"\n\
         [[fallback]]\nname = \"emboss\"\nsetup = \"emboss.tss\"\n[fallback.geometry]\nshape = \"tessellated_quad\"\nemboss = { set = 1, scale = 0.01 }\n\
         [[fallback]]\nname = \"plain\"\nsetup = \"plain.tss\"\n",
    )
    .unwrap();
    let t = s.techniques();
    let names: Vec<&str> = t.iter().map(|s| s.technique.as_str()).collect();
    assert_eq!(names, ["DOT3", "emboss", "plain"]);
    assert!(t[1].geometry.emboss.is_some() && t[0].geometry.emboss.is_none());
    assert_eq!(t[2].geometry, s.geometry);
    assert!(t.iter().all(|s| s.fallbacks.is_empty()));
    assert_eq!(parse("setup = \"x/dot3.tss\"\n").unwrap().technique, "dot3");
}

#[test]
fn fallback_errors_are_located() {
    let e = parse("setup = \"a.tss\"\n[[fallback]]\nname = \"x\"\nsetup = \"b.tss\"\n[[fallback]]\nname = \"x\"\nsetup = \"c.tss\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains(":6:") && e.contains("second fallback named"), "{e}");
    let e = parse("setup = \"a.tss\"\n[[fallback]]\nsetup = \"b.tss\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("name"), "{e}");
}

fn parse(text: &str) -> Result<Scene, SceneError> {
    Scene::parse(text, Path::new("s.toml"))
}

#[test]
fn a_bad_colour_says_what_a_colour_may_be() {
    // Before: "data did not match any variant of untagged enum ColorValue".
    for (value, col) in [
        ("\"0xGG000000\"", 9),
        ("\"red\"", 9),
        ("\"0x1ff0000000\"", 9),
        ("[1, 0]", 9),
        ("[1, 0, 0, 0, 1]", 9),
        ("true", 9),
    ] {
        let text = format!("setup = \"a.tss\"\nclear = {value}\n");
        let e = Scene::parse(&text, Path::new("s.toml")).unwrap_err().to_string();
        assert!(e.starts_with(&format!("s.toml:2:{col}: error:")), "{value}: {e}");
        assert!(
            e.contains("\"0xAARRGGBB\" (eight hexadecimal digits) or [r, g, b, a] with each in 0..1"),
            "{value}: {e}"
        );
        assert!(!e.contains("untagged"), "{value}: {e}");
    }
}

#[test]
fn colours_outside_0_to_1_are_refused_at_the_value() {
    // Before: accepted silently although the docs say 0..1.
    let text = "setup = \"a.tss\"\nclear = [2.0, -1.0, 0, 1]\n";
    let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
    assert!(
        e.starts_with("s.toml:2:9: error: clear holds 2, outside 0..1"),
        "{e}"
    );
    let text = "setup = \"a.tss\"\n[geometry]\nspecular = [0, 0, 1.5, 1]\n";
    let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
    assert!(e.starts_with("s.toml:3:12: error: specular holds 1.5"), "{e}");
    // The ends of the range are colours.
    Scene::parse(
        "setup = \"a.tss\"\nclear = [0, 1, 0.0, 1.0]\n",
        Path::new("s.toml"),
    )
    .unwrap();
}

#[test]
fn a_camera_at_its_target_or_with_up_along_the_view_is_refused() {
    // Before: eye == target rendered only the clear colour.
    let text = "setup = \"a.tss\"\n[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]\n";
    let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
    assert!(e.starts_with("s.toml:3:7: error: camera eye"), "{e}");
    assert!(
        e.contains("looks nowhere") && e.contains("help: move the eye"),
        "{e}"
    );
    let e = Scene::parse(
        "setup = \"a.tss\"\n[camera]\neye = [0, 0, 0]\n",
        Path::new("s.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("looks nowhere"), "{e}");
    let text = "setup = \"a.tss\"\n[camera]\neye = [0, 5, 0]\nup = [0, 2, 0]\n";
    let e = Scene::parse(text, Path::new("s.toml")).unwrap_err().to_string();
    assert!(e.starts_with("s.toml:4:6: error: camera up"), "{e}");
    Scene::parse(
        "setup = \"a.tss\"\n[camera]\neye = [0, 0, -3]\n",
        Path::new("s.toml"),
    )
    .unwrap();
}

#[test]
fn errors_in_several_sections_are_all_reported_with_their_lines() {
    let text = "setup = \"a.tss\"\nsize = [0, 64]\nclear = [2.0, 0, 0, 1]\n\
                [geometry]\nextent = nan\n";
    let e = Scene::parse(text, Path::new("s.toml")).unwrap_err();
    let SceneError::Invalid(all) = &e else {
        panic!("{e}")
    };
    let lines: Vec<u32> = all.iter().map(|d| d.location.line).collect();
    assert_eq!(lines, [2, 3, 5], "{e}");
    let shown = e.to_string();
    assert!(
        shown.contains(" 3 | clear = [2.0, 0, 0, 1]\n   |         ^"),
        "{shown}"
    );
    assert!(shown.ends_with("3 errors in s.toml"), "{shown}");
}
