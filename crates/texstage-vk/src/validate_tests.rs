//! Unit tests for `validate.rs` (no device needed).

use super::*;
use crate::spirv::{Resource, ResourceKind};
use crate::types::{TextureData, Topology, VertexAttribute};
use crate::VkError;

fn limits() -> DeviceLimits {
    DeviceLimits {
        max_image_dimension_2d: 16384,
        max_framebuffer_width: 16384,
        max_framebuffer_height: 16384,
        max_per_stage_descriptor_samplers: 16,
        max_per_stage_descriptor_sampled_images: 16,
        max_per_stage_descriptor_uniform_buffers: 12,
        max_bound_descriptor_sets: 8,
        max_vertex_input_attributes: 32,
        max_vertex_input_attribute_offset: 2047,
        max_vertex_input_binding_stride: 2048,
        max_vertex_output_components: 128,
        max_fragment_input_components: 128,
        max_uniform_buffer_range: 65536,
        max_push_constants_size: 128,
        max_sampler_anisotropy: 16.0,
        max_sampler_lod_bias: 16.0,
        max_color_attachments: 8,
        max_memory_allocation_count: 4096,
    }
}

fn shaders() -> (Reflection, Reflection) {
    let vs = Reflection {
        entry_points: vec![(EXEC_VERTEX, "main".into())],
        input_locations: vec![0, 1],
        output_locations: vec![0],
        ..Default::default()
    };
    let fs = Reflection {
        entry_points: vec![(EXEC_FRAGMENT, "main".into())],
        input_locations: vec![0],
        output_locations: vec![0],
        resources: vec![
            Resource {
                set: 0,
                binding: 0,
                kind: ResourceKind::UniformBuffer,
                image: None,
            },
            Resource {
                set: 0,
                binding: 1,
                kind: ResourceKind::CombinedImageSampler,
                image: None,
            },
        ],
        ..Default::default()
    };
    (vs, fs)
}

const ATTRS: [VertexAttribute; 2] = [
    VertexAttribute {
        location: 0,
        offset: 0,
        components: 4,
    },
    VertexAttribute {
        location: 1,
        offset: 16,
        components: 2,
    },
];

fn desc<'a>(attrs: &'a [VertexAttribute], samplers: &'a [u32]) -> PipelineDesc<'a> {
    PipelineDesc {
        name: "t",
        vertex_spirv: &[],
        fragment_spirv: &[],
        vertex_stride: 24,
        attributes: attrs,
        topology: Topology::TriangleList,
        uniform_binding: Some(0),
        sampler_bindings: samplers,
        previous_target_binding: None,
        blend: None,
        target_format: Default::default(),
    }
}

fn is_invalid<T: std::fmt::Debug>(r: Result<T>, needle: &str) {
    match r {
        Err(VkError::InvalidInput(m)) => assert!(m.contains(needle), "{m:?} lacks {needle:?}"),
        other => panic!("expected InvalidInput containing {needle:?}, got {other:?}"),
    }
}

#[test]
fn good_pipeline_passes() {
    let (vs, fs) = shaders();
    let iface = pipeline_desc(&desc(&ATTRS, &[1]), &limits(), &vs, &fs).unwrap();
    assert_eq!(iface.vertex_stride, 24);
    assert_eq!(iface.sampler_bindings, vec![1]);
}

#[test]
fn a_storage_buffer_at_the_uniform_binding_is_bound_as_one() {
    let (mut vs, mut fs) = shaders();
    let iface = pipeline_desc(&desc(&ATTRS, &[1]), &limits(), &vs, &fs).unwrap();
    assert!(!iface.uniform_is_storage, "a uniform block stays one");
    fs.resources[0].kind = ResourceKind::StorageBuffer;
    let iface = pipeline_desc(&desc(&ATTRS, &[1]), &limits(), &vs, &fs).unwrap();
    assert!(iface.uniform_is_storage);
    // Both stages must agree on what the binding is.
    vs.resources.push(Resource {
        set: 0,
        binding: 0,
        kind: ResourceKind::UniformBuffer,
        image: None,
    });
    is_invalid(
        pipeline_desc(&desc(&ATTRS, &[1]), &limits(), &vs, &fs),
        "the other a storage buffer",
    );
    // And a storage buffer elsewhere is still not in the layout.
    fs.resources[0].binding = 5;
    is_invalid(
        pipeline_desc(&desc(&ATTRS, &[1]), &limits(), &shaders().0, &fs),
        "storage buffer at set 0 binding 5",
    );
}

