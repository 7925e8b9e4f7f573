//! The shipped profiles parse and are fully sourced; malformed profiles
//! are located errors.

use std::path::Path;

use super::*;

#[test]
fn every_builtin_profile_parses_and_is_named_after_its_file() {
    let profiles = builtin();
    assert_eq!(profiles.len(), 13, "reference plus twelve cards");
    for (p, (file, _)) in profiles.iter().zip(builtin_files()) {
        assert_eq!(format!("{}.toml", p.name), *file);
        assert!(!p.card.is_empty());
    }
    let mut names: Vec<&str> = profiles.iter().map(|p| p.name.as_str()).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), 13, "names are unique");
}

#[test]
fn every_field_of_every_profile_is_sourced_or_assumed() {
    let registry = sources::registry();
    for p in builtin() {
        for f in p.fields() {
            match &f.provenance {
                Provenance::Sources(keys) => {
                    assert!(!keys.is_empty(), "{} {}", p.name, f.name);
                    for k in keys {
                        assert!(
                            registry.contains_key(k),
                            "{} {}: unknown source {k}",
                            p.name,
                            f.name
                        );
                    }
                }
                Provenance::Assumed(why) => assert!(!why.trim().is_empty(), "{} {}", p.name, f.name),
            }
        }
    }
}

#[test]
fn every_registry_source_is_cited_somewhere_and_has_a_class() {
    let cited: std::collections::BTreeSet<String> =
        builtin().iter().flat_map(|p| p.cited_sources()).collect();
    for (key, entry) in sources::registry() {
        assert!(
            !entry.cite.trim().is_empty() && !entry.class.trim().is_empty(),
            "{key}"
        );
        assert!(cited.contains(&key), "source {key} is cited by no profile");
    }
}

#[test]
fn the_cards_differ_where_the_sources_say() {
    let p = |n: &str| find(n).unwrap();
    for n in [
        "geforce256",
        "geforce2_gts",
        "geforce3",
        "radeon7500",
        "radeon8500",
        "permedia3",
        "kyro2",
    ] {
        assert!(p(n).has_dot3(), "{n} has DOT3");
    }
    for n in ["riva_tnt2", "g400", "voodoo3", "voodoo5"] {
        assert!(!p(n).has_dot3(), "{n} lacks DOT3");
    }
    for n in ["g400", "radeon7500", "radeon8500", "geforce3", "kyro2"] {
        assert!(p(n).has_embm(), "{n} has EMBM");
    }
    for n in ["geforce256", "geforce2_gts", "riva_tnt2", "voodoo3", "permedia3"] {
        assert!(!p(n).has_embm(), "{n} lacks EMBM");
    }
    assert_eq!(p("voodoo3").max_texture_size.value, 256);
    assert_eq!(p("voodoo3").framebuffer_formats.value, vec![TargetFormat::R5G6B5]);
    assert!(!p("voodoo3").has_texture_format(TextureFormat::A8R8G8B8));
    assert_eq!(p("permedia3").op_placement[0].value.stages, vec![0]);
    assert_eq!(p("reference").max_blend_stages.value, 8);
}

#[test]
fn find_is_case_insensitive_and_names_the_known_profiles_on_a_miss() {
    assert_eq!(find("GeForce3").unwrap().name, "geforce3");
    let e = find("geforce4").unwrap_err().to_string();
    assert!(e.contains("geforce4") && e.contains("riva_tnt2"), "{e}");
}

#[test]
fn bayer4_is_the_voodoo_matrix() {
    // MAME's dither_helper::s_dither_matrix_4x4 (profiles/sources.toml, mame-voodoo).
    let voodoo = [0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5];
    assert_eq!(check::bayer(2).matrix, voodoo);
    assert_eq!(check::bayer(1).matrix, [0, 2, 3, 1]);
    let b8 = check::bayer(3);
    let mut sorted = b8.matrix.clone();
    sorted.sort_unstable();
    assert_eq!(sorted, (0..64).collect::<Vec<u8>>());
}

/// The reference profile with one line replaced.
fn edited(find_line: &str, replace: &str) -> String {
    let (_, text) = builtin_files()[0];
    let line = text
        .lines()
        .find(|l| l.starts_with(find_line))
        .expect("line to edit");
    text.replace(line, replace)
}

