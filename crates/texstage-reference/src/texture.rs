//! Texture sampling with normalised coordinates, the way Direct3D 9 and
//! Vulkan define it.
//!
//! - Texel `i` of an axis of `n` texels has its centre at `(i + 0.5) / n`.
//! - [`Filter::Point`] takes texel `floor(u·n)` (Vulkan spec, "Texel
//!   Selection", `VK_FILTER_NEAREST`; D3D `D3DTEXF_POINT`).
//! - [`Filter::Linear`] takes the four texels around `u·n − 0.5` with the
//!   weights `frac(u·n − 0.5)` (Vulkan `VK_FILTER_LINEAR`; D3D
//!   `D3DTEXF_LINEAR`); the address mode is applied to each integer texel
//!   index separately, so `Wrap` at `u = 0` mixes the last and first texel.
//! - Non-finite coordinates (NaN, ±∞) are read as 0: neither API defines
//!   them, and the oracle must not panic.
//!
//! Coordinates are computed in `f64`: the reference is the ideal sampler,
//! the GPU's 8-bit sub-texel weights are inside the comparison tolerance.
//!
//! Which filter applies (MAG or MIN) and which mip levels are read depend
//! on the level of detail, computed in [`crate::lod`] from the coordinates'
//! screen-space derivatives. [`sample`] and [`sample_decoded`] have no
//! derivatives: they read level 0 with the MAG filter.

use texstage_model::TextureImage;

/// Minification/magnification filter (`D3DSAMP_MAGFILTER`/`MINFILTER`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Filter {
    /// `D3DTEXF_POINT` / `VK_FILTER_NEAREST` (Direct3D's default).
    #[default]
    Point,
    /// `D3DTEXF_LINEAR` / `VK_FILTER_LINEAR` (bilinear).
    Linear,
}

/// Mip filter (`D3DSAMP_MIPFILTER`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MipFilter {
    /// `D3DTEXF_NONE`: level 0 only (Direct3D's default).
    #[default]
    None,
    /// `D3DTEXF_POINT` / `VK_SAMPLER_MIPMAP_MODE_NEAREST`.
    Point,
    /// `D3DTEXF_LINEAR` / `VK_SAMPLER_MIPMAP_MODE_LINEAR` (trilinear with linear filters).
    Linear,
}

/// Texture addressing mode of one axis (`D3DTEXTUREADDRESS`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Address {
    /// `D3DTADDRESS_WRAP` / `VK_SAMPLER_ADDRESS_MODE_REPEAT` (D3D's default).
    #[default]
    Wrap,
    /// `D3DTADDRESS_MIRROR` / `MIRRORED_REPEAT`.
    Mirror,
    /// `D3DTADDRESS_CLAMP` / `CLAMP_TO_EDGE`.
    Clamp,
    /// `D3DTADDRESS_BORDER` / `CLAMP_TO_BORDER`, with the border colour as
    /// 8-bit `[r, g, b, a]` (`D3DSAMP_BORDERCOLOR`). A tap outside the image
    /// on this axis reads the border colour; when both axes are `Border` and
    /// both are outside, the U axis's colour is used.
    Border([u8; 4]),
    /// `D3DTADDRESS_MIRRORONCE` / `MIRROR_CLAMP_TO_EDGE`: mirror once about
    /// 0, then clamp.
    MirrorOnce,
}

/// One stage's sampler state; the default is Direct3D's (point, wrap, no mips).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SamplerState {
    /// `D3DSAMP_MAGFILTER`: the filter when the level of detail is ≤ 0.
    pub mag_filter: Filter,
    /// `D3DSAMP_MINFILTER`: the filter when the level of detail is > 0.
    pub min_filter: Filter,
    /// `D3DSAMP_MIPFILTER`.
    pub mip_filter: MipFilter,
    /// `D3DSAMP_ADDRESSU` (default [`Address::Wrap`]).
    pub address_u: Address,
    /// `D3DSAMP_ADDRESSV` (default [`Address::Wrap`]).
    pub address_v: Address,
    /// `D3DSAMP_MIPMAPLODBIAS` (clamped to ±15 when used, as Direct3D 9's mip limits are).
    pub lod_bias: f32,
    /// `D3DSAMP_MAXMIPLEVEL`: the lowest level of detail used when mipmapping.
    pub max_mip_level: u32,
}

