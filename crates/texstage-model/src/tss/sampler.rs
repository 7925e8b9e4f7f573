//! Sampler state in both syntaxes: the `D3DSAMP_*` table, the value names
//! (`D3DTADDRESS_*`, `D3DTEXF_*` and DX7's `D3DTFG_*`/`D3DTFN_*`/`D3DTFP_*`),
//! decoding a value into the model, and [`Builder::set_sampler`].
//!
//! Filter numbering: a named value is decoded by its own enumeration, so
//! DX7's `D3DTFP_POINT` (2) and D3D9's `D3DTEXF_POINT` (1) both mean point.
//! A raw number is read as a DX8/D3D9 `D3DTEXTUREFILTERTYPE` (`D3DTEXF_*`),
//! whichever call wrote it: DX7's TSS filter states numbered their values
//! differently only for the cubic/anisotropic filters and for MIPFILTER
//! (`D3DTFP_NONE` = 1), which a DX7 file spells by name in practice.

use crate::sampler::{MipFilter, SamplerState, TextureAddress, TextureFilter};
use crate::setup::StateRef;

use super::build::{Builder, Note, PResult, Pos};
use super::expr::{Family, Spanned, Val};
use super::lexer::clip;
use super::states::suggest;
use super::values::as_float;

/// Which sampler state a setting writes. `AddressUV` (DX7 `D3DTSS_ADDRESS`,
/// native `address`) writes U and V; `Filters` (native `filter`) writes MAG and MIN.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SamplerSlot {
    AddressUV,
    AddressU,
    AddressV,
    AddressW,
    BorderColor,
    Filters,
    MagFilter,
    MinFilter,
    MipFilter,
    LodBias,
    MaxMipLevel,
    MaxAnisotropy,
}

impl SamplerSlot {
    /// The state name (`D3DSAMP_` and `D3DTSS_` agree), also the [`StateRef`] name.
    pub fn name(self) -> &'static str {
        match self {
            SamplerSlot::AddressUV => "ADDRESS",
            SamplerSlot::AddressU => "ADDRESSU",
            SamplerSlot::AddressV => "ADDRESSV",
            SamplerSlot::AddressW => "ADDRESSW",
            SamplerSlot::BorderColor => "BORDERCOLOR",
            SamplerSlot::Filters => "FILTER",
            SamplerSlot::MagFilter => "MAGFILTER",
            SamplerSlot::MinFilter => "MINFILTER",
            SamplerSlot::MipFilter => "MIPFILTER",
            SamplerSlot::LodBias => "MIPMAPLODBIAS",
            SamplerSlot::MaxMipLevel => "MAXMIPLEVEL",
            SamplerSlot::MaxAnisotropy => "MAXANISOTROPY",
        }
    }

    /// The single states this slot writes.
    fn parts(self) -> &'static [SamplerSlot] {
        match self {
            SamplerSlot::AddressUV => &[SamplerSlot::AddressU, SamplerSlot::AddressV],
            SamplerSlot::Filters => &[SamplerSlot::MagFilter, SamplerSlot::MinFilter],
            SamplerSlot::AddressU => &[SamplerSlot::AddressU],
            SamplerSlot::AddressV => &[SamplerSlot::AddressV],
            SamplerSlot::AddressW => &[SamplerSlot::AddressW],
            SamplerSlot::BorderColor => &[SamplerSlot::BorderColor],
            SamplerSlot::MagFilter => &[SamplerSlot::MagFilter],
            SamplerSlot::MinFilter => &[SamplerSlot::MinFilter],
            SamplerSlot::MipFilter => &[SamplerSlot::MipFilter],
            SamplerSlot::LodBias => &[SamplerSlot::LodBias],
            SamplerSlot::MaxMipLevel => &[SamplerSlot::MaxMipLevel],
            SamplerSlot::MaxAnisotropy => &[SamplerSlot::MaxAnisotropy],
        }
    }
}

