//! Shared helpers for the GPU test binaries: GLSL -> SPIR-V with the
//! glslang crate, a validated `Context`, the canary check and a few
//! ready-made shaders and vertex layouts.
#![allow(dead_code)] // Each test binary uses a different subset.

use glslang::{
    Compiler, CompilerOptions, ShaderInput, ShaderSource, ShaderStage, SpirvVersion, Target, VulkanVersion,
};
use texstage_vk::{
    take_validation_messages, Context, ContextDesc, PipelineDesc, Topology, ValidationMode, VertexAttribute,
};

/// Compiles GLSL 450 for Vulkan 1.1 / SPIR-V 1.3; panics with the log.
pub fn compile(src: &str, stage: ShaderStage) -> Vec<u32> {
    let compiler = Compiler::acquire().expect("glslang initialises");
    let source = ShaderSource::from(src);
    let options = CompilerOptions {
        target: Target::Vulkan {
            version: VulkanVersion::Vulkan1_1,
            spirv_version: SpirvVersion::SPIRV1_3,
        },
        ..Default::default()
    };
    let input = ShaderInput::new(&source, stage, &options, None::<&[(&str, Option<&str>)]>, None)
        .expect("shader input");
    let shader = glslang::Shader::new(compiler, input)
        .parse()
        .unwrap_or_else(|e| panic!("GLSL parse failed: {e:?}\n{src}"));
    shader
        .compile()
        .unwrap_or_else(|e| panic!("SPIR-V generation failed: {e:?}\n{src}"))
}

pub fn vs(src: &str) -> Vec<u32> {
    compile(src, ShaderStage::Vertex)
}

pub fn fs(src: &str) -> Vec<u32> {
    compile(src, ShaderStage::Fragment)
}

/// Puts llvmpipe's float-sampling request
/// (`texstage_vk::software_sampling::exact_sampling_env`) in the
/// environment, once per test process, before any Vulkan loader opens:
/// every context and device enumeration in these tests calls this first,
/// as the `texstage` binary does at the start of `main`.
pub fn exact_sampling() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if let Some((name, value)) = texstage_vk::software_sampling::exact_sampling_env() {
            std::env::set_var(name, value);
        }
    });
}

/// A context on the default device with validation required.
pub fn context() -> Context {
    exact_sampling();
    let ctx = Context::new(&ContextDesc {
        device_index: None,
        validation: ValidationMode::Required,
        ..Default::default()
    })
    .expect("Context::new with ValidationMode::Required");
    assert!(ctx.validation_enabled());
    ctx
}

/// Fails the test if the debug messenger recorded anything.
pub fn assert_no_validation_messages() {
    let messages = take_validation_messages();
    assert!(
        messages.is_empty(),
        "{} validation message(s):\n{}",
        messages.len(),
        messages.join("\n---\n")
    );
}

/// Runs `body` with a fresh validated context, then drops the context
/// (so destruction is validated too) and checks the canary.
pub fn with_context(body: impl FnOnce(&Context)) {
    let ctx = context();
    body(&ctx);
    drop(ctx);
    assert_no_validation_messages();
}

/// Vertex layout used by most tests: vec4 position @0, vec4 colour @1,
/// vec2 uv @2; 40 bytes.
pub const STRIDE: u32 = 40;
pub const ATTRIBUTES: [VertexAttribute; 3] = [
    VertexAttribute {
        location: 0,
        offset: 0,
        components: 4,
    },
    VertexAttribute {
        location: 1,
        offset: 16,
        components: 4,
    },
    VertexAttribute {
        location: 2,
        offset: 32,
        components: 2,
    },
];

/// A full-target quad as two triangles (list), colour `c`. Clip-space
/// y = -1 is the top row, and uv (0, 0) is the top-left corner.
pub fn quad(c: [f32; 4]) -> Vec<f32> {
    let corner = |x: f32, y: f32| {
        let (u, v) = ((x + 1.0) / 2.0, (y + 1.0) / 2.0);
        vec![x, y, 0.0, 1.0, c[0], c[1], c[2], c[3], u, v]
    };
    [
        (-1.0, -1.0),
        (1.0, -1.0),
        (-1.0, 1.0),
        (-1.0, 1.0),
        (1.0, -1.0),
        (1.0, 1.0),
    ]
    .iter()
    .flat_map(|&(x, y)| corner(x, y))
    .collect()
}

/// Pass-through vertex shader for [`ATTRIBUTES`].
pub const PASSTHROUGH_VS: &str = "#version 450
layout(location = 0) in vec4 a_pos;
layout(location = 1) in vec4 a_color;
layout(location = 2) in vec2 a_uv;
layout(location = 0) out vec4 v_color;
layout(location = 1) out vec2 v_uv;
void main() {
    v_color = a_color;
    v_uv = a_uv;
    gl_Position = a_pos;
}
";

/// Unit float to UNORM8 as the spec rounds it.
pub fn unorm8(x: f64) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Asserts every byte is within `tol` of the expected one.
pub fn assert_close(actual: &[u8], expected: &[u8], tol: u8, what: &str) {
    assert_eq!(actual.len(), expected.len(), "{what}: length");
    for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
        assert!(
            a.abs_diff(*e) <= tol,
            "{what}: byte {i} (pixel {}, channel {}) is {a}, expected {e} +- {tol}\nactual   {actual:?}\nexpected {expected:?}",
            i / 4,
            i % 4
        );
    }
}

/// The pipeline most tests draw with: the [`ATTRIBUTES`] layout, a
/// triangle list, no blending, the RGBA8 target.
pub fn quad_desc<'a>(
    name: &'a str,
    vertex_spirv: &'a [u32],
    fragment_spirv: &'a [u32],
    uniform_binding: Option<u32>,
    sampler_bindings: &'a [u32],
) -> PipelineDesc<'a> {
    PipelineDesc {
        name,
        vertex_spirv,
        fragment_spirv,
        vertex_stride: STRIDE,
        attributes: &ATTRIBUTES,
        topology: Topology::TriangleList,
        uniform_binding,
        sampler_bindings,
        previous_target_binding: None,
        blend: None,
        target_format: Default::default(),
    }
}
