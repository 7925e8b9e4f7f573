//! docs/limits.md states the limits the code enforces: each constant's
//! value appears in the row that names it, so changing a limit without
//! the documentation fails here.

use std::path::Path;

fn doc() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/limits.md")).unwrap()
}

/// The table row naming `constant`.
fn row<'a>(doc: &'a str, constant: &str) -> &'a str {
    doc.lines()
        .find(|l| l.starts_with('|') && l.contains(constant))
        .unwrap_or_else(|| panic!("docs/limits.md has no row naming {constant}"))
}

#[test]
fn every_limit_is_documented_with_its_value() {
    let doc = doc();
    let mib = |b: u64| format!("{} MiB", b >> 20);
    for (constant, value) in [
        (
            "MAX_TEXT_FILE_BYTES",
            mib(texstage_model::text_file::MAX_TEXT_FILE_BYTES),
        ),
        ("MAX_STAGES", texstage_model::MAX_STAGES.to_string()),
        (
            "MAX_TEXCOORD_SETS",
            texstage_model::vertices::MAX_TEXCOORD_SETS.to_string(),
        ),
        ("MAX_PASSES", texstage_model::scene::MAX_PASSES.to_string()),
        ("MAX_FALLBACKS", texstage_model::scene::MAX_FALLBACKS.to_string()),
        ("MAX_DIVISIONS", texstage_model::scene::MAX_DIVISIONS.to_string()),
        (
            "`MAX_TEXTURE_DIMENSION` |",
            texstage_model::texture::MAX_TEXTURE_DIMENSION.to_string(),
        ),
        (
            "MAX_GENERATED_CUBE_SIZE",
            texstage_model::scene_cube::MAX_GENERATED_CUBE_SIZE.to_string(),
        ),
        (
            "MAX_PASS_TEXTURE_BYTES",
            mib(texstage::textures::MAX_PASS_TEXTURE_BYTES),
        ),
        (
            "exact::MAX_TEXTURE_SIDE",
            texstage::exact::MAX_TEXTURE_SIDE.to_string(),
        ),
        (
            "MAX_PALETTE_ENTRIES",
            texstage_model::scene_texture::MAX_PALETTE_ENTRIES.to_string(),
        ),
        (
            "MAX_ERRORS_PER_FILE",
            texstage_model::diag::MAX_ERRORS_PER_FILE.to_string(),
        ),
        (
            "MAX_WARNINGS_PER_FILE",
            texstage_model::tss::MAX_WARNINGS_PER_FILE.to_string(),
        ),
        ("MAX_ENTRY_BYTES", mib(texstage::cache::MAX_ENTRY_BYTES)),
        (
            "MAX_EXPANDED_TOKENS",
            format!("{} 000 tokens", texstage_model::tss::MAX_EXPANDED_TOKENS / 1000),
        ),
        (
            "MAX_EXPANDED_TOKENS",
            format!("{} macros deep", texstage_model::tss::MAX_MACRO_DEPTH),
        ),
    ] {
        let r = row(&doc, constant);
        assert!(r.contains(&value), "{constant} = {value}, the row says: {r}");
    }
    let side = (texstage::accuracy::MAX_CAPTURED_PIXELS as f64).sqrt() as u64;
    assert!(
        doc.contains(&format!("{side} × {side} pixels")),
        "captured comparisons"
    );
}

#[test]
fn the_readme_links_the_limits() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md")).unwrap();
    assert!(readme.contains("(docs/limits.md)"));
}