/// A checked sampler value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SamplerValue {
    Address(TextureAddress),
    Color(u32),
    Filter(TextureFilter),
    Mip(MipFilter),
    Float(f32),
    Int(u32),
}

/// `D3DSAMPLERSTATETYPE`: name, code, and the slot (`None`: recognised, not modelled).
pub(crate) const SAMPLER_STATES: &[(&str, u32, Option<SamplerSlot>)] = &[
    ("ADDRESSU", 1, Some(SamplerSlot::AddressU)),
    ("ADDRESSV", 2, Some(SamplerSlot::AddressV)),
    ("ADDRESSW", 3, Some(SamplerSlot::AddressW)),
    ("BORDERCOLOR", 4, Some(SamplerSlot::BorderColor)),
    ("MAGFILTER", 5, Some(SamplerSlot::MagFilter)),
    ("MINFILTER", 6, Some(SamplerSlot::MinFilter)),
    ("MIPFILTER", 7, Some(SamplerSlot::MipFilter)),
    ("MIPMAPLODBIAS", 8, Some(SamplerSlot::LodBias)),
    ("MAXMIPLEVEL", 9, Some(SamplerSlot::MaxMipLevel)),
    ("MAXANISOTROPY", 10, Some(SamplerSlot::MaxAnisotropy)),
    ("SRGBTEXTURE", 11, None),
    ("ELEMENTINDEX", 12, None),
    ("DMAPOFFSET", 13, None),
];

/// `D3DSAMP_*` names.
pub(crate) fn sampler_state_names() -> Vec<String> {
    SAMPLER_STATES
        .iter()
        .map(|(n, ..)| format!("D3DSAMP_{n}"))
        .collect()
}

/// `D3DTEXTUREFILTERTYPE` (D3D9/DX8): name and code.
const TEXF: &[(&str, u32)] = &[
    ("NONE", 0),
    ("POINT", 1),
    ("LINEAR", 2),
    ("ANISOTROPIC", 3),
    ("PYRAMIDALQUAD", 6),
    ("GAUSSIANQUAD", 7),
    ("CONVOLUTIONMONO", 8),
];
/// DX7 `D3DTEXTUREMAGFILTER`.
const TFG: &[(&str, u32)] = &[
    ("POINT", 1),
    ("LINEAR", 2),
    ("FLATCUBIC", 3),
    ("GAUSSIANCUBIC", 4),
    ("ANISOTROPIC", 5),
];
/// DX7 `D3DTEXTUREMINFILTER`.
const TFN: &[(&str, u32)] = &[("POINT", 1), ("LINEAR", 2), ("ANISOTROPIC", 3)];
/// DX7 `D3DTEXTUREMIPFILTER`.
const TFP: &[(&str, u32)] = &[("NONE", 1), ("POINT", 2), ("LINEAR", 3)];

/// The sampler-number names of `d3d9types.h`.
const SAMPLER_NUMBERS: &[(&str, u32)] = &[
    ("D3DDMAPSAMPLER", 256),
    ("D3DVERTEXTEXTURESAMPLER0", 257),
    ("D3DVERTEXTEXTURESAMPLER1", 258),
    ("D3DVERTEXTEXTURESAMPLER2", 259),
    ("D3DVERTEXTEXTURESAMPLER3", 260),
];

const PREFIXES: &[(&str, &[(&str, u32)])] = &[
    ("D3DTEXF_", TEXF),
    ("D3DTFG_", TFG),
    ("D3DTFN_", TFN),
    ("D3DTFP_", TFP),
];

/// A sampler constant's value and family, for the expression evaluator.
pub(crate) fn constant(name: &str) -> Option<(u32, Family)> {
    if let Some(&(_, v)) = SAMPLER_NUMBERS.iter().find(|(n, _)| *n == name) {
        return Some((v, Family::Plain));
    }
    if let Some(rest) = name.strip_prefix("D3DTADDRESS_") {
        return TextureAddress::from_name(rest)
            .filter(|a| a.d3d_name() == rest)
            .map(|a| (a.code(), Family::Sampler));
    }
    PREFIXES.iter().find_map(|(prefix, table)| {
        let rest = name.strip_prefix(prefix)?;
        table
            .iter()
            .find(|(n, _)| *n == rest)
            .map(|&(_, v)| (v, Family::Sampler))
    })
}

