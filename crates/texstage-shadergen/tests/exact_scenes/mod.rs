//! The exact tier over the shipped scenes (part of `snapshots.rs`): every
//! pass of every technique of every `scenes/*.toml` generates an exact
//! shader on each kind of card that glslang compiles and `spirv-val`
//! accepts, and a few are held to reviewed snapshots in
//! `tests/snapshots/exact/<scene>[.pass<n>]@<card>.snap`.
//!
//! Each pass is keyed as the host draws the exact tier: its setup after
//! the host's per-vertex texgen (a generating stage n reads set n with no
//! texgen, as `texstage_reference::frame::reference_vertices` remaps it,
//! restated here so the shader generator's tests do not depend on the
//! reference), the card's exact precision and dither, and the scene's
//! target format and the setup's blend as the framebuffer.

use std::fmt::Write as _;
use std::path::Path;

use texstage_model::binding::declared_kinds;
use texstage_model::format::TextureFormat;
use texstage_model::legacy::resolve_color_key;
use texstage_model::profile::{self, Profile};
use texstage_model::scene::Scene;
use texstage_model::texgen::TexGen;
use texstage_model::tss::load_tss;
use texstage_model::{StageSetup, TextureKind, MAX_STAGES};
use texstage_shadergen::exact::KeyFramebuffer;
use texstage_shadergen::{compile_key, CompiledShader, KeyDither, OutputKind, TierKind};

use super::{insta_settings, scene_files, spirv_tool};

/// One of each kind of combiner: 8-bit [0, 1], 9-bit [-1, 1], 12-bit
/// [-8, 8], and the float reference (run as an 8-bit [0, 1] card).
const CARDS: [&str; 4] = ["riva_tnt2", "geforce256", "radeon8500", "reference"];

/// `(scene, pass, card)` held to snapshots: a DOT3 cascade, the blending
/// second pass of a two-pass draw, EMBM with luminance on a signed card,
/// a cube map, a colour key, the dithered 565 target and a signed chain
/// on an unsigned card.
const SNAPSHOTS: &[(&str, usize, &str)] = &[
    ("dot3", 0, "geforce256"),
    ("dot3_two_pass", 1, "geforce256"),
    ("embm_luminance", 0, "radeon8500"),
    ("cube_reflect", 0, "geforce256"),
    ("colorkey", 1, "riva_tnt2"),
    ("dither_r5g6b5", 0, "voodoo3"),
    ("signed_chain", 0, "riva_tnt2"),
];

/// `setup` as the host draws it in the exact tier: texgen done per
/// vertex, every active stage n reading set n (unchanged when no active
/// stage generates).
fn host_texgen(setup: &StageSetup) -> StageSetup {
    let active = setup.active_stage_count();
    let stages = &setup.stages[..active];
    if !stages.iter().any(|s| s.texgen.generates()) || stages.iter().any(|s| s.texcoord_index > 7) {
        return setup.clone();
    }
    let mut out = setup.clone();
    for (n, stage) in out.stages.iter_mut().enumerate().take(active.min(MAX_STAGES)) {
        stage.texcoord_index = n as u32;
        stage.texgen = TexGen::PassThru;
    }
    out
}

struct ExactPass {
    /// `<scene>` or `<scene>.pass<n>` (`.<technique>` for a fallback).
    name: String,
    setup_path: String,
    shader: CompiledShader,
}

