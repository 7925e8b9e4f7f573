//! What a card does to what it cannot store: a texture format it lacks is
//! converted to one it has, a texture past its size limit is shrunk to the
//! largest mip level that fits (as games of the period skipped top levels),
//! and a framebuffer format it lacks becomes one it has. Validation
//! ([`crate::validate_device`]) has already refused what cannot be adapted
//! (a signed format, a cube map on a card without them).

use crate::format::TextureFormat;
use crate::profile::Profile;
use crate::scene::TargetFormat;
use crate::texture::TextureImage;

/// The format an unsigned texture in `format` is stored in on `profile`:
/// `format` itself when the card has it; otherwise the first the card has
/// of a preference list that keeps what the texture holds (alpha, then
/// colour depth; luminance stays luminance where it can). `None` for a
/// signed format, or a card with none of the candidates.
pub fn texture_format(profile: &Profile, format: TextureFormat) -> Option<TextureFormat> {
    use TextureFormat as F;
    if format.is_signed() {
        return profile.has_texture_format(format).then_some(format);
    }
    if profile.has_texture_format(format) {
        return Some(format);
    }
    let preference: &[TextureFormat] = match format {
        F::L8 => &[
            F::A8L8,
            F::X8R8G8B8,
            F::A8R8G8B8,
            F::R5G6B5,
            F::X1R5G5B5,
            F::A4R4G4B4,
        ],
        F::A8L8 | F::A4L4 => &[F::A8L8, F::A8R8G8B8, F::A4R4G4B4, F::A1R5G5B5],
        F::A8 => &[F::A8L8, F::A8R8G8B8, F::A4R4G4B4],
        // P8's palette entries carry alpha (peFlags, Direct3D 9).
        f if crate::legacy::format_has_alpha(f) || f == F::P8 => &[F::A8R8G8B8, F::A4R4G4B4, F::A1R5G5B5],
        _ => &[
            F::X8R8G8B8,
            F::A8R8G8B8,
            F::R5G6B5,
            F::X1R5G5B5,
            F::A1R5G5B5,
            F::A4R4G4B4,
        ],
    };
    preference
        .iter()
        .copied()
        .find(|&f| profile.has_texture_format(f))
}

/// The framebuffer `wanted` becomes on `profile`: itself, or the card's
/// format with the same alpha need and the most colour bits.
pub fn framebuffer_format(profile: &Profile, wanted: TargetFormat) -> TargetFormat {
    if profile.has_framebuffer(wanted) {
        return wanted;
    }
    let formats = &profile.framebuffer_formats.value;
    let needs_alpha = !wanted.lacks_alpha();
    let score = |f: &TargetFormat| {
        let bits = f.bits();
        let alpha_ok = !needs_alpha || bits[3] > 0;
        (alpha_ok, bits[0] + bits[1] + bits[2], bits[3])
    };
    formats.iter().copied().max_by_key(score).unwrap_or(wanted)
}

/// How many times a texture of `size` (a cube: one face) must be halved to
/// fit `limit` on its longer side.
pub fn halvings_to_fit(size: [u32; 2], limit: u32) -> u32 {
    let mut n = 0;
    let mut longest = size[0].max(size[1]);
    while longest > limit.max(1) {
        longest /= 2;
        n += 1;
    }
    n
}

/// How many times the longer side of `size` must be halved for the ratio
/// of the sides to be at most `max_aspect`.
pub fn halvings_to_aspect(size: [u32; 2], max_aspect: u32) -> u32 {
    let (mut long, short) = (size[0].max(size[1]), size[0].min(size[1]).max(1));
    let mut n = 0;
    while long / short > max_aspect.max(1) {
        long /= 2;
        n += 1;
    }
    n
}

