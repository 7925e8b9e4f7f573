//! Colour values as a scene writes them: a `D3DCOLOR` string
//! (`"0xAARRGGBB"`) or `[r, g, b, a]` in 0..1. They deserialise directly
//! (an unparsable colour is a TOML error at its value); whether the floats
//! are finite is checked with the rest of the scene (`check`).

use serde::Deserialize;

/// A colour written as a `D3DCOLOR` string (`"0xAARRGGBB"`) or `[r, g, b, a]` in 0..1.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum ColorValue {
    /// `"0xAARRGGBB"`.
    Hex(HexColor),
    /// Unit floats.
    Unit([f32; 4]),
}

/// A `D3DCOLOR` parsed from a `"0x…"` string.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HexColor(pub u32);

impl<'de> Deserialize<'de> for HexColor {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        let digits = s
            .strip_prefix("0x")
            .or_else(|| s.strip_prefix("0X"))
            .ok_or_else(|| {
                serde::de::Error::custom(format!("colour {s:?} must be \"0xAARRGGBB\" or [r, g, b, a]"))
            })?;
        u32::from_str_radix(digits, 16)
            .map(HexColor)
            .map_err(|_| serde::de::Error::custom(format!("colour {s:?} is not a hexadecimal D3DCOLOR")))
    }
}

impl ColorValue {
    /// The colour as unit floats `[r, g, b, a]`.
    pub fn to_unit(self) -> [f32; 4] {
        match self {
            ColorValue::Hex(HexColor(c)) => crate::color::d3dcolor_to_unit(c),
            ColorValue::Unit(v) => v,
        }
    }
}
