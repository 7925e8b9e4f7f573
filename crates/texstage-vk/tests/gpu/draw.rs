//! Draws whose every pixel is checked.

use texstage_vk::{
    AddressMode, BlendState, ClearColor, DrawInputs, Filter, PipelineDesc, TextureData, Topology,
};

use crate::common::{
    assert_close, fs, quad, quad_desc, unorm8, vs, with_context, ATTRIBUTES, PASSTHROUGH_VS, STRIDE,
};

const UBO_COLOR_FS: &str = "#version 450
layout(set = 0, binding = 0) uniform Params { vec4 color; } params;
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out vec4 o_color;
void main() { o_color = params.color; }
";

fn floats_to_bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|f| f.to_le_bytes()).collect()
}

#[test]
fn gpu_ubo_color_fills_every_pixel() {
    with_context(|ctx| {
        let (v, f) = (vs(PASSTHROUGH_VS), fs(UBO_COLOR_FS));
        let pipeline = ctx
            .create_pipeline(&quad_desc("ubo-color", &v, &f, Some(0), &[]))
            .expect("create_pipeline");
        // 0.2 * 255 = 51, 0.4 * 255 = 102, 0.6 * 255 = 153: exact in UNORM8.
        let color = [0.2f32, 0.4, 0.6, 1.0];
        let ubo = floats_to_bytes(&color);
        let verts = quad([0.0; 4]);
        let out = ctx
            .draw(
                &pipeline,
                &DrawInputs {
                    width: 7,
                    height: 5,
                    vertex_data: &verts,
                    vertex_count: 6,
                    uniform_data: Some(&ubo),
                    textures: &[],
                    clear_color: ClearColor::Unit([1.0, 0.0, 1.0, 1.0]),
                    frames: 1,
                    viewport_offset: [0.0, 0.0],
                    initial_rgba8: None,
                },
            )
            .expect("draw");
        assert_eq!((out.width, out.height), (7, 5));
        assert_eq!(out.rgba8.len(), 7 * 5 * 4);
        assert_eq!(out.frame_ms.len(), 1);
        for (i, px) in out.rgba8.chunks_exact(4).enumerate() {
            assert_eq!(px, [51, 102, 153, 255], "pixel {i}");
        }
    });
}

const TEXTURE_FS: &str = "#version 450
layout(set = 0, binding = 1) uniform sampler2D tex0;
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out vec4 o_color;
void main() { o_color = texture(tex0, v_uv); }
";

#[test]
fn gpu_texture_nearest_texels_come_back_exactly_row0_on_top() {
    with_context(|ctx| {
        let (v, f) = (vs(PASSTHROUGH_VS), fs(TEXTURE_FS));
        let pipeline = ctx
            .create_pipeline(&quad_desc("texture", &v, &f, None, &[1]))
            .unwrap();
        #[rustfmt::skip]
        let texels: [u8; 16] = [
            255, 0, 0, 255,    0, 255, 0, 255,   // row 0: red, green
            0, 0, 255, 255,    10, 20, 30, 40,   // row 1: blue, odd
        ];
        let verts = quad([0.0; 4]);
        let textures = [TextureData {
            binding: 1,
            width: 2,
            height: 2,
            rgba8: &texels,
            mag_filter: Filter::Nearest,
            min_filter: Filter::Nearest,
            address_u: AddressMode::ClampToEdge,
            address_v: AddressMode::ClampToEdge,
            ..Default::default()
        }];
        let out = ctx
            .draw(
                &pipeline,
                &DrawInputs {
                    width: 2,
                    height: 2,
                    vertex_data: &verts,
                    vertex_count: 6,
                    uniform_data: None,
                    textures: &textures,
                    clear_color: ClearColor::Unit([0.0; 4]),
                    frames: 1,
                    viewport_offset: [0.0, 0.0],
                    initial_rgba8: None,
                },
            )
            .unwrap();
        assert_eq!(out.rgba8, texels, "row 0 of the output is row 0 of the texture");
        assert!(out.upload_ms > 0.0);
    });
}

/// Four D3D-style stages over two textures (bindings 1, 2) and a UBO:
/// s0 = tex1 * diffuse; s1 = sat(s0 + tex2); s2 = sat(2 * s1 * tfactor);
/// s3 = mix(tex2, s2, tfactor.a) (BLENDFACTORALPHA).
const FOUR_STAGE_FS: &str = "#version 450
layout(set = 0, binding = 0) uniform Params { vec4 tfactor; } params;
layout(set = 0, binding = 1) uniform sampler2D tex1;
layout(set = 0, binding = 2) uniform sampler2D tex2;
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out vec4 o_color;
void main() {
    vec4 t1 = texture(tex1, v_uv);
    vec4 t2 = texture(tex2, v_uv);
    vec4 s0 = t1 * v_color;
    vec4 s1 = clamp(s0 + t2, 0.0, 1.0);
    vec4 s2 = clamp(2.0 * s1 * params.tfactor, 0.0, 1.0);
    o_color = s2 * params.tfactor.a + t2 * (1.0 - params.tfactor.a);
}
";

