//! One stage's sampler state: addressing, filtering, mipmapping.
//!
//! Direct3D 9 keeps these in `SetSamplerState` (`D3DSAMPLERSTATETYPE`);
//! DX7 and DX8 kept them in `SetTextureStageState` (`D3DTSS_ADDRESSU`,
//! `D3DTSS_MAGFILTER`, ...). In the fixed-function pipeline sampler `n` is
//! the one stage `n` samples with. Defaults, from the Direct3D 9
//! documentation of `D3DSAMPLERSTATETYPE`: ADDRESSU/V/W = `D3DTADDRESS_WRAP`,
//! BORDERCOLOR = 0x00000000, MAGFILTER = MINFILTER = `D3DTEXF_POINT`,
//! MIPFILTER = `D3DTEXF_NONE`, MIPMAPLODBIAS = 0.0, MAXMIPLEVEL = 0,
//! MAXANISOTROPY = 1.
//!
//! Only what texstage renders is representable: the anisotropic, cubic and
//! quad filters are read as [`TextureFilter::Linear`] by the parser, with a
//! warning. Mip levels are not stored with the texture: when MIPFILTER is
//! not NONE, texstage builds a box-filtered chain from the image
//! ([`crate::texture::mip_chain`]); with NONE only the image itself is
//! used and MAXMIPLEVEL has no effect.

/// A `D3DTEXTUREADDRESS` mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum TextureAddress {
    /// `D3DTADDRESS_WRAP` (1): repeat (the default).
    #[default]
    Wrap = 1,
    /// `D3DTADDRESS_MIRROR` (2): repeat, every other copy mirrored.
    Mirror = 2,
    /// `D3DTADDRESS_CLAMP` (3): clamp to the edge texels.
    Clamp = 3,
    /// `D3DTADDRESS_BORDER` (4): outside the texture reads BORDERCOLOR.
    Border = 4,
    /// `D3DTADDRESS_MIRRORONCE` (5): mirror once about 0, then clamp.
    MirrorOnce = 5,
}

impl TextureAddress {
    /// Every mode, in code order.
    pub const ALL: &'static [TextureAddress] = &[
        TextureAddress::Wrap,
        TextureAddress::Mirror,
        TextureAddress::Clamp,
        TextureAddress::Border,
        TextureAddress::MirrorOnce,
    ];

    /// The `D3DTADDRESS_*` code.
    pub fn code(self) -> u32 {
        self as u32
    }

    /// The mode for a `D3DTADDRESS_*` code.
    pub fn from_code(code: u32) -> Option<Self> {
        Self::ALL.iter().copied().find(|a| a.code() == code)
    }

    /// The name after `D3DTADDRESS_`, e.g. `"MIRRORONCE"`.
    pub fn d3d_name(self) -> &'static str {
        match self {
            TextureAddress::Wrap => "WRAP",
            TextureAddress::Mirror => "MIRROR",
            TextureAddress::Clamp => "CLAMP",
            TextureAddress::Border => "BORDER",
            TextureAddress::MirrorOnce => "MIRRORONCE",
        }
    }

    /// The mode named `name`, with or without `D3DTADDRESS_`, any case.
    pub fn from_name(name: &str) -> Option<Self> {
        let upper = name.to_ascii_uppercase();
        let bare = upper.strip_prefix("D3DTADDRESS_").unwrap_or(&upper);
        Self::ALL.iter().copied().find(|a| a.d3d_name() == bare)
    }
}

/// A magnification or minification filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum TextureFilter {
    /// `D3DTEXF_POINT` (1; DX7 `D3DTFG_POINT`/`D3DTFN_POINT`): nearest texel (the default).
    #[default]
    Point,
    /// `D3DTEXF_LINEAR` (2; DX7 `D3DTFG_LINEAR`/`D3DTFN_LINEAR`): bilinear.
    Linear,
}

impl TextureFilter {
    /// The `D3DTEXF_*` code.
    pub fn code(self) -> u32 {
        match self {
            TextureFilter::Point => 1,
            TextureFilter::Linear => 2,
        }
    }
}

/// A mip filter (`D3DSAMP_MIPFILTER`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum MipFilter {
    /// `D3DTEXF_NONE` (0; DX7 `D3DTFP_NONE` = 1): no mipmapping (the default).
    #[default]
    None,
    /// `D3DTEXF_POINT` (1; DX7 `D3DTFP_POINT` = 2): the nearest level.
    Point,
    /// `D3DTEXF_LINEAR` (2; DX7 `D3DTFP_LINEAR` = 3): blend the two nearest levels.
    Linear,
}

