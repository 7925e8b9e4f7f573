//! Each stage's sampler state, for the GPU and for the reference.
//!
//! - [`texture_data`] maps a stage's `texstage_model::sampler::SamplerState`
//!   to Vulkan sampler parameters: POINT/LINEAR to `NEAREST`/`LINEAR`
//!   (MAG and MIN apart), WRAP/MIRROR/CLAMP/BORDER to
//!   `REPEAT`/`MIRRORED_REPEAT`/`CLAMP_TO_EDGE`/`CLAMP_TO_BORDER`,
//!   MIRRORONCE to `MIRROR_CLAMP_TO_EDGE` where the device has it,
//!   BORDERCOLOR 0x00000000 / 0xFF000000 / 0xFFFFFFFF to the three core
//!   border colours and any other through `VK_EXT_custom_border_color`,
//!   MIPFILTER to the mipmap mode, MAXMIPLEVEL to `minLod`, and
//!   MIPMAPLODBIAS (clamped to ±15, Direct3D 9's mip limit) to `mipLodBias`.
//!   What the device cannot do is a [`SamplerError`] naming the stage, the
//!   state and the value.
//! - [`mip_levels`]: with MIPFILTER POINT or LINEAR a stage samples the
//!   box-filtered chain of `texstage_model::texture::mip_levels` (a bump
//!   stage's [`stage_image`] is float-stored, so its du/dv average as
//!   signed values); with NONE, only the image.
//! - [`reference_chain`] and [`reference_samplers`] give the reference the
//!   same levels and states.

use texstage_model::sampler::{MipFilter, SamplerState, TextureAddress, TextureFilter};
use texstage_model::scene_texture::TextureSource;
use texstage_model::setup::StateRef;
use texstage_model::texture::{self, TextureImage};
use texstage_model::{StageSetup, TextureOp, MAX_STAGES};
use texstage_reference::lod::MAX_LOD_BIAS;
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

fn is_bump_stage(setup: &StageSetup, stage: usize) -> bool {
    setup
        .stages
        .get(stage)
        .is_some_and(|s| matches!(s.color.op, TextureOp::BumpEnvMap | TextureOp::BumpEnvMapLuminance))
}

fn sampler(setup: &StageSetup, stage: usize) -> SamplerState {
    setup.samplers.get(stage).copied().unwrap_or_default()
}

/// The image stage `stage` samples: a bump stage's RGBA8 texture of no
/// declared format decoded at load as `X8L8V8U8`-like signed du/dv and
/// unsigned L ([`TextureImage::bump_decoded`], float-stored so the GPU
/// filters the signed values); any other image as it is.
pub fn stage_image(setup: &StageSetup, stage: usize, image: &TextureImage) -> TextureImage {
    if is_bump_stage(setup, stage) {
        image.bump_decoded()
    } else {
        image.clone()
    }
}

/// A scene texture as bump stage `stage` reads it, before [`stage_image`]:
/// a texture in a named unsigned format is read as the unsigned values it
/// holds (du, dv in 0..1, as Direct3D reads unsigned data; BUMPENVMAP
/// over such formats failed ValidateDevice on most cards), so it is
/// float-stored here and [`stage_image`] leaves it alone. Signed formats
/// are float already; a PNG of no named format keeps the `X8L8V8U8`-like
/// reading; any other stage gets `image` unchanged.
pub fn bump_view(
    setup: &StageSetup,
    stage: usize,
    source: &TextureSource,
    image: TextureImage,
) -> TextureImage {
    let named_unsigned = match source {
        TextureSource::File { format, .. } => format.is_some_and(|f| !f.is_signed()),
        TextureSource::Inline { format, .. } => !format.is_signed(),
        TextureSource::Cube(_) => false,
    };
    if !is_bump_stage(setup, stage) || !named_unsigned || image.is_float() {
        return image;
    }
    let texels: Vec<[f32; 4]> = image
        .rgba8
        .chunks_exact(4)
        .map(|t| [0, 1, 2, 3].map(|c| f32::from(t[c]) / 255.0))
        .collect();
    TextureImage::from_f32(image.width, image.height, &texels)
}

/// The mip levels below `image` (already [`stage_image`]) that stage
/// `stage` samples: none unless its MIPFILTER is POINT or LINEAR.
pub fn mip_levels(setup: &StageSetup, stage: usize, image: &TextureImage) -> Vec<TextureImage> {
    if !sampler(setup, stage).uses_mips() {
        return Vec::new();
    }
    texture::mip_levels(image)
}

/// The [`stage_image`] of `image` and its [`mip_levels`] stage `stage`
/// samples, level 0 first: what the GPU uploads and what
/// `texstage_reference::evaluate_pixel_lod` samples.
pub fn reference_chain(setup: &StageSetup, stage: usize, image: &TextureImage) -> Vec<TextureImage> {
    let base = stage_image(setup, stage, image);
    let mut chain = vec![base];
    chain.extend(mip_levels(setup, stage, &chain[0]));
    chain
}

