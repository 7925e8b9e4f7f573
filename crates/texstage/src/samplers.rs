//! Each stage's binding as Vulkan texture data: the one mapping from a
//! `texstage_model::binding::StageBinding` (levels, kind, sampler state) to
//! [`vk::TextureData`].
//!
//! - A cube uploads as six layers of one face size per level (its levels
//!   hold the faces stacked); a 2D texture as one layer.
//! - POINT/LINEAR map to `NEAREST`/`LINEAR` (MAG and MIN apart),
//!   WRAP/MIRROR/CLAMP/BORDER to
//!   `REPEAT`/`MIRRORED_REPEAT`/`CLAMP_TO_EDGE`/`CLAMP_TO_BORDER`,
//!   MIRRORONCE to `MIRROR_CLAMP_TO_EDGE` where the device has it,
//!   BORDERCOLOR 0x00000000 / 0xFF000000 / 0xFFFFFFFF to the three core
//!   border colours and any other through `VK_EXT_custom_border_color`,
//!   MIPFILTER to the mipmap mode, MAXMIPLEVEL to `minLod`, and
//!   MIPMAPLODBIAS (the model's clamp, `texstage_model::sampler::MAX_LOD_BIAS`)
//!   to `mipLodBias`.
//!
//! What the device cannot do is a [`SamplerError`] naming the stage, the
//! state and the value. Which levels a stage samples, and how a bump
//! texture is decoded, is the model's (`texstage_model::binding`).

use texstage_model::binding::{StageBinding, TextureKind};
use texstage_model::sampler::{MipFilter, TextureAddress, TextureFilter, MAX_LOD_BIAS};
use texstage_model::setup::StateRef;
use texstage_vk as vk;

/// A sampler state the device cannot honour.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("stage {stage} {}: {message}", state.name)]
pub struct SamplerError {
    /// The stage.
    pub stage: usize,
    /// The state at fault, for locating it in the setup file.
    pub state: StateRef,
    /// What is wrong, with the value.
    pub message: String,
    /// How to fix it.
    pub help: String,
}

/// Optional device features and limits sampling may need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeviceCaps {
    /// `MIRROR_CLAMP_TO_EDGE` (D3DTADDRESS_MIRRORONCE).
    pub mirror_clamp_to_edge: bool,
    /// `VK_EXT_custom_border_color` (any other BORDERCOLOR).
    pub custom_border_color: bool,
    /// `maxSamplerLodBias`.
    pub max_lod_bias: f32,
}

impl Default for DeviceCaps {
    /// A device with neither feature and the limit Direct3D 9 needs (±15).
    fn default() -> Self {
        Self {
            mirror_clamp_to_edge: false,
            custom_border_color: false,
            max_lod_bias: MAX_LOD_BIAS,
        }
    }
}

impl DeviceCaps {
    /// What `ctx` supports.
    pub fn of(ctx: &vk::Context) -> Self {
        Self {
            mirror_clamp_to_edge: ctx.supports_mirror_clamp_to_edge(),
            custom_border_color: ctx.supports_custom_border_color(),
            max_lod_bias: ctx.device_info().limits.max_sampler_lod_bias,
        }
    }
}

fn filter(f: TextureFilter) -> vk::Filter {
    match f {
        TextureFilter::Point => vk::Filter::Nearest,
        TextureFilter::Linear => vk::Filter::Linear,
    }
}

