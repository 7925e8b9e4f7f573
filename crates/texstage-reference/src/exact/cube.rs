//! The exact tier's cube maps (docs/tiers.md, "exact", "Cube maps"): the
//! face and (s_c, t_c, |r_A|) from the face table of [`crate::cube`], the
//! position on the face in 1/256 texel by scaling with a power of two (no
//! division in floats), then the face filtered as a 2D level with CLAMP on
//! both axes, as Direct3D 9 cards did (no seamless filtering).

use texstage_model::TextureImage;

use super::arith::I4;
use super::sample::{filtered, Level};
use super::ExactParams;
use crate::texture::{Address, SamplerState};

/// What a malformed cube (height not six faces) reads: (0, 0, 0, 1), as
/// the float sampler returns there.
const OPAQUE_BLACK: I4 = [0, 0, 0, 255];

/// The face (0 = +X … 5 = −Z) direction `dir` selects on a cube of faces
/// `size` texels a side, and the position (Xs, Ys) on it in 1/256 texel.
///
/// ma = 0, NaN or not a normal float: face +X at its centre (Xs = Ys =
/// 128·size). Otherwise E = the exponent of ma (`(bits >> 23) − 127`, held
/// to [−112, 127]: P stays a normal float), P = 2^(14−E), MA = floor(ma·P), S = floor(sc·P), T =
/// floor(tc·P) (exact: scaling by a power of two) clamped to [−MA, MA];
/// with A = (S + MA)·size, `Xs = (A / MA)·128 + ((A % MA)·128) / MA`, Ys
/// likewise from T.
///
/// Readings where the doc is silent (docs/tiers.md says MA "is an integer
/// in [2¹⁴, 2¹⁵)"): ma·P has ma's 24 mantissa bits, so MA is floored
/// (ma > 0: the same as truncating); an S or T that is NaN (a NaN
/// component beside a finite major axis) reads as 0; the integers are
/// formed in i64, which gives exactly the i32 results; below 2^−112 MA
/// falls under 2^14 (at least 1 for a normal ma) and the position is
/// coarser there, on both sides alike.
pub fn face_position(dir: [f32; 3], size: u32) -> (usize, i32, i32) {
    let centre = (0, 128 * size as i32, 128 * size as i32);
    let (face, sc, tc, ma) = crate::cube::face_axes(dir);
    if !ma.is_normal() {
        return centre;
    }
    let exponent = ((ma.to_bits() >> 23) as i32 - 127).clamp(-112, 127);
    let p = f32::from_bits(((127 + 14 - exponent) as u32) << 23);
    let ma_fixed = (ma * p).floor() as i64;
    if ma_fixed <= 0 {
        return centre;
    }
    let fixed = |c: f32| {
        let scaled = (c * p).floor();
        let v = if scaled.is_nan() { 0 } else { scaled as i64 };
        v.clamp(-ma_fixed, ma_fixed)
    };
    let place = |s: i64| {
        let a = (s + ma_fixed) * i64::from(size);
        ((a / ma_fixed) * 128 + ((a % ma_fixed) * 128) / ma_fixed) as i32
    };
    (face, place(fixed(sc)), place(fixed(tc)))
}

/// A cube stage's texel: level 0 of `levels` (six faces stacked top to
/// bottom) in direction `dir`, the selected face filtered with the MAG
/// filter, CLAMP on both axes, at [`face_position`].
pub fn sample_cube(
    levels: &[TextureImage],
    sampler: &SamplerState,
    dir: [f32; 3],
    params: &ExactParams,
) -> I4 {
    let Some(image) = levels.first() else {
        return OPAQUE_BLACK;
    };
    let size = image.width;
    if size == 0 || image.height != 6 * size {
        return OPAQUE_BLACK;
    }
    let (face, xs, ys) = face_position(dir, size);
    let level = Level {
        image,
        first_row: face as u32 * size,
        height: size,
    };
    let clamp = (Address::Clamp, Address::Clamp);
    filtered(&level, clamp, sampler.mag_filter, xs, ys, params.weight_bits)
}
