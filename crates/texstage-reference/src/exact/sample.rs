//! The exact tier's 2D texturing in fixed point (docs/tiers.md, "exact",
//! sections "Inputs", "Coordinates" and "Filtering"): texel positions in
//! 1/256 texel, the five address modes on integer indices, POINT and
//! LINEAR filtering with the card's weight bits, the bump offset with the
//! card's matrix bits, and BUMPENVMAPLUMINANCE's scale.
//!
//! The only float operations are the ones the doc names, each a single
//! correctly rounded `f32` multiply or add: the texture transform (done
//! by the evaluator), `u·(256·W)`, and the `q` of the matrix, the scale
//! and the offset.

use texstage_model::TextureImage;

use super::arith::{fdiv, q, I4};
use super::ExactParams;
use crate::arith::BumpCarry;
use crate::texture::{Address, Filter, SamplerState};

/// Positions are clamped to ±2³⁰ (in 1/256 texel) before they become an `i32`.
pub const POSITION_LIMIT: f32 = (1u32 << 30) as f32;

/// What an unbound or malformed texture reads: (0, 0, 0, 1).
const OPAQUE_BLACK: I4 = [0, 0, 0, 255];

/// One level as the filter reads it: `height` rows of `image` from row
/// `first_row` (a whole 2D level, or one face of a stacked cube).
#[derive(Debug, Clone, Copy)]
pub struct Level<'a> {
    /// The stored image.
    pub image: &'a TextureImage,
    /// The first row of the level in `image`.
    pub first_row: u32,
    /// The level's height in texels (its width is the image's).
    pub height: u32,
}

impl<'a> Level<'a> {
    /// The whole of `image`.
    pub fn whole(image: &'a TextureImage) -> Self {
        Self {
            image,
            first_row: 0,
            height: image.height,
        }
    }

    /// A texel as the tier reads it: an 8-bit texture's stored bytes; a
    /// float-stored (signed, bump) texture's f16 values as `q(f, 255,
    /// −255, 255)`. A texel outside the stored data reads 0 (never reached
    /// after the evaluator's size check).
    pub fn texel(&self, x: u32, y: u32) -> I4 {
        let image = self.image;
        let Some(y) = y.checked_add(self.first_row) else {
            return [0; 4];
        };
        if image.is_float() {
            return image
                .texel_f32(x, y)
                .map_or([0; 4], |t| t.map(|f| q(f, 255.0, -255, 255)));
        }
        let i = (y as usize)
            .checked_mul(image.width as usize)
            .and_then(|r| r.checked_add(x as usize))
            .and_then(|t| t.checked_mul(4));
        i.and_then(|i| image.rgba8.get(i..i + 4))
            .map_or([0; 4], |t| [t[0], t[1], t[2], t[3]].map(i32::from))
    }
}

/// Address mode `mode` applied to the integer index `i` on an axis of `n`
/// texels: `Ok(index in 0..n)`, or `Err(border colour)` for BORDER
/// outside [0, n). WRAP `i mod n` (floor mod); CLAMP `clamp(i, 0, n−1)`;
/// MIRROR j = i mod 2n, `j < n ? j : 2n−1−j`; MIRRORONCE j = `i < 0 ? −1−i
/// : i`, then clamped.
pub fn address(mode: Address, i: i32, n: i32) -> Result<i32, [u8; 4]> {
    Ok(match mode {
        Address::Wrap => i.rem_euclid(n),
        Address::Clamp => i.clamp(0, n - 1),
        Address::Mirror => {
            let j = i.rem_euclid(2 * n);
            if j < n {
                j
            } else {
                2 * n - 1 - j
            }
        }
        Address::MirrorOnce => {
            let j = if i < 0 { -1 - i } else { i };
            j.clamp(0, n - 1)
        }
        Address::Border(c) => {
            if (0..n).contains(&i) {
                i
            } else {
                return Err(c);
            }
        }
    })
}

/// The tap at integer indices (i, j) through the sampler's address modes
/// `(u_mode, v_mode)`: a texel, or the border colour's bytes when either
/// axis is outside its BORDER range.
pub fn tap(level: &Level<'_>, modes: (Address, Address), i: i32, j: i32) -> I4 {
    let (w, h) = (level.image.width as i32, level.height as i32);
    match (address(modes.0, i, w), address(modes.1, j, h)) {
        (Ok(x), Ok(y)) => level.texel(x as u32, y as u32),
        (Err(c), _) | (_, Err(c)) => c.map(i32::from),
    }
}

/// The position of normalised `u` on an axis of `size` texels in 1/256
/// texel: `floor(u·(256·size))`, one rounded `f32` multiply, the float
/// clamped to ±[`POSITION_LIMIT`] (NaN reads as 0, as the reference reads
/// a non-finite coordinate).
pub fn position(u: f32, size: u32) -> i32 {
    let scaled = u * (256 * size) as f32;
    if scaled.is_nan() {
        return 0;
    }
    scaled.floor().clamp(-POSITION_LIMIT, POSITION_LIMIT) as i32
}

/// POINT: the texel (Xs >> 8, Ys >> 8) (arithmetic shift: floor).
pub fn point(level: &Level<'_>, modes: (Address, Address), xs: i32, ys: i32) -> I4 {
    tap(level, modes, xs >> 8, ys >> 8)
}