fn names_with(prefix: &str, table: &[(&str, u32)]) -> Vec<String> {
    table.iter().map(|(n, _)| format!("{prefix}{n}")).collect()
}

fn address_names() -> Vec<String> {
    TextureAddress::ALL
        .iter()
        .map(|a| format!("D3DTADDRESS_{}", a.d3d_name()))
        .collect()
}

/// The error for an unknown name with a sampler-value prefix, if it has one.
pub(crate) fn unknown_constant(name: &str, pos: Pos) -> Option<Note> {
    let shown = clip(name);
    if name.starts_with("D3DTADDRESS_") {
        return Some(
            Note::new(pos, format!("unknown texture address mode `{shown}`"))
                .help(suggest(name, &address_names())),
        );
    }
    let (prefix, table) = PREFIXES.iter().find(|(p, _)| name.starts_with(p))?;
    Some(
        Note::new(pos, format!("unknown texture filter `{shown}`"))
            .help(suggest(name, &names_with(prefix, table))),
    )
}

/// The name that gave `v` its value, when it is a sampler constant.
fn sampler_name(v: &Spanned) -> Option<&str> {
    match &v.val {
        Val::Int(i) if i.family == Family::Sampler => i.named.as_ref().map(|(n, _)| n.as_str()),
        _ => None,
    }
}

/// An integer that is a number or a sampler name, else an error naming what was found.
fn int_of(v: &Spanned, what: &str, help: &str) -> PResult<u32> {
    match &v.val {
        Val::Int(i) if i.family == Family::Plain || i.family == Family::Sampler => Ok(i.value),
        Val::Int(i) => {
            let (pos, name) = match &i.named {
                Some((n, p)) => (*p, format!("`{}` is {}", clip(n), i.family.describe())),
                None => (v.pos, format!("found {}", i.family.describe())),
            };
            Err(Note::new(pos, format!("{name}, not {what}")).help(help))
        }
        Val::Float(x) => Err(Note::new(v.pos, format!("expected {what}, found the float {x}")).help(help)),
    }
}

const ADDRESS_HELP: &str =
    "address modes are D3DTADDRESS_WRAP (1), MIRROR (2), CLAMP (3), BORDER (4), MIRRORONCE (5)";
const FILTER_HELP: &str = "filters are D3DTEXF_POINT (1) or D3DTEXF_LINEAR (2); D3DTEXF_ANISOTROPIC (3), \
     PYRAMIDALQUAD (6) and GAUSSIANQUAD (7) are read as LINEAR";
const MIP_HELP: &str = "mip filters are D3DTEXF_NONE (0), D3DTEXF_POINT (1), D3DTEXF_LINEAR (2) \
     (DX7: D3DTFP_NONE, D3DTFP_POINT, D3DTFP_LINEAR)";

