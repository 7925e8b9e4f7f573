//! What a draw hands the device besides textures: the vertex attributes of
//! a shader's inputs in the host vertex, and its uniform block's bytes.

use texstage_model::{color, HostVertex, StageSetup};
use texstage_shadergen::ShaderInput as _;
use texstage_shadergen::{UniformSlot, VertexInput};
use texstage_vk as vk;

/// The Vulkan attributes of `inputs`: one `vec4` each, at its slot of the host vertex.
pub fn vertex_attributes(inputs: &[VertexInput]) -> Vec<vk::VertexAttribute> {
    inputs
        .iter()
        .map(|v| vk::VertexAttribute {
            location: v.location(),
            offset: HostVertex::offset_of(v.slot()),
            components: 4,
        })
        .collect()
}

/// The uniform block contents for `slots`, one `vec4` each.
pub fn uniform_bytes(setup: &StageSetup, slots: &[UniformSlot]) -> Vec<u8> {
    let mut out = Vec::with_capacity(slots.len() * 16);
    for slot in slots {
        let v: [f32; 4] = match *slot {
            UniformSlot::TFactor => color::d3dcolor_to_unit(setup.render.texture_factor),
            UniformSlot::Constant(n) => color::d3dcolor_to_unit(setup.stages[n as usize].constant),
            UniformSlot::BumpEnvMat(n) => setup.stages[n as usize].bump_env_mat,
            UniformSlot::BumpEnvLuminance(n) => {
                let s = &setup.stages[n as usize];
                [s.bump_env_lscale, s.bump_env_loffset, 0.0, 0.0]
            }
            UniformSlot::TexMatrix(n, r) => {
                let m = &setup.stages[n as usize].transform.matrix;
                let r = usize::from(r) * 4;
                [m[r], m[r + 1], m[r + 2], m[r + 3]]
            }
            UniformSlot::AlphaRef => [setup.render.alpha_ref8() as f32, 0.0, 0.0, 0.0],
            UniformSlot::FogColor => color::d3dcolor_to_unit(setup.render.fog_color),
            UniformSlot::BlendFactor => color::d3dcolor_to_unit(setup.render.blend_factor),
            UniformSlot::ColorKeyLow => setup.color_key_test.map_or([0.0; 4], |k| k.low),
            UniformSlot::ColorKeyHigh => setup.color_key_test.map_or([0.0; 4], |k| k.high),
            UniformSlot::FogParams => {
                let r = &setup.render;
                [
                    r.fog_start,
                    r.fog_end,
                    1.0 / (r.fog_end - r.fog_start),
                    r.fog_density,
                ]
            }
        };
        for f in v {
            out.extend_from_slice(&f.to_le_bytes());
        }
    }
    out
}
