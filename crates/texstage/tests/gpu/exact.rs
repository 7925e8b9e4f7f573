//! The exact tier (docs/tiers.md, "exact") on the GPU against the CPU
//! reference's exact tier (`texstage_reference::exact`, written apart from
//! the generator's `texstage_exact.glsl`): every shipped scene on a card of
//! each family equal byte for byte on the GPU's own interpolants; the same
//! bytes whichever of llvmpipe's sampling paths runs; integer blending
//! where lavapipe's float blender loses a small addend into 5 bits; and
//! the states the tier refuses, refused through the CLI.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use texstage::accuracy::compare_bytes_with_reference_captured;
use texstage::card::{plan_on_card_at, CardError};
use texstage::render::prepare_passes;
use texstage_model::profile;
use texstage_model::scene::Scene;
use texstage_shadergen::TierKind;

use crate::harness::with_renderer;

/// A profile of each family the tier distinguishes: 8-bit [0, 1]
/// combiners (TNT2, Voodoo3, G400, their weight and matrix bits apart),
/// the GeForce's signed 9 bits, the Radeon 8500's 12 bits [-8, 8], and the
/// float `reference` (run as an 8-bit [0, 1] card).
const FAMILIES: [&str; 6] = [
    "riva_tnt2",
    "voodoo3",
    "g400",
    "geforce256",
    "radeon8500",
    "reference",
];

fn shipped_scenes() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn gpu_the_exact_tier_equals_the_cpu_exact_reference_byte_for_byte_on_every_shipped_scene() {
    let mut drawn = 0;
    let mut refused = Vec::new();
    let mut differing: Vec<String> = Vec::new();
    let mut fast_differs = 0;
    with_renderer(|r| {
        for path in shipped_scenes() {
            let mut scene = Scene::load(&path).unwrap();
            scene.size = [64, 64];
            let file = path.file_name().unwrap().to_string_lossy().into_owned();
            for card in FAMILIES {
                let p = profile::find(card).unwrap();
                let name = format!("{file} on {card}");
                let draw = match plan_on_card_at(&scene, &p, TierKind::Exact) {
                    Ok(d) => d,
                    Err(e @ (CardError::Refused { .. } | CardError::Exact(_))) => {
                        let first = e.to_string().lines().take(2).collect::<Vec<_>>().join(" / ");
                        println!("{name}: skipped: {first}");
                        refused.push(name);
                        continue;
                    }
                    Err(e) => panic!("{name}: {e}"),
                };
                assert!(draw.passes.iter().all(|p| p.tier.kind() == TierKind::Exact));
                let out = r
                    .render_passes(&draw.scene, &draw.passes, 1)
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
                assert!(out.key.to_string().starts_with("tier=exact("), "{}", out.key);
                assert!(out.levels.is_some(), "{name}: an exact draw reads back levels");
                let d = compare_bytes_with_reference_captured(r, &draw.scene, &draw.passes, &out.rgba8)
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
                println!(
                    "{name}: {} in {} pass(es), {} px ({} covered), {} differing bytes in {} px",
                    draw.technique,
                    draw.pass_count(),
                    d.compared,
                    d.covered,
                    d.differing_bytes,
                    d.differing_pixels
                );
                drawn += 1;
                if d.differing_bytes > 0 {
                    differing.push(format!(
                        "{name}: {} bytes, first {:?}",
                        d.differing_bytes, d.first
                    ));
                }
                assert!(d.covered > 0, "{name}: nothing drawn");
                if card == "geforce256" {
                    // The control: the same draw at the fast tier (float
                    // arithmetic, Vulkan's filtering and blending) is not
                    // the exact reference's image.
                    let fast: Vec<_> = draw
                        .passes
                        .iter()
                        .cloned()
                        .map(|pass| pass.at_tier(TierKind::Fast, &p))
                        .collect();
                    let fast_out = r.render_passes(&draw.scene, &fast, 1).unwrap();
                    let f =
                        compare_bytes_with_reference_captured(r, &draw.scene, &draw.passes, &fast_out.rgba8)
                            .unwrap();
                    println!(
                        "  control: the fast tier's image against the exact reference: {} differing bytes in {} px",
                        f.differing_bytes, f.differing_pixels
                    );
                    fast_differs += usize::from(f.differing_bytes > 0);
                }
            }
        }
    });
    println!(
        "exact tier: {drawn} draws compared, {} refused, {} differing",
        refused.len(),
        differing.len()
    );
    // Measured: 96 of the 24 scenes × 6 cards drawn, 48 refused by the
    // card (cube maps, DOTPRODUCT3, the bump ops it lacks), none by the
    // exact tier.
    assert!(drawn >= 90, "drawn {drawn}");
    assert!(
        fast_differs >= 10,
        "the fast tier matched the exact reference on all but {fast_differs} scenes"
    );
    assert!(
        differing.is_empty(),
        "{} draws differ from the CPU exact reference:\n{}",
        differing.len(),
        differing.join("\n")
    );
}

