//! Pure mappings from the public value types to Vulkan enums and back
//! (wgpu-hal's `conv.rs`). No handles, no calls; unit-tested below.

use ash::vk;

use crate::types::{AddressMode, BlendFactor, BlendOp, BorderColor, Filter, MipmapMode, Topology};

pub(crate) fn map_topology(t: Topology) -> vk::PrimitiveTopology {
    match t {
        Topology::TriangleList => vk::PrimitiveTopology::TRIANGLE_LIST,
        Topology::TriangleStrip => vk::PrimitiveTopology::TRIANGLE_STRIP,
    }
}

/// `components` must already be validated to 1..=4.
pub(crate) fn map_float_format(components: u32) -> vk::Format {
    match components {
        1 => vk::Format::R32_SFLOAT,
        2 => vk::Format::R32G32_SFLOAT,
        3 => vk::Format::R32G32B32_SFLOAT,
        _ => vk::Format::R32G32B32A32_SFLOAT,
    }
}

pub(crate) fn map_filter(f: Filter) -> vk::Filter {
    match f {
        Filter::Nearest => vk::Filter::NEAREST,
        Filter::Linear => vk::Filter::LINEAR,
    }
}

pub(crate) fn map_address_mode(a: AddressMode) -> vk::SamplerAddressMode {
    match a {
        AddressMode::Repeat => vk::SamplerAddressMode::REPEAT,
        AddressMode::MirroredRepeat => vk::SamplerAddressMode::MIRRORED_REPEAT,
        AddressMode::ClampToEdge => vk::SamplerAddressMode::CLAMP_TO_EDGE,
        AddressMode::ClampToBorder => vk::SamplerAddressMode::CLAMP_TO_BORDER,
        AddressMode::MirrorClampToEdge => vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE,
    }
}

/// `Custom` maps to `FLOAT_CUSTOM_EXT`; its colour goes in a
/// `VkSamplerCustomBorderColorCreateInfoEXT` ([`custom_border_color`]).
pub(crate) fn map_border_color(b: BorderColor) -> vk::BorderColor {
    match b {
        BorderColor::TransparentBlack => vk::BorderColor::FLOAT_TRANSPARENT_BLACK,
        BorderColor::OpaqueBlack => vk::BorderColor::FLOAT_OPAQUE_BLACK,
        BorderColor::OpaqueWhite => vk::BorderColor::FLOAT_OPAQUE_WHITE,
        BorderColor::Custom(_) => vk::BorderColor::FLOAT_CUSTOM_EXT,
    }
}

/// The float colour of a `Custom` border: each byte / 255 (UNORM).
pub(crate) fn custom_border_color(b: BorderColor) -> Option<[f32; 4]> {
    match b {
        BorderColor::Custom(rgba) => Some(rgba.map(|c| f32::from(c) / 255.0)),
        _ => None,
    }
}

/// The Vulkan mipmap mode and `(minLod, maxLod)` for `mode`; `min_lod` is
/// the caller's (validated) most detailed level.
pub(crate) fn map_mipmap_mode(mode: MipmapMode, min_lod: f32) -> (vk::SamplerMipmapMode, f32, f32) {
    match mode {
        MipmapMode::None => (vk::SamplerMipmapMode::NEAREST, 0.0, 0.25),
        MipmapMode::Nearest => (vk::SamplerMipmapMode::NEAREST, min_lod, vk::LOD_CLAMP_NONE),
        MipmapMode::Linear => (vk::SamplerMipmapMode::LINEAR, min_lod, vk::LOD_CLAMP_NONE),
    }
}

pub(crate) fn map_blend_factor(f: BlendFactor) -> vk::BlendFactor {
    match f {
        BlendFactor::Zero => vk::BlendFactor::ZERO,
        BlendFactor::One => vk::BlendFactor::ONE,
        BlendFactor::SrcColor => vk::BlendFactor::SRC_COLOR,
        BlendFactor::OneMinusSrcColor => vk::BlendFactor::ONE_MINUS_SRC_COLOR,
        BlendFactor::DstColor => vk::BlendFactor::DST_COLOR,
        BlendFactor::OneMinusDstColor => vk::BlendFactor::ONE_MINUS_DST_COLOR,
        BlendFactor::SrcAlpha => vk::BlendFactor::SRC_ALPHA,
        BlendFactor::OneMinusSrcAlpha => vk::BlendFactor::ONE_MINUS_SRC_ALPHA,
        BlendFactor::DstAlpha => vk::BlendFactor::DST_ALPHA,
        BlendFactor::OneMinusDstAlpha => vk::BlendFactor::ONE_MINUS_DST_ALPHA,
        BlendFactor::ConstantColor => vk::BlendFactor::CONSTANT_COLOR,
        BlendFactor::OneMinusConstantColor => vk::BlendFactor::ONE_MINUS_CONSTANT_COLOR,
        BlendFactor::SrcAlphaSaturate => vk::BlendFactor::SRC_ALPHA_SATURATE,
    }
}

