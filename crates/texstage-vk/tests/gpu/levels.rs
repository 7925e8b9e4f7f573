//! The integer target (`TargetFormat::Rgba8Uint`): a shader that writes
//! levels and reads the target as it was before the draw (the previous
//! target, copied before the render pass), a write mask without blending,
//! a cube read through a 2D-array view of its faces, and the mistakes the
//! integer target refuses before any Vulkan call.

use texstage_vk::{BlendState, ClearColor, DrawInputs, PipelineDesc, TargetFormat, TextureData, VkError};

use crate::common::{fs, quad, quad_desc, vs, with_context, PASSTHROUGH_VS};

/// Adds (1, 2, 3, 4) to what the target held before the draw.
const ADD_TO_PREVIOUS_FS: &str = "#version 450
layout(set = 0, binding = 9) uniform usampler2D previous;
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out uvec4 o_levels;
void main() {
    o_levels = texelFetch(previous, ivec2(gl_FragCoord.xy), 0) + uvec4(1u, 2u, 3u, 4u);
}
";

/// Face `x % 6` of a cube's texel (0, 0), as integers.
const CUBE_LAYERS_FS: &str = "#version 450
layout(set = 0, binding = 1) uniform sampler2DArray faces;
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out uvec4 o_levels;
void main() {
    int face = int(gl_FragCoord.x) % 6;
    o_levels = uvec4(round(texelFetch(faces, ivec3(0, 0, face), 0) * 255.0));
}
";

fn expect_invalid<T: std::fmt::Debug>(r: Result<T, VkError>, needle: &str) {
    match r {
        Err(VkError::InvalidInput(m)) => assert!(m.contains(needle), "{m:?} lacks {needle:?}"),
        other => panic!("expected InvalidInput containing {needle:?}, got {other:?}"),
    }
}

fn levels_desc<'a>(
    v: &'a [u32],
    f: &'a [u32],
    samplers: &'a [u32],
    previous: Option<u32>,
) -> PipelineDesc<'a> {
    PipelineDesc {
        previous_target_binding: previous,
        target_format: TargetFormat::Rgba8Uint,
        ..quad_desc("levels", v, f, None, samplers)
    }
}

fn inputs<'a>(verts: &'a [f32], clear: ClearColor, initial: Option<&'a [u8]>) -> DrawInputs<'a> {
    DrawInputs {
        width: 4,
        height: 3,
        vertex_data: verts,
        vertex_count: 6,
        uniform_data: None,
        textures: &[],
        clear_color: clear,
        frames: 2,
        viewport_offset: [0.0, 0.0],
        initial_rgba8: initial,
    }
}

#[test]
fn gpu_a_levels_shader_reads_the_cleared_or_loaded_target_and_keeps_masked_channels() {
    with_context(|ctx| {
        let (v, f) = (vs(PASSTHROUGH_VS), fs(ADD_TO_PREVIOUS_FS));
        // Alpha masked: it keeps the level the target held.
        let pipeline = ctx
            .create_pipeline(&PipelineDesc {
                blend: Some(BlendState {
                    write_mask: 0b0111,
                    ..BlendState::REPLACE
                }),
                ..levels_desc(&v, &f, &[], Some(9))
            })
            .expect("create_pipeline");
        let verts = quad([0.0; 4]);
        // Cleared: every pixel reads the clear levels. Two frames, each
        // from the clear, so the second does not add to the first.
        let out = ctx
            .draw(
                &pipeline,
                &inputs(&verts, ClearColor::Levels([10, 20, 30, 40]), None),
            )
            .expect("draw");
        assert_eq!(out.frame_ms.len(), 2);
        for (i, px) in out.rgba8.chunks_exact(4).enumerate() {
            assert_eq!(px, [11, 22, 33, 40], "pixel {i}");
        }
        // Loaded: each pixel reads its own earlier levels.
        let initial: Vec<u8> = (0..12u8).flat_map(|i| [i, 2 * i, 100 + i, 200 + i]).collect();
        let out = ctx
            .draw(
                &pipeline,
                &inputs(&verts, ClearColor::Levels([0; 4]), Some(&initial)),
            )
            .expect("draw");
        for (i, (px, was)) in out.rgba8.chunks_exact(4).zip(initial.chunks_exact(4)).enumerate() {
            assert_eq!(px, [was[0] + 1, was[1] + 2, was[2] + 3, was[3]], "pixel {i}");
        }
    });
}