/// `texstage ARGS` with `env` set (and backtraces off), validation
/// required. `GALLIVM_PERF` is not passed on from this process (the
/// harness sets it): the binary chooses llvmpipe's sampling path itself.
fn texstage(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_texstage"));
    c.args(args)
        .args(["--validation", "required"])
        .env("RUST_BACKTRACE", "0")
        .env_remove(texstage_vk::software_sampling::GALLIVM_PERF)
        .env_remove(texstage_vk::software_sampling::KEEP_FAST_ENV);
    for (k, v) in env {
        c.env(k, v);
    }
    c.output().expect("run texstage")
}

fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(name)
        .tempdir_in(env!("CARGO_TARGET_TMPDIR"))
        .expect("create scratch dir")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `scene` rendered by the CLI at `tier` on `card` under `env`: its RGBA8 bytes.
fn cli_render(scene: &Path, card: &str, tier: &str, env: &[(&str, &str)], out: &Path) -> Vec<u8> {
    let o = texstage(
        &[
            "render",
            scene.to_str().unwrap(),
            "--profile",
            card,
            "--tier",
            tier,
            "--size",
            "96x96",
            "--force",
            "-o",
            out.to_str().unwrap(),
        ],
        env,
    );
    let err = stderr(&o);
    assert!(o.status.success(), "{}: {err}", scene.display());
    assert!(!err.contains("validation:"), "validation messages: {err}");
    image::open(out).unwrap().to_rgba8().into_raw()
}

/// Bytes that differ between two images.
fn differing_bytes(a: &[u8], b: &[u8]) -> usize {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).filter(|(x, y)| x != y).count()
}

#[test]
fn gpu_the_exact_tier_draws_the_same_bytes_on_llvmpipes_float_and_8_bit_sampling_paths() {
    // Two processes: the binary asks for the float path
    // (GALLIVM_PERF=no_aos_sampling) unless told to keep llvmpipe's 8-bit
    // AoS shortcut (texstage_vk::software_sampling).
    let float_path: &[(&str, &str)] = &[];
    let eight_bit: &[(&str, &str)] = &[(texstage_vk::software_sampling::KEEP_FAST_ENV, "1")];
    let tmp = scratch("exact-sampling");
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut fast_differs = 0;
    crate::harness::with_gpu(|_| {
        for (scene, card) in [
            ("dot3.toml", "geforce256"),
            ("emboss.toml", "riva_tnt2"),
            ("embm.toml", "radeon8500"),
            ("cube_reflect.toml", "geforce256"),
        ] {
            let path = scenes.join(scene);
            let at = |tier: &str, env, n: &str| cli_render(&path, card, tier, env, &tmp.path().join(n));
            let exact_float = at("exact", float_path, "exact-float.png");
            let exact_8bit = at("exact", eight_bit, "exact-8bit.png");
            let fast_float = at("fast", float_path, "fast-float.png");
            let fast_8bit = at("fast", eight_bit, "fast-8bit.png");
            let (exact, fast) = (
                differing_bytes(&exact_float, &exact_8bit),
                differing_bytes(&fast_float, &fast_8bit),
            );
            println!(
                "{scene} on {card}: float vs 8-bit sampling path: exact {exact} differing bytes, fast {fast}"
            );
            assert_eq!(
                exact, 0,
                "{scene} on {card}: the exact tier depends on the sampling path"
            );
            fast_differs += usize::from(fast > 0);
        }
    });
    // The 8-bit path is really taken: the fast tier, which samples with
    // texture(), draws other bytes on it for some scene.
    assert!(
        fast_differs > 0,
        "the fast tier drew the same bytes on both paths"
    );
}

