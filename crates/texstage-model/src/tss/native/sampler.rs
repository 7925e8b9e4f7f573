//! Sampler settings of the native syntax, inside `stage N { ... }`
//! (described in [`crate::tss`]): `filter`, `magfilter`, `minfilter`,
//! `mipfilter`, `address`, `addressu/v/w`, `border`, `lodbias`,
//! `maxmiplevel`, `maxanisotropy`.
//!
//! Filter and address values are bare words (`linear`, `mirroronce`) or the
//! Direct3D names (`D3DTEXF_LINEAR`); they go through the same decoding as
//! pasted code, so `anisotropic` warns and reads as linear in both.

use crate::sampler::TextureAddress;

use super::super::build::{Note, PResult};
use super::super::expr::{Family, IntVal, Spanned, Val, Want};
use super::super::lexer::{clip, Tok};
use super::super::sampler::{constant, decode, SamplerSlot};
use super::super::states::suggest;
use super::Parser;

/// The sampler keys (lower case) and what each writes.
const KEYS: &[(&str, SamplerSlot)] = &[
    ("filter", SamplerSlot::Filters),
    ("magfilter", SamplerSlot::MagFilter),
    ("minfilter", SamplerSlot::MinFilter),
    ("mipfilter", SamplerSlot::MipFilter),
    ("address", SamplerSlot::AddressUV),
    ("addressu", SamplerSlot::AddressU),
    ("addressv", SamplerSlot::AddressV),
    ("addressw", SamplerSlot::AddressW),
    ("border", SamplerSlot::BorderColor),
    ("bordercolor", SamplerSlot::BorderColor),
    ("lodbias", SamplerSlot::LodBias),
    ("mipmaplodbias", SamplerSlot::LodBias),
    ("maxmiplevel", SamplerSlot::MaxMipLevel),
    ("maxanisotropy", SamplerSlot::MaxAnisotropy),
];

/// The sampler keys, for suggestions.
pub(super) fn keys() -> Vec<String> {
    KEYS.iter().map(|(k, _)| k.to_string()).collect()
}

/// True for a sampler key (lower case).
pub(super) fn is_sampler_key(lower: &str) -> bool {
    KEYS.iter().any(|(k, _)| *k == lower)
}

const FILTER_WORDS: &[&str] = &[
    "point",
    "linear",
    "anisotropic",
    "pyramidalquad",
    "gaussianquad",
    "none",
];
const MIP_WORDS: &[&str] = &["none", "point", "linear"];

impl Parser<'_, '_> {
    /// After a sampler key (`lower`) and its `=`.
    pub(super) fn sampler_setting(&mut self, stage: usize, lower: &str) -> PResult<()> {
        let Some(&(_, slot)) = KEYS.iter().find(|(k, _)| *k == lower) else {
            return Ok(());
        };
        let v = match slot {
            SamplerSlot::Filters | SamplerSlot::MagFilter | SamplerSlot::MinFilter => {
                self.sampler_word(slot, "D3DTEXF_", FILTER_WORDS)?
            }
            SamplerSlot::MipFilter => self.sampler_word(slot, "D3DTEXF_", MIP_WORDS)?,
            SamplerSlot::AddressUV
            | SamplerSlot::AddressU
            | SamplerSlot::AddressV
            | SamplerSlot::AddressW => {
                let words: Vec<&str> = TextureAddress::ALL.iter().map(|a| a.d3d_name()).collect();
                let lower_words: Vec<String> = words.iter().map(|w| w.to_ascii_lowercase()).collect();
                let lower_refs: Vec<&str> = lower_words.iter().map(String::as_str).collect();
                self.sampler_word(slot, "D3DTADDRESS_", &lower_refs)?
            }
            SamplerSlot::BorderColor => self.value(Want::Color)?,
            SamplerSlot::LodBias => self.value(Want::Number)?,
            SamplerSlot::MaxMipLevel | SamplerSlot::MaxAnisotropy => self.value(Want::Sampler)?,
        };
        let mut notes = Vec::new();
        let decoded = decode(slot, &v, false, &mut notes)?;
        for n in notes {
            self.b.warn(n);
        }
        self.b.set_sampler(stage, slot, decoded, v.pos);
        Ok(())
    }

    /// A bare word from `words` (or a Direct3D name), as the value its
    /// Direct3D name `prefix` + WORD has.
    fn sampler_word(&mut self, slot: SamplerSlot, prefix: &str, words: &[&str]) -> PResult<Spanned> {
        let key = slot.name().to_ascii_lowercase();
        let list = words.join(", ");
        let Some((word, pos)) = self.c.peek().and_then(|t| match &t.tok {
            Tok::Ident(s) => Some((s.as_str(), t.pos)),
            _ => None,
        }) else {
            return Err(self.c.error_expected(&format!("one of {list}")));
        };
        let upper = word.to_ascii_uppercase();
        let name = if upper.starts_with("D3D") {
            upper
        } else {
            format!("{prefix}{upper}")
        };
        let known = words
            .iter()
            .any(|w| format!("{prefix}{}", w.to_ascii_uppercase()) == name)
            || (upper_is_d3d(word) && constant(&name).is_some());
        let Some((value, family)) = constant(&name).filter(|(_, f)| known && *f == Family::Sampler) else {
            let owned: Vec<String> = words.iter().map(|w| w.to_string()).collect();
            return Err(
                Note::new(pos, format!("unknown value `{}` for {key}", clip(word)))
                    .help(suggest(word, &owned)),
            );
        };
        self.c.bump();
        Ok(Spanned {
            val: Val::Int(IntVal {
                value,
                family,
                named: Some((name, pos)),
            }),
            pos,
        })
    }
}

fn upper_is_d3d(word: &str) -> bool {
    word.to_ascii_uppercase().starts_with("D3D")
}