/// The Vulkan texture of stage `stage`'s `binding` at descriptor
/// `slot`: its levels (`mips` holds the bytes of the levels below level 0,
/// [`mip_bytes`]), one layer of its face size per level for a 2D texture,
/// six for a cube, sampled as its state says.
pub fn texture_data<'a>(
    stage: usize,
    binding: &'a StageBinding,
    slot: u32,
    mips: &'a [&'a [u8]],
    caps: DeviceCaps,
) -> Result<vk::TextureData<'a>, SamplerError> {
    let s = binding.sampler();
    let image = binding.base();
    let [width, height] = binding.extent();
    let error = |name: &'static str, message: String, help: &str| SamplerError {
        stage,
        state: StateRef::stage(stage, name),
        message,
        help: help.to_string(),
    };
    let address = |mode: TextureAddress, name: &'static str| match mode {
        TextureAddress::Wrap => Ok(vk::AddressMode::Repeat),
        TextureAddress::Mirror => Ok(vk::AddressMode::MirroredRepeat),
        TextureAddress::Clamp => Ok(vk::AddressMode::ClampToEdge),
        TextureAddress::Border => Ok(vk::AddressMode::ClampToBorder),
        TextureAddress::MirrorOnce if caps.mirror_clamp_to_edge => Ok(vk::AddressMode::MirrorClampToEdge),
        TextureAddress::MirrorOnce => Err(error(
            name,
            "D3DTADDRESS_MIRRORONCE needs MIRROR_CLAMP_TO_EDGE, which this Vulkan device does not support"
                .into(),
            "use D3DTADDRESS_MIRROR or D3DTADDRESS_CLAMP, or a device with samplerMirrorClampToEdge",
        )),
    };
    let border = if s.uses_border() {
        match s.border_color {
            0x0000_0000 => vk::BorderColor::TransparentBlack,
            0xff00_0000 => vk::BorderColor::OpaqueBlack,
            0xffff_ffff => vk::BorderColor::OpaqueWhite,
            c if caps.custom_border_color => {
                let [a, r, g, b] = c.to_be_bytes();
                vk::BorderColor::Custom([r, g, b, a])
            }
            c => {
                return Err(error(
                    "BORDERCOLOR",
                    format!("border colour {c:#010x} needs VK_EXT_custom_border_color, which this Vulkan device does not support"),
                    "use 0x00000000, 0xff000000 or 0xffffffff (the core Vulkan border colours)",
                ))
            }
        }
    } else {
        vk::BorderColor::TransparentBlack
    };
    let mipmap_mode = match s.mip_filter {
        MipFilter::None => vk::MipmapMode::None,
        MipFilter::Point => vk::MipmapMode::Nearest,
        MipFilter::Linear => vk::MipmapMode::Linear,
    };
    let bias = s.lod_bias();
    if bias.abs() > caps.max_lod_bias {
        return Err(error(
            "MIPMAPLODBIAS",
            format!(
                "MIPMAPLODBIAS {bias} is beyond this Vulkan device's maxSamplerLodBias ({})",
                caps.max_lod_bias
            ),
            "use a smaller bias",
        ));
    }
    Ok(vk::TextureData {
        binding: slot,
        width,
        height,
        format: texel_format(image),
        rgba8: image.bytes(),
        mip_levels: mips,
        mag_filter: filter(s.mag_filter),
        min_filter: filter(s.min_filter),
        mipmap_mode,
        mip_lod_bias: bias,
        min_lod: s.max_mip_level.min(mips.len() as u32) as f32,
        address_u: address(s.address_u, "ADDRESSU")?,
        address_v: address(s.address_v, "ADDRESSV")?,
        border,
        cube: binding.kind() == TextureKind::Cube,
        cube_as_layers: false,
    })
}

/// How `image`'s texels are uploaded: 16-bit float for a float-stored
/// (signed or bump) image, 8-bit UNORM otherwise.
fn texel_format(image: &texstage_model::TextureImage) -> vk::TexelFormat {
    if image.is_float() {
        vk::TexelFormat::Rgba16Float
    } else {
        vk::TexelFormat::Rgba8Unorm
    }
}

/// The Vulkan texture of `binding` at descriptor `slot` for a shader that
/// reads its texels with `texelFetch` and filters and addresses them itself
/// (the exact tier, docs/tiers.md): level 0 only, the sampler NEAREST and
/// CLAMP (`texelFetch` ignores it), so no sampler state can be refused by
/// the device. A cube is viewed as a 2D array of its faces with
/// `cube_as_layers` (`texstage_shadergen::SamplerView::CubeLayers`).
pub fn fetched_texture_data(binding: &StageBinding, slot: u32, cube_as_layers: bool) -> vk::TextureData<'_> {
    let image = binding.base();
    let [width, height] = binding.extent();
    let cube = binding.kind() == TextureKind::Cube;
    vk::TextureData {
        binding: slot,
        width,
        height,
        format: texel_format(image),
        rgba8: image.bytes(),
        mip_levels: &[],
        mag_filter: vk::Filter::Nearest,
        min_filter: vk::Filter::Nearest,
        mipmap_mode: vk::MipmapMode::None,
        mip_lod_bias: 0.0,
        min_lod: 0.0,
        address_u: vk::AddressMode::ClampToEdge,
        address_v: vk::AddressMode::ClampToEdge,
        border: vk::BorderColor::TransparentBlack,
        cube,
        cube_as_layers: cube && cube_as_layers,
    }
}

/// The bytes of `binding`'s levels below level 0, as [`texture_data`] takes them.
pub fn mip_bytes(binding: &StageBinding) -> Vec<&[u8]> {
    binding.mips().iter().map(|l| l.bytes()).collect()
}

#[cfg(test)]
mod tests {
    use texstage_model::sampler::SamplerState;
    use texstage_model::texture::TextureImage;
    use texstage_model::StageSetup;

    use super::*;

    const ALL: DeviceCaps = DeviceCaps {
        mirror_clamp_to_edge: true,
        custom_border_color: true,
        max_lod_bias: 16.0,
    };

