//! A profile file as written: the private serde form [`super::check`]
//! turns into a [`super::Profile`]. Unknown keys are TOML errors; every
//! field keeps its span so its error names its own `file:line:col`.

use serde::Deserialize;
use toml::Spanned;

/// `source = "m-nv10"` or `source = ["m-nv10", "g-ue2"]`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawSources {
    One(String),
    Many(Vec<String>),
}

impl RawSources {
    /// The keys, split at commas and trimmed.
    pub(super) fn keys(&self) -> Vec<String> {
        let list: Vec<&str> = match self {
            RawSources::One(s) => s.split(',').collect(),
            RawSources::Many(v) => v.iter().flat_map(|s| s.split(',')).collect(),
        };
        list.into_iter()
            .map(|k| k.trim().to_string())
            .filter(|k| !k.is_empty())
            .collect()
    }
}

/// The provenance every field carries: `source` or `assumed`, and a note.
pub(super) trait RawProvenance {
    fn source(&self) -> Option<&Spanned<RawSources>>;
    fn assumed(&self) -> Option<&Spanned<String>>;
    fn note(&self) -> Option<&String>;
}

/// Declares a raw field struct with the three provenance keys appended.
macro_rules! with_provenance {
    ($(#[$m:meta])* $name:ident $(<$t:ident>)? { $($(#[$fm:meta])* $field:ident : $ty:ty,)* }) => {
        $(#[$m])*
        #[derive(Debug, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(super) struct $name $(<$t>)? {
            $($(#[$fm])* pub $field: $ty,)*
            #[serde(default)]
            pub source: Option<Spanned<RawSources>>,
            #[serde(default)]
            pub assumed: Option<Spanned<String>>,
            #[serde(default)]
            pub note: Option<String>,
        }

        impl $(<$t>)? RawProvenance for $name $(<$t>)? {
            fn source(&self) -> Option<&Spanned<RawSources>> {
                self.source.as_ref()
            }
            fn assumed(&self) -> Option<&Spanned<String>> {
                self.assumed.as_ref()
            }
            fn note(&self) -> Option<&String> {
                self.note.as_ref()
            }
        }
    };
}

with_provenance! {
    /// `{ value = ..., source = ... }`.
    RawValue<T> { value: Spanned<T>, }
}

with_provenance! {
    /// `[[op_placement]]`.
    RawPlacement { op: Spanned<String>, stages: Spanned<Vec<u8>>, }
}

with_provenance! {
    /// `[[arg_rules]]`.
    RawArgRule { op: Spanned<String>, arg: Spanned<u8>, forbidden: Spanned<Vec<String>>, }
}

with_provenance! {
    /// `[[quirks]]`.
    RawQuirk { text: Spanned<String>, }
}

with_provenance! {
    /// `filters = { linear, mip, trilinear_single_texture_only, ... }`.
    RawFilters {
        linear: bool,
        mip: Spanned<Vec<String>>,
        #[serde(default)]
        trilinear_single_texture_only: bool,
    }
}

with_provenance! {
    /// `combiner = { bits, range, clamp, ... }`.
    RawCombiner { bits: Spanned<u8>, range: Spanned<[i8; 2]>, clamp: Spanned<String>, }
}

/// `cube_maps = { value = false }` or `{ value = 2048 }`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawCube {
    Flag(bool),
    Size(u32),
}

/// `dither = { value = "none" | "bayer2" | "bayer4" | "bayer8" | [[rows]] }`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum RawDither {
    Named(String),
    Rows(Vec<Vec<u8>>),
}

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawProfile {
    pub name: Spanned<String>,
    pub card: String,
    pub year: Spanned<u16>,
    pub api: String,
    pub max_blend_stages: Spanned<RawValue<u8>>,
    pub max_simultaneous_textures: Spanned<RawValue<u8>>,
    pub color_ops: Spanned<RawValue<Vec<String>>>,
    pub alpha_ops: Spanned<RawValue<Vec<String>>>,
    pub args: Spanned<RawValue<Vec<String>>>,
    #[serde(default)]
    pub op_placement: Vec<Spanned<RawPlacement>>,
    #[serde(default)]
    pub arg_rules: Vec<Spanned<RawArgRule>>,
    pub cube_maps: Spanned<RawValue<RawCube>>,
    pub max_texture_size: Spanned<RawValue<u32>>,
    pub max_texture_aspect: Spanned<RawValue<u32>>,
    pub texture_formats: Spanned<RawValue<Vec<String>>>,
    pub bump_formats: Spanned<RawValue<Vec<String>>>,
    pub framebuffer_formats: Spanned<RawValue<Vec<String>>>,
    pub dither: Spanned<RawValue<RawDither>>,
    pub filters: Spanned<RawFilters>,
    pub combiner: Spanned<RawCombiner>,
    pub bump_env_bits: Spanned<RawValue<u8>>,
    pub bilinear_weight_bits: Spanned<RawValue<u8>>,
    #[serde(default)]
    pub quirks: Vec<Spanned<RawQuirk>>,
}