/// `image` with its width (`horizontal`) or height halved: each pair of
/// texels along that axis averaged (RGBA8 rounded to nearest, float-stored
/// images rounded to f16), an odd last texel left out, as
/// [`crate::texture::mip_levels`] filters.
pub fn halve_axis(image: &TextureImage, horizontal: bool) -> TextureImage {
    let (w, h) = if horizontal {
        ((image.width / 2).max(1), image.height)
    } else {
        (image.width, (image.height / 2).max(1))
    };
    let pair = |x: u32, y: u32| {
        let (a, b) = if horizontal {
            ((2 * x, y), ((2 * x + 1).min(image.width - 1), y))
        } else {
            ((x, 2 * y), (x, (2 * y + 1).min(image.height - 1)))
        };
        (a, b)
    };
    if image.is_float() {
        let texels: Vec<[f32; 4]> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .map(|(x, y)| {
                let (a, b) = pair(x, y);
                let (ta, tb) = (
                    image.texel_f32(a.0, a.1).unwrap_or_default(),
                    image.texel_f32(b.0, b.1).unwrap_or_default(),
                );
                std::array::from_fn(|c| (ta[c] + tb[c]) / 2.0)
            })
            .collect();
        return TextureImage::from_f32(w, h, &texels);
    }
    let mut rgba8 = Vec::with_capacity(w as usize * h as usize * 4);
    for y in 0..h {
        for x in 0..w {
            let (a, b) = pair(x, y);
            let (ta, tb) = (image.texel(a.0, a.1), image.texel(b.0, b.1));
            rgba8.extend((0..4).map(|c| (u16::from(ta[c]) + u16::from(tb[c])).div_ceil(2) as u8));
        }
    }
    TextureImage {
        width: w,
        height: h,
        rgba8,
        rgba16f: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::find;

    #[test]
    fn voodoo3_stores_32_bit_textures_in_16_bits_and_draws_into_565() {
        let v3 = find("voodoo3").unwrap();
        assert_eq!(
            texture_format(&v3, TextureFormat::A8R8G8B8),
            Some(TextureFormat::A4R4G4B4)
        );
        assert_eq!(
            texture_format(&v3, TextureFormat::X8R8G8B8),
            Some(TextureFormat::R5G6B5)
        );
        assert_eq!(
            texture_format(&v3, TextureFormat::R5G6B5),
            Some(TextureFormat::R5G6B5)
        );
        assert_eq!(texture_format(&v3, TextureFormat::V8U8), None);
        assert_eq!(
            framebuffer_format(&v3, TargetFormat::A8R8G8B8),
            TargetFormat::R5G6B5
        );
        let gf = find("geforce256").unwrap();
        assert_eq!(
            framebuffer_format(&gf, TargetFormat::A8R8G8B8),
            TargetFormat::A8R8G8B8
        );
        assert_eq!(
            texture_format(&gf, TextureFormat::P8),
            Some(TextureFormat::A8R8G8B8)
        );
    }

    #[test]
    fn a_texture_past_the_aspect_limit_loses_detail_along_its_longer_side() {
        assert_eq!(halvings_to_aspect([256, 8], 8), 2);
        assert_eq!(halvings_to_aspect([8, 64], 8), 0);
        let strip = TextureImage {
            width: 4,
            height: 1,
            rgba8: vec![0, 0, 0, 255, 255, 255, 255, 255, 10, 20, 30, 40, 20, 30, 40, 51],
            rgba16f: Vec::new(),
        };
        let half = halve_axis(&strip, true);
        assert_eq!((half.width, half.height), (2, 1));
        assert_eq!(half.rgba8, vec![128, 128, 128, 255, 15, 25, 35, 46]);
        let float = TextureImage::from_f32(1, 2, &[[-1.0, 0.5, 0.0, 1.0], [0.0, 0.5, 1.0, 1.0]]);
        let f = halve_axis(&float, false);
        assert_eq!(f.texel_f32(0, 0), Some([-0.5, 0.5, 0.5, 1.0]));
    }

    #[test]
    fn shrinking_halves_until_the_longer_side_fits() {
        assert_eq!(halvings_to_fit([512, 512], 256), 1);
        assert_eq!(halvings_to_fit([2048, 64], 256), 3);
        assert_eq!(halvings_to_fit([256, 256], 256), 0);
    }
}