#[test]
fn gpu_a_cube_viewed_as_layers_gives_each_face_to_texel_fetch() {
    with_context(|ctx| {
        let (v, f) = (vs(PASSTHROUGH_VS), fs(CUBE_LAYERS_FS));
        let pipeline = ctx
            .create_pipeline(&levels_desc(&v, &f, &[1], None))
            .expect("create_pipeline");
        // Six 1×1 faces, face n = (n, 10n, 20n, 255).
        let faces: Vec<u8> = (0..6u8).flat_map(|n| [n, 10 * n, 20 * n, 255]).collect();
        let tex = [TextureData {
            binding: 1,
            width: 1,
            height: 1,
            rgba8: &faces,
            cube: true,
            cube_as_layers: true,
            ..Default::default()
        }];
        let verts = quad([0.0; 4]);
        let out = ctx
            .draw(
                &pipeline,
                &DrawInputs {
                    width: 6,
                    height: 1,
                    textures: &tex,
                    frames: 1,
                    ..inputs(&verts, ClearColor::Levels([0; 4]), None)
                },
            )
            .expect("draw");
        assert_eq!(out.rgba8, faces);
    });
}

#[test]
fn gpu_the_integer_target_refuses_blending_float_clears_and_mismatched_views() {
    with_context(|ctx| {
        let (v, add) = (vs(PASSTHROUGH_VS), fs(ADD_TO_PREVIOUS_FS));
        expect_invalid(
            ctx.create_pipeline(&PipelineDesc {
                blend: Some(BlendState::ALPHA),
                ..levels_desc(&v, &add, &[], Some(9))
            }),
            "cannot blend",
        );
        // The shader declares binding 9; without it the layout lacks it.
        expect_invalid(
            ctx.create_pipeline(&levels_desc(&v, &add, &[], None)),
            "binding 9",
        );
        // A previous target needs the integer target.
        expect_invalid(
            ctx.create_pipeline(&PipelineDesc {
                target_format: TargetFormat::Rgba8Unorm,
                ..levels_desc(&v, &add, &[], Some(9))
            }),
            "needs an Rgba8Uint target",
        );
        // A float colour into the integer target, and levels into UNORM.
        let unit = fs("#version 450
layout(location = 0) out vec4 o;
void main() { o = vec4(1.0); }
");
        expect_invalid(
            ctx.create_pipeline(&levels_desc(&v, &unit, &[], None)),
            "Rgba8Uint",
        );
        let levels_out = fs("#version 450
layout(location = 0) out uvec4 o;
void main() { o = uvec4(1u); }
");
        expect_invalid(
            ctx.create_pipeline(&quad_desc("unorm", &v, &levels_out, None, &[])),
            "takes Float",
        );
        let pipeline = ctx.create_pipeline(&levels_desc(&v, &add, &[], Some(9))).unwrap();
        let verts = quad([0.0; 4]);
        expect_invalid(
            ctx.draw(&pipeline, &inputs(&verts, ClearColor::Unit([0.0; 4]), None)),
            "takes ClearColor::Levels",
        );
        expect_invalid(
            ctx.draw(
                &pipeline,
                &inputs(&verts, ClearColor::Levels([0, 0, 256, 0]), None),
            ),
            "0..=255",
        );
        // A flat texture where the shader reads a 2D array.
        let (v2, layers) = (vs(PASSTHROUGH_VS), fs(CUBE_LAYERS_FS));
        let cube_reader = ctx
            .create_pipeline(&levels_desc(&v2, &layers, &[1], None))
            .unwrap();
        let texel = [1u8, 2, 3, 4];
        let flat = [TextureData {
            binding: 1,
            width: 1,
            height: 1,
            rgba8: &texel,
            ..Default::default()
        }];
        expect_invalid(
            ctx.draw(
                &cube_reader,
                &DrawInputs {
                    textures: &flat,
                    ..inputs(&verts, ClearColor::Levels([0; 4]), None)
                },
            ),
            "viewed as a sampler2D, but the fragment shader declares a sampler2DArray",
        );
    });
}
