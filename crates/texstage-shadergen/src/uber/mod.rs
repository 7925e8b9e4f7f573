//! The ubershader: one shader pair per tier that interprets the stage
//! machine at run time from a uniform block, beside the specialised
//! shaders of [`crate::glsl`] (one per canonical [`ShaderKey`]).
//!
//! The design is DXVK's D3D9 fixed-function ubershader
//! (doitsujin/dxvk#5192) and Dolphin's ubershaders (dolphin-emu/dolphin
//! `Source/Core/VideoCommon/UberShaderPixel.cpp`): the stage state a specialised shader bakes
//! into its code is data instead, so a setup never drawn before needs no
//! glslang and no new pipeline, only new bytes in the block. What the
//! block holds is the canonical key itself ([`layout::state_words`]): every
//! normalisation the key does (the unbound-texture rewrite of
//! [`crate::key::as_run`], dropped stages, PREMODULATE, bump pairs, the
//! colour key, the post-cascade, the dither) is done once, on the host,
//! for both kinds, and the interpreter calls the tier's helper library
//! (`shaders/texstage_fast.glsl`, `shaders/texstage_quantized.glsl`) the
//! way the specialised code does, so both kinds give the same image.
//!
//! What it costs: every stage's textures are bound whether used or not
//! (a 1×1 dummy where a key samples nothing: a 2D and a cube binding per
//! stage slot, [`layout::flat_binding`], [`layout::cube_binding`]), every
//! texture-coordinate attribute is read, and each pixel branches through
//! eight stage slots. The quantized tier's precision is in the block too
//! (one quantized ubershader for every card). Blending, the colour write
//! mask, the topology and the target format stay pipeline state, as for
//! the specialised kind (the exact tier blends in the shader, so its
//! blend is in the block too). docs/shaders.md has the costs measured.

pub mod layout;

mod combine_stage;
mod exact;
mod fragment;
mod vertex;

use std::fmt;

use crate::glsl::GeneratedGlsl;
use crate::interface::{OutputKind, SamplerSlot, SamplerView, ShaderInterface, VertexInput};
use crate::key::{ShaderKey, Tier, TierKind};
use crate::GenError;

/// Which kind of shader draws a setup.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ShaderKind {
    /// One shader per canonical key ([`crate::glsl`]): only what the key
    /// uses is declared, bound and computed; a new key runs glslang and
    /// builds a pipeline.
    #[default]
    Specialised,
    /// One shader per tier ([`crate::uber`]): the key is data in a
    /// uniform block; a new key compiles nothing.
    Uber,
}

impl ShaderKind {
    /// Both kinds, the specialised first.
    pub const ALL: [ShaderKind; 2] = [ShaderKind::Specialised, ShaderKind::Uber];

    /// The kind's name on the command line (`--shaders`).
    pub fn name(self) -> &'static str {
        match self {
            ShaderKind::Specialised => "specialised",
            ShaderKind::Uber => "uber",
        }
    }

    /// The kind named `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// What an ubershader is generated from: the tier without its precision
/// (the quantized tier's precision is in the block), so the shader cache
/// holds at most one ubershader per tier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct UberKey {
    /// The tier.
    pub tier: TierKind,
}

impl UberKey {
    /// The ubershader that draws `key`, or why none can.
    pub fn of(key: &ShaderKey) -> Result<Self, GenError> {
        match key.tier {
            Tier::Fast | Tier::Quantized(_) if key.framebuffer.is_some() => {
                return Err(GenError::Uber {
                    what: format!(
                        "a {} key with the exact tier's framebuffer (levels written by the shader)",
                        key.tier.name()
                    ),
                })
            }
            Tier::Fast | Tier::Quantized(_) => {}
            // What the exact tier refuses, the ubershader refuses alike.
            Tier::Exact(_) => crate::exact_gen::check_refusals(key)?,
        }
        if key.stages.len() > layout::SLOTS {
            return Err(GenError::Uber {
                what: format!(
                    "{} active stages (the ubershader has {} slots)",
                    key.stages.len(),
                    layout::SLOTS
                ),
            });
        }
        Ok(Self {
            tier: key.tier.kind(),
        })
    }

    /// True for the quantized tier's ubershader.
    pub(crate) fn quantized(self) -> bool {
        self.tier == TierKind::Quantized
    }

    /// True for the exact tier's ubershader.
    pub(crate) fn exact(self) -> bool {
        self.tier == TierKind::Exact
    }

    /// The tier's helper library, as the specialised shaders include it.
    fn helper_library(self) -> &'static str {
        match self.tier {
            TierKind::Fast => Tier::Fast.helper_library(),
            TierKind::Quantized => "texstage_quantized.glsl",
            TierKind::Exact => "texstage_exact.glsl",
        }
    }
}

impl fmt::Display for UberKey {
    /// `uber tier=fast`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "uber tier={}", self.tier.name())
    }
}

/// Every vertex input the ubershader reads: the whole host vertex.
pub fn vertex_inputs() -> Vec<VertexInput> {
    let mut inputs = vec![VertexInput::Position, VertexInput::Diffuse, VertexInput::Specular];
    inputs.extend((0..8).map(VertexInput::TexCoord));
    inputs.extend([VertexInput::CameraPosition, VertexInput::CameraNormal]);
    inputs
}

/// The vertex and fragment shader of the ubershader `key`.
pub fn generate(key: &UberKey) -> Result<GeneratedGlsl, GenError> {
    // The exact tier fetches a cube's faces as layers and writes levels,
    // blending against the previous pass's itself.
    let (cube_view, output) = if key.exact() {
        (SamplerView::CubeLayers, OutputKind::Levels)
    } else {
        (SamplerView::Cube, OutputKind::UnitColor)
    };
    let mut samplers = Vec::with_capacity(2 * layout::SLOTS);
    for slot in 0..layout::SLOTS as u8 {
        samplers.push(SamplerSlot {
            binding: layout::flat_binding(slot),
            stage: slot,
            view: SamplerView::Flat,
        });
    }
    for slot in 0..layout::SLOTS as u8 {
        samplers.push(SamplerSlot {
            binding: layout::cube_binding(slot),
            stage: slot,
            view: cube_view,
        });
    }
    Ok(GeneratedGlsl {
        vertex: vertex::generate(key),
        fragment: if key.exact() {
            exact::generate(key)
        } else {
            fragment::generate(key)
        },
        interface: ShaderInterface {
            vertex_inputs: vertex_inputs(),
            // The block is the ubershader's own ([`layout`]), not a list of slots.
            uniforms: Vec::new(),
            samplers,
            output,
            reads_target: key.exact(),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_round_trip_through_their_names() {
        for k in ShaderKind::ALL {
            assert_eq!(ShaderKind::from_name(k.name()), Some(k));
        }
        assert_eq!(ShaderKind::from_name("specialized"), None);
    }
}
