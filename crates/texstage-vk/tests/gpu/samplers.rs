//! Sampler parameters on the device: mip levels and their selection
//! (explicit LOD, `min_lod`, `mip_lod_bias`), the MAG/MIN choice without
//! mipmaps, and custom border colours.

use texstage_vk::{AddressMode, BorderColor, ClearColor, DrawInputs, Filter, MipmapMode, TextureData};

use crate::common::{assert_close, fs, quad, quad_desc, vs, with_context, PASSTHROUGH_VS};

/// Samples at `p.xy` with the explicit level of detail `p.z`.
const LOD_FS: &str = "#version 450
layout(set = 0, binding = 0) uniform Params { vec4 p; } params;
layout(set = 0, binding = 1) uniform sampler2D tex0;
layout(location = 0) in vec4 v_color;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out vec4 o_color;
void main() { o_color = textureLod(tex0, params.p.xy, params.p.z); }
";

const RED: [u8; 4] = [255, 0, 0, 255];
const GREEN: [u8; 4] = [0, 255, 0, 255];
const BLUE: [u8; 4] = [0, 0, 255, 255];

/// Draws one pixel sampling `tex` at (u, v) with level of detail `lod`.
fn sample_one(
    ctx: &texstage_vk::Context,
    pipeline: &texstage_vk::Pipeline,
    tex: TextureData<'_>,
    uvl: [f32; 3],
) -> Vec<u8> {
    let ubo: Vec<u8> = [uvl[0], uvl[1], uvl[2], 0.0]
        .iter()
        .flat_map(|f| f.to_le_bytes())
        .collect();
    let verts = quad([0.0; 4]);
    ctx.draw(
        pipeline,
        &DrawInputs {
            width: 1,
            height: 1,
            vertex_data: &verts,
            vertex_count: 6,
            uniform_data: Some(&ubo),
            textures: &[tex],
            clear_color: ClearColor::Unit([0.0; 4]),
            frames: 1,
            viewport_offset: [0.0, 0.0],
            initial_rgba8: None,
        },
    )
    .expect("draw")
    .rgba8
}

fn lod_pipeline(ctx: &texstage_vk::Context) -> texstage_vk::Pipeline {
    let (v, f) = (vs(PASSTHROUGH_VS), fs(LOD_FS));
    ctx.create_pipeline(&quad_desc("explicit-lod", &v, &f, Some(0), &[1]))
        .expect("create_pipeline")
}

#[test]
fn gpu_mip_levels_are_uploaded_and_selected() {
    with_context(|ctx| {
        let pipeline = lod_pipeline(ctx);
        // 4x4 red, 2x2 green, 1x1 blue: the colour says which level was read.
        let (l0, l1, l2) = (RED.repeat(16), GREEN.repeat(4), BLUE.to_vec());
        let levels: [&[u8]; 2] = [&l1, &l2];
        let base = TextureData {
            binding: 1,
            width: 4,
            height: 4,
            rgba8: &l0,
            mip_levels: &levels,
            mag_filter: Filter::Linear,
            min_filter: Filter::Linear,
            mipmap_mode: MipmapMode::Nearest,
            address_u: AddressMode::ClampToEdge,
            address_v: AddressMode::ClampToEdge,
            ..Default::default()
        };
        for (lod, want) in [(0.0, RED), (1.0, GREEN), (1.4, GREEN), (1.6, BLUE), (7.0, BLUE)] {
            let got = sample_one(ctx, &pipeline, base, [0.5, 0.5, lod]);
            assert_eq!(got, want, "nearest, lod {lod}");
        }
        let linear = TextureData {
            mipmap_mode: MipmapMode::Linear,
            ..base
        };
        let got = sample_one(ctx, &pipeline, linear, [0.5, 0.5, 1.5]);
        assert_close(&got, &[0, 128, 128, 255], 1, "linear, lod 1.5");
        let clamped = TextureData { min_lod: 2.0, ..base };
        assert_eq!(
            sample_one(ctx, &pipeline, clamped, [0.5, 0.5, 0.0]),
            BLUE,
            "min_lod 2"
        );
        let biased = TextureData {
            mip_lod_bias: 1.0,
            ..base
        };
        assert_eq!(
            sample_one(ctx, &pipeline, biased, [0.5, 0.5, 0.0]),
            GREEN,
            "bias 1"
        );
        let none = TextureData {
            mipmap_mode: MipmapMode::None,
            ..base
        };
        assert_eq!(
            sample_one(ctx, &pipeline, none, [0.5, 0.5, 2.0]),
            RED,
            "no mipmapping"
        );
    });
}

#[test]
fn gpu_mag_and_min_filters_differ_without_mipmaps() {
    with_context(|ctx| {
        let pipeline = lod_pipeline(ctx);
        let texels: [u8; 8] = [0, 0, 0, 255, 255, 255, 255, 255];
        let tex = TextureData {
            binding: 1,
            width: 2,
            height: 1,
            rgba8: &texels,
            mag_filter: Filter::Nearest,
            min_filter: Filter::Linear,
            address_u: AddressMode::ClampToEdge,
            address_v: AddressMode::ClampToEdge,
            ..Default::default()
        };
        // u = 0.5 is the edge between the two texels.
        assert_eq!(
            sample_one(ctx, &pipeline, tex, [0.5, 0.5, -1.0]),
            [255; 4],
            "magnified: nearest"
        );
        let got = sample_one(ctx, &pipeline, tex, [0.5, 0.5, 1.0]);
        assert_close(&got, &[128, 128, 128, 255], 1, "minified: linear");
    });
}

#[test]
fn gpu_custom_border_colour_is_exact() {
    with_context(|ctx| {
        if !ctx.supports_custom_border_color() {
            eprintln!("VK_EXT_custom_border_color not supported; skipped");
            return;
        }
        let pipeline = lod_pipeline(ctx);
        let texels = RED;
        for colour in [[10u8, 200, 30, 128], [0, 0, 0, 0], [255, 255, 255, 1]] {
            let tex = TextureData {
                binding: 1,
                width: 1,
                height: 1,
                rgba8: &texels,
                address_u: AddressMode::ClampToBorder,
                address_v: AddressMode::ClampToBorder,
                border: BorderColor::Custom(colour),
                ..Default::default()
            };
            assert_eq!(sample_one(ctx, &pipeline, tex, [-0.5, 0.5, 0.0]), colour);
            assert_eq!(sample_one(ctx, &pipeline, tex, [0.5, 0.5, 0.0]), RED);
        }
    });
}