#[test]
fn gpu_four_stages_two_textures_at_bindings_1_and_2() {
    with_context(|ctx| {
        let (v, f) = (vs(PASSTHROUGH_VS), fs(FOUR_STAGE_FS));
        let pipeline = ctx
            .create_pipeline(&PipelineDesc {
                name: "four-stage",
                vertex_spirv: &v,
                fragment_spirv: &f,
                vertex_stride: STRIDE,
                attributes: &ATTRIBUTES,
                topology: Topology::TriangleList,
                uniform_binding: Some(0),
                sampler_bindings: &[1, 2],
                previous_target_binding: None,
                blend: None,
                target_format: Default::default(),
            })
            .unwrap();
        #[rustfmt::skip]
        let tex1: [u8; 16] = [200, 100, 50, 255,  0, 128, 255, 128,  64, 64, 64, 64,  255, 255, 255, 255];
        #[rustfmt::skip]
        let tex2: [u8; 16] = [10, 20, 30, 0,  100, 0, 0, 50,  0, 200, 0, 100,  30, 30, 30, 30];
        let diffuse = [0.5f32, 1.0, 0.25, 1.0];
        let tfactor = [0.75f32, 0.5, 1.0, 0.6];
        let verts = quad(diffuse);
        let ubo: Vec<u8> = tfactor.iter().flat_map(|f| f.to_le_bytes()).collect();
        let textures = [
            TextureData {
                binding: 2,
                width: 2,
                height: 2,
                rgba8: &tex2,
                ..Default::default()
            },
            TextureData {
                binding: 1,
                width: 2,
                height: 2,
                rgba8: &tex1,
                ..Default::default()
            },
        ];
        let out = ctx
            .draw(
                &pipeline,
                &DrawInputs {
                    width: 2,
                    height: 2,
                    vertex_data: &verts,
                    vertex_count: 6,
                    uniform_data: Some(&ubo),
                    textures: &textures,
                    clear_color: ClearColor::Unit([0.0; 4]),
                    frames: 1,
                    viewport_offset: [0.0, 0.0],
                    initial_rgba8: None,
                },
            )
            .unwrap();
        let mut expected = Vec::new();
        for i in 0..16 {
            let (t1, t2) = (f64::from(tex1[i]) / 255.0, f64::from(tex2[i]) / 255.0);
            let (d, tf, a) = (
                f64::from(diffuse[i % 4]),
                f64::from(tfactor[i % 4]),
                f64::from(tfactor[3]),
            );
            let s1 = (t1 * d + t2).clamp(0.0, 1.0);
            let s2 = (2.0 * s1 * tf).clamp(0.0, 1.0);
            expected.push(unorm8(s2 * a + t2 * (1.0 - a)));
        }
        assert_close(&out.rgba8, &expected, 1, "four-stage");
    });
}

const HALF_RED_FS: &str = "#version 450
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out vec4 o_color;
void main() { o_color = v_color; }
";

#[test]
fn gpu_alpha_blend_over_clear_color() {
    with_context(|ctx| {
        let (v, f) = (vs(PASSTHROUGH_VS), fs(HALF_RED_FS));
        let pipeline = ctx
            .create_pipeline(&PipelineDesc {
                name: "blend",
                vertex_spirv: &v,
                fragment_spirv: &f,
                vertex_stride: STRIDE,
                attributes: &ATTRIBUTES,
                topology: Topology::TriangleList,
                uniform_binding: None,
                sampler_bindings: &[],
                previous_target_binding: None,
                blend: Some(BlendState::ALPHA),
                target_format: Default::default(),
            })
            .unwrap();
        let verts = quad([1.0, 0.0, 0.0, 0.5]);
        let out = ctx
            .draw(
                &pipeline,
                &DrawInputs {
                    width: 3,
                    height: 3,
                    vertex_data: &verts,
                    vertex_count: 6,
                    uniform_data: None,
                    textures: &[],
                    clear_color: ClearColor::Unit([0.0, 0.0, 1.0, 1.0]),
                    frames: 1,
                    viewport_offset: [0.0, 0.0],
                    initial_rgba8: None,
                },
            )
            .unwrap();
        // colour: 0.5 * red + 0.5 * blue; alpha: 0.5 * 0.5 + 0.5 * 1.
        let expected: Vec<u8> = [128, 0, 128, 191].repeat(9);
        assert_close(&out.rgba8, &expected, 1, "alpha blend");
    });
}

/// A strip, no attributes: the vertex shader makes a full-screen triangle
/// pair from `gl_VertexIndex`.
const VERTEX_INDEX_VS: &str = "#version 450
void main() {
    vec2 p = vec2(float(gl_VertexIndex & 1), float(gl_VertexIndex >> 1)) * 2.0 - 1.0;
    gl_Position = vec4(p, 0.0, 1.0);
}
";
const SOLID_FS: &str = "#version 450
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(0.0, 1.0, 0.0, 1.0); }
";