fn error_of(text: &str) -> String {
    Profile::parse(text, Path::new("my.toml"))
        .unwrap_err()
        .to_string()
}

#[test]
fn a_field_without_source_or_assumed_is_located() {
    let text = edited("max_blend_stages", "max_blend_stages = { value = 8 }");
    let line = text
        .lines()
        .position(|l| l.starts_with("max_blend_stages"))
        .unwrap()
        + 1;
    let e = error_of(&text);
    assert!(e.starts_with(&format!("my.toml:{line}:")), "{e}");
    assert!(
        e.contains("neither `source` nor `assumed`") && e.contains("help:"),
        "{e}"
    );
}

#[test]
fn unknown_source_keys_ops_and_formats_are_located_errors() {
    let e = error_of(&edited(
        "max_blend_stages",
        "max_blend_stages = { value = 8, source = \"no-such-key\" }",
    ));
    assert!(e.contains("unknown source key \"no-such-key\""), "{e}");
    let e = error_of(&edited(
        "color_ops",
        "color_ops = { value = [\"DOT4\"], source = \"msdn-texop\" }",
    ));
    assert!(e.contains("unknown op \"DOT4\"") && e.contains("D3DTOP_"), "{e}");
    let e = error_of(&edited(
        "texture_formats",
        "texture_formats = { value = [\"V8U8\"], source = \"msdn-devtype\" }",
    ));
    assert!(e.contains("signed (bump) format"), "{e}");
    let e = error_of(&edited(
        "max_blend_stages",
        "max_blend_stages = { value = 9, source = \"msdn-caps\" }",
    ));
    assert!(e.contains("out of range") && e.contains("1..=8"), "{e}");
    let e = error_of(&edited(
        "dither",
        "dither = { value = [[0, 1], [1, 0]], assumed = \"x\" }",
    ));
    assert!(e.contains("0..side²"), "{e}");
    let e = error_of(&edited(
        "max_blend_stages",
        "max_blend_stages = { value = 8, source = \"msdn-caps\", assumed = \"x\" }",
    ));
    assert!(e.contains("both"), "{e}");
}

#[test]
fn toml_syntax_errors_and_unknown_keys_are_located() {
    let e = error_of("name = \"x\"\nbogus = [\n");
    assert!(e.starts_with("my.toml:"), "{e}");
    let e = error_of(&edited("year", "year = 2001\nspeed = 3"));
    assert!(e.contains("speed"), "{e}");
}

#[test]
fn the_profile_format_example_in_the_docs_parses() {
    let doc = include_str!("../../../../docs/profiles.md");
    let blocks: Vec<_> = crate::doc_blocks::fenced_blocks(doc)
        .into_iter()
        .filter(|(_, info, _)| info == "toml")
        .collect();
    assert!(!blocks.is_empty());
    for (line, _, body) in blocks {
        let p = Profile::parse(&body, Path::new("docs/profiles.md"))
            .unwrap_or_else(|e| panic!("docs/profiles.md block at line {line}: {e}"));
        assert_eq!(p.name, "mycard");
        assert_eq!(p.op_placement.len(), 1);
    }
}

#[test]
fn errors_in_several_sections_are_all_reported_with_their_lines() {
    let text = edited(
        "max_blend_stages",
        "max_blend_stages = { value = 9, source = \"msdn-caps\" }",
    );
    let (_, original) = builtin_files()[0];
    let dither_line = original
        .lines()
        .find(|l| l.starts_with("dither"))
        .expect("a dither line");
    let text = text.replace(
        dither_line,
        "dither = { value = [[0, 1], [1, 0]], assumed = \"x\" }",
    );
    let line_of = |key: &str| text.lines().position(|l| l.starts_with(key)).unwrap() as u32 + 1;
    let e = Profile::parse(&text, Path::new("my.toml")).unwrap_err();
    let ProfileError::Invalid(all) = &e else {
        panic!("{e}")
    };
    let lines: Vec<u32> = all.iter().map(|d| d.location.line).collect();
    assert_eq!(lines, [line_of("max_blend_stages"), line_of("dither")], "{e}");
    let shown = e.to_string();
    assert!(shown.contains("| max_blend_stages = { value = 9"), "{shown}");
    assert!(shown.ends_with("2 errors in my.toml"), "{shown}");
}