impl From<&texstage_model::sampler::SamplerState> for SamplerState {
    /// The reference's view of a stage's model sampler state; the
    /// BORDERCOLOR `D3DCOLOR` becomes the border texel of `Border` axes.
    fn from(s: &texstage_model::sampler::SamplerState) -> Self {
        use texstage_model::sampler::{MipFilter as M, TextureAddress as A, TextureFilter as F};
        let [a, r, g, b] = s.border_color.to_be_bytes();
        let address = |mode: A| match mode {
            A::Wrap => Address::Wrap,
            A::Mirror => Address::Mirror,
            A::Clamp => Address::Clamp,
            A::Border => Address::Border([r, g, b, a]),
            A::MirrorOnce => Address::MirrorOnce,
        };
        let filter = |f: F| match f {
            F::Point => Filter::Point,
            F::Linear => Filter::Linear,
        };
        Self {
            mag_filter: filter(s.mag_filter),
            min_filter: filter(s.min_filter),
            mip_filter: match s.mip_filter {
                M::None => MipFilter::None,
                M::Point => MipFilter::Point,
                M::Linear => MipFilter::Linear,
            },
            address_u: address(s.address_u),
            address_v: address(s.address_v),
            lod_bias: s.mip_lod_bias,
            max_mip_level: s.max_mip_level,
        }
    }
}

/// Why a texture image cannot be sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MalformedTexture {
    /// Width claimed by the image.
    pub width: u32,
    /// Height claimed by the image.
    pub height: u32,
    /// Bytes actually present.
    pub bytes: usize,
}

/// Checks that `image` has a non-zero size and exactly `width·height·4`
/// bytes (RGBA8) or `width·height·8` (float-stored RGBA16F).
pub fn check_image(image: &TextureImage) -> Result<(), MalformedTexture> {
    let texel_bytes = if image.is_float() { 8 } else { 4 };
    let expected = (image.width as usize)
        .checked_mul(image.height as usize)
        .and_then(|n| n.checked_mul(texel_bytes));
    if image.width == 0 || image.height == 0 || expected != Some(image.bytes().len()) {
        return Err(MalformedTexture {
            width: image.width,
            height: image.height,
            bytes: image.bytes().len(),
        });
    }
    Ok(())
}

/// Decodes an 8-bit texel as unsigned unit floats (value / 255), the way
/// `VK_FORMAT_R8G8B8A8_UNORM` and `D3DFMT_A8R8G8B8` read.
pub fn decode_unorm(texel: [u8; 4]) -> [f32; 4] {
    texel.map(|c| f32::from(c) / 255.0)
}

/// Decodes a byte as a signed 8-bit two's-complement value / 127, clamped
/// to [−1, 1]: Vulkan's SNORM rule, which is how D3D's `V8U8` bump format
/// reads (docs/sources.md d.13: V8U8 maps to SNORM).
pub fn decode_snorm8(byte: u8) -> f32 {
    (f32::from(byte as i8) / 127.0).max(-1.0)
}

/// Decodes a texel of a bump-map stage: R = du and G = dv signed
/// ([`decode_snorm8`]), B = luminance and A unsigned. This is `V8U8` plus
/// the unsigned L of `X8L8V8U8` (docs/sources.md d.13) stored in RGBA8.
/// The sampler itself no longer uses it (bump textures are decoded at
/// load, `TextureImage::bump_decoded`); kept as the per-texel rule.
pub fn decode_bump(texel: [u8; 4]) -> [f32; 4] {
    [
        decode_snorm8(texel[0]),
        decode_snorm8(texel[1]),
        f32::from(texel[2]) / 255.0,
        f32::from(texel[3]) / 255.0,
    ]
}

/// Samples level 0 of `image` at normalised (u, v) with the MAG filter,
/// decoding texels as unsigned unit floats. Never panics: texel data
/// missing from a malformed image reads as 0 (use [`check_image`] to
/// reject such images first).
pub fn sample(image: &TextureImage, sampler: &SamplerState, u: f32, v: f32) -> [f32; 4] {
    sample_decoded(image, sampler, u, v, decode_unorm)
}

