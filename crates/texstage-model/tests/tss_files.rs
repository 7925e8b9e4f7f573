//! `.tss` files on disk: both syntaxes of one setup load to the same model,
//! textures resolve against the file's directory, and I/O errors name the file.

use std::path::{Path, PathBuf};

use texstage_model::sampler::TextureFilter;
use texstage_model::setup::StateRef;
use texstage_model::tss::{load_tss, TssError};
use texstage_model::TextureOp;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tss").join(name)
}

#[test]
fn both_syntaxes_of_bump_earth_load_to_the_same_model() {
    let pasted = load_tss(&fixture("bump_earth.tss")).unwrap_or_else(|e| panic!("{e}"));
    let native = load_tss(&fixture("bump_earth_native.tss")).unwrap_or_else(|e| panic!("{e}"));
    assert!(pasted.same_state(&native));
    assert_eq!(pasted.active_stage_count(), 3);
    assert_eq!(pasted.stages[1].color.op, TextureOp::BumpEnvMapLuminance);
    assert_eq!(pasted.stages[1].bump_env_mat, [0.5, 0.0, 0.0, 0.5]);
    assert_eq!(
        pasted.textures[2].as_ref().map(|t| t.path.clone()),
        Some(fixture("envmap.png"))
    );
    // The DX8-style sampler state on the last line is modelled, with its location.
    assert!(pasted.warnings.is_empty(), "{:?}", pasted.warnings);
    assert!(native.warnings.is_empty());
    assert_eq!(pasted.samplers[1].min_filter, TextureFilter::Linear);
    let min = pasted.origin(StateRef::stage(1, "MINFILTER")).map(|l| l.line);
    assert_eq!(min, Some(29));
    let origin = pasted.origin(StateRef::stage(1, "BUMPENVMAT11")).cloned();
    assert_eq!(
        origin.map(|l| (l.file, l.line)),
        Some((fixture("bump_earth.tss"), 19))
    );
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let missing = fixture("no_such_file.tss");
    match load_tss(&missing) {
        Err(e @ TssError::Io { .. }) => assert!(e.to_string().contains("no_such_file.tss"), "{e}"),
        other => panic!("expected an I/O error, got {other:?}"),
    }
}
