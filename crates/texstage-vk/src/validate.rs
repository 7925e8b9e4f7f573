//! Input validation, done before any Vulkan call (pure, unit-tested).
//!
//! Anything a caller can get wrong through the safe API is rejected here
//! as [`VkError::InvalidInput`] naming the field, so the driver never sees
//! it: sizes against the device limits, data lengths, attribute layouts,
//! binding sets, and the shaders' declared interface (via `spirv.rs`)
//! against the pipeline layout.

use crate::adapter::DeviceLimits;
use crate::error::{invalid, Result};
use crate::spirv::{ComponentType, ImageShape, Reflection, ResourceKind, EXEC_FRAGMENT, EXEC_VERTEX};
use crate::types::{
    AddressMode, BorderColor, ClearColor, DrawInputs, MipmapMode, PipelineDesc, TargetFormat, TextureData,
};

/// Binding numbers above this are refused: drivers size layouts by the
/// highest binding, and nothing here needs more.
pub(crate) const MAX_BINDING: u32 = 1023;

/// What `draw` needs to know about a pipeline's interface.
#[derive(Debug, Clone)]
pub(crate) struct Interface {
    pub(crate) name: String,
    /// Bytes per vertex, or 0 when there are no attributes.
    pub(crate) vertex_stride: u32,
    pub(crate) uniform_binding: Option<u32>,
    /// The shaders declare the block at `uniform_binding` as a read-only
    /// storage buffer (`buffer`) rather than a uniform block.
    pub(crate) uniform_is_storage: bool,
    pub(crate) sampler_bindings: Vec<u32>,
    /// The image each sampler binding's shader variable reads, where the
    /// fragment shader declares it.
    pub(crate) sampler_shapes: Vec<(u32, ImageShape)>,
    /// [`PipelineDesc::previous_target_binding`].
    pub(crate) previous_target_binding: Option<u32>,
    pub(crate) target_format: TargetFormat,
}