/// Decodes `v` for `slot`; `warn` receives notes about values read as something else.
pub(crate) fn decode(
    slot: SamplerSlot,
    v: &Spanned,
    int_is_bits: bool,
    warn: &mut Vec<Note>,
) -> PResult<SamplerValue> {
    let name = sampler_name(v).map(str::to_string);
    let named_pos = match &v.val {
        Val::Int(i) => i.named.as_ref().map_or(v.pos, |(_, p)| *p),
        Val::Float(_) => v.pos,
    };
    let wrong_kind = |expected: &str, help: &str| -> Option<Note> {
        let n = name.as_deref()?;
        let ok = match expected {
            "address" => n.starts_with("D3DTADDRESS_"),
            "mag" => n.starts_with("D3DTEXF_") || n.starts_with("D3DTFG_"),
            "min" => n.starts_with("D3DTEXF_") || n.starts_with("D3DTFN_"),
            "both" => n.starts_with("D3DTEXF_"),
            _ => n.starts_with("D3DTEXF_") || n.starts_with("D3DTFP_"),
        };
        (!ok).then(|| {
            Note::new(
                named_pos,
                format!("`{}` is not a value of {}", clip(n), slot.name()),
            )
            .help(help.to_string())
        })
    };
    match slot {
        SamplerSlot::AddressUV | SamplerSlot::AddressU | SamplerSlot::AddressV | SamplerSlot::AddressW => {
            if let Some(e) = wrong_kind("address", ADDRESS_HELP) {
                return Err(e);
            }
            let n = int_of(v, "a texture address mode (D3DTADDRESS_*)", ADDRESS_HELP)?;
            TextureAddress::from_code(n)
                .map(SamplerValue::Address)
                .ok_or_else(|| {
                    Note::new(v.pos, format!("{n} is not a texture address mode")).help(ADDRESS_HELP)
                })
        }
        SamplerSlot::BorderColor => {
            let help = "write a D3DCOLOR such as 0xff00ff00 or D3DCOLOR_ARGB(255, 0, 255, 0)";
            let n = int_of(v, "a D3DCOLOR (0xAARRGGBB)", help)?;
            match name {
                None => Ok(SamplerValue::Color(n)),
                Some(n) => Err(Note::new(named_pos, format!("`{}` is not a D3DCOLOR", clip(&n))).help(help)),
            }
        }
        SamplerSlot::Filters | SamplerSlot::MagFilter | SamplerSlot::MinFilter => {
            let kind = match slot {
                SamplerSlot::MinFilter => "min",
                SamplerSlot::MagFilter => "mag",
                _ => "both",
            };
            if let Some(e) = wrong_kind(kind, FILTER_HELP) {
                return Err(e);
            }
            let n = int_of(v, "a texture filter (D3DTEXF_*)", FILTER_HELP)?;
            let table = match name.as_deref().and_then(|n| n.split_once('_')).map(|(p, _)| p) {
                Some("D3DTFG") => TFG,
                Some("D3DTFN") => TFN,
                _ => TEXF,
            };
            let label = table.iter().find(|(_, c)| *c == n).map(|(l, _)| *l);
            let filter = match label {
                Some("POINT") => TextureFilter::Point,
                Some("LINEAR") => TextureFilter::Linear,
                Some("NONE") => {
                    warn.push(Note::new(named_pos, format!("{} = NONE is read as POINT", slot.name())).help(
                        "D3DTEXF_NONE is a MIPFILTER value; for MAGFILTER and MINFILTER it samples like POINT (DXVK)",
                    ));
                    TextureFilter::Point
                }
                Some(
                    l @ ("ANISOTROPIC" | "PYRAMIDALQUAD" | "GAUSSIANQUAD" | "FLATCUBIC" | "GAUSSIANCUBIC"),
                ) => {
                    warn.push(
                        Note::new(named_pos, format!("{} {l} is not modelled; read as LINEAR", slot.name()))
                            .help("texstage filters bilinearly; anisotropic, cubic and quad filters are not modelled"),
                    );
                    TextureFilter::Linear
                }
                _ => {
                    return Err(
                        Note::new(v.pos, format!("{n} is not a texture filter for {}", slot.name()))
                            .help(FILTER_HELP),
                    )
                }
            };
            Ok(SamplerValue::Filter(filter))
        }
        SamplerSlot::MipFilter => {
            if let Some(e) = wrong_kind("mip", MIP_HELP) {
                return Err(e);
            }
            let n = int_of(v, "a mip filter (D3DTEXF_*)", MIP_HELP)?;
            let dx7 = name.as_deref().is_some_and(|n| n.starts_with("D3DTFP_"));
            let table = if dx7 { TFP } else { TEXF };
            let label = table.iter().find(|(_, c)| *c == n).map(|(l, _)| *l);
            let mip = match label {
                Some("NONE") => MipFilter::None,
                Some("POINT") => MipFilter::Point,
                Some("LINEAR") => MipFilter::Linear,
                Some(l @ ("ANISOTROPIC" | "PYRAMIDALQUAD" | "GAUSSIANQUAD")) => {
                    warn.push(
                        Note::new(named_pos, format!("MIPFILTER {l} is read as LINEAR")).help(MIP_HELP),
                    );
                    MipFilter::Linear
                }
                _ => return Err(Note::new(v.pos, format!("{n} is not a mip filter")).help(MIP_HELP)),
            };
            Ok(SamplerValue::Mip(mip))
        }
        SamplerSlot::LodBias => as_float(v, int_is_bits, "MIPMAPLODBIAS").map(SamplerValue::Float),
        SamplerSlot::MaxMipLevel => {
            let n = int_of(
                v,
                "a mip level number",
                "write the level index; 0 is the full-size image",
            )?;
            if name.is_some() {
                return Err(
                    Note::new(named_pos, "MAXMIPLEVEL takes a level number, not a name")
                        .help("write the level index; 0 is the full-size image"),
                );
            }
            Ok(SamplerValue::Int(n))
        }
        SamplerSlot::MaxAnisotropy => {
            let help = "MAXANISOTROPY is 1 (the default) to the device's maximum, e.g. 16";
            let n = int_of(v, "a number", help)?;
            if name.is_some() || n == 0 {
                return Err(
                    Note::new(named_pos, format!("MAXANISOTROPY must be at least 1, found {n}")).help(help),
                );
            }
            if n > 1 {
                warn.push(Note::new(v.pos, format!("MAXANISOTROPY {n} has no effect")).help(
                    "anisotropic filtering is not modelled (it is read as LINEAR), so its maximum is unused",
                ));
            }
            Ok(SamplerValue::Int(n))
        }
    }
}

