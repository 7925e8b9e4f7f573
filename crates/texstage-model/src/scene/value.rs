//! Colour values as a scene writes them: a `D3DCOLOR` string
//! (`"0xAARRGGBB"`) or `[r, g, b, a]` in 0..1. They deserialise directly
//! (an unparsable colour is a TOML error at its value); whether the floats
//! are finite is checked with the rest of the scene (`check`).

use serde::Deserialize;

/// What a colour may be, for errors.
pub(crate) const COLOR_FORMS: &str =
    "a colour is \"0xAARRGGBB\" (eight hexadecimal digits) or [r, g, b, a] with each in 0..1";

/// A colour written as a `D3DCOLOR` string (`"0xAARRGGBB"`) or `[r, g, b, a]` in 0..1.
/// Deserialised by hand, not `untagged`, so a bad value says what a
/// colour may be rather than "did not match any variant".
#[derive(Debug, Clone, Copy, PartialEq)]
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
                serde::de::Error::custom(format!("colour {s:?} does not start with 0x; {COLOR_FORMS}"))
            })?;
        let hex = digits.len() <= 8 && !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_hexdigit());
        hex.then(|| u32::from_str_radix(digits, 16).ok())
            .flatten()
            .map(HexColor)
            .ok_or_else(|| {
                serde::de::Error::custom(format!(
                    "colour {s:?} is not a hexadecimal D3DCOLOR; {COLOR_FORMS}"
                ))
            })
    }
}

impl<'de> Deserialize<'de> for ColorValue {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = ColorValue;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(COLOR_FORMS)
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<ColorValue, E> {
                HexColor::deserialize(serde::de::value::StrDeserializer::<E>::new(s)).map(ColorValue::Hex)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<ColorValue, A::Error> {
                let mut v = [0.0f32; 4];
                for (i, slot) in v.iter_mut().enumerate() {
                    *slot = seq
                        .next_element::<f32>()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
                    return Err(serde::de::Error::invalid_length(5, &self));
                }
                Ok(ColorValue::Unit(v))
            }
        }
        d.deserialize_any(Visitor)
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