pub(crate) fn map_blend_op(op: BlendOp) -> vk::BlendOp {
    match op {
        BlendOp::Add => vk::BlendOp::ADD,
        BlendOp::Subtract => vk::BlendOp::SUBTRACT,
        BlendOp::ReverseSubtract => vk::BlendOp::REVERSE_SUBTRACT,
        BlendOp::Min => vk::BlendOp::MIN,
        BlendOp::Max => vk::BlendOp::MAX,
    }
}

/// `"cpu"`, `"discrete-gpu"`, ... for [`crate::DeviceInfo::device_type`].
pub(crate) fn device_type_name(t: vk::PhysicalDeviceType) -> &'static str {
    match t {
        vk::PhysicalDeviceType::INTEGRATED_GPU => "integrated-gpu",
        vk::PhysicalDeviceType::DISCRETE_GPU => "discrete-gpu",
        vk::PhysicalDeviceType::VIRTUAL_GPU => "virtual-gpu",
        vk::PhysicalDeviceType::CPU => "cpu",
        _ => "other",
    }
}

/// Preference order used when no device index is given (lower is better).
pub(crate) fn device_type_rank(t: vk::PhysicalDeviceType) -> u32 {
    match t {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

/// `"1.3.230"` from a packed `VK_MAKE_API_VERSION` value.
pub(crate) fn version_string(v: u32) -> String {
    format!(
        "{}.{}.{}",
        vk::api_version_major(v),
        vk::api_version_minor(v),
        vk::api_version_patch(v)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn version_string_unpacks() {
        assert_eq!(version_string(vk::make_api_version(0, 1, 3, 230)), "1.3.230");
    }

    #[test]
    fn discrete_gpu_outranks_cpu() {
        assert!(
            device_type_rank(vk::PhysicalDeviceType::DISCRETE_GPU)
                < device_type_rank(vk::PhysicalDeviceType::INTEGRATED_GPU)
        );
        assert!(
            device_type_rank(vk::PhysicalDeviceType::VIRTUAL_GPU)
                < device_type_rank(vk::PhysicalDeviceType::CPU)
        );
        assert_eq!(device_type_name(vk::PhysicalDeviceType::CPU), "cpu");
    }

    #[test]
    fn float_formats_by_component_count() {
        assert_eq!(map_float_format(1), vk::Format::R32_SFLOAT);
        assert_eq!(map_float_format(3), vk::Format::R32G32B32_SFLOAT);
        assert_eq!(map_float_format(4), vk::Format::R32G32B32A32_SFLOAT);
    }

    #[test]
    fn address_and_blend_maps() {
        assert_eq!(
            map_address_mode(AddressMode::MirrorClampToEdge),
            vk::SamplerAddressMode::MIRROR_CLAMP_TO_EDGE
        );
        assert_eq!(
            map_blend_factor(BlendFactor::OneMinusSrcAlpha),
            vk::BlendFactor::ONE_MINUS_SRC_ALPHA
        );
        assert_eq!(
            map_blend_op(BlendOp::ReverseSubtract),
            vk::BlendOp::REVERSE_SUBTRACT
        );
        assert_eq!(
            map_border_color(BorderColor::OpaqueWhite),
            vk::BorderColor::FLOAT_OPAQUE_WHITE
        );
        let custom = BorderColor::Custom([255, 0, 51, 0]);
        assert_eq!(map_border_color(custom), vk::BorderColor::FLOAT_CUSTOM_EXT);
        assert_eq!(custom_border_color(custom), Some([1.0, 0.0, 0.2, 0.0]));
        assert_eq!(custom_border_color(BorderColor::OpaqueBlack), None);
        assert_eq!(
            map_mipmap_mode(MipmapMode::None, 3.0),
            (vk::SamplerMipmapMode::NEAREST, 0.0, 0.25)
        );
        assert_eq!(
            map_mipmap_mode(MipmapMode::Linear, 1.0),
            (vk::SamplerMipmapMode::LINEAR, 1.0, vk::LOD_CLAMP_NONE)
        );
    }
}
