//! Hardware profiles: what one period card could do and how it behaved.
//!
//! A profile is data, one TOML file per card (`crates/texstage-model/profiles/`,
//! shipped inside the binary by [`builtin`]; users load their own with
//! [`Profile::load`]). Every field carries where its value comes from: one
//! or more keys of the source registry (`profiles/sources.toml`, each a
//! public document, driver or game source) or an `assumed` reason where no
//! source says. [`Profile::parse`] rejects a field with neither, an unknown
//! source key, an unknown op or format, with the field's `file:line:col`.
//!
//! What reads a profile: [`crate::validate_device`] (the ValidateDevice
//! answer), [`crate::multipass`] (splitting a setup a card cannot run in
//! one pass), and the renderer (texture formats and limits, framebuffer,
//! dither). The precision fields (combiner bits and range, bump-env and
//! bilinear-weight bits) are integers: the precision tiers consume them.

mod check;
mod raw;
pub mod sources;

#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

use crate::diag::{Diagnostics, SourceLocation};
use crate::format::TextureFormat;
use crate::sampler::MipFilter;
use crate::scene::TargetFormat;
use crate::stage::{ArgSource, TextureOp};

/// Where a profile value comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Provenance {
    /// Keys of the source registry ([`sources::registry`]).
    Sources(Vec<String>),
    /// No source says; the reason for the value chosen.
    Assumed(String),
}

/// A profile value with its provenance, an optional note, and where the
/// profile file wrote it.
#[derive(Debug, Clone, PartialEq)]
pub struct Sourced<T> {
    /// The value.
    pub value: T,
    /// Its source keys, or why it is assumed.
    pub provenance: Provenance,
    /// What the source says, in a line.
    pub note: Option<String>,
    /// The field in the profile file.
    pub at: SourceLocation,
}

impl<T> Sourced<T> {
    /// `"m-nv10, g-ue2"`, or `"assumed: why"`.
    pub fn provenance_text(&self) -> String {
        match &self.provenance {
            Provenance::Sources(keys) => keys.join(", "),
            Provenance::Assumed(why) => format!("assumed: {why}"),
        }
    }
}

/// A set of `D3DTOP_*` ops, as a bit mask over the op codes (like
/// `D3DCAPS.TextureOpCaps`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct OpSet(u32);

impl OpSet {
    /// Every op.
    pub fn all() -> Self {
        let mut s = Self::default();
        for &op in TextureOp::ALL {
            s.insert(op);
        }
        s
    }

    /// Adds `op`.
    pub fn insert(&mut self, op: TextureOp) {
        self.0 |= 1 << op.code();
    }

    /// Removes `op`.
    pub fn remove(&mut self, op: TextureOp) {
        self.0 &= !(1 << op.code());
    }

    /// Whether `op` is in the set. DISABLE always is.
    pub fn contains(&self, op: TextureOp) -> bool {
        op == TextureOp::Disable || self.0 & (1 << op.code()) != 0
    }

    /// The ops in code order.
    pub fn ops(&self) -> Vec<TextureOp> {
        TextureOp::ALL
            .iter()
            .copied()
            .filter(|&op| self.contains(op))
            .collect()
    }
}

/// Where one op may run: Permedia 3 does DOTPRODUCT3 in chip stage 0 only.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OpPlacement {
    /// The op.
    pub op: TextureOp,
    /// The stages it may be set in.
    pub stages: Vec<u8>,
}

/// An argument an op may not take: the G400 "cannot put texture in 2nd
/// arg" of MODULATEALPHA_ADDCOLOR.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ArgRule {
    /// The op.
    pub op: TextureOp,
    /// Which argument (0 = ARG0, 1 = ARG1, 2 = ARG2).
    pub arg: u8,
    /// The sources it may not read.
    pub forbidden: Vec<ArgSource>,
}

/// The filters a card's texture units offer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FilterCaps {
    /// Bilinear magnification and minification (every card here has it).
    pub linear: bool,
    /// The mip filters offered (NONE always is).
    pub mip: Vec<MipFilter>,
    /// Trilinear (MIPFILTER LINEAR) only while a single texture is bound:
    /// the card spends both texture units on it (answered
    /// `D3DERR_CONFLICTINGTEXTUREFILTER` otherwise).
    pub trilinear_single_texture_only: bool,
}

/// Where the combiner clamps its values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ClampPoint {
    /// After every stage, to the combiner's range.
    PerStage,
    /// Only where the value leaves the combiners.
    Final,
}