/// Eight passes of `SELECTARG1(TFACTOR)` with TFACTOR `tfactor`, blended
/// ONE / ONE into a black R5G6B5 target.
fn additive_scene(dir: &Path, tfactor: u32) -> PathBuf {
    std::fs::write(
        dir.join("add.tss"),
        format!(
            "pDevice->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
pDevice->SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TFACTOR);
pDevice->SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1);
pDevice->SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_TFACTOR);
pDevice->SetRenderState(D3DRS_TEXTUREFACTOR, {tfactor:#010x});
pDevice->SetRenderState(D3DRS_ALPHABLENDENABLE, TRUE);
pDevice->SetRenderState(D3DRS_SRCBLEND, D3DBLEND_ONE);
pDevice->SetRenderState(D3DRS_DESTBLEND, D3DBLEND_ONE);
"
        ),
    )
    .unwrap();
    let mut toml = String::from(
        "setup = \"add.tss\"\nsize = [8, 8]\nformat = \"R5G6B5\"\nclear = \"0xff000000\"\n\n[geometry]\nshape = \"strip\"\n",
    );
    for [x, y] in [[-0.5, -0.5], [7.5, -0.5], [-0.5, 7.5], [7.5, 7.5]] {
        toml +=
            &format!("\n[[geometry.vertices]]\nxyzrhw = [{x}, {y}, 0.5, 1.0]\ndiffuse = \"0xffffffff\"\n");
    }
    for _ in 1..8 {
        toml += "\n[[passes]]\nsetup = \"add.tss\"\n";
    }
    let path = dir.join("add.toml");
    std::fs::write(&path, toml).unwrap();
    path
}

#[test]
fn gpu_eight_additive_passes_into_r5g6b5_keep_the_high_bits_in_the_exact_tier() {
    // Each pass adds s to e(L) and stores the high b bits, v >> (8 − b)
    // (docs/tiers.md, "The framebuffer"). 0x05: red and blue 5 >> 3 = 0
    // every pass; green (6 bits) steps 1, 2, ..., 8, e(8) = rdiv(8·255, 63)
    // = 32. 0x08 red: levels 1, 2, ..., 8, e(8) = rdiv(8·255, 31) = 66.
    let cases: [(u32, [u8; 3], [u8; 3]); 2] = [
        (0xff05_0505, [0, 8, 0], [0, 32, 0]),
        (0xff08_0000, [8, 0, 0], [66, 0, 0]),
    ];
    let reference = profile::find("reference").unwrap();
    with_renderer(|r| {
        for (tfactor, levels, bytes) in cases {
            let tmp = scratch("exact-additive");
            let scene = Scene::load(&additive_scene(tmp.path(), tfactor)).unwrap();
            let written = prepare_passes(&scene).unwrap();
            assert_eq!(written.len(), 8);
            let at = |tier| -> Vec<_> {
                written
                    .iter()
                    .cloned()
                    .map(|p| p.at_tier(tier, &reference))
                    .collect()
            };
            let (exact, fast) = (at(TierKind::Exact), at(TierKind::Fast));
            let exact_out = r.render_passes(&scene, &exact, 1).unwrap();
            let fast_out = r.render_passes(&scene, &fast, 1).unwrap();
            let target_levels = exact_out.levels.as_ref().unwrap();
            println!(
                "8 x ONE/ONE {tfactor:#010x} into R5G6B5: exact {:?} (levels {:?}), fast (lavapipe's blender) {:?}",
                &exact_out.rgba8[..3],
                &target_levels[..3],
                &fast_out.rgba8[..3]
            );
            assert!(
                exact_out.rgba8.chunks_exact(4).all(|p| p[..3] == bytes),
                "exact {tfactor:#010x}: {:?}",
                &exact_out.rgba8[..12]
            );
            assert!(
                target_levels.chunks_exact(4).all(|p| p[..3] == levels),
                "the target's levels for {tfactor:#010x}: {:?}",
                &target_levels[..12]
            );
            // The CPU exact reference draws the same, byte for byte.
            let d = compare_bytes_with_reference_captured(r, &scene, &exact, &exact_out.rgba8).unwrap();
            assert_eq!(d.differing_bytes, 0, "{tfactor:#010x}: {d:?}");
            if tfactor == 0xff05_0505 {
                // The fast tier's blend is lavapipe's, stored by its
                // truncating UNORM conversion: the same image here.
                assert_eq!(exact_out.rgba8, fast_out.rgba8, "fast against exact");
            }
        }
    });
}