#[test]
fn pipeline_errors_name_the_problem() {
    let (vs, fs) = shaders();
    let l = limits();
    // Shader samples binding 1 but the layout has none.
    is_invalid(pipeline_desc(&desc(&ATTRS, &[]), &l, &vs, &fs), "binding 1");
    // Shader reads location 1, no attribute.
    is_invalid(
        pipeline_desc(&desc(&ATTRS[..1], &[1]), &l, &vs, &fs),
        "location 1",
    );
    // Attribute runs past the stride.
    let long = [
        ATTRS[0],
        VertexAttribute {
            location: 1,
            offset: 16,
            components: 3,
        },
    ];
    is_invalid(
        pipeline_desc(&desc(&long, &[1]), &l, &vs, &fs),
        "inside the 24-byte vertex",
    );
    let five = [
        ATTRS[0],
        VertexAttribute {
            location: 1,
            offset: 0,
            components: 5,
        },
    ];
    is_invalid(pipeline_desc(&desc(&five, &[1]), &l, &vs, &fs), "5 components");
    let dup = [
        ATTRS[0],
        VertexAttribute {
            location: 0,
            offset: 16,
            components: 2,
        },
    ];
    is_invalid(pipeline_desc(&desc(&dup, &[1]), &l, &vs, &fs), "two attributes");
    is_invalid(
        pipeline_desc(&desc(&ATTRS, &[1, 1]), &l, &vs, &fs),
        "declared twice",
    );
    is_invalid(
        pipeline_desc(&desc(&ATTRS, &[0, 1]), &l, &vs, &fs),
        "declared twice",
    );
    let mut bad_stride = desc(&ATTRS, &[1]);
    bad_stride.vertex_stride = 26;
    is_invalid(pipeline_desc(&bad_stride, &l, &vs, &fs), "vertex_stride");
    let mut no_ubo = desc(&ATTRS, &[1]);
    no_ubo.uniform_binding = None;
    is_invalid(pipeline_desc(&no_ubo, &l, &vs, &fs), "uniform buffer");
    let (mut vs2, _) = shaders();
    vs2.has_push_constants = true;
    is_invalid(
        pipeline_desc(&desc(&ATTRS, &[1]), &l, &vs2, &fs),
        "push constants",
    );
    // Swapped stages.
    is_invalid(
        pipeline_desc(&desc(&ATTRS, &[1]), &l, &fs, &vs),
        "Vertex entry point",
    );
}

fn iface() -> Interface {
    Interface {
        uniform_is_storage: false,
        name: "t".into(),
        vertex_stride: 24,
        uniform_binding: Some(0),
        sampler_bindings: vec![1],
        sampler_shapes: Vec::new(),
        previous_target_binding: None,
        target_format: TargetFormat::Rgba8Unorm,
    }
}

const TEXELS: [u8; 16] = [255; 16];

fn inputs<'a>(verts: &'a [f32], textures: &'a [TextureData<'a>]) -> DrawInputs<'a> {
    DrawInputs {
        width: 4,
        height: 4,
        vertex_data: verts,
        vertex_count: 3,
        uniform_data: Some(&[0; 16]),
        textures,
        clear_color: ClearColor::Unit([0.0; 4]),
        frames: 1,
        viewport_offset: [0.0, 0.0],
        initial_rgba8: None,
    }
}

fn tex() -> TextureData<'static> {
    TextureData {
        binding: 1,
        width: 2,
        height: 2,
        rgba8: &TEXELS,
        ..Default::default()
    }
}

#[test]
fn good_draw_passes_and_sizes_readback() {
    let verts = [0.0; 18];
    let t = [tex()];
    assert_eq!(
        draw_inputs(&iface(), &inputs(&verts, &t), &limits(), false).unwrap(),
        64
    );
}

