//! The ubershader (`texstage_shadergen::uber`) against the specialised
//! shaders on the device: every shipped scene on cards of each kind of
//! combiner (and the `reference` profile's float one) at every tier draws
//! the same image with either kind; a second setup drawn with the
//! ubershader compiles no shader and builds no pipeline; what the
//! ubershader cannot draw is the error the specialised shader gives.

use std::path::Path;

use texstage::card::{plan_on_card_at, CardError};
use texstage::{DrawDesc, PreparedSetup, RenderError, Renderer};
use texstage_model::profile;
use texstage_model::scene::Scene;
use texstage_model::stage::{Arg, ArgSource, TextureOp};
use texstage_model::{StageSetup, TextureImage, MAX_STAGES};
use texstage_shadergen::{GenError, Options, ShaderKind, TierKind};

use crate::harness::{fullscreen_quad, with_gpu};

/// The largest per-channel difference of two RGBA8 images (alpha
/// included) and how many pixels differ at all.
pub(crate) fn difference(a: &[u8], b: &[u8]) -> (u8, usize) {
    let mut max = 0u8;
    let mut differing = 0;
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let d = pa.iter().zip(pb).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
        max = max.max(d);
        differing += usize::from(d > 0);
    }
    (max, differing)
}

/// Every shipped scene: `scenes/*.toml` and `scenes/bench/*.toml`.
fn shipped_scenes() -> Vec<std::path::PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let mut files: Vec<_> = [root.clone(), root.join("bench")]
        .iter()
        .flat_map(|dir| std::fs::read_dir(dir).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn renderer(gpu: &crate::harness::Gpu, kind: ShaderKind) -> Renderer {
    gpu.renderer_with(
        Options {
            kind,
            ..Options::default()
        },
        None,
    )
}

/// How far the ubershader's image may be from the specialised shader's,
/// in 1/255 steps on any channel, and in the share of pixels that differ
/// at all. Both kinds call the same helper-library functions on the same
/// values in the same order; measured (Mesa 22.3.6 lavapipe, float
/// sampling path, 128×128, 327 draws): byte-identical at the fast and
/// exact tiers and on every card at the quantized tier, and 1/255 on 86
/// of 16384 pixels (0.52 %) in one draw, emboss3.toml at the quantized
/// tier on the `reference` profile (a float combiner: no grid rounding
/// after each op). There the specialised shader multiplies the stage's
/// 8-bit-rounded texel (`tsq_in8`) straight into MODULATE, an expression
/// the compiler may reassociate as it likes (no NoContraction in either
/// kind), while the ubershader's texel reaches the op through its argument
/// select; the ubershader is the one nearer the CPU reference there
/// (24.93 % of pixels differ from it at 1024², the specialised 25.16 %).
/// The exact tier is integer or `precise` throughout. The bounds: the
/// fast and exact tiers exact; the quantized tier that one step, on at
/// most 1 % of the pixels (the measured 0.52 % with a margin for another
/// scene size landing more pixels on the rounding tie).
pub(crate) const QUANTIZED_MAX_STEPS: u8 = 1;
pub(crate) const QUANTIZED_MAX_SHARE: f64 = 0.01;

/// `emboss_bump_addsigned.toml` on the float-combiner `reference` profile
/// at the quantized tier: H0/2 + (1 − H1/2) − 0.5 over half-value 8-bit
/// textures is (a − b + 127.5)/255 at every texel centre, exactly half a
/// step, so the final 8-bit rounding lands on a tie wherever the bilinear
/// weights are near a texel centre, and the last float bit of either
/// kind's expression order decides it. Measured 1/255 on 1213 of 16384
/// pixels (7.4 %) at Scale 0.006 and on 1231 (7.5 %) at the scene's 0.012;
/// the bound is one step on at most 15 % (the measurement with a margin for
/// another size moving more pixels onto the tie).
const TIE_MAX_SHARE: f64 = 0.15;

/// The same scene at the fast tier on every card: the same tie, which a
/// pixel whose bilinear weights put it exactly on a texel centre hits.
/// Measured 1/255 on 1 of 16384 pixels (0.006 %) on each of the four
/// cards at Scale 0.012; bound one step on at most 0.1 %.
const TIE_MAX_SHARE_FAST: f64 = 0.001;

/// The draws [`TIE_MAX_SHARE`] bounds (at the fast tier, any card: pass
/// `"reference"`).
fn on_a_tie(path: &Path, card: &str) -> bool {
    card == "reference"
        && path
            .file_name()
            .is_some_and(|n| n == "emboss_bump_addsigned.toml")
}

#[test]
fn gpu_every_shipped_scene_draws_the_same_image_with_the_ubershader() {
    let cards = ["riva_tnt2", "geforce256", "radeon8500", "reference"];
    let mut drawn = 0;
    let mut off: Vec<String> = Vec::new();
    with_gpu(|gpu| {
        let mut specialised = renderer(gpu, ShaderKind::Specialised);
        let mut uber = renderer(gpu, ShaderKind::Uber);
        for path in shipped_scenes() {
            let mut scene = Scene::load(&path).unwrap();
            scene.size = [128, 128];
            for card in cards {
                let p = profile::find(card).unwrap();
                for tier in TierKind::ALL {
                    let name = format!(
                        "{} on {card} at {}",
                        path.file_name().unwrap().to_string_lossy(),
                        tier.name()
                    );
                    let draw = match plan_on_card_at(&scene, &p, tier) {
                        Ok(d) => d,
                        Err(CardError::Refused { .. }) => continue,
                        Err(e) => panic!("{name}: {e}"),
                    };
                    let a = specialised
                        .render_passes(&draw.scene, &draw.passes, 1)
                        .unwrap_or_else(|e| panic!("{name}: {e}"));
                    let b = uber
                        .render_passes(&draw.scene, &draw.passes, 1)
                        .unwrap_or_else(|e| panic!("{name} (uber): {e}"));
                    assert_eq!(a.key, b.key, "{name}: both kinds draw the same key");
                    let (max, differing) = difference(&a.rgba8, &b.rgba8);
                    drawn += 1;
                    if differing > 0 {
                        println!("{name}: max {max}/255, {differing} px differ");
                    }
                    let share = differing as f64 / (a.rgba8.len() / 4) as f64;
                    let within = match tier {
                        TierKind::Quantized if on_a_tie(&path, card) => {
                            max <= QUANTIZED_MAX_STEPS && share <= TIE_MAX_SHARE
                        }
                        TierKind::Fast if on_a_tie(&path, "reference") => {
                            max <= QUANTIZED_MAX_STEPS && share <= TIE_MAX_SHARE_FAST
                        }
                        TierKind::Quantized => max <= QUANTIZED_MAX_STEPS && share <= QUANTIZED_MAX_SHARE,
                        // The fast and exact tiers: byte-identical.
                        _ => differing == 0,
                    };
                    if !within {
                        off.push(format!(
                            "{name}: max {max}/255, {differing} px differ (key {})",
                            a.key
                        ));
                    }
                }
            }
        }
        // One shader per tier, however many setups.
        assert_eq!(uber.shader_count(), TierKind::ALL.len());
        println!(
            "drawn {drawn}: specialised {} shaders, {} pipelines; uber {} shaders, {} pipelines",
            specialised.shader_count(),
            specialised.pipeline_count(),
            uber.shader_count(),
            uber.pipeline_count()
        );
    });
    assert!(drawn > 60, "drawn {drawn}");
    assert!(off.is_empty(), "{} draws differ:\n{}", off.len(), off.join("\n"));
}

/// One stage modulating its texture with the diffuse colour.
fn one_stage() -> PreparedSetup {
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    textures[0] = Some(TextureImage::solid(2, 2, [40, 80, 120, 255]));
    PreparedSetup::flat(StageSetup::default(), textures)
}

/// Three stages, other ops and arguments, another texture, TFACTOR.
fn three_stages() -> PreparedSetup {
    let mut s = StageSetup::default();
    s.render.texture_factor = 0xff20_6080;
    s.stages[0].color.op = TextureOp::AddSigned;
    s.stages[0].color.args[2] = Arg::plain(ArgSource::TFactor);
    s.stages[1].color.op = TextureOp::Modulate2x;
    s.stages[1].color.args[1] = Arg {
        complement: true,
        ..Arg::plain(ArgSource::Texture)
    };
    s.stages[1].alpha.op = TextureOp::SelectArg2;
    s.stages[2].color.op = TextureOp::Lerp;
    s.stages[2].color.args = [
        Arg::plain(ArgSource::Diffuse),
        Arg::plain(ArgSource::Current),
        Arg::plain(ArgSource::TFactor),
    ];
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    textures[0] = Some(TextureImage::solid(4, 4, [200, 30, 90, 128]));
    textures[1] = Some(TextureImage::solid(2, 2, [10, 250, 60, 255]));
    PreparedSetup::flat(s, textures)
}

#[test]
fn gpu_a_second_setup_on_the_ubershader_compiles_nothing_and_builds_no_pipeline() {
    with_gpu(|gpu| {
        let mut uber = renderer(gpu, ShaderKind::Uber);
        let mut specialised = renderer(gpu, ShaderKind::Specialised);
        let v = fullscreen_quad([1.0, 0.5, 0.25, 1.0], [0.0; 4]);
        let (a, b) = (one_stage(), three_stages());
        let draw =
            |r: &mut Renderer, p: &PreparedSetup| r.draw(&DrawDesc::new(p, "uber test", &v, [8, 8])).unwrap();
        let first = draw(&mut uber, &a);
        assert!(
            first.compile_ms > 0.0 && first.pipeline_ms > 0.0,
            "the first draw builds"
        );
        assert_eq!((uber.shader_count(), uber.pipeline_count()), (1, 1));
        let second = draw(&mut uber, &b);
        assert_ne!(first.key, second.key, "two setups, two canonical keys");
        assert_eq!(
            (second.compile_ms, second.pipeline_ms),
            (0.0, 0.0),
            "no glslang, no pipeline"
        );
        assert_eq!(
            (uber.shader_count(), uber.pipeline_count()),
            (1, 1),
            "no new shader module or pipeline"
        );
        // And each is the image its specialised shader draws.
        for (p, got) in [(&a, &first), (&b, &second)] {
            let want = draw(&mut specialised, p);
            assert_eq!(difference(&want.rgba8, &got.rgba8), (0, 0), "{}", want.key);
        }
        assert_ne!(first.rgba8, second.rgba8);
        assert_eq!(
            specialised.pipeline_count(),
            2,
            "the specialised kind builds one per key"
        );
    });
}

#[test]
fn gpu_what_the_ubershader_cannot_draw_is_the_specialised_shaders_error() {
    with_gpu(|gpu| {
        let v = fullscreen_quad([1.0; 4], [0.0; 4]);
        let p = profile::find("geforce256").unwrap();
        // The exact tier has no model of PROJECTED's divide.
        let mut exact = one_stage();
        exact.setup.stages[0].transform.flags = 2 | texstage_model::stage::D3DTTFF_PROJECTED;
        let exact = PreparedSetup {
            tier: TierKind::Exact.on(&p),
            ..exact
        };
        let error = |kind| {
            let mut r = renderer(gpu, kind);
            let e = r
                .draw(&DrawDesc::new(&exact, "exact.tss", &v, [4, 4]))
                .unwrap_err();
            assert_eq!(r.pipeline_count(), 0);
            e
        };
        let (specialised, uber) = (error(ShaderKind::Specialised), error(ShaderKind::Uber));
        assert!(
            matches!(
                &uber,
                RenderError::Shader {
                    error: GenError::ExactRefused { .. },
                    ..
                }
            ),
            "{uber:?}"
        );
        assert!(uber.to_string().contains("PROJECTED"), "{uber}");
        assert_eq!(uber.to_string(), specialised.to_string());
    });
}