pub(crate) fn pipeline_desc(
    desc: &PipelineDesc<'_>,
    limits: &DeviceLimits,
    vs: &Reflection,
    fs: &Reflection,
) -> Result<Interface> {
    let name = desc.name;
    if !vs.has_entry_point(EXEC_VERTEX, "main") {
        return invalid(format!(
            "pipeline {name:?}: vertex_spirv has no Vertex entry point \"main\""
        ));
    }
    if !fs.has_entry_point(EXEC_FRAGMENT, "main") {
        return invalid(format!(
            "pipeline {name:?}: fragment_spirv has no Fragment entry point \"main\""
        ));
    }

    // Vertex layout.
    let attrs = desc.attributes;
    if !attrs.is_empty() {
        let stride = desc.vertex_stride;
        if stride == 0 || stride % 4 != 0 || stride > limits.max_vertex_input_binding_stride {
            return invalid(format!(
                "pipeline {name:?}: vertex_stride {stride} must be a non-zero multiple of 4 and <= {}",
                limits.max_vertex_input_binding_stride
            ));
        }
    }
    if attrs.len() as u64 > u64::from(limits.max_vertex_input_attributes) {
        return invalid(format!(
            "pipeline {name:?}: {} attributes exceed maxVertexInputAttributes {}",
            attrs.len(),
            limits.max_vertex_input_attributes
        ));
    }
    for (i, a) in attrs.iter().enumerate() {
        if !(1..=4).contains(&a.components) {
            return invalid(format!(
                "pipeline {name:?}: attribute {i} has {} components (1..=4)",
                a.components
            ));
        }
        if a.location >= limits.max_vertex_input_attributes {
            return invalid(format!(
                "pipeline {name:?}: attribute {i} location {} is beyond the device limit",
                a.location
            ));
        }
        if attrs[..i].iter().any(|b| b.location == a.location) {
            return invalid(format!(
                "pipeline {name:?}: location {} is used by two attributes",
                a.location
            ));
        }
        let end = u64::from(a.offset) + 4 * u64::from(a.components);
        if a.offset % 4 != 0
            || a.offset > limits.max_vertex_input_attribute_offset
            || end > u64::from(desc.vertex_stride)
        {
            return invalid(format!(
                "pipeline {name:?}: attribute {i} (offset {}, {} floats) must be 4-aligned and lie inside the {}-byte vertex",
                a.offset, a.components, desc.vertex_stride
            ));
        }
    }
    for loc in &vs.input_locations {
        if !attrs.iter().any(|a| a.location == *loc) {
            return invalid(format!(
                "pipeline {name:?}: the vertex shader reads location {loc}, which no attribute provides"
            ));
        }
    }
    for loc in &fs.input_locations {
        if !vs.output_locations.contains(loc) {
            return invalid(format!("pipeline {name:?}: the fragment shader reads location {loc}, which the vertex shader does not write"));
        }
    }

    // Layout bindings.
    let samplers = desc.sampler_bindings;
    let previous = desc.previous_target_binding;
    for (i, b) in samplers.iter().chain(previous.iter()).enumerate() {
        let earlier = samplers.iter().chain(previous.iter()).take(i);
        if earlier.clone().any(|e| e == b) || desc.uniform_binding == Some(*b) {
            return invalid(format!("pipeline {name:?}: binding {b} is declared twice"));
        }
    }
    for b in samplers
        .iter()
        .chain(desc.uniform_binding.iter())
        .chain(previous.iter())
    {
        if *b > MAX_BINDING {
            return invalid(format!("pipeline {name:?}: binding {b} is above {MAX_BINDING}"));
        }
    }
    let max_samplers = limits
        .max_per_stage_descriptor_samplers
        .min(limits.max_per_stage_descriptor_sampled_images);
    let sampler_count = samplers.len() + usize::from(previous.is_some());
    if sampler_count as u64 > u64::from(max_samplers) {
        return invalid(format!(
            "pipeline {name:?}: {sampler_count} samplers exceed the per-stage limit {max_samplers}"
        ));
    }

    // An integer target: no blending, a uint output; only it reads the previous target.
    let integer = desc.target_format.is_integer();
    if integer && desc.blend.is_some_and(|b| !b.is_replace()) {
        return invalid(format!(
            "pipeline {name:?}: an {:?} target cannot blend (Vulkan blends only float formats); \
             only a write mask (BlendState::REPLACE) applies",
            desc.target_format
        ));
    }
    if previous.is_some() && !integer {
        return invalid(format!(
            "pipeline {name:?}: previous_target_binding needs an Rgba8Uint target, not {:?}",
            desc.target_format
        ));
    }
    let wanted = if integer {
        ComponentType::Uint
    } else {
        ComponentType::Float
    };
    for &(loc, ty) in &fs.output_types {
        if loc == 0 && ty != wanted {
            return invalid(format!(
                "pipeline {name:?}: the fragment shader writes a {ty:?} colour at location 0, \
                 but the {:?} target takes {wanted:?}",
                desc.target_format
            ));
        }
    }

    // Shader resources against the layout.
    let mut buffer_kinds = Vec::new();
    for (stage, r) in [("vertex", vs), ("fragment", fs)] {
        if r.has_push_constants {
            return invalid(format!(
                "pipeline {name:?}: the {stage} shader uses push constants, which are not supported"
            ));
        }
        for res in &r.resources {
            let b = res.binding;
            let ok = res.set == 0
                && match &res.kind {
                    ResourceKind::UniformBuffer | ResourceKind::StorageBuffer => {
                        buffer_kinds.push(res.kind.clone());
                        desc.uniform_binding == Some(b)
                    }
                    ResourceKind::CombinedImageSampler => {
                        stage == "fragment" && (samplers.contains(&b) || previous == Some(b))
                    }
                    ResourceKind::Other(_) => false,
                };
            if !ok {
                let what = match &res.kind {
                    ResourceKind::UniformBuffer => "uniform buffer",
                    ResourceKind::StorageBuffer => "storage buffer",
                    ResourceKind::CombinedImageSampler => "combined image sampler",
                    ResourceKind::Other(s) => s,
                };
                return invalid(format!(
                    "pipeline {name:?}: the {stage} shader declares a {what} at set {} binding {b}, \
                     which the layout (uniform_binding {:?}, fragment sampler_bindings {:?}, \
                     previous_target_binding {previous:?}) does not provide",
                    res.set, desc.uniform_binding, samplers
                ));
            }
        }
    }
    let shape_at = |b: u32| {
        fs.resources
            .iter()
            .find(|r| r.set == 0 && r.binding == b)
            .and_then(|r| r.image)
    };
    if let Some(shape) = previous.and_then(shape_at) {
        if shape != ImageShape::UINT_FLAT {
            return invalid(format!(
                "pipeline {name:?}: the previous target at binding {} is an R8G8B8A8_UINT 2D image \
                 (usampler2D), but the fragment shader declares a {}",
                previous.unwrap_or_default(),
                shape.glsl()
            ));
        }
    }

    let uniform_is_storage = buffer_kinds.contains(&ResourceKind::StorageBuffer);
    if uniform_is_storage && buffer_kinds.contains(&ResourceKind::UniformBuffer) {
        return invalid(format!(
            "pipeline {name:?}: one shader declares binding {:?} a uniform block, the other a storage buffer",
            desc.uniform_binding
        ));
    }
    Ok(Interface {
        name: name.to_owned(),
        uniform_is_storage,
        vertex_stride: if attrs.is_empty() { 0 } else { desc.vertex_stride },
        uniform_binding: desc.uniform_binding,
        sampler_bindings: samplers.to_vec(),
        sampler_shapes: samplers
            .iter()
            .filter_map(|&b| shape_at(b).map(|s| (b, s)))
            .collect(),
        previous_target_binding: previous,
        target_format: desc.target_format,
    })
}