/// [`sample`] with a custom texel decoding of RGBA8 texels. Filtering
/// happens on decoded values; the border colour goes through the same
/// decoding. A float-stored image (signed formats, bump textures) is read
/// as its f16 values, whatever `decode` says: the signed values are what
/// gets filtered, as Vulkan SNORM/float formats do.
pub fn sample_decoded(
    image: &TextureImage,
    sampler: &SamplerState,
    u: f32,
    v: f32,
    decode: impl Fn([u8; 4]) -> [f32; 4],
) -> [f32; 4] {
    filtered(image, sampler, sampler.mag_filter, u, v, &decode)
}

/// One level sampled with `filter` (the sampler's addressing).
pub(crate) fn filtered(
    image: &TextureImage,
    sampler: &SamplerState,
    filter: Filter,
    u: f32,
    v: f32,
    decode: &impl Fn([u8; 4]) -> [f32; 4],
) -> [f32; 4] {
    let (w, h) = (i64::from(image.width), i64::from(image.height));
    if w == 0 || h == 0 {
        return [0.0; 4];
    }
    let x = finite_or_zero(u) * w as f64;
    let y = finite_or_zero(v) * h as f64;
    let fetch = |i: i64, j: i64| -> [f64; 4] {
        let tu = resolve(sampler.address_u, i, w);
        let tv = resolve(sampler.address_v, j, h);
        let texel = match (tu, tv) {
            (Ok(i), Ok(j)) if image.is_float() => {
                let (i, j) = (u32::try_from(i).unwrap_or(0), u32::try_from(j).unwrap_or(0));
                return image.texel_f32(i, j).unwrap_or([0.0; 4]).map(f64::from);
            }
            (Ok(i), Ok(j)) => fetch_texel(image, i, j),
            (Err(border), _) | (_, Err(border)) => border,
        };
        decode(texel).map(f64::from)
    };
    let out = match filter {
        Filter::Point => fetch(to_index(x.floor()), to_index(y.floor())),
        Filter::Linear => {
            let (xs, ys) = (x - 0.5, y - 0.5);
            let (x0, y0) = (xs.floor(), ys.floor());
            let (a, b) = (xs - x0, ys - y0);
            let (i0, j0) = (to_index(x0), to_index(y0));
            let (i1, j1) = (i0 + 1, j0 + 1);
            let (t00, t10, t01, t11) = (fetch(i0, j0), fetch(i1, j0), fetch(i0, j1), fetch(i1, j1));
            std::array::from_fn(|c| {
                let top = t00[c] * (1.0 - a) + t10[c] * a;
                let bottom = t01[c] * (1.0 - a) + t11[c] * a;
                top * (1.0 - b) + bottom * b
            })
        }
    };
    out.map(|c| c as f32)
}

/// A coordinate as the float tiers sample it (docs/extremes.md, "Large
/// texture coordinates"; the GPU's `ts_coord` in shaders/texstage_fast.glsl
/// states the same rule): NaN, ±Inf and denormals read 0 (Vulkan lets a
/// driver flush denormals), and the value is clamped to [−2048, 2048], the
/// repeat range texstage defines (a card's `D3DCAPS9.MaxTextureRepeat`).
fn finite_or_zero(c: f32) -> f64 {
    if !c.is_finite() || c.abs() < f32::MIN_POSITIVE {
        return 0.0;
    }
    f64::from(c.clamp(-MAX_REPEAT, MAX_REPEAT))
}

/// The coordinate range the float tiers sample within (docs/extremes.md).
pub const MAX_REPEAT: f32 = 2048.0;

/// Far beyond any meaningful coordinate, small enough that `i + 1` and
/// `2n` periods never overflow.
const INDEX_LIMIT: f64 = 1e15;

fn to_index(f: f64) -> i64 {
    f.clamp(-INDEX_LIMIT, INDEX_LIMIT) as i64
}