#[test]
fn gpu_strip_without_attributes_and_256_timing() {
    with_context(|ctx| {
        let (v, f) = (vs(VERTEX_INDEX_VS), fs(SOLID_FS));
        let pipeline = ctx
            .create_pipeline(&PipelineDesc {
                name: "strip",
                vertex_spirv: &v,
                fragment_spirv: &f,
                vertex_stride: 0,
                attributes: &[],
                topology: Topology::TriangleStrip,
                uniform_binding: None,
                sampler_bindings: &[],
                previous_target_binding: None,
                blend: None,
                target_format: Default::default(),
            })
            .unwrap();
        let out = ctx
            .draw(
                &pipeline,
                &DrawInputs {
                    width: 256,
                    height: 256,
                    vertex_data: &[],
                    vertex_count: 4,
                    uniform_data: None,
                    textures: &[],
                    clear_color: ClearColor::Unit([1.0, 0.0, 0.0, 1.0]),
                    frames: 5,
                    viewport_offset: [0.0, 0.0],
                    initial_rgba8: None,
                },
            )
            .unwrap();
        assert_eq!(out.frame_ms.len(), 5);
        assert!(out.frame_ms.iter().all(|ms| *ms > 0.0));
        assert!(out.rgba8.chunks_exact(4).all(|px| px == [0, 255, 0, 255]));
        eprintln!(
            "256x256 strip: create_ms {:.3}, upload_ms {:.3}, frame_ms {:?}",
            pipeline.create_ms(),
            out.upload_ms,
            out.frame_ms
        );
    });
}

#[test]
fn gpu_pipeline_is_reusable_across_sizes_and_outlives_context() {
    let ctx = crate::common::context();
    let (v, f) = (vs(PASSTHROUGH_VS), fs(HALF_RED_FS));
    let pipeline = ctx
        .create_pipeline(&quad_desc("reuse", &v, &f, None, &[]))
        .unwrap();
    let verts = quad([0.0, 0.0, 1.0, 1.0]);
    for (w, h) in [(1, 1), (13, 3), (64, 65)] {
        let out = ctx
            .draw(
                &pipeline,
                &DrawInputs {
                    width: w,
                    height: h,
                    vertex_data: &verts,
                    vertex_count: 6,
                    uniform_data: None,
                    textures: &[],
                    clear_color: ClearColor::Unit([0.0; 4]),
                    frames: 2,
                    viewport_offset: [0.0, 0.0],
                    initial_rgba8: None,
                },
            )
            .unwrap();
        assert!(
            out.rgba8.chunks_exact(4).all(|px| px == [0, 0, 255, 255]),
            "{w}x{h}"
        );
    }
    drop(ctx);
    drop(pipeline); // The device lives until here.
    crate::common::assert_no_validation_messages();
}

/// Samples a 2x1 texture [A, B] at u = -0.75 (v = 0.5) under each address
/// mode: mirroring lands on B (u' = 0.75), repeating and clamping on A,
/// border on the border colour.
const FIXED_UV_FS: &str = "#version 450
layout(set = 0, binding = 1) uniform sampler2D tex0;
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out vec4 o_color;
void main() { o_color = texture(tex0, vec2(-0.75, 0.5)); }
";

#[test]
fn gpu_address_modes_including_mirror_once() {
    with_context(|ctx| {
        let (v, f) = (vs(PASSTHROUGH_VS), fs(FIXED_UV_FS));
        let pipeline = ctx
            .create_pipeline(&quad_desc("address-modes", &v, &f, None, &[1]))
            .unwrap();
        let texels: [u8; 8] = [10, 20, 30, 40, 200, 150, 100, 50];
        let (a, b) = (&texels[..4], &texels[4..]);
        let verts = quad([0.0; 4]);
        let mut cases = vec![
            (AddressMode::Repeat, a),
            (AddressMode::MirroredRepeat, b),
            (AddressMode::ClampToEdge, a),
            (AddressMode::ClampToBorder, &[255u8, 255, 255, 255][..]),
        ];
        if ctx.supports_mirror_clamp_to_edge() {
            cases.push((AddressMode::MirrorClampToEdge, b));
        }
        for (mode, expected) in cases {
            let tex = [TextureData {
                binding: 1,
                width: 2,
                height: 1,
                rgba8: &texels,
                mag_filter: Filter::Nearest,
                min_filter: Filter::Nearest,
                address_u: mode,
                address_v: AddressMode::ClampToEdge,
                border: texstage_vk::BorderColor::OpaqueWhite,
                ..Default::default()
            }];
            let out = ctx
                .draw(
                    &pipeline,
                    &DrawInputs {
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
                    },
                )
                .unwrap();
            assert_eq!(out.rgba8, expected, "{mode:?}");
        }
    });
}