/// `texstage render` of a scene whose setup is `setup`, at the exact tier:
/// a clean failure naming the state and the way out.
fn assert_refused(dir: &Path, name: &str, setup: &str, extra: &str, state: &str) {
    std::fs::write(dir.join(format!("{name}.tss")), setup).unwrap();
    let scene = dir.join(format!("{name}.toml"));
    std::fs::write(
        &scene,
        format!("setup = \"{name}.tss\"\nsize = [16, 16]\n{extra}"),
    )
    .unwrap();
    let out = dir.join(format!("{name}.png"));
    let o = texstage(
        &[
            "render",
            scene.to_str().unwrap(),
            "--tier",
            "exact",
            "-o",
            out.to_str().unwrap(),
        ],
        &[],
    );
    let err = stderr(&o);
    println!("{name}: {err}");
    assert_eq!(o.status.code(), Some(1), "{name}: exit 1, not a crash: {err}");
    assert!(!err.contains("panicked"), "{name}: {err}");
    assert!(
        err.contains(&format!("{name}.toml")),
        "{name}: names the scene: {err}"
    );
    assert!(err.contains(state), "{name}: names {state}: {err}");
    assert!(err.contains("the exact tier cannot draw"), "{name}: {err}");
    assert!(err.contains("help: use --tier quantized"), "{name}: {err}");
    assert!(!out.exists(), "{name}: nothing written");
}

#[test]
fn gpu_the_states_the_exact_tier_refuses_are_clean_cli_errors() {
    let tmp = scratch("exact-refusals");
    let dir = tmp.path();
    texstage::output::write_png(
        &dir.join("t.png"),
        4,
        4,
        &[200; 64],
        texstage::textures::PngChannels::Rgba,
        texstage::output::Replace::Allowed,
    )
    .unwrap();
    texstage::output::write_png(
        &dir.join("wide_texture.png"),
        2049,
        1,
        &vec![100; 2049 * 4],
        texstage::textures::PngChannels::Rgba,
        texstage::output::Replace::Allowed,
    )
    .unwrap();
    let textured = |extra: &str| {
        format!(
            "pDevice->SetTexture(0, \"t.png\");
pDevice->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
pDevice->SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE);
{extra}"
        )
    };
    crate::harness::with_gpu(|_| {
        assert_refused(
            dir,
            "projected",
            &textured("pDevice->SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT3 | D3DTTFF_PROJECTED);\n"),
            "",
            "stage 0 TEXTURETRANSFORMFLAGS",
        );
        assert_refused(
            dir,
            "mipmaps",
            &textured("pDevice->SetSamplerState(0, D3DSAMP_MIPFILTER, D3DTEXF_POINT);\n"),
            "",
            "stage 0 MIPFILTER",
        );
        assert_refused(
            dir,
            "minmag",
            &textured("pDevice->SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_LINEAR);\n"),
            "",
            "stage 0 MINFILTER",
        );
        assert_refused(
            dir,
            "tablefog",
            &textured(
                "pDevice->SetRenderState(D3DRS_FOGENABLE, TRUE);\npDevice->SetRenderState(D3DRS_FOGTABLEMODE, D3DFOG_LINEAR);\n",
            ),
            "",
            "FOGTABLEMODE",
        );
        assert_refused(
            dir,
            "wide",
            "pDevice->SetTexture(0, \"wide_texture.png\");
pDevice->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
pDevice->SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE);
",
            "",
            "stage 0 TEXTURE",
        );
    });
}