    /// Stage 1's binding of a 4×4 texture under sampler state `s`.
    fn binding(s: SamplerState, image: TextureImage, kind: TextureKind) -> StageBinding {
        let mut setup = StageSetup::default();
        setup.samplers[1] = s;
        StageBinding::new(&setup, 1, image, kind)
    }

    fn data(s: SamplerState, caps: DeviceCaps) -> Result<vk::TextureData<'static>, SamplerError> {
        // Leaked (a few bytes per call) so the borrowed data can be returned.
        let image = TextureImage::solid(4, 4, [1, 2, 3, 4]);
        let b: &'static StageBinding = Box::leak(Box::new(binding(s, image, TextureKind::Flat)));
        texture_data(1, b, 2, &[], caps)
    }

    #[test]
    fn direct3d_defaults_map_to_point_wrap_without_mips() {
        let t = data(SamplerState::default(), DeviceCaps::default()).unwrap();
        assert_eq!(
            (t.mag_filter, t.min_filter),
            (vk::Filter::Nearest, vk::Filter::Nearest)
        );
        assert_eq!(
            (t.address_u, t.address_v),
            (vk::AddressMode::Repeat, vk::AddressMode::Repeat)
        );
        assert_eq!((t.mipmap_mode, t.binding, t.width), (vk::MipmapMode::None, 2, 4));
    }

    #[test]
    fn a_cube_is_six_layers_of_its_face_size() {
        let cube = texstage_model::cube::CubeTexture::normalization(4).stacked();
        let b = binding(SamplerState::default(), cube, TextureKind::Cube);
        let t = texture_data(1, &b, 3, &[], DeviceCaps::default()).unwrap();
        assert_eq!(
            (t.width, t.height, t.cube, t.rgba8.len()),
            (4, 4, true, 6 * 4 * 4 * 4)
        );
    }

    #[test]
    fn border_colours_map_to_core_or_custom() {
        let border = |c: u32| SamplerState {
            address_u: TextureAddress::Border,
            border_color: c,
            ..SamplerState::default()
        };
        let b = |c: u32, caps| data(border(c), caps).map(|t| t.border);
        assert_eq!(b(0, DeviceCaps::default()), Ok(vk::BorderColor::TransparentBlack));
        assert_eq!(
            b(0xff00_0000, DeviceCaps::default()),
            Ok(vk::BorderColor::OpaqueBlack)
        );
        assert_eq!(
            b(0xffff_ffff, DeviceCaps::default()),
            Ok(vk::BorderColor::OpaqueWhite)
        );
        assert_eq!(
            b(0x80ff_4020, ALL),
            Ok(vk::BorderColor::Custom([0xff, 0x40, 0x20, 0x80]))
        );
        let e = b(0x80ff_4020, DeviceCaps::default()).unwrap_err();
        assert_eq!(e.state, StateRef::stage(1, "BORDERCOLOR"));
        assert!(e.to_string().contains("0x80ff4020"), "{e}");
        // Without a BORDER axis the colour is not read, so it needs nothing.
        let unused = SamplerState {
            border_color: 0x1234_5678,
            ..SamplerState::default()
        };
        assert!(data(unused, DeviceCaps::default()).is_ok());
    }

    #[test]
    fn mirror_once_needs_the_device_feature() {
        let s = SamplerState {
            address_v: TextureAddress::MirrorOnce,
            ..SamplerState::default()
        };
        assert_eq!(
            data(s, ALL).unwrap().address_v,
            vk::AddressMode::MirrorClampToEdge
        );
        let e = data(s, DeviceCaps::default()).unwrap_err();
        assert_eq!(e.state, StateRef::stage(1, "ADDRESSV"));
    }

    #[test]
    fn mips_map_to_the_mip_filter_min_lod_and_clamped_bias() {
        let s = SamplerState {
            mip_filter: MipFilter::Linear,
            max_mip_level: 7,
            mip_lod_bias: -40.0,
            ..SamplerState::default()
        };
        let b = binding(s, TextureImage::solid(8, 4, [9; 4]), TextureKind::Flat);
        let mips = mip_bytes(&b);
        assert_eq!(mips.len(), 3);
        let t = texture_data(1, &b, 1, &mips, DeviceCaps::default()).unwrap();
        assert_eq!(
            (t.mipmap_mode, t.min_lod, t.mip_lod_bias),
            (vk::MipmapMode::Linear, 3.0, -15.0)
        );
        assert_eq!(
            texstage_reference::SamplerState::from(b.sampler()).mip_filter,
            texstage_reference::MipFilter::Linear
        );
        let small = DeviceCaps {
            max_lod_bias: 2.0,
            ..DeviceCaps::default()
        };
        let e = texture_data(1, &b, 1, &mips, small).unwrap_err();
        assert_eq!(e.state, StateRef::stage(1, "MIPMAPLODBIAS"));
    }
}
