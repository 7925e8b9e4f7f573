//! Bad inputs are `VkError::InvalidInput`, never a panic or a driver call.

use texstage_vk::{ClearColor, DrawInputs, PipelineDesc, TextureData, VkError};

use crate::common::{fs, quad, quad_desc, vs, with_context, ATTRIBUTES, PASSTHROUGH_VS};

const TEXTURE_FS: &str = "#version 450
layout(set = 0, binding = 1) uniform sampler2D tex0;
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out vec4 o_color;
void main() { o_color = texture(tex0, v_uv) * v_color; }
";

fn expect_invalid<T: std::fmt::Debug>(r: Result<T, VkError>, needle: &str) {
    match r {
        Err(VkError::InvalidInput(m)) => assert!(m.contains(needle), "{m:?} lacks {needle:?}"),
        other => panic!("expected InvalidInput containing {needle:?}, got {other:?}"),
    }
}

#[test]
fn gpu_invalid_draw_inputs_are_rejected() {
    with_context(|ctx| {
        let (v, f) = (vs(PASSTHROUGH_VS), fs(TEXTURE_FS));
        let desc = quad_desc("invalid-inputs", &v, &f, None, &[1]);
        let pipeline = ctx.create_pipeline(&desc).unwrap();
        let verts = quad([1.0; 4]);
        let texels = [255u8; 16];
        let good_tex = [TextureData {
            binding: 1,
            width: 2,
            height: 2,
            rgba8: &texels,
            ..Default::default()
        }];
        let good = DrawInputs {
            width: 4,
            height: 4,
            vertex_data: &verts,
            vertex_count: 6,
            uniform_data: None,
            textures: &good_tex,
            clear_color: ClearColor::Unit([0.0; 4]),
            frames: 1,
            viewport_offset: [0.0, 0.0],
            initial_rgba8: None,
        };
        assert!(ctx.draw(&pipeline, &good).is_ok());

        expect_invalid(
            ctx.draw(
                &pipeline,
                &DrawInputs {
                    width: 0,
                    height: 0,
                    ..good
                },
            ),
            "0x0",
        );
        expect_invalid(
            ctx.draw(
                &pipeline,
                &DrawInputs {
                    width: 100_000,
                    height: 100_000,
                    ..good
                },
            ),
            "100000x100000",
        );
        let short = [TextureData {
            rgba8: &texels[..12],
            ..good_tex[0]
        }];
        expect_invalid(
            ctx.draw(
                &pipeline,
                &DrawInputs {
                    textures: &short,
                    ..good
                },
            ),
            "12 bytes",
        );
        let huge_tex = [TextureData {
            width: 100_000,
            height: 100_000,
            ..good_tex[0]
        }];
        expect_invalid(
            ctx.draw(
                &pipeline,
                &DrawInputs {
                    textures: &huge_tex,
                    ..good
                },
            ),
            "100000x100000",
        );
        expect_invalid(
            ctx.draw(
                &pipeline,
                &DrawInputs {
                    vertex_data: &verts[..59],
                    ..good
                },
            ),
            "59 floats",
        );
        expect_invalid(
            ctx.draw(
                &pipeline,
                &DrawInputs {
                    textures: &[],
                    ..good
                },
            ),
            "binding 1",
        );
        expect_invalid(
            ctx.draw(
                &pipeline,
                &DrawInputs {
                    uniform_data: Some(&[0; 16]),
                    ..good
                },
            ),
            "uniform",
        );
        expect_invalid(ctx.draw(&pipeline, &DrawInputs { frames: 0, ..good }), "frames");
    });
}

#[test]
fn gpu_shader_layout_mismatch_is_invalid_input() {
    with_context(|ctx| {
        let (v, f) = (vs(PASSTHROUGH_VS), fs(TEXTURE_FS));
        let base = quad_desc("mismatch", &v, &f, None, &[1]);
        // The shader samples binding 1; the layout declares 2.
        expect_invalid(
            ctx.create_pipeline(&PipelineDesc {
                sampler_bindings: &[2],
                ..base
            }),
            "binding 1",
        );
        // The shader reads location 2; no attribute provides it.
        expect_invalid(
            ctx.create_pipeline(&PipelineDesc {
                attributes: &ATTRIBUTES[..2],
                ..base
            }),
            "location 2",
        );
        // Stages swapped.
        expect_invalid(
            ctx.create_pipeline(&PipelineDesc {
                vertex_spirv: &f,
                fragment_spirv: &v,
                ..base
            }),
            "entry point",
        );
        // Not SPIR-V at all.
        expect_invalid(
            ctx.create_pipeline(&PipelineDesc {
                vertex_spirv: &[1, 2, 3, 4, 5],
                ..base
            }),
            "magic",
        );
        let five = [
            texstage_vk::VertexAttribute {
                location: 2,
                offset: 32,
                components: 5,
            },
            ATTRIBUTES[0],
            ATTRIBUTES[1],
        ];
        expect_invalid(
            ctx.create_pipeline(&PipelineDesc {
                attributes: &five,
                ..base
            }),
            "components",
        );
        assert!(ctx.create_pipeline(&base).is_ok());
    });
}

#[test]
fn gpu_pipeline_from_another_context_is_rejected() {
    with_context(|ctx_a| {
        let ctx_b = crate::common::context();
        let (v, f) = (vs(PASSTHROUGH_VS), fs(TEXTURE_FS));
        let pipeline = ctx_b
            .create_pipeline(&quad_desc("foreign", &v, &f, None, &[1]))
            .unwrap();
        let verts = quad([1.0; 4]);
        let texels = [255u8; 4];
        let tex = [TextureData {
            binding: 1,
            width: 1,
            height: 1,
            rgba8: &texels,
            ..Default::default()
        }];
        let inputs = DrawInputs {
            width: 1,
            height: 1,
            vertex_data: &verts,
            vertex_count: 6,
            uniform_data: None,
            textures: &tex,
            clear_color: ClearColor::Unit([0.0; 4]),
            frames: 1,
            viewport_offset: [0.0, 0.0],
            initial_rgba8: None,
        };
        expect_invalid(ctx_a.draw(&pipeline, &inputs), "another Context");
        assert!(ctx_b.draw(&pipeline, &inputs).is_ok());
    });
}
