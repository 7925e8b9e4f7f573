//! Shared GPU-test plumbing: one renderer per test, validation canary,
//! comparisons against the CPU reference.

use std::sync::Mutex;

use texstage::render::PreparedSetup;
use texstage::Renderer;
use texstage_model::texture::TextureImage;
use texstage_model::{StageSetup, MAX_STAGES};
use texstage_reference::{evaluate_pixel, FloatArith, PixelInputs, SamplerState};
use texstage_shadergen::VERTEX_VEC4S;
use texstage_vk::{ContextDesc, ValidationMode};

static GPU: Mutex<()> = Mutex::new(());

/// Runs `f` with a fresh renderer (validation required), then asserts the
/// validation layer reported nothing.
pub fn with_renderer<T>(f: impl FnOnce(&mut Renderer) -> T) -> T {
    let _guard = GPU.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let _ = texstage_vk::take_validation_messages();
    let desc = ContextDesc {
        device_index: None,
        validation: ValidationMode::Required,
        ..ContextDesc::default()
    };
    let mut renderer =
        Renderer::new(&desc, Default::default()).expect("open the Vulkan device with validation");
    let out = f(&mut renderer);
    drop(renderer);
    let messages = texstage_vk::take_validation_messages();
    assert!(
        messages.is_empty(),
        "validation layer reported:\n{}",
        messages.join("\n")
    );
    out
}

/// A full-screen quad (two triangles) in the host layout, constant diffuse
/// and specular, texture coordinates (0,0) top left to (1,1) bottom right
/// in every set.
pub fn fullscreen_quad(diffuse: [f32; 4], specular: [f32; 4]) -> (Vec<f32>, u32) {
    let corner = |x: f32, y: f32| -> Vec<f32> {
        let mut v = vec![2.0 * x - 1.0, 1.0 - 2.0 * y, 0.5, 1.0];
        v.extend_from_slice(&diffuse);
        v.extend_from_slice(&specular);
        for _ in 0..8 {
            v.extend_from_slice(&[x, y, 0.0, 1.0]);
        }
        v
    };
    let corners = [
        corner(0.0, 0.0),
        corner(1.0, 0.0),
        corner(0.0, 1.0),
        corner(1.0, 1.0),
    ];
    let mut data = Vec::new();
    for k in [0, 2, 1, 1, 2, 3] {
        data.extend_from_slice(&corners[k]);
    }
    assert_eq!(data.len(), 6 * VERTEX_VEC4S * 4);
    (data, 6)
}

/// The largest per-channel difference, in 1/255 steps, between the GPU
/// image and the CPU reference evaluated at each pixel centre of a
/// full-screen quad; with the first pixel that reaches it.
pub struct Comparison {
    pub max_error: f32,
    pub worst: (u32, u32, [u8; 4], [f32; 4]),
}

/// Renders `prepared` on a full-screen quad of `size` and compares every
/// pixel with the reference.
pub fn render_and_compare(
    renderer: &mut Renderer,
    prepared: &PreparedSetup,
    diffuse: [f32; 4],
    specular: [f32; 4],
    size: [u32; 2],
) -> Comparison {
    let (vertices, count) = fullscreen_quad(diffuse, specular);
    let out = renderer
        .draw(
            prepared,
            "test setup",
            &vertices,
            count,
            size,
            [0.0, 0.0, 0.0, 0.0],
            1,
        )
        .unwrap_or_else(|e| panic!("render failed: {e}"));
    let textures: [Option<&TextureImage>; MAX_STAGES] =
        std::array::from_fn(|i| prepared.textures[i].as_ref());
    let samplers = [SamplerState::default(); MAX_STAGES];
    let mut cmp = Comparison {
        max_error: 0.0,
        worst: (0, 0, [0; 4], [0.0; 4]),
    };
    for y in 0..size[1] {
        for x in 0..size[0] {
            let uv = [
                (x as f32 + 0.5) / size[0] as f32,
                (y as f32 + 0.5) / size[1] as f32,
                0.0,
                1.0,
            ];
            let inputs = PixelInputs {
                diffuse,
                specular,
                texcoords: [uv; MAX_STAGES],
            };
            let want = evaluate_pixel::<FloatArith>(&prepared.setup, &textures, &samplers, &inputs)
                .expect("reference evaluates")
                .color;
            let i = ((y * size[0] + x) * 4) as usize;
            let got: [u8; 4] = out.rgba8[i..i + 4].try_into().expect("four bytes");
            for c in 0..4 {
                let err = (f32::from(got[c]) - want[c].clamp(0.0, 1.0) * 255.0).abs();
                if err > cmp.max_error {
                    cmp.max_error = err;
                    cmp.worst = (x, y, got, want);
                }
            }
        }
    }
    cmp
}

/// Asserts the comparison is within `tolerance` 1/255 steps.
pub fn assert_within(cmp: &Comparison, tolerance: f32, what: &str) {
    let (x, y, got, want) = cmp.worst;
    assert!(
        cmp.max_error <= tolerance,
        "{what}: GPU and reference differ by {:.3}/255 at pixel ({x}, {y}): GPU {got:?}, reference {:?}",
        cmp.max_error,
        want.map(|v| v * 255.0)
    );
}

/// A setup with constant 1×1 textures on the first `n` stages.
pub fn with_solid_textures(setup: StageSetup, colours: &[[u8; 4]]) -> PreparedSetup {
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    for (i, c) in colours.iter().enumerate() {
        textures[i] = Some(TextureImage::solid(1, 1, *c));
    }
    PreparedSetup { setup, textures }
}