fn check_extent(what: &str, width: u32, height: u32, max_w: u32, max_h: u32) -> Result<()> {
    if width == 0 || height == 0 || width > max_w || height > max_h {
        return invalid(format!(
            "{what} is {width}x{height}; each side must be 1..={max_w}x{max_h}"
        ));
    }
    Ok(())
}

/// Checks `inputs` against the pipeline interface and the device.
/// Returns the readback size in bytes.
pub(crate) fn draw_inputs(
    iface: &Interface,
    inputs: &DrawInputs<'_>,
    limits: &DeviceLimits,
    mirror_clamp_to_edge: bool,
) -> Result<usize> {
    let max_w = limits.max_image_dimension_2d.min(limits.max_framebuffer_width);
    let max_h = limits.max_image_dimension_2d.min(limits.max_framebuffer_height);
    check_extent("the render target", inputs.width, inputs.height, max_w, max_h)?;
    let target_bytes = (inputs.width as usize)
        .checked_mul(inputs.height as usize)
        .and_then(|n| n.checked_mul(4))
        .ok_or_else(|| crate::VkError::InvalidInput("render target too large".into()))?;
    if inputs.frames == 0 {
        return invalid("frames must be at least 1");
    }
    match (iface.target_format.is_integer(), inputs.clear_color) {
        (true, ClearColor::Levels(l)) if l.iter().any(|&v| v > 255) => {
            return invalid(format!(
                "clear_color {l:?}: an Rgba8Uint target holds 0..=255 a channel"
            ))
        }
        (true, ClearColor::Unit(c)) => {
            return invalid(format!(
                "clear_color Unit({c:?}) for pipeline {:?}'s Rgba8Uint target; it takes ClearColor::Levels",
                iface.name
            ))
        }
        (false, ClearColor::Levels(l)) => {
            return invalid(format!(
                "clear_color Levels({l:?}) for pipeline {:?}'s {:?} target; it takes ClearColor::Unit",
                iface.name, iface.target_format
            ))
        }
        _ => {}
    }
    if let Some(initial) = inputs.initial_rgba8 {
        if initial.len() != target_bytes {
            return invalid(format!(
                "initial_rgba8 has {} bytes; a {}x{} target has {target_bytes}",
                initial.len(),
                inputs.width,
                inputs.height
            ));
        }
    }
    if inputs
        .viewport_offset
        .iter()
        .any(|v| !v.is_finite() || v.abs() > 1.0)
    {
        return invalid(format!(
            "viewport_offset {:?} must be finite and within one pixel",
            inputs.viewport_offset
        ));
    }
    if inputs.vertex_count == 0 {
        return invalid("vertex_count is 0");
    }
    if iface.vertex_stride > 0 {
        let needed = u64::from(inputs.vertex_count) * u64::from(iface.vertex_stride / 4);
        if (inputs.vertex_data.len() as u64) < needed {
            return invalid(format!(
                "vertex_data has {} floats; {} vertices of {} bytes need {needed}",
                inputs.vertex_data.len(),
                inputs.vertex_count,
                iface.vertex_stride
            ));
        }
    }

    match (iface.uniform_binding, inputs.uniform_data) {
        (Some(b), None) => {
            return invalid(format!(
                "pipeline {:?} has a uniform block at binding {b} but uniform_data is None",
                iface.name
            ))
        }
        (None, Some(_)) => {
            return invalid(format!(
                "pipeline {:?} has no uniform block but uniform_data is given",
                iface.name
            ))
        }
        (Some(_), Some(data)) => {
            if data.is_empty() || data.len() as u64 > u64::from(limits.max_uniform_buffer_range) {
                return invalid(format!(
                    "uniform_data has {} bytes; it must be 1..={} (maxUniformBufferRange)",
                    data.len(),
                    limits.max_uniform_buffer_range
                ));
            }
        }
        (None, None) => {}
    }

    for (i, t) in inputs.textures.iter().enumerate() {
        if !iface.sampler_bindings.contains(&t.binding) {
            return invalid(format!(
                "texture {i} is for binding {}, which is not one of the pipeline's sampler bindings {:?}",
                t.binding, iface.sampler_bindings
            ));
        }
        if inputs.textures[..i].iter().any(|u| u.binding == t.binding) {
            return invalid(format!("two textures are given for binding {}", t.binding));
        }
        let dim = limits.max_image_dimension_2d;
        check_extent(
            &format!("texture for binding {}", t.binding),
            t.width,
            t.height,
            dim,
            dim,
        )?;
        if t.cube && t.width != t.height {
            return invalid(format!(
                "cube texture for binding {} is {}x{}; cube faces are square",
                t.binding, t.width, t.height
            ));
        }
        let layers = if t.cube { 6 } else { 1 };
        let expected = layers * u64::from(t.width) * u64::from(t.height) * t.format.texel_bytes();
        if t.rgba8.len() as u64 != expected {
            return invalid(format!(
                "texture for binding {} is {}x{} {:?} but rgba8 has {} bytes (expected {expected})",
                t.binding,
                t.width,
                t.height,
                t.format,
                t.rgba8.len()
            ));
        }
        let view = match (t.cube, t.cube_as_layers) {
            (false, false) => ImageShape::FLAT,
            (true, false) => ImageShape::CUBE,
            (true, true) => ImageShape::LAYERS,
            (false, true) => {
                return invalid(format!(
                    "texture for binding {}: cube_as_layers without cube",
                    t.binding
                ))
            }
        };
        if let Some(&(_, shape)) = iface.sampler_shapes.iter().find(|(b, _)| *b == t.binding) {
            if shape != view {
                return invalid(format!(
                    "texture for binding {} is viewed as a {}, but the fragment shader declares a {}",
                    t.binding,
                    view.glsl(),
                    shape.glsl()
                ));
            }
        }
        let mirror_once = [t.address_u, t.address_v].contains(&AddressMode::MirrorClampToEdge);
        if mirror_once && !mirror_clamp_to_edge {
            return invalid(format!(
                "texture for binding {}: MirrorClampToEdge is not supported by this device",
                t.binding
            ));
        }
    }
    for b in &iface.sampler_bindings {
        if !inputs.textures.iter().any(|t| t.binding == *b) {
            return invalid(format!("no texture given for sampler binding {b}"));
        }
    }
    Ok(target_bytes)
}

