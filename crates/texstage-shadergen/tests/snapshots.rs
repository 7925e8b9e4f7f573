//! Snapshot tests (naga-style): for every scene in `scenes/*.toml` the
//! generator's output — key, shader interface, vertex and fragment GLSL — is
//! compared with a reviewed snapshot in `tests/snapshots/<scene>.snap`, and
//! the fragment SPIR-V disassembly (`spirv-dis`) with `<scene>.spirv.snap`.
//! Both stages' SPIR-V must also pass `spirv-val`.
//!
//! Scenes are discovered at run time, so a new scene without a snapshot
//! fails: insta's default (`INSTA_UPDATE` unset = `auto`) writes
//! `<scene>.snap.new` next to the snapshots (nothing when `CI` is set) and
//! fails the assertion. To accept an intended change, review the diff and
//! run
//!
//! ```text
//! INSTA_UPDATE=always cargo test -p texstage-shadergen --test snapshots
//! ```
//!
//! (or `cargo insta review` where cargo-insta is installed).
//!
//! `spirv-val` and `spirv-dis` are optional locally (the checks that need
//! them are skipped when the tool is missing) and required when
//! `TEXSTAGE_REQUIRE_SPIRV_VAL` is set, as `ci/test` does.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use texstage_model::binding::declared_kinds;
use texstage_model::scene::Scene;
use texstage_model::tss::load_tss;
use texstage_model::MAX_STAGES;
use texstage_shadergen::{compile, CompiledShader, Options};

mod exact_scenes;

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// Every `scenes/*.toml`, sorted by file name.
fn scene_files() -> Vec<PathBuf> {
    let dir = scenes_dir();
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn require_spirv_tools() -> bool {
    std::env::var_os("TEXSTAGE_REQUIRE_SPIRV_VAL").is_some()
}

/// Runs a SPIRV-Tools program with the words on stdin; `None` when the tool
/// is not installed (an error when `TEXSTAGE_REQUIRE_SPIRV_VAL` is set).
fn spirv_tool(tool: &str, args: &[&str], words: &[u32]) -> Option<Result<String, String>> {
    let child = Command::new(tool)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn();
    let mut child = match child {
        Ok(child) => child,
        Err(e) if require_spirv_tools() => {
            panic!("{tool} cannot be run ({e}) but TEXSTAGE_REQUIRE_SPIRV_VAL is set")
        }
        Err(_) => return None,
    };
    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    child
        .stdin
        .take()
        .expect("piped stdin")
        .write_all(&bytes)
        .expect("write SPIR-V to the tool");
    let out = child.wait_with_output().expect("tool output");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    Some(if out.status.success() {
        Ok(stdout)
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned() + &stdout)
    })
}

struct SceneShader {
    stem: String,
    scene: Scene,
    bound: [bool; MAX_STAGES],
    shader: CompiledShader,
}

fn compile_scene(path: &Path) -> SceneShader {
    let scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    let setup = load_tss(&scene.setup_path()).unwrap_or_else(|e| panic!("{e}"));
    // What the setup's SetTexture calls and the scene's entries bind.
    let kinds = declared_kinds(&setup, &scene.texture_sources);
    let shader =
        compile(&setup, &kinds, &Options::default()).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let bound = kinds.map(|k| k.is_some());
    let stem = path
        .file_stem()
        .expect("file stem")
        .to_string_lossy()
        .into_owned();
    SceneShader {
        stem,
        scene,
        bound,
        shader,
    }
}

/// The reviewed text: everything about the shader that does not depend on
/// where the checkout lives.
fn snapshot_text(s: &SceneShader) -> String {
    let glsl = &s.shader.glsl;
    let mut t = String::new();
    let _ = writeln!(t, "setup: {}", s.scene.setup.display());
    let _ = writeln!(t, "bound: {:?}", s.bound);
    let _ = writeln!(t, "key: {}", s.shader.key);
    let _ = writeln!(t, "\n--- interface ---\n{:#?}", glsl.interface);
    let _ = writeln!(t, "\n--- vertex.glsl ---\n{}", glsl.vertex);
    let _ = write!(t, "--- fragment.glsl ---\n{}", glsl.fragment);
    t
}

fn insta_settings() -> insta::Settings {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("snapshots");
    settings.set_prepend_module_to_snapshot(false);
    settings.set_omit_expression(true);
    settings
}

#[test]
fn scenes_directory_has_scenes() {
    assert!(
        !scene_files().is_empty(),
        "no scenes/*.toml under {}",
        scenes_dir().display()
    );
}

#[test]
fn every_snapshot_belongs_to_a_scene() {
    // insta cannot see a snapshot whose scene was renamed or deleted; this can.
    let stems: Vec<String> = scene_files()
        .iter()
        .map(|p| p.file_stem().expect("file stem").to_string_lossy().into_owned())
        .collect();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots");
    for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let name = entry
            .expect("directory entry")
            .file_name()
            .to_string_lossy()
            .into_owned();
        let Some(snapshot) = name.strip_suffix(".snap") else {
            continue; // `.snap.new` files are insta's pending proposals
        };
        let stem = snapshot.strip_suffix(".spirv").unwrap_or(snapshot);
        assert!(
            stems.iter().any(|s| s == stem),
            "tests/snapshots/{name} has no scenes/{stem}.toml: delete it"
        );
    }
    let exact = dir.join("exact");
    for entry in std::fs::read_dir(&exact).unwrap_or_else(|e| panic!("{}: {e}", exact.display())) {
        let name = entry
            .expect("directory entry")
            .file_name()
            .to_string_lossy()
            .into_owned();
        let Some(stem) = exact_scenes::exact_snapshot_stem(&name) else {
            continue;
        };
        assert!(
            stems.iter().any(|s| s == stem),
            "tests/snapshots/exact/{name} has no scenes/{stem}.toml: delete it"
        );
    }
}

#[test]
fn every_scene_matches_its_glsl_snapshot() {
    let _guard = insta_settings().bind_to_scope();
    for path in scene_files() {
        let s = compile_scene(&path);
        insta::assert_snapshot!(s.stem.as_str(), snapshot_text(&s));
    }
}

#[test]
fn every_scene_validates_with_spirv_val() {
    for path in scene_files() {
        let s = compile_scene(&path);
        for (stage, words) in [
            ("vertex", &s.shader.vertex_spirv),
            ("fragment", &s.shader.fragment_spirv),
        ] {
            assert_eq!(words.first(), Some(&0x0723_0203), "{}: SPIR-V magic", s.stem);
            let Some(result) = spirv_tool("spirv-val", &["--target-env", "vulkan1.1", "-"], words) else {
                return;
            };
            if let Err(e) = result {
                panic!("{}: spirv-val rejected the {stage} shader: {e}", s.stem);
            }
        }
    }
}

#[test]
fn every_scene_matches_its_spirv_disassembly_snapshot() {
    let _guard = insta_settings().bind_to_scope();
    for path in scene_files() {
        let s = compile_scene(&path);
        // Raw ids and no header: the most stable text spirv-dis writes.
        let args = ["--no-color", "--no-header", "--raw-id", "-"];
        let Some(result) = spirv_tool("spirv-dis", &args, &s.shader.fragment_spirv) else {
            return;
        };
        let text = result.unwrap_or_else(|e| panic!("{}: spirv-dis failed: {e}", s.stem));
        let name = format!("{}.spirv", s.stem);
        insta::assert_snapshot!(name.as_str(), text);
    }
}