fn apply(s: &mut SamplerState, slot: SamplerSlot, value: SamplerValue) -> bool {
    match (slot, value) {
        (SamplerSlot::AddressU, SamplerValue::Address(a)) => s.address_u = a,
        (SamplerSlot::AddressV, SamplerValue::Address(a)) => s.address_v = a,
        (SamplerSlot::AddressW, SamplerValue::Address(a)) => s.address_w = a,
        (SamplerSlot::BorderColor, SamplerValue::Color(c)) => s.border_color = c,
        (SamplerSlot::MagFilter, SamplerValue::Filter(f)) => s.mag_filter = f,
        (SamplerSlot::MinFilter, SamplerValue::Filter(f)) => s.min_filter = f,
        (SamplerSlot::MipFilter, SamplerValue::Mip(m)) => s.mip_filter = m,
        (SamplerSlot::LodBias, SamplerValue::Float(f)) => s.mip_lod_bias = f,
        (SamplerSlot::MaxMipLevel, SamplerValue::Int(n)) => s.max_mip_level = n,
        (SamplerSlot::MaxAnisotropy, SamplerValue::Int(n)) => s.max_anisotropy = n,
        _ => return false,
    }
    true
}

impl Builder {
    /// Writes a sampler state of `stage` (already range-checked), recording
    /// each single state it sets (`ADDRESS` records ADDRESSU and ADDRESSV).
    pub fn set_sampler(&mut self, stage: usize, slot: SamplerSlot, value: SamplerValue, pos: Pos) {
        for &part in slot.parts() {
            let Some(s) = self.setup.samplers.get_mut(stage) else {
                return;
            };
            if apply(s, part, value) {
                self.record(StateRef::stage(stage, part.name()), pos);
            }
        }
    }

    /// Notes gathered by [`decode`], as warnings.
    pub fn warn_all(&mut self, notes: Vec<Note>) {
        for n in notes {
            self.warn(n);
        }
    }
}