#[test]
fn draw_errors_name_the_problem() {
    let verts = [0.0; 18];
    let t = [tex()];
    let l = limits();
    let i = iface();
    let mut d = inputs(&verts, &t);
    d.width = 0;
    is_invalid(draw_inputs(&i, &d, &l, false), "0x4");
    let mut d = inputs(&verts, &t);
    d.width = 100_000;
    d.height = 100_000;
    is_invalid(draw_inputs(&i, &d, &l, false), "100000x100000");
    is_invalid(draw_inputs(&i, &inputs(&verts[..17], &t), &l, false), "17 floats");
    let short = [TextureData {
        rgba8: &TEXELS[..15],
        ..tex()
    }];
    is_invalid(draw_inputs(&i, &inputs(&verts, &short), &l, false), "15 bytes");
    // A cube needs six faces' bytes and square faces.
    let cube = [TextureData { cube: true, ..tex() }];
    is_invalid(draw_inputs(&i, &inputs(&verts, &cube), &l, false), "expected 96");
    let six = [0u8; 6 * 16];
    let cube = [TextureData {
        cube: true,
        rgba8: &six,
        ..tex()
    }];
    assert!(draw_inputs(&i, &inputs(&verts, &cube), &l, false).is_ok());
    let flat = [0u8; 6 * 8];
    let oblong = [TextureData {
        cube: true,
        height: 1,
        rgba8: &flat,
        ..tex()
    }];
    is_invalid(
        draw_inputs(&i, &inputs(&verts, &oblong), &l, false),
        "cube faces are square",
    );
    let wrong = [TextureData { binding: 2, ..tex() }];
    is_invalid(draw_inputs(&i, &inputs(&verts, &wrong), &l, false), "binding 2");
    is_invalid(draw_inputs(&i, &inputs(&verts, &[]), &l, false), "no texture");
    let twice = [tex(), tex()];
    is_invalid(
        draw_inputs(&i, &inputs(&verts, &twice), &l, false),
        "two textures",
    );
    let mirror = [TextureData {
        address_v: AddressMode::MirrorClampToEdge,
        ..tex()
    }];
    is_invalid(
        draw_inputs(&i, &inputs(&verts, &mirror), &l, false),
        "MirrorClampToEdge",
    );
    assert!(draw_inputs(&i, &inputs(&verts, &mirror), &l, true).is_ok());
    let mut d = inputs(&verts, &t);
    d.uniform_data = None;
    is_invalid(draw_inputs(&i, &d, &l, false), "uniform_data is None");
    let big = vec![0u8; 65537];
    let mut d = inputs(&verts, &t);
    d.uniform_data = Some(&big);
    is_invalid(draw_inputs(&i, &d, &l, false), "maxUniformBufferRange");
    let mut d = inputs(&verts, &t);
    d.frames = 0;
    is_invalid(draw_inputs(&i, &d, &l, false), "frames");
    let mut d = inputs(&verts, &t);
    d.vertex_count = 0;
    is_invalid(draw_inputs(&i, &d, &l, false), "vertex_count");
}

#[test]
fn mip_levels_and_sampler_parameters_are_checked() {
    use crate::types::{BorderColor, MipmapMode};
    let l = limits();
    let ok = |t: &[TextureData<'_>], custom: bool| texture_samplers(t, &l, custom);
    let level1 = [0u8; 4];
    let levels: [&[u8]; 1] = [&level1];
    let mipped = TextureData {
        mip_levels: &levels,
        mipmap_mode: MipmapMode::Linear,
        min_lod: 1.0,
        mip_lod_bias: -16.0,
        ..tex()
    };
    assert!(ok(&[mipped], false).is_ok());
    let too_many: [&[u8]; 2] = [&level1, &level1];
    is_invalid(
        ok(
            &[TextureData {
                mip_levels: &too_many,
                ..mipped
            }],
            false,
        ),
        "at most 2",
    );
    let short = [0u8; 3];
    let short_levels: [&[u8]; 1] = [&short];
    is_invalid(
        ok(
            &[TextureData {
                mip_levels: &short_levels,
                ..mipped
            }],
            false,
        ),
        "mip level 1 is 1x1 but has 3 bytes",
    );
    is_invalid(
        ok(
            &[TextureData {
                mip_lod_bias: 16.5,
                ..mipped
            }],
            false,
        ),
        "maxSamplerLodBias",
    );
    is_invalid(
        ok(
            &[TextureData {
                mip_lod_bias: f32::NAN,
                ..mipped
            }],
            false,
        ),
        "mip_lod_bias NaN",
    );
    is_invalid(
        ok(
            &[TextureData {
                min_lod: 2.0,
                ..mipped
            }],
            false,
        ),
        "min_lod 2",
    );
    // MipmapMode::None ignores min_lod.
    let none = TextureData {
        min_lod: 7.0,
        mipmap_mode: MipmapMode::None,
        ..mipped
    };
    assert!(ok(&[none], false).is_ok());
    let custom = TextureData {
        border: BorderColor::Custom([1, 2, 3, 4]),
        ..tex()
    };
    is_invalid(ok(&[custom], false), "VK_EXT_custom_border_color");
    assert!(ok(&[custom], true).is_ok());
}