/// LINEAR with `wb` weight bits: X = Xs − 128, Y = Ys − 128; x0 = X >> 8,
/// y0 = Y >> 8; wx = (X & 255) >> (8 − wb), wy likewise; F = 2^wb; each
/// lane `(T00·(F−wx)·(F−wy) + T10·wx·(F−wy) + T01·(F−wx)·wy + T11·wx·wy +
/// 2^(2wb−1)) >> 2wb`.
pub fn linear(level: &Level<'_>, modes: (Address, Address), xs: i32, ys: i32, wb: u32) -> I4 {
    let (x, y) = (xs - 128, ys - 128);
    let (x0, y0) = (x >> 8, y >> 8);
    let (wx, wy) = ((x & 255) >> (8 - wb), (y & 255) >> (8 - wb));
    let f = 1 << wb;
    let t00 = tap(level, modes, x0, y0);
    let t10 = tap(level, modes, x0 + 1, y0);
    let t01 = tap(level, modes, x0, y0 + 1);
    let t11 = tap(level, modes, x0 + 1, y0 + 1);
    std::array::from_fn(|c| {
        let sum = t00[c] * (f - wx) * (f - wy)
            + t10[c] * wx * (f - wy)
            + t01[c] * (f - wx) * wy
            + t11[c] * wx * wy
            + (1 << (2 * wb - 1));
        sum >> (2 * wb)
    })
}

/// `filter` at (Xs, Ys) in 1/256 texel with `wb` weight bits.
pub fn filtered(
    level: &Level<'_>,
    modes: (Address, Address),
    filter: Filter,
    xs: i32,
    ys: i32,
    wb: u32,
) -> I4 {
    match filter {
        Filter::Point => point(level, modes, xs, ys),
        Filter::Linear => linear(level, modes, xs, ys, wb),
    }
}

/// The bump matrix entry `m` with `eb` fraction bits:
/// `clamp(floor(m·2^eb + 0.5), −2^(eb+1), 2^(eb+1))` (BUMPENVMAT held to
/// [−2, 2]).
pub fn matrix_entry(m: f32, eb: u32) -> i32 {
    q(m, (1u32 << eb) as f32, -(1 << (eb + 1)), 1 << (eb + 1))
}

/// The bump offset of the next stage in 1/256 texel, from the bump
/// stage's (du, dv) (the 255 scale, signed), its `matrix` (M00, M01, M10,
/// M11) and the size `w`×`h` of the next stage's level 0:
/// `ou = (M00q·du + M10q·dv)·W`, `ov = (M01q·du + M11q·dv)·H`, each
/// `rdiv(o·2^(8−eb), 255)`.
pub fn bump_offset(du: i32, dv: i32, matrix: [f32; 4], w: u32, h: u32, eb: u32) -> [i32; 2] {
    // Within the tier's limits (|du|, |dv| ≤ 255, eb ≤ 8, W, H ≤ 2048) every
    // product stays below 2²¹·255 and the i32 formula is exact; the sums
    // are formed in i64 only so that a larger texture handed in directly
    // cannot overflow, and the result is held to ±2³⁰.
    let [m00, m01, m10, m11] = matrix.map(|x| i64::from(matrix_entry(x, eb)));
    let (du, dv) = (i64::from(du), i64::from(dv));
    let ou = (m00 * du + m10 * dv) * i64::from(w);
    let ov = (m01 * du + m11 * dv) * i64::from(h);
    [ou, ov].map(|o| {
        let scaled = o * (1 << (8 - eb));
        // rdiv(scaled, 255) on i64: floor((scaled + 127) / 255).
        let r = (scaled + 127).div_euclid(255);
        r.clamp(-(1 << 30), 1 << 30) as i32
    })
}

/// BUMPENVMAPLUMINANCE's factor k in 0..=255 from the bump stage's L (the
/// 255 scale): `LSq = clamp(floor(LSCALE·2^eb + 0.5), −2^(eb+3),
/// 2^(eb+3))`, `LOq = q(LOFFSET, 255, −2040, 2040)`,
/// `k = clamp(fdiv(L·LSq + 2^(eb−1), 2^eb) + LOq, 0, 255)`.
pub fn luminance_factor(l: i32, lscale: f32, loffset: f32, eb: u32) -> i32 {
    let lsq = q(lscale, (1u32 << eb) as f32, -(1 << (eb + 3)), 1 << (eb + 3));
    let loq = q(loffset, 255.0, -2040, 2040);
    (fdiv(l * lsq + (1 << (eb - 1)), 1 << eb) + loq).clamp(0, 255)
}

/// A 2D stage's texel: level 0 of `levels` at (u, v) `uv` with the MAG
/// filter (the tier refuses stages where that is not the whole story),
/// offset by a preceding bump stage's [`bump_offset`] (added to Xs, Ys).
pub fn sample_2d(
    levels: &[TextureImage],
    sampler: &SamplerState,
    uv: [f32; 2],
    bump: Option<&BumpCarry<I4>>,
    params: &ExactParams,
) -> I4 {
    let Some(image) = levels.first().filter(|i| i.width > 0 && i.height > 0) else {
        return OPAQUE_BLACK;
    };
    let mut xs = position(uv[0], image.width);
    let mut ys = position(uv[1], image.height);
    if let Some(c) = bump {
        let [ou, ov] = bump_offset(
            c.texel[0],
            c.texel[1],
            c.matrix,
            image.width,
            image.height,
            params.bump_bits,
        );
        xs = xs.saturating_add(ou);
        ys = ys.saturating_add(ov);
    }
    let modes = (sampler.address_u, sampler.address_v);
    filtered(
        &Level::whole(image),
        modes,
        sampler.mag_filter,
        xs,
        ys,
        params.weight_bits,
    )
}
