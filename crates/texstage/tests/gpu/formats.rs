//! Inline scene textures in every named format, through the scene parser
//! and `load_scene_texture` / `bump_view` as `prepare` uses them, rendered
//! on the real device and compared pixel by pixel with the reference
//! (within [`ROUNDING`]; measured 0.50/255 at most): plain sampling of each format, and signed formats (plus one
//! unsigned one) driving BUMPENVMAP / BUMPENVMAPLUMINANCE.

use std::path::Path;

use texstage::textures::load_scene_texture;
use texstage::PreparedSetup;
use texstage_model::binding::bump_view;
use texstage_model::format::TextureFormat;
use texstage_model::sampler::{MipFilter, TextureFilter};
use texstage_model::scene::Scene;
use texstage_model::stage::Combiner;
use texstage_model::{Arg, ArgSource, StageSetup, TextureImage, TextureOp, MAX_STAGES};

use crate::harness::{assert_within, render_and_compare, with_renderer, ROUNDING};

/// Deterministic well-mixed 32-bit values (a multiplicative hash of `i`).
fn mixed(i: u32, salt: u32) -> u32 {
    (i.wrapping_add(salt).wrapping_mul(0x9e37_79b1) ^ 0x5bd1_e995).rotate_left(13)
}

/// The `[textures.N]` body holding a `w`×`h` inline texture in `format`:
/// packed texels (first two texels 0 and the format's maximum, the rest
/// hashed), a 16-entry palette for P8, hashed blocks for DXT.
fn inline_entry(stage: usize, format: TextureFormat, w: u32, h: u32) -> String {
    let mut out = format!("[textures.{stage}]\nformat = \"{}\"\n", format.name());
    if let Some(size) = format.block_bytes() {
        let rows: Vec<String> = (0..h.div_ceil(4))
            .map(|by| {
                let blocks: Vec<String> = (0..w.div_ceil(4))
                    .map(|bx| {
                        let bytes: String = (0..size as u32)
                            .map(|k| format!("{:02x}", mixed(by * 97 + bx * 13 + k, 7) as u8))
                            .collect();
                        format!("\"{bytes}\"")
                    })
                    .collect();
                format!("[{}]", blocks.join(", "))
            })
            .collect();
        out += &format!("width = {w}\nheight = {h}\nblocks = [{}]\n", rows.join(", "));
        return out;
    }
    let max = if format == TextureFormat::P8 {
        15
    } else {
        format.max_texel().expect("a non-block format")
    };
    if format == TextureFormat::P8 {
        let palette: Vec<String> = (0..16).map(|i| format!("\"{:#010x}\"", mixed(i, 3))).collect();
        out += &format!("palette = [{}]\n", palette.join(", "));
    }
    let rows: Vec<String> = (0..h)
        .map(|y| {
            let row: Vec<String> = (0..w)
                .map(|x| {
                    let i = y * w + x;
                    let v = match i {
                        0 => 0,
                        1 => max,
                        _ => mixed(i, 11) & max,
                    };
                    format!("{v:#x}")
                })
                .collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    out += &format!("texels = [{}]\n", rows.join(", "));
    out
}

/// Parses a scene holding `entries` and returns each stage's texture as
/// `prepare` would bind it for `setup`.
fn scene_textures(setup: &StageSetup, entries: &str) -> [Option<TextureImage>; MAX_STAGES] {
    let text = format!("setup = \"unused.tss\"\n{entries}");
    let scene = Scene::parse(&text, Path::new("formats.toml")).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    for (stage, source) in &scene.texture_sources {
        let image = load_scene_texture(&scene, *stage, source).expect("inline textures need no file");
        textures[*stage] = Some(bump_view(setup, *stage, source, image));
    }
    textures
}

fn select(op: TextureOp, a1: ArgSource) -> Combiner {
    Combiner {
        op,
        args: [ArgSource::Current, a1, ArgSource::Current].map(Arg::plain),
    }
}

/// Stage 0 outputs its texture's colour and alpha.
fn show_texture() -> StageSetup {
    let mut s = StageSetup::default();
    s.stages[0].color = select(TextureOp::SelectArg1, ArgSource::Texture);
    s.stages[0].alpha = select(TextureOp::SelectArg1, ArgSource::Texture);
    s
}

#[test]
fn gpu_every_format_samples_like_the_reference() {
    // POINT sampling (Direct3D's default) of an 8×8 texture on a 16×16
    // target: each pixel centre is a quarter texel inside one texel.
    let setup = show_texture();
    with_renderer(|r| {
        for format in TextureFormat::ALL {
            let textures = scene_textures(&setup, &inline_entry(0, format, 8, 8));
            assert_eq!(
                textures[0].as_ref().map(|t| t.is_float()),
                Some(format.is_signed())
            );
            let prepared = PreparedSetup::flat(setup.clone(), textures);
            let cmp = render_and_compare(r, &prepared, [1.0; 4], [0.0; 4], [16, 16]);
            eprintln!("{format}: max error {:.3}/255", cmp.max_error);
            assert_within(&cmp, ROUNDING, format.name());
        }
    });
}

#[test]
fn gpu_bilinear_formats_match_the_reference() {
    // LINEAR between texels for one format of each storage kind.
    let mut setup = show_texture();
    (setup.samplers[0].mag_filter, setup.samplers[0].min_filter) =
        (TextureFilter::Linear, TextureFilter::Linear);
    with_renderer(|r| {
        for format in [
            TextureFormat::R5G6B5,
            TextureFormat::A4L4,
            TextureFormat::Dxt5,
            TextureFormat::Q8W8V8U8,
        ] {
            let prepared = PreparedSetup::flat(
                setup.clone(),
                scene_textures(&setup, &inline_entry(0, format, 4, 4)),
            );
            let cmp = render_and_compare(r, &prepared, [1.0; 4], [0.0; 4], [16, 16]);
            eprintln!("{format} bilinear: max error {:.3}/255", cmp.max_error);
            assert_within(&cmp, ROUNDING, &format!("{format} bilinear"));
        }
    });
}

#[test]
fn gpu_format_mip_chains_match_the_reference() {
    // A 16×16 texture on a 4×4 target: λ = 2, so MIPFILTER POINT samples
    // level 2 (4×4) at its texel centres; the box-filtered chain of the
    // decoded texels (RGBA8 or f16) is what both sides read.
    let mut setup = show_texture();
    let sampler = &mut setup.samplers[0];
    (sampler.mag_filter, sampler.min_filter) = (TextureFilter::Linear, TextureFilter::Linear);
    sampler.mip_filter = MipFilter::Point;
    with_renderer(|r| {
        for format in [
            TextureFormat::A1R5G5B5,
            TextureFormat::P8,
            TextureFormat::Dxt1,
            TextureFormat::V8U8,
            TextureFormat::L6V5U5,
        ] {
            let prepared = PreparedSetup::flat(
                setup.clone(),
                scene_textures(&setup, &inline_entry(0, format, 16, 16)),
            );
            let cmp = render_and_compare(r, &prepared, [1.0; 4], [0.0; 4], [4, 4]);
            eprintln!("{format} mip level 2: max error {:.3}/255", cmp.max_error);
            assert_within(&cmp, ROUNDING, &format!("{format} mip level 2"));
        }
    });
}

/// Stage 0 bump-maps stage 1's lookup into a 16×16 gradient (`R5G6B5`
/// inline texels: red across, green down).
fn bump_setup(op: TextureOp) -> (StageSetup, String) {
    let mut s = StageSetup::default();
    s.stages[0].color = select(op, ArgSource::Texture);
    s.stages[0].alpha = select(TextureOp::SelectArg1, ArgSource::Diffuse);
    s.stages[0].bump_env_mat = [0.25, 0.05, -0.05, 0.25];
    s.stages[0].bump_env_lscale = 0.75;
    s.stages[0].bump_env_loffset = 0.125;
    s.stages[1].color = select(TextureOp::SelectArg1, ArgSource::Texture);
    s.stages[1].alpha = select(TextureOp::SelectArg1, ArgSource::Texture);
    let rows: Vec<String> = (0..16u32)
        .map(|y| {
            let row: Vec<String> = (0..16u32)
                .map(|x| format!("{:#06x}", ((x * 2) << 11) | ((y * 4) << 5) | 16))
                .collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    let env = format!(
        "[textures.1]\nformat = \"R5G6B5\"\ntexels = [{}]\n",
        rows.join(", ")
    );
    (s, env)
}

#[test]
fn gpu_signed_bump_formats_match_the_reference() {
    with_renderer(|r| {
        for (op, format) in [
            (TextureOp::BumpEnvMap, TextureFormat::V8U8),
            (TextureOp::BumpEnvMap, TextureFormat::L6V5U5),
            (TextureOp::BumpEnvMap, TextureFormat::Q8W8V8U8),
            (TextureOp::BumpEnvMap, TextureFormat::V16U16),
            (TextureOp::BumpEnvMapLuminance, TextureFormat::L6V5U5),
            (TextureOp::BumpEnvMapLuminance, TextureFormat::X8L8V8U8),
            // An unsigned format is read as it is (du, dv in 0..1).
            (TextureOp::BumpEnvMap, TextureFormat::A8R8G8B8),
        ] {
            let (setup, env) = bump_setup(op);
            let textures = scene_textures(&setup, &format!("{}{env}", inline_entry(0, format, 4, 4)));
            let bump = textures[0].as_ref().expect("stage 0 texture");
            assert!(bump.is_float(), "{format}: a bump stage reads float texels");
            if !format.is_signed() {
                // Read as-is: no texel may have turned negative.
                let all: Vec<[f32; 4]> = (0..16).filter_map(|i| bump.texel_f32(i % 4, i / 4)).collect();
                assert!(all.iter().flatten().all(|&v| v >= 0.0), "{format}: {all:?}");
            }
            let prepared = PreparedSetup::flat(setup, textures);
            let cmp = render_and_compare(r, &prepared, [0.5; 4], [0.0; 4], [16, 16]);
            let what = format!("{} {format}", op.d3d_name());
            eprintln!("{what}: max error {:.3}/255", cmp.max_error);
            assert_within(&cmp, ROUNDING, &what);
        }
    });
}