/// A cube stage's chain, level 0 (six stacked faces) first, then with
/// MIPFILTER POINT or LINEAR the per-face box-filtered levels of
/// `texstage_model::cube::cube_mip_levels`: what the GPU uploads (all
/// levels × six layers) and the reference samples.
pub fn cube_chain(setup: &StageSetup, stage: usize, stacked: &TextureImage) -> Vec<TextureImage> {
    let mut chain = vec![stacked.clone()];
    if sampler(setup, stage).uses_mips() {
        chain.extend(texstage_model::cube::cube_mip_levels(stacked));
    }
    chain
}

/// Every stage's sampler state as the reference reads it.
pub fn reference_samplers(setup: &StageSetup) -> [texstage_reference::SamplerState; MAX_STAGES] {
    std::array::from_fn(|i| texstage_reference::SamplerState::from(&sampler(setup, i)))
}

fn filter(f: TextureFilter) -> vk::Filter {
    match f {
        TextureFilter::Point => vk::Filter::Nearest,
        TextureFilter::Linear => vk::Filter::Linear,
    }
}

/// The Vulkan texture for stage `stage`: `image` with `levels` (its
/// [`mip_levels`]' bytes) at `binding`, sampled as the stage's state says.
pub fn texture_data<'a>(
    setup: &StageSetup,
    stage: usize,
    binding: u32,
    image: &'a TextureImage,
    levels: &'a [&'a [u8]],
    caps: DeviceCaps,
) -> Result<vk::TextureData<'a>, SamplerError> {
    let s = sampler(setup, stage);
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
    let bias = if s.mip_lod_bias.is_finite() {
        s.mip_lod_bias.clamp(-MAX_LOD_BIAS, MAX_LOD_BIAS)
    } else {
        0.0
    };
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
        binding,
        width: image.width,
        height: image.height,
        format: if image.is_float() {
            vk::TexelFormat::Rgba16Float
        } else {
            vk::TexelFormat::Rgba8Unorm
        },
        rgba8: image.bytes(),
        mip_levels: levels,
        mag_filter: filter(s.mag_filter),
        min_filter: filter(s.min_filter),
        mipmap_mode,
        mip_lod_bias: bias,
        min_lod: s.max_mip_level.min(levels.len() as u32) as f32,
        address_u: address(s.address_u, "ADDRESSU")?,
        address_v: address(s.address_v, "ADDRESSV")?,
        border,
        cube: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: DeviceCaps = DeviceCaps {
        mirror_clamp_to_edge: true,
        custom_border_color: true,
        max_lod_bias: 16.0,
    };

    fn data(s: SamplerState, caps: DeviceCaps) -> Result<vk::TextureData<'static>, SamplerError> {
        static IMAGE: std::sync::OnceLock<TextureImage> = std::sync::OnceLock::new();
        let image = IMAGE.get_or_init(|| TextureImage::solid(4, 4, [1, 2, 3, 4]));
        let mut setup = StageSetup::default();
        setup.samplers[1] = s;
        texture_data(&setup, 1, 2, image, &[], caps)
    }

    #[test]
    fn cube_chains_have_face_mips_only_when_the_stage_mipmaps() {
        let mut setup = StageSetup::default();
        let cube = texstage_model::cube::CubeTexture::normalization(4).stacked();
        assert_eq!(cube_chain(&setup, 2, &cube).len(), 1);
        setup.samplers[2].mip_filter = MipFilter::Point;
        let heights: Vec<u32> = cube_chain(&setup, 2, &cube).iter().map(|l| l.height).collect();
        assert_eq!(heights, [24, 12, 6]);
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
    fn mips_follow_the_mip_filter() {
        let mut setup = StageSetup::default();
        let image = TextureImage::solid(8, 4, [9; 4]);
        assert!(mip_levels(&setup, 0, &image).is_empty());
        setup.samplers[0].mip_filter = MipFilter::Linear;
        setup.samplers[0].max_mip_level = 7;
        setup.samplers[0].mip_lod_bias = -40.0;
        let levels = mip_levels(&setup, 0, &image);
        assert_eq!(levels.len(), 3);
        assert_eq!(reference_chain(&setup, 0, &image).len(), 4);
        let bytes: Vec<&[u8]> = levels.iter().map(|l| l.bytes()).collect();
        let t = texture_data(&setup, 0, 1, &image, &bytes, DeviceCaps::default()).unwrap();
        assert_eq!(
            (t.mipmap_mode, t.min_lod, t.mip_lod_bias),
            (vk::MipmapMode::Linear, 3.0, -15.0)
        );
        assert_eq!(
            reference_samplers(&setup)[0].mip_filter,
            texstage_reference::MipFilter::Linear
        );
        let small = DeviceCaps {
            max_lod_bias: 2.0,
            ..DeviceCaps::default()
        };
        let e = texture_data(&setup, 0, 1, &image, &bytes, small).unwrap_err();
        assert_eq!(e.state, StateRef::stage(0, "MIPMAPLODBIAS"));
    }
}
