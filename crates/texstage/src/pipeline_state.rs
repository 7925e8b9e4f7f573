//! The render state that is Vulkan pipeline state rather than shader code:
//! Direct3D's fixed-function blender (`D3DRS_ALPHABLENDENABLE`,
//! `SRCBLEND`, `DESTBLEND`, `BLENDOP`, `BLENDFACTOR`) and
//! `D3DRS_COLORWRITEENABLE`.
//!
//! [`PipelineState`] is the second half of the renderer's pipeline key:
//! two setups that differ only here share one shader and get two
//! pipelines. It is normalised like the shader key: the blend states are
//! left out when ALPHABLENDENABLE is FALSE, and BLENDFACTOR when no factor
//! reads it.
//!
//! Direct3D 9 without `D3DRS_SEPARATEALPHABLENDENABLE` blends alpha with
//! the colour factors; Vulkan's colour factors used as alpha factors mean
//! the same (SRCCOLOR → As, SRCALPHASAT → 1, BLENDFACTOR → its alpha), so
//! colour and alpha get the same factors. BOTHSRCALPHA / BOTHINVSRCALPHA
//! are resolved by [`texstage_model::RenderState::blend`].

use texstage_model::color::d3dcolor_to_unit;
use texstage_model::post_cascade::{Blend, BlendOp, EffectiveBlend};
use texstage_model::RenderState;
use texstage_vk as vk;

/// Blending and the colour write mask, normalised (hashable: a cache key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PipelineState {
    /// The blend, when ALPHABLENDENABLE is TRUE.
    pub blend: Option<EffectiveBlend>,
    /// `D3DRS_BLENDFACTOR`, or 0 when no factor reads it.
    pub blend_factor: u32,
    /// `D3DRS_COLORWRITEENABLE` (R = 1, G = 2, B = 4, A = 8).
    pub write_mask: u8,
}

impl PipelineState {
    /// The pipeline state `render` asks for.
    pub fn new(render: &RenderState) -> Self {
        let blend = render.blend();
        let reads_factor = blend.is_some_and(|b| b.src.reads_blend_factor() || b.dst.reads_blend_factor());
        Self {
            blend,
            blend_factor: if reads_factor { render.blend_factor } else { 0 },
            write_mask: (render.color_write_mask() & 0xf) as u8,
        }
    }

    /// The pipeline state of an exact-tier draw under `render`: its shader
    /// blends itself (docs/tiers.md, "The framebuffer"), so the pipeline
    /// keeps only the colour write mask.
    pub fn write_mask_only(render: &RenderState) -> Self {
        Self {
            blend: None,
            blend_factor: 0,
            write_mask: (render.color_write_mask() & 0xf) as u8,
        }
    }

    /// The Vulkan blend state; `None` (blending off, all channels written)
    /// for Direct3D's defaults.
    pub fn to_vk(&self) -> Option<vk::BlendState> {
        let constant = d3dcolor_to_unit(self.blend_factor);
        let state = match self.blend {
            None if self.write_mask == 0xf => return None,
            None => vk::BlendState::REPLACE,
            Some(b) => {
                let (src, dst, op) = (factor(b.src), factor(b.dst), blend_op(b.op));
                vk::BlendState {
                    src_color: src,
                    dst_color: dst,
                    color_op: op,
                    src_alpha: src,
                    dst_alpha: dst,
                    alpha_op: op,
                    constant,
                    write_mask: 0xf,
                }
            }
        };
        Some(vk::BlendState {
            write_mask: self.write_mask,
            ..state
        })
    }
}

/// A `D3DBLEND` factor as Vulkan's.
fn factor(b: Blend) -> vk::BlendFactor {
    use vk::BlendFactor as F;
    match b {
        Blend::Zero => F::Zero,
        Blend::One => F::One,
        Blend::SrcColor => F::SrcColor,
        Blend::InvSrcColor => F::OneMinusSrcColor,
        // BOTH* never reach here unresolved; as a single factor they read
        // as SRCALPHA / INVSRCALPHA (RenderState::blend).
        Blend::SrcAlpha | Blend::BothSrcAlpha => F::SrcAlpha,
        Blend::InvSrcAlpha | Blend::BothInvSrcAlpha => F::OneMinusSrcAlpha,
        Blend::DestAlpha => F::DstAlpha,
        Blend::InvDestAlpha => F::OneMinusDstAlpha,
        Blend::DestColor => F::DstColor,
        Blend::InvDestColor => F::OneMinusDstColor,
        Blend::SrcAlphaSat => F::SrcAlphaSaturate,
        Blend::BlendFactor => F::ConstantColor,
        Blend::InvBlendFactor => F::OneMinusConstantColor,
    }
}

/// A `D3DBLENDOP` as Vulkan's.
fn blend_op(op: BlendOp) -> vk::BlendOp {
    match op {
        BlendOp::Add => vk::BlendOp::Add,
        BlendOp::Subtract => vk::BlendOp::Subtract,
        BlendOp::RevSubtract => vk::BlendOp::ReverseSubtract,
        BlendOp::Min => vk::BlendOp::Min,
        BlendOp::Max => vk::BlendOp::Max,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_need_no_blend_state() {
        assert_eq!(PipelineState::new(&RenderState::default()).to_vk(), None);
    }

    #[test]
    fn dead_blend_state_is_normalised_away() {
        let mut r = RenderState {
            src_blend: Blend::DestColor,
            blend_factor: 0x1234_5678,
            ..RenderState::default()
        };
        assert_eq!(
            PipelineState::new(&r),
            PipelineState::new(&RenderState::default())
        );
        r.alpha_blend_enable = true;
        let a = PipelineState::new(&r);
        r.blend_factor = 7;
        assert_eq!(a, PipelineState::new(&r), "BLENDFACTOR unread");
        r.dest_blend = Blend::InvBlendFactor;
        assert_ne!(PipelineState::new(&r).blend_factor, 0);
    }

    #[test]
    fn write_mask_without_blending_is_replace() {
        let r = RenderState {
            color_write_enable: 0b0101,
            ..RenderState::default()
        };
        let b = PipelineState::new(&r).to_vk().unwrap();
        assert!(b.is_replace());
        assert_eq!(b.write_mask, 0b0101);
    }

    #[test]
    fn both_src_alpha_is_the_classic_over() {
        let r = RenderState {
            alpha_blend_enable: true,
            src_blend: Blend::BothSrcAlpha,
            ..RenderState::default()
        };
        let b = PipelineState::new(&r).to_vk().unwrap();
        assert_eq!(
            (b.src_color, b.dst_color),
            (vk::BlendFactor::SrcAlpha, vk::BlendFactor::OneMinusSrcAlpha)
        );
        assert_eq!((b.src_alpha, b.dst_alpha), (b.src_color, b.dst_color));
    }
}
