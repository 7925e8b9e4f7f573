//! The render target and the rasterisation convention a scene draws
//! under: its `D3DFORMAT` and the API whose pixel centres it follows.

use serde::Deserialize;

/// The API whose rasterisation conventions the scene follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Api {
    /// Direct3D 7: pixel centres at integer coordinates, as Direct3D 9.
    D3d7,
    /// Direct3D 8: as Direct3D 9.
    D3d8,
    /// Direct3D 9: pixel (x, y) is shaded at screen position (x, y).
    #[default]
    D3d9,
    /// Direct3D 10 and later: pixel centres at (x + 0.5, y + 0.5), as Vulkan.
    D3d10,
    /// Vulkan: pixel centres at (x + 0.5, y + 0.5).
    Vulkan,
}

/// The render target's `D3DFORMAT`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Default)]
pub enum TargetFormat {
    /// 8 bits per channel with alpha (`D3DFMT_A8R8G8B8`).
    #[default]
    A8R8G8B8,
    /// 8 bits per colour channel, no alpha: destination alpha reads 1.
    X8R8G8B8,
    /// 5-6-5 bits, no alpha.
    R5G6B5,
    /// 5-5-5 bits and 1 bit of alpha.
    A1R5G5B5,
    /// 5-5-5 bits, no alpha.
    X1R5G5B5,
}

impl TargetFormat {
    /// Bits of r, g, b, a the format stores (0: the channel reads as 1).
    pub fn bits(self) -> [u32; 4] {
        match self {
            TargetFormat::A8R8G8B8 => [8, 8, 8, 8],
            TargetFormat::X8R8G8B8 => [8, 8, 8, 0],
            TargetFormat::R5G6B5 => [5, 6, 5, 0],
            TargetFormat::A1R5G5B5 => [5, 5, 5, 1],
            TargetFormat::X1R5G5B5 => [5, 5, 5, 0],
        }
    }

    /// True when the format stores no alpha: what is written there is
    /// dropped and the destination alpha reads as 1.
    pub fn lacks_alpha(self) -> bool {
        self.bits()[3] == 0
    }

    /// A unit colour as the target stores it, read back as unit floats:
    /// each channel rounded to its bits (round to nearest), 1 where the
    /// format has no such channel.
    pub fn store(self, c: [f32; 4]) -> [f32; 4] {
        let bits = self.bits();
        std::array::from_fn(|i| {
            if bits[i] == 0 {
                return 1.0;
            }
            let max = ((1u32 << bits[i]) - 1) as f32;
            (c[i].clamp(0.0, 1.0) * max).round() / max
        })
    }
}

/// Where a pixel's sample point lies relative to its integer coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum PixelCentre {
    /// At (x + 0.5, y + 0.5): Vulkan, OpenGL, Direct3D 10+.
    #[default]
    HalfIntegers,
    /// At (x, y): Direct3D 9 and earlier ("Directly Mapping Texels to
    /// Pixels (Direct3D 9)", MSDN).
    Integers,
}

impl Api {
    /// The API's pixel-centre convention.
    pub fn pixel_centre(self) -> PixelCentre {
        match self {
            Api::D3d7 | Api::D3d8 | Api::D3d9 => PixelCentre::Integers,
            Api::D3d10 | Api::Vulkan => PixelCentre::HalfIntegers,
        }
    }
}
