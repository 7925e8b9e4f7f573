//! `D3DCOLOR` (0xAARRGGBB) packing and unpacking.

/// Unpacks a `D3DCOLOR` (0xAARRGGBB) into 8-bit `[r, g, b, a]`.
pub fn unpack_d3dcolor(c: u32) -> [u8; 4] {
    [(c >> 16) as u8, (c >> 8) as u8, c as u8, (c >> 24) as u8]
}

/// Packs 8-bit `[r, g, b, a]` into a `D3DCOLOR` (0xAARRGGBB).
pub fn pack_d3dcolor(rgba: [u8; 4]) -> u32 {
    (u32::from(rgba[3]) << 24) | (u32::from(rgba[0]) << 16) | (u32::from(rgba[1]) << 8) | u32::from(rgba[2])
}

/// A `D3DCOLOR` as unit-range floats `[r, g, b, a]` (value / 255).
pub fn d3dcolor_to_unit(c: u32) -> [f32; 4] {
    unpack_d3dcolor(c).map(|v| f32::from(v) / 255.0)
}

/// Encodes a signed vector component in [-1, 1] the way DOT3 reads it back:
/// `(c − 127.5)/127.5` per the lecture, so `c = round(127.5·v + 127.5)`.
pub fn encode_signed_unit(v: f32) -> u8 {
    let v = if v.is_finite() { v.clamp(-1.0, 1.0) } else { 0.0 };
    (127.5 * v + 127.5).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d3dcolor_round_trips() {
        let c = 0x80ff_8040;
        assert_eq!(unpack_d3dcolor(c), [0xff, 0x80, 0x40, 0x80]);
        assert_eq!(pack_d3dcolor(unpack_d3dcolor(c)), c);
    }

    #[test]
    fn signed_unit_encoding_hits_the_ends() {
        assert_eq!(encode_signed_unit(-1.0), 0);
        assert_eq!(encode_signed_unit(1.0), 255);
        assert_eq!(encode_signed_unit(0.0), 128);
        assert_eq!(encode_signed_unit(f32::NAN), 128);
    }
}
