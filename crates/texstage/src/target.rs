//! How a draw meets its render target: the primitive and pixel-centre
//! convention it is drawn with and the card's dither ([`DrawOptions`]), and the Direct3D target
//! format's Vulkan attachment ([`vk_target_format`]). What the format does
//! to the clear value and the render state is the model's
//! (`texstage_model::render_target`), shared with the reference.

use texstage_vk as vk;

/// How a draw assembles and samples its vertices, and what the target
/// holds before it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DrawOptions<'a> {
    /// Triangle list or strip.
    pub primitive: texstage_model::vertices::Primitive,
    /// Pixel-centre convention: the default, Vulkan's half-integer
    /// centres, is what the fullscreen-quad tests sample texel centres
    /// with; scenes use their `api`'s (Direct3D 9: integer centres).
    pub centre: texstage_model::scene::PixelCentre,
    /// The target's RGBA8 contents before the draw (a later pass); `None`
    /// clears to the clear colour.
    pub initial_rgba8: Option<&'a [u8]>,
    /// The target's levels before the draw, as an earlier exact-tier pass
    /// stored them ([`crate::Rendered::levels`]); an exact-tier draw reads
    /// them in place of [`DrawOptions::initial_rgba8`], which another tier
    /// reads in place of these.
    pub initial_levels: Option<&'a [u8]>,
    /// The render target's format.
    pub format: texstage_model::scene::TargetFormat,
    /// The card's ordered-dither pattern (its profile's `dither`); `None`,
    /// the default, draws undithered. It applies only where the setup's
    /// `D3DRS_DITHERENABLE` is TRUE and `format` has fewer than 8 bits in
    /// a colour channel (`texstage_shadergen::KeyDither::new`).
    pub dither: Option<&'a texstage_model::profile::DitherPattern>,
}

/// The Vulkan attachment format of a Direct3D target format: the X
/// formats share their A format's attachment, with alpha never written.
pub fn vk_target_format(format: texstage_model::scene::TargetFormat) -> vk::TargetFormat {
    use texstage_model::scene::TargetFormat as F;
    match format {
        F::A8R8G8B8 | F::X8R8G8B8 => vk::TargetFormat::Rgba8Unorm,
        F::R5G6B5 => vk::TargetFormat::R5G6B5Unorm,
        F::A1R5G5B5 | F::X1R5G5B5 => vk::TargetFormat::A1R5G5B5Unorm,
    }
}

impl DrawOptions<'_> {
    /// The viewport shift that gives `centre` on Vulkan: half a pixel
    /// towards +x, +y for Direct3D 9's integer centres, as DXVK corrects
    /// its D3D9 viewports (doitsujin/dxvk#1864, `d3d9_device.cpp`
    /// viewport "cf" offset; SPIRV-Cross#2291 recommends the same fix-up).
    pub fn viewport_offset(&self) -> [f32; 2] {
        match self.centre {
            texstage_model::scene::PixelCentre::HalfIntegers => [0.0, 0.0],
            texstage_model::scene::PixelCentre::Integers => [0.5, 0.5],
        }
    }

    /// The Vulkan topology of `primitive`.
    pub fn topology(&self) -> vk::Topology {
        match self.primitive {
            texstage_model::vertices::Primitive::TriangleList => vk::Topology::TriangleList,
            texstage_model::vertices::Primitive::TriangleStrip => vk::Topology::TriangleStrip,
        }
    }
}