/// Applies an address mode to texel index `i` of an axis of `n` texels:
/// `Ok(index in 0..n)` or `Err(border texel)`.
fn resolve(mode: Address, i: i64, n: i64) -> Result<i64, [u8; 4]> {
    Ok(match mode {
        Address::Wrap => i.rem_euclid(n),
        Address::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m < n {
                m
            } else {
                2 * n - 1 - m
            }
        }
        Address::Clamp => i.clamp(0, n - 1),
        Address::Border(c) => {
            if (0..n).contains(&i) {
                i
            } else {
                return Err(c);
            }
        }
        Address::MirrorOnce => {
            let m = if i < 0 { -1 - i } else { i };
            m.min(n - 1)
        }
    })
}

fn fetch_texel(image: &TextureImage, x: i64, y: i64) -> [u8; 4] {
    let idx = (y as usize)
        .checked_mul(image.width as usize)
        .and_then(|r| r.checked_add(x as usize))
        .and_then(|t| t.checked_mul(4));
    idx.and_then(|i| image.rgba8.get(i..i + 4))
        .map_or([0; 4], |t| [t[0], t[1], t[2], t[3]])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::sampler;

    const BLACK: [u8; 4] = [0, 0, 0, 255];
    const WHITE: [u8; 4] = [255, 255, 255, 255];

    fn image(width: u32, height: u32, texels: &[[u8; 4]]) -> TextureImage {
        TextureImage {
            width,
            height,
            rgba8: texels.concat(),
            rgba16f: Vec::new(),
        }
    }

    fn close(a: [f32; 4], b: [f32; 4]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6)
    }

    #[test]
    fn linear_clamp_between_two_texel_centres_is_half() {
        let img = image(2, 1, &[BLACK, WHITE]);
        let s = sample(&img, &sampler(Filter::Linear, Address::Clamp), 0.5, 0.5);
        assert!(close(s, [0.5, 0.5, 0.5, 1.0]), "{s:?}");
    }

    #[test]
    fn linear_at_a_texel_centre_is_that_texel() {
        let img = image(2, 1, &[BLACK, WHITE]);
        let s = sample(&img, &sampler(Filter::Linear, Address::Wrap), 0.25, 0.5);
        assert!(close(s, [0.0, 0.0, 0.0, 1.0]), "{s:?}");
        let s = sample(&img, &sampler(Filter::Linear, Address::Wrap), 0.75, 0.5);
        assert!(close(s, [1.0, 1.0, 1.0, 1.0]), "{s:?}");
    }

    #[test]
    fn linear_wrap_at_zero_mixes_last_and_first_texel() {
        let img = image(2, 1, &[BLACK, WHITE]);
        let s = sample(&img, &sampler(Filter::Linear, Address::Wrap), 0.0, 0.5);
        assert!(close(s, [0.5, 0.5, 0.5, 1.0]), "{s:?}");
    }

    #[test]
    fn linear_clamp_at_zero_is_the_first_texel() {
        let img = image(2, 1, &[BLACK, WHITE]);
        let s = sample(&img, &sampler(Filter::Linear, Address::Clamp), 0.0, 0.5);
        assert!(close(s, [0.0, 0.0, 0.0, 1.0]), "{s:?}");
    }

    #[test]
    fn linear_quarter_weights() {
        // x = 0.375·4 − 0.5 = 1.0 → texel 1 exactly; u = 0.3125 → x = 0.75:
        // 0.25·t0 + 0.75·t1.
        let img = image(4, 1, &[[0, 0, 0, 0], [200, 100, 40, 255], [0; 4], [0; 4]]);
        let s = sample(&img, &sampler(Filter::Linear, Address::Clamp), 0.3125, 0.5);
        let e = [150.0 / 255.0, 75.0 / 255.0, 30.0 / 255.0, 191.25 / 255.0];
        assert!(close(s, e), "{s:?} vs {e:?}");
    }

    #[test]
    fn bilinear_2x2_centre_averages_all_four() {
        let img = image(
            2,
            2,
            &[[0, 0, 0, 0], [255, 0, 0, 0], [0, 255, 0, 0], [0, 0, 255, 255]],
        );
        let s = sample(&img, &sampler(Filter::Linear, Address::Clamp), 0.5, 0.5);
        assert!(close(s, [0.25; 4]), "{s:?}");
    }

    #[test]
    fn point_takes_floor_of_u_times_width() {
        let img = image(2, 1, &[BLACK, WHITE]);
        let p = sampler(Filter::Point, Address::Wrap);
        assert_eq!(sample(&img, &p, 0.49, 0.5), [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(sample(&img, &p, 0.5, 0.5), [1.0; 4]);
        assert_eq!(sample(&img, &p, 1.2, 0.5), [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(sample(&img, &p, -0.2, 0.5), [1.0; 4]);
    }

    #[test]
    fn mirror_and_mirror_once_reflect() {
        let img = image(2, 1, &[BLACK, WHITE]);
        // u = 1.25: index 2 → mirror gives 1 (white); u = 1.75: index 3 → 0.
        let m = sampler(Filter::Point, Address::Mirror);
        assert_eq!(sample(&img, &m, 1.25, 0.5), [1.0; 4]);
        assert_eq!(sample(&img, &m, 1.75, 0.5), [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(sample(&img, &m, 2.25, 0.5), [0.0, 0.0, 0.0, 1.0]);
        // u = −0.25: index −1 → mirror once gives 0; u = 3.0 clamps to 1.
        let mo = sampler(Filter::Point, Address::MirrorOnce);
        assert_eq!(sample(&img, &mo, -0.25, 0.5), [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(sample(&img, &mo, -0.75, 0.5), [1.0; 4]);
        assert_eq!(sample(&img, &mo, -5.0, 0.5), [1.0; 4]);
        assert_eq!(sample(&img, &mo, 3.0, 0.5), [1.0; 4]);
    }

    #[test]
    fn border_reads_border_colour_outside() {
        let img = image(2, 1, &[BLACK, WHITE]);
        let b = sampler(Filter::Point, Address::Border([255, 0, 0, 0]));
        assert_eq!(sample(&img, &b, 1.5, 0.5), [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(sample(&img, &b, 0.75, 0.5), [1.0; 4]);
        // Linear at u = 1.0: half the last texel, half border.
        let bl = sampler(Filter::Linear, Address::Border([0, 0, 0, 0]));
        let s = sample(&img, &bl, 1.0, 0.5);
        assert!(close(s, [0.5; 4]), "{s:?}");
    }

    #[test]
    fn non_finite_coordinates_read_as_zero() {
        let img = image(2, 1, &[BLACK, WHITE]);
        let p = sampler(Filter::Linear, Address::Clamp);
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            assert_eq!(sample(&img, &p, bad, bad), sample(&img, &p, 0.0, 0.0));
        }
        let w = sampler(Filter::Linear, Address::Mirror);
        let _ = sample(&img, &w, f32::MAX, -f32::MAX);
    }

    #[test]
    fn malformed_images_are_detected_and_do_not_panic() {
        let img = TextureImage {
            width: 4,
            height: 4,
            rgba8: vec![255; 12],
            rgba16f: Vec::new(),
        };
        assert!(check_image(&img).is_err());
        let _ = sample(&img, &SamplerState::default(), 0.9, 0.9);
        let empty = TextureImage {
            width: 0,
            height: 3,
            rgba8: vec![],
            rgba16f: Vec::new(),
        };
        assert!(check_image(&empty).is_err());
        assert_eq!(sample(&empty, &SamplerState::default(), 0.5, 0.5), [0.0; 4]);
        assert!(check_image(&image(2, 1, &[BLACK, WHITE])).is_ok());
    }

    #[test]
    fn snorm_decoding_is_twos_complement_over_127() {
        assert_eq!(decode_snorm8(0), 0.0);
        assert_eq!(decode_snorm8(127), 1.0);
        assert_eq!(decode_snorm8(0x81), -1.0);
        assert_eq!(decode_snorm8(0x80), -1.0);
        assert!((decode_snorm8(0xff) + 1.0 / 127.0).abs() < 1e-7);
        assert_eq!(decode_bump([127, 0x81, 255, 0]), [1.0, -1.0, 1.0, 0.0]);
    }
}