/// The combiner's arithmetic: fixed point of `bits` bits (sign included
/// where `range_min` < 0) spanning `[range_min, range_max]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CombinerPrecision {
    /// Bits per channel, the sign bit included.
    pub bits: u8,
    /// The lowest value (0 or −1, or −8 on the Radeon 8500).
    pub range_min: i8,
    /// The highest value (1, or 8 on the Radeon 8500).
    pub range_max: i8,
    /// Where it clamps.
    pub clamp: ClampPoint,
}

/// An ordered-dither pattern: a square threshold matrix of side 2, 4 or 8,
/// entries 0..side² (Bayer order), added before the framebuffer rounds
/// to its bits.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DitherPattern {
    /// The matrix side.
    pub side: u8,
    /// `side × side` thresholds, row-major.
    pub matrix: Vec<u8>,
}

/// One hardware profile. Made only by [`Profile::parse`]: every value
/// checked, every field sourced or marked assumed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Profile {
    /// Short name, the file's stem: `geforce256`.
    pub name: String,
    /// The card: "NVIDIA GeForce 256".
    pub card: String,
    /// The year it shipped.
    pub year: u16,
    /// The newest Direct3D its driver exposed, "DirectX 7".
    pub api: String,
    /// `MaxTextureBlendStages`.
    pub max_blend_stages: Sourced<u8>,
    /// `MaxSimultaneousTextures`.
    pub max_simultaneous_textures: Sourced<u8>,
    /// `TextureOpCaps` as the colour ops see it.
    pub color_ops: Sourced<OpSet>,
    /// The ops the alpha channel may use.
    pub alpha_ops: Sourced<OpSet>,
    /// The argument registers a stage may read (DIFFUSE, CURRENT and
    /// TEXTURE always; TFACTOR, SPECULAR, TEMP and CONSTANT when listed).
    pub args: Sourced<Vec<ArgSource>>,
    /// Ops that may run only in some stages.
    pub op_placement: Vec<Sourced<OpPlacement>>,
    /// Arguments some ops may not take.
    pub arg_rules: Vec<Sourced<ArgRule>>,
    /// The largest cube face, or `None` without cube textures.
    pub cube_maps: Sourced<Option<u32>>,
    /// The largest texture side.
    pub max_texture_size: Sourced<u32>,
    /// The largest ratio of a texture's longer side to its shorter.
    pub max_texture_aspect: Sourced<u32>,
    /// The unsigned texture formats.
    pub texture_formats: Sourced<Vec<TextureFormat>>,
    /// The signed (bump) formats.
    pub bump_formats: Sourced<Vec<TextureFormat>>,
    /// The framebuffer formats.
    pub framebuffer_formats: Sourced<Vec<TargetFormat>>,
    /// The ordered-dither pattern, or `None` where the card has none.
    pub dither: Sourced<Option<DitherPattern>>,
    /// Filter caps.
    pub filters: Sourced<FilterCaps>,
    /// Combiner precision.
    pub combiner: Sourced<CombinerPrecision>,
    /// Bits of the bump-env matrix entries (fraction and sign).
    pub bump_env_bits: Sourced<u8>,
    /// Bits of the bilinear filter weights.
    pub bilinear_weight_bits: Sourced<u8>,
    /// Known quirks, each a line.
    pub quirks: Vec<Sourced<String>>,
    /// The profile file.
    pub file: PathBuf,
}

/// A profile could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ProfileError {
    /// The file could not be read.
    #[error("{path}: cannot read profile: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The file is malformed or holds an invalid value.
    #[error("{0}")]
    Invalid(Diagnostics),
    /// No built-in profile has that name.
    #[error("no hardware profile named {name:?}; known: {known}")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The built-in names.
        known: String,
    },
}

/// The profile files shipped in the binary, by file name.
const BUILTIN: &[(&str, &str)] = &[
    ("reference.toml", include_str!("../../profiles/reference.toml")),
    ("riva_tnt2.toml", include_str!("../../profiles/riva_tnt2.toml")),
    ("voodoo3.toml", include_str!("../../profiles/voodoo3.toml")),
    ("voodoo5.toml", include_str!("../../profiles/voodoo5.toml")),
    ("g400.toml", include_str!("../../profiles/g400.toml")),
    ("permedia3.toml", include_str!("../../profiles/permedia3.toml")),
    ("neon250.toml", include_str!("../../profiles/neon250.toml")),
    ("geforce256.toml", include_str!("../../profiles/geforce256.toml")),
    (
        "geforce2_gts.toml",
        include_str!("../../profiles/geforce2_gts.toml"),
    ),
    ("radeon7500.toml", include_str!("../../profiles/radeon7500.toml")),
    ("geforce3.toml", include_str!("../../profiles/geforce3.toml")),
    ("kyro2.toml", include_str!("../../profiles/kyro2.toml")),
    ("radeon8500.toml", include_str!("../../profiles/radeon8500.toml")),
];