impl MipFilter {
    /// The `D3DTEXF_*` code.
    pub fn code(self) -> u32 {
        match self {
            MipFilter::None => 0,
            MipFilter::Point => 1,
            MipFilter::Linear => 2,
        }
    }
}

/// The largest `D3DSAMP_MIPMAPLODBIAS` magnitude honoured (Direct3D 9's
/// mip limits, DXVK's clamp): the GPU sampler mapping and the CPU
/// reference's level of detail both clamp to it.
pub const MAX_LOD_BIAS: f32 = 15.0;

/// `bias` as the device uses it: clamped to ±[`MAX_LOD_BIAS`]; a
/// non-finite bias (which neither API defines) reads as 0.
pub fn clamp_lod_bias(bias: f32) -> f32 {
    if bias.is_finite() {
        bias.clamp(-MAX_LOD_BIAS, MAX_LOD_BIAS)
    } else {
        0.0
    }
}

/// One stage's sampler state, with Direct3D 9's defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplerState {
    /// `D3DSAMP_ADDRESSU`.
    pub address_u: TextureAddress,
    /// `D3DSAMP_ADDRESSV`.
    pub address_v: TextureAddress,
    /// `D3DSAMP_ADDRESSW` (kept; 2D textures do not read it).
    pub address_w: TextureAddress,
    /// `D3DSAMP_BORDERCOLOR`, a `D3DCOLOR` (0xAARRGGBB).
    pub border_color: u32,
    /// `D3DSAMP_MAGFILTER`.
    pub mag_filter: TextureFilter,
    /// `D3DSAMP_MINFILTER`.
    pub min_filter: TextureFilter,
    /// `D3DSAMP_MIPFILTER`.
    pub mip_filter: MipFilter,
    /// `D3DSAMP_MIPMAPLODBIAS`, added to the computed level of detail.
    pub mip_lod_bias: f32,
    /// `D3DSAMP_MAXMIPLEVEL`: the index of the largest (most detailed)
    /// level used; 0 is the full-size image.
    pub max_mip_level: u32,
    /// `D3DSAMP_MAXANISOTROPY` (kept; anisotropic filtering is read as linear).
    pub max_anisotropy: u32,
}

impl Default for SamplerState {
    fn default() -> Self {
        Self {
            address_u: TextureAddress::Wrap,
            address_v: TextureAddress::Wrap,
            address_w: TextureAddress::Wrap,
            border_color: 0,
            mag_filter: TextureFilter::Point,
            min_filter: TextureFilter::Point,
            mip_filter: MipFilter::None,
            mip_lod_bias: 0.0,
            max_mip_level: 0,
            max_anisotropy: 1,
        }
    }
}

impl SamplerState {
    /// True when either axis reads the border colour.
    pub fn uses_border(&self) -> bool {
        self.address_u == TextureAddress::Border || self.address_v == TextureAddress::Border
    }

    /// `D3DSAMP_MIPMAPLODBIAS` as the device uses it ([`clamp_lod_bias`]).
    pub fn lod_bias(&self) -> f32 {
        clamp_lod_bias(self.mip_lod_bias)
    }

    /// True when the stage samples a mip chain (MIPFILTER is POINT or LINEAR).
    pub fn uses_mips(&self) -> bool {
        self.mip_filter != MipFilter::None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_direct3d_9() {
        let s = SamplerState::default();
        assert_eq!(s.address_u.code(), 1);
        assert_eq!(s.mag_filter.code(), 1);
        assert_eq!(s.min_filter.code(), 1);
        assert_eq!(s.mip_filter.code(), 0);
        assert_eq!((s.border_color, s.max_mip_level, s.max_anisotropy), (0, 0, 1));
        assert_eq!(s.mip_lod_bias, 0.0);
        assert!(!s.uses_border() && !s.uses_mips());
    }

    #[test]
    fn address_codes_round_trip_through_names() {
        for &a in TextureAddress::ALL {
            assert_eq!(TextureAddress::from_code(a.code()), Some(a));
            assert_eq!(TextureAddress::from_name(a.d3d_name()), Some(a));
            let prefixed = format!("d3dtaddress_{}", a.d3d_name().to_lowercase());
            assert_eq!(TextureAddress::from_name(&prefixed), Some(a));
        }
        assert_eq!(TextureAddress::from_code(0), None);
        assert_eq!(TextureAddress::from_code(6), None);
        assert_eq!(TextureAddress::MirrorOnce.code(), 5);
    }
}
