//! `texstage profiles`, `validate` and the profile flags end to end: the
//! table, one profile with its sources, a diff, ValidateDevice answers
//! with their exit codes and JSON, and a malformed profile file as a
//! located error. `gpu_` tests also render.

use std::path::{Path, PathBuf};

mod common;
use common::*;

#[test]
fn profiles_lists_every_card_and_show_prints_sources_and_assumptions() {
    let o = texstage(&["profiles"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for name in [
        "reference",
        "riva_tnt2",
        "voodoo3",
        "voodoo5",
        "g400",
        "permedia3",
        "neon250",
        "geforce256",
        "geforce2_gts",
        "geforce3",
        "radeon7500",
        "radeon8500",
        "kyro2",
    ] {
        assert!(out.lines().any(|l| l.starts_with(name)), "{name} listed:\n{out}");
    }
    let o = texstage(&["profiles", "show", "permedia3"]);
    let out = stdout(&o);
    assert!(o.status.success());
    assert!(
        out.contains("op_placement DOTPRODUCT3") && out.contains("stages 0"),
        "{out}"
    );
    assert!(
        out.contains("source: ddk-p3") && out.contains("ASSUMED:"),
        "{out}"
    );
    assert!(out.contains("[ddk-p3] Windows Server 2003 DDK"), "{out}");
    let o = texstage(&["profiles", "diff", "geforce256", "geforce3"]);
    let out = stdout(&o);
    assert!(
        out.contains("max_simultaneous_textures") && out.contains("fields differ"),
        "{out}"
    );
    assert!(!out.contains("max_blend_stages "), "both have 8 stages:\n{out}");
}

#[test]
fn validate_answers_like_validate_device_with_the_exit_code() {
    let o = texstage(&["validate", &scene("dot3.toml"), "--profile", "geforce256"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("D3D_OK, 1 pass"), "{}", stdout(&o));

    let o = texstage(&["validate", &scene("dot3.toml"), "--profile", "riva_tnt2"]);
    assert_eq!(o.status.code(), Some(1));
    let out = stdout(&o);
    assert!(
        out.contains("D3DERR_UNSUPPORTEDCOLOROPERATION (0x88760819)"),
        "{out}"
    );
    assert!(
        out.contains("dot3.tss:") && out.contains("stage 0 COLOROP"),
        "{out}"
    );
    assert!(
        out.contains("D3DTEXOPCAPS_DOTPRODUCT3") && out.contains("instead:"),
        "{out}"
    );
    assert!(
        out.contains("texstage draws: emboss (fallback), 2 passes"),
        "{out}"
    );

    let o = texstage(&["validate", &scene("dot3_stage1.toml"), "--profile", "permedia3"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).contains("stage 0 only"), "{}", stdout(&o));

    let o = texstage(&["validate", &scene("embm.toml"), "--all-profiles"]);
    assert_eq!(o.status.code(), Some(1), "not every card has EMBM");
    let out = stdout(&o);
    let line = |name: &str| {
        out.lines()
            .find(|l| l.starts_with(name))
            .unwrap_or_default()
            .to_string()
    };
    assert!(line("g400 ").contains("D3D_OK"), "{out}");
    assert!(
        line("geforce2_gts").contains("UNSUPPORTEDCOLOROPERATION"),
        "{out}"
    );
    assert!(
        line("geforce2_gts").contains("flat environment map (fallback)"),
        "{out}"
    );
}

#[test]
fn validate_json_is_one_object_per_profile() {
    let o = texstage(&["validate", &scene("dot3.toml"), "--all-profiles", "--json"]);
    let out = stdout(&o);
    assert!(
        out.starts_with("{\"scene\": ") && out.trim_end().ends_with("]}"),
        "{out}"
    );
    assert_eq!(out.matches("\"profile\": ").count(), 13, "{out}");
    assert!(out.contains("\"profile\": \"riva_tnt2\", \"card\": \"NVIDIA Riva TNT2\", \"ok\": false, \"error\": \"D3DERR_UNSUPPORTEDCOLOROPERATION\""), "{out}");
    assert!(
        out.contains("\"draws\": {\"technique\": \"emboss\", \"fallback\": 1, \"passes\": 2}"),
        "{out}"
    );
}

#[test]
fn a_malformed_profile_file_is_a_located_error_and_an_unknown_name_lists_the_known() {
    let dir = scratch("profile_file");
    let file = dir.path().join("mycard.toml");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../texstage-model/profiles/geforce256.toml"),
    )
    .unwrap();
    let broken = text.replace(
        "max_simultaneous_textures = { value = 2, source = \"g-ue2, m-nv10\" }",
        "max_simultaneous_textures = { value = 2 }",
    );
    assert_ne!(broken, text);
    std::fs::write(&file, &broken).unwrap();
    let o = texstage(&[
        "validate",
        &scene("dot3.toml"),
        "--profile-file",
        file.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let line = broken
        .lines()
        .position(|l| l.starts_with("max_simultaneous_textures"))
        .unwrap()
        + 1;
    let err = stderr(&o);
    assert!(
        err.contains(&format!("mycard.toml:{line}:")) && err.contains("neither `source` nor `assumed`"),
        "{err}"
    );
    assert!(!err.contains("panicked"));

    // A good copy of a built-in file loads as a custom profile.
    std::fs::write(&file, &text).unwrap();
    let o = texstage(&[
        "validate",
        &scene("dot3.toml"),
        "--profile-file",
        file.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));

    let o = texstage(&["validate", &scene("dot3.toml"), "--profile", "geforce4"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("no hardware profile named \"geforce4\"") && stderr(&o).contains("geforce3"),
        "{}",
        stderr(&o)
    );
}

fn png_size(path: &PathBuf) -> (u32, u32) {
    let d = std::fs::read(path).unwrap();
    let be = |i: usize| u32::from_be_bytes([d[i], d[i + 1], d[i + 2], d[i + 3]]);
    (be(16), be(20))
}

#[test]
fn gpu_compare_over_the_showcase_scenes_writes_a_sheet_and_a_report_each() {
    let dir = scratch("compare");
    let out = dir.path().join("sheets");
    let html = dir.path().join("html");
    let scenes: Vec<String> = ["dot3.toml", "emboss.toml", "embm.toml"]
        .iter()
        .map(|s| scene(s))
        .collect();
    let mut args = vec!["compare"];
    args.extend(scenes.iter().map(String::as_str));
    args.extend([
        "--profiles",
        "all",
        "--size",
        "64x64",
        "-o",
        out.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
    ]);
    let o = texstage(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("riva_tnt2     emboss (2 passes)"), "{text}");
    assert!(
        text.contains("geforce2_gts  flat environment map (1 pass)"),
        "{text}"
    );
    for stem in ["dot3", "emboss", "embm"] {
        let sheet = out.join(format!("{stem}.png"));
        let (w, h) = png_size(&sheet);
        assert!(
            w > 5 * 64 && h > 3 * 64,
            "{stem}: a 5-column sheet of 13 cards, {w}x{h}"
        );
        let page = std::fs::read_to_string(html.join(format!("{stem}.html"))).unwrap();
        assert!(
            page.contains("NVIDIA Riva TNT2") && page.contains("max_simultaneous_textures"),
            "{stem}"
        );
    }
    // Nothing is replaced without --force.
    let o = texstage(&args);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
}

#[test]
fn gpu_render_on_a_card_says_what_it_draws_and_adapts() {
    let dir = scratch("render_profile");
    let png = dir.path().join("v3.png");
    let o = texstage(&[
        "render",
        &scene("dot3.toml"),
        "--profile",
        "voodoo3",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("on 3dfx Voodoo3: plain texture (fallback), 1 pass"),
        "{out}"
    );
    assert!(
        out.contains("technique \"DOT3\" refused: D3DERR_UNSUPPORTEDCOLOROPERATION"),
        "{out}"
    );
    assert!(out.contains("technique \"emboss\" refused"), "{out}");
    assert!(out.contains("framebuffer A8R8G8B8 -> R5G6B5"), "{out}");
    assert!(out.contains("texture A8R8G8B8 -> A4R4G4B4"), "{out}");
}

/// The README's contact sheets (`docs/sheets/NAME.png`) are `ci/demo`'s
/// `compare` output for `scenes/NAME.toml` at 128x128 on every profile,
/// so they cannot drift from what the code draws (`ci/demo --bless`
/// refreshes them). The lecture's contrast sheets (`contrast_*`,
/// `texstage sheet`) are held by tests/lecture_sheets.rs.
#[test]
fn gpu_readme_sheets_are_the_demo_output() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(repo.join("README.md")).unwrap();
    let names: Vec<&str> = readme
        .split("](docs/sheets/")
        .skip(1)
        .filter_map(|rest| rest.split_once(".png)").map(|(name, _)| name))
        .filter(|name| !name.starts_with("contrast_"))
        .collect();
    assert!(!names.is_empty(), "the README shows a contact sheet");
    let dir = scratch("readme_sheets");
    for name in names {
        let out = dir.path().join(format!("{name}.png"));
        let o = texstage(&[
            "compare",
            &scene(&format!("{name}.toml")),
            "--profiles",
            "all",
            "--size",
            "128x128",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let want = image::open(repo.join(format!("docs/sheets/{name}.png")))
            .unwrap()
            .into_rgb8();
        let got = image::open(&out).unwrap().into_rgb8();
        assert_eq!(want.dimensions(), got.dimensions(), "{name}: size");
        // One llvmpipe step, as the README pictures allow (readme_images.rs).
        let max = want
            .as_raw()
            .iter()
            .zip(got.as_raw())
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap_or(0);
        assert!(
            max <= 1,
            "{name}: docs/sheets differs by {max}/255: run ci/demo --bless"
        );
    }
}

#[test]
fn gpu_compare_at_the_quantized_tier_shows_the_combiners_apart() {
    let dir = scratch("compare_tier");
    let out = dir.path().join("signed.png");
    let o = texstage(&[
        "compare",
        &scene("signed_chain.toml"),
        "--profiles",
        "riva_tnt2,geforce256",
        "--tier",
        "quantized",
        "--size",
        "64x64",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let mean = text
        .lines()
        .find(|l| l.trim_start().starts_with("geforce256"))
        .and_then(|l| l.split("mean ").nth(1))
        .and_then(|m| m.split_whitespace().next())
        .and_then(|m| m.parse::<f64>().ok())
        .unwrap_or_else(|| panic!("a mean difference for geforce256:\n{text}"));
    // The signed 9-bit combiner keeps what the TNT2 clamps: measured 14.39/255 at 256².
    assert!(mean > 5.0, "{text}");
    assert!(text.contains("quantized tier"), "{text}");
}