/// The built-in profile files: (file name, text).
pub fn builtin_files() -> &'static [(&'static str, &'static str)] {
    BUILTIN
}

/// Every built-in profile, `reference` first, then by year.
///
/// # Panics
/// Never for the shipped files: every one is parsed by the tests.
pub fn builtin() -> Vec<Profile> {
    builtin_parsed().to_vec()
}

/// The built-in profiles, parsed once per process (each lookup by
/// [`find`] and each list reads them).
// Built-in data compiled into the binary, not input: every file is parsed by the tests.
#[allow(clippy::panic)]
fn builtin_parsed() -> &'static [Profile] {
    static PARSED: std::sync::OnceLock<Vec<Profile>> = std::sync::OnceLock::new();
    PARSED.get_or_init(|| {
        BUILTIN
            .iter()
            .map(|(file, text)| {
                Profile::parse(text, Path::new(&format!("<builtin>/{file}")))
                    .unwrap_or_else(|e| panic!("built-in profile {file}: {e}"))
            })
            .collect()
    })
}

/// The built-in profile called `name` (its short name, any case).
pub fn find(name: &str) -> Result<Profile, ProfileError> {
    let wanted = name.to_ascii_lowercase();
    let profiles = builtin_parsed();
    profiles
        .iter()
        .find(|p| p.name == wanted)
        .cloned()
        .ok_or_else(|| ProfileError::Unknown {
            name: name.to_string(),
            known: profiles
                .iter()
                .map(|p| p.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

impl Profile {
    /// Reads and checks a profile file.
    pub fn load(path: &Path) -> Result<Profile, ProfileError> {
        let text = crate::text_file::read(path).map_err(|source| ProfileError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Checks the text of a profile file; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<Profile, ProfileError> {
        check::parse(text, file)
    }

    /// Whether `op` may be a colour op here.
    pub fn has_color_op(&self, op: TextureOp) -> bool {
        self.color_ops.value.contains(op)
    }

    /// DOTPRODUCT3 as a colour op.
    pub fn has_dot3(&self) -> bool {
        self.has_color_op(TextureOp::DotProduct3)
    }

    /// BUMPENVMAP as a colour op.
    pub fn has_embm(&self) -> bool {
        self.has_color_op(TextureOp::BumpEnvMap)
    }

    /// Whether `format` may be a texture here (unsigned or bump).
    pub fn has_texture_format(&self, format: TextureFormat) -> bool {
        self.texture_formats.value.contains(&format) || self.bump_formats.value.contains(&format)
    }

    /// Whether the framebuffer may be `format`.
    pub fn has_framebuffer(&self, format: TargetFormat) -> bool {
        self.framebuffer_formats.value.contains(&format)
    }

    /// Every source key the profile cites, sorted, without repeats.
    pub fn cited_sources(&self) -> Vec<String> {
        let mut keys: Vec<String> = self
            .fields()
            .into_iter()
            .filter_map(|f| match f.provenance {
                Provenance::Sources(keys) => Some(keys),
                Provenance::Assumed(_) => None,
            })
            .flatten()
            .collect();
        keys.sort();
        keys.dedup();
        keys
    }

    /// Every field as (name, value as text, provenance, note), in file
    /// order: what `profiles show` prints and `profiles diff` compares.
    pub fn fields(&self) -> Vec<FieldView> {
        fn view<T>(name: &str, s: &Sourced<T>, value: String) -> FieldView {
            FieldView {
                name: name.to_string(),
                value,
                provenance: s.provenance.clone(),
                note: s.note.clone(),
            }
        }
        // The shorter of the list and "all but" the ops missing.
        let ops = |s: &OpSet| {
            let names = |keep: bool| {
                TextureOp::ALL
                    .iter()
                    .filter(|&&op| op != TextureOp::Disable && s.contains(op) == keep)
                    .map(|op| op.d3d_name())
                    .collect::<Vec<_>>()
            };
            let (have, lack) = (names(true), names(false));
            if lack.is_empty() {
                "all".to_string()
            } else if lack.len() < have.len() {
                format!("all but {}", lack.join(" "))
            } else {
                have.join(" ")
            }
        };
        let formats = |f: &[TextureFormat]| {
            if f.is_empty() {
                "none".to_string()
            } else {
                f.iter().map(|f| f.name()).collect::<Vec<_>>().join(" ")
            }
        };
        let mut out = vec![
            view(
                "max_blend_stages",
                &self.max_blend_stages,
                self.max_blend_stages.value.to_string(),
            ),
            view(
                "max_simultaneous_textures",
                &self.max_simultaneous_textures,
                self.max_simultaneous_textures.value.to_string(),
            ),
            view("color_ops", &self.color_ops, ops(&self.color_ops.value)),
            view("alpha_ops", &self.alpha_ops, ops(&self.alpha_ops.value)),
            view(
                "args",
                &self.args,
                self.args
                    .value
                    .iter()
                    .map(|a| a.d3d_name())
                    .collect::<Vec<_>>()
                    .join(" "),
            ),
        ];
        for p in &self.op_placement {
            let stages = p
                .value
                .stages
                .iter()
                .map(u8::to_string)
                .collect::<Vec<_>>()
                .join(",");
            out.push(view(
                &format!("op_placement {}", p.value.op.d3d_name()),
                p,
                format!("stages {stages}"),
            ));
        }
        for r in &self.arg_rules {
            let names = r
                .value
                .forbidden
                .iter()
                .map(|a| a.d3d_name())
                .collect::<Vec<_>>()
                .join(" ");
            out.push(view(
                &format!("arg_rule {} ARG{}", r.value.op.d3d_name(), r.value.arg),
                r,
                format!("not {names}"),
            ));
        }
        out.extend([
            view(
                "cube_maps",
                &self.cube_maps,
                match self.cube_maps.value {
                    Some(n) => format!("up to {n}²"),
                    None => "no".to_string(),
                },
            ),
            view(
                "max_texture_size",
                &self.max_texture_size,
                self.max_texture_size.value.to_string(),
            ),
            view(
                "max_texture_aspect",
                &self.max_texture_aspect,
                self.max_texture_aspect.value.to_string(),
            ),
            view(
                "texture_formats",
                &self.texture_formats,
                formats(&self.texture_formats.value),
            ),
            view(
                "bump_formats",
                &self.bump_formats,
                formats(&self.bump_formats.value),
            ),
            view(
                "framebuffer_formats",
                &self.framebuffer_formats,
                self.framebuffer_formats
                    .value
                    .iter()
                    .map(|f| format!("{f:?}"))
                    .collect::<Vec<_>>()
                    .join(" "),
            ),
            view(
                "dither",
                &self.dither,
                match &self.dither.value {
                    Some(d) => format!("{}x{} ordered", d.side, d.side),
                    None => "none".to_string(),
                },
            ),
            view("filters", &self.filters, {
                let f = &self.filters.value;
                let mips = f
                    .mip
                    .iter()
                    .map(|m| format!("{m:?}").to_uppercase())
                    .collect::<Vec<_>>();
                format!(
                    "{}; mip {}{}",
                    if f.linear { "bilinear" } else { "point only" },
                    mips.join(" "),
                    if f.trilinear_single_texture_only {
                        "; trilinear with one texture only"
                    } else {
                        ""
                    }
                )
            }),
            view("combiner", &self.combiner, {
                let c = &self.combiner.value;
                format!(
                    "{} bits, [{}, {}], clamp {}",
                    c.bits,
                    c.range_min,
                    c.range_max,
                    match c.clamp {
                        ClampPoint::PerStage => "per stage",
                        ClampPoint::Final => "at the end",
                    }
                )
            }),
            view(
                "bump_env_bits",
                &self.bump_env_bits,
                self.bump_env_bits.value.to_string(),
            ),
            view(
                "bilinear_weight_bits",
                &self.bilinear_weight_bits,
                self.bilinear_weight_bits.value.to_string(),
            ),
        ]);
        for (i, q) in self.quirks.iter().enumerate() {
            out.push(view(&format!("quirk {}", i + 1), q, q.value.clone()));
        }
        out
    }
}

/// One field of a profile as text ([`Profile::fields`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldView {
    /// The field's name (`max_blend_stages`, `op_placement DOTPRODUCT3`).
    pub name: String,
    /// Its value, as `profiles show` prints it.
    pub value: String,
    /// Its provenance.
    pub provenance: Provenance,
    /// The note the file gives.
    pub note: Option<String>,
}