/// The exact shader of every pass of every technique of `scene` on `card`.
fn exact_passes(path: &Path, card: &Profile) -> Vec<ExactPass> {
    let scene = Scene::load(path).unwrap_or_else(|e| panic!("{e}"));
    let stem = path
        .file_stem()
        .expect("file stem")
        .to_string_lossy()
        .into_owned();
    let mut out = Vec::new();
    for (t, technique) in scene.techniques().iter().enumerate() {
        for pass in technique.passes() {
            let mut setup = load_tss(&pass.setup_path).unwrap_or_else(|e| panic!("{e}"));
            let kinds = declared_kinds(&setup, pass.texture_sources);
            // The source colour key applies once stage 0's texture is known;
            // its bounds are uniforms, so the shader depends only on whether
            // it applies, not on the format (taken as X8R8G8B8 here).
            let formats = kinds.map(|k| (k == Some(TextureKind::Flat)).then_some(TextureFormat::X8R8G8B8));
            resolve_color_key(&mut setup, &formats).unwrap_or_else(|(_, e)| panic!("{e}"));
            let setup = host_texgen(&setup);
            let format = technique.format;
            let framebuffer = KeyFramebuffer {
                bits: format.bits().map(|b| b as u8),
                blend: setup.render.blend(),
            };
            let dither = KeyDither::new(setup.render.dither_enable, card.dither.value.as_ref(), format);
            let key = texstage_shadergen::key_of(
                &setup,
                &kinds,
                &texstage_shadergen::Options {
                    tier: TierKind::Exact.on(card),
                    ..Default::default()
                },
            )
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .with_dither(dither)
            .with_framebuffer(Some(framebuffer));
            let mut name = stem.clone();
            if t > 0 {
                let _ = write!(name, ".{}", technique.technique.replace(' ', "_"));
            }
            if pass.index > 0 {
                let _ = write!(name, ".pass{}", pass.index);
            }
            let shader = compile_key(key).unwrap_or_else(|e| panic!("{name} on {}: {e}", card.name));
            let setup_path = pass
                .setup_path
                .file_name()
                .expect("setup file name")
                .to_string_lossy()
                .into_owned();
            out.push(ExactPass {
                name,
                setup_path,
                shader,
            });
        }
    }
    out
}

fn card(name: &str) -> Profile {
    profile::find(name).expect("shipped profile")
}

#[test]
fn every_scene_pass_compiles_and_validates_in_the_exact_tier() {
    let mut count = 0;
    for path in scene_files() {
        for name in CARDS {
            for pass in exact_passes(&path, &card(name)) {
                count += 1;
                let glsl = &pass.shader.glsl;
                assert_eq!(glsl.interface.output, OutputKind::Levels, "{}", pass.name);
                assert!(
                    !glsl.fragment.contains("texture("),
                    "{}: the exact tier reads texels with texelFetch only",
                    pass.name
                );
                for (stage, words) in [
                    ("vertex", &pass.shader.vertex_spirv),
                    ("fragment", &pass.shader.fragment_spirv),
                ] {
                    let Some(result) = spirv_tool("spirv-val", &["--target-env", "vulkan1.1", "-"], words)
                    else {
                        continue;
                    };
                    if let Err(e) = result {
                        panic!(
                            "{} on {name}: spirv-val rejected the {stage} shader: {e}",
                            pass.name
                        );
                    }
                }
            }
        }
    }
    assert!(count >= 4 * scene_files().len(), "{count} exact shaders");
}

#[test]
fn a_few_scenes_match_their_exact_glsl_snapshots() {
    let mut settings = insta_settings();
    // Relative to this module's directory.
    settings.set_snapshot_path("../snapshots/exact");
    let _guard = settings.bind_to_scope();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    for &(scene, pass, card_name) in SNAPSHOTS {
        let passes = exact_passes(&dir.join(format!("{scene}.toml")), &card(card_name));
        let want = match pass {
            0 => scene.to_string(),
            n => format!("{scene}.pass{n}"),
        };
        let p = passes
            .iter()
            .find(|p| p.name == want)
            .unwrap_or_else(|| panic!("{scene} has no pass {pass}"));
        let glsl = &p.shader.glsl;
        let mut t = String::new();
        let _ = writeln!(t, "setup: {}", p.setup_path);
        let _ = writeln!(t, "card: {card_name}");
        let _ = writeln!(t, "key: {}", p.shader.key);
        let _ = writeln!(t, "\n--- interface ---\n{:#?}", glsl.interface);
        let _ = writeln!(t, "\n--- vertex.glsl ---\n{}", glsl.vertex);
        let _ = write!(t, "--- fragment.glsl ---\n{}", glsl.fragment);
        insta::assert_snapshot!(format!("{}@{card_name}", p.name), t);
    }
}

/// The exact snapshot names' scenes exist (as `every_snapshot_belongs_to_a_scene`
/// checks the other snapshots').
pub(crate) fn exact_snapshot_stem(file: &str) -> Option<&str> {
    let name = file.strip_suffix(".snap")?;
    let scene = name.split('@').next()?;
    Some(scene.split('.').next().unwrap_or(scene))
}