/// Checks each texture's mip levels and sampler parameters against the
/// device: level count and sizes, `mipLodBias` within `maxSamplerLodBias`,
/// `min_lod` inside the chain, and custom border colours only where enabled.
pub(crate) fn texture_samplers(
    textures: &[TextureData<'_>],
    limits: &DeviceLimits,
    custom_border_color: bool,
) -> Result<()> {
    for t in textures {
        let b = t.binding;
        let full = 32 - t.width.max(t.height).max(1).leading_zeros();
        let levels = 1 + t.mip_levels.len() as u64;
        if levels > u64::from(full) {
            return invalid(format!(
                "texture for binding {b}: {levels} mip levels, but a {}x{} image has at most {full}",
                t.width, t.height
            ));
        }
        for (i, level) in t.mip_levels.iter().enumerate() {
            let shift = i as u32 + 1;
            let (w, h) = ((t.width >> shift).max(1), (t.height >> shift).max(1));
            let layers = if t.cube { 6 } else { 1 };
            let expected = layers * u64::from(w) * u64::from(h) * t.format.texel_bytes();
            if level.len() as u64 != expected {
                return invalid(format!(
                    "texture for binding {b}: mip level {shift} is {w}x{h} but has {} bytes (expected {expected})",
                    level.len()
                ));
            }
        }
        let max_bias = limits.max_sampler_lod_bias;
        if !t.mip_lod_bias.is_finite() || t.mip_lod_bias.abs() > max_bias {
            return invalid(format!(
                "texture for binding {b}: mip_lod_bias {} is outside ±{max_bias} (maxSamplerLodBias)",
                t.mip_lod_bias
            ));
        }
        let last = (levels - 1) as f32;
        if t.mipmap_mode != MipmapMode::None && !(0.0..=last).contains(&t.min_lod) {
            return invalid(format!(
                "texture for binding {b}: min_lod {} is outside its levels 0..={last}",
                t.min_lod
            ));
        }
        if let (BorderColor::Custom(c), false) = (t.border, custom_border_color) {
            return invalid(format!(
                "texture for binding {b}: border colour {c:?} needs VK_EXT_custom_border_color, \
                 which this device does not support (only transparent black, opaque black and opaque white)"
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
#[path = "validate_tests.rs"]
mod tests;
