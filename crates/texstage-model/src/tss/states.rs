//! Direct3D state tables (`D3DTEXTURESTAGESTATETYPE` codes and the names
//! texstage knows) and "did you mean" suggestions.

use crate::stage::{ArgSource, TextureOp};

/// The colour or the alpha half of a stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Channel {
    Color,
    Alpha,
}

/// A float-valued stage state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FloatSlot {
    /// `BUMPENVMAT00, 01, 10, 11` (index 0..4).
    Mat(usize),
    LScale,
    LOffset,
}

/// What a texture stage state holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StateKind {
    Op(Channel),
    /// Argument `n` (0 = ARG0).
    Arg(Channel, usize),
    Result,
    TexCoord,
    Float(FloatSlot),
    Constant,
    /// A DX7/DX8 sampler state (Direct3D 9 moved these to `SetSamplerState`).
    Sampler(super::sampler::SamplerSlot),
    /// `D3DTSS_TEXTURETRANSFORMFLAGS`.
    Transform,
}

/// One `D3DTSS_*` state.
#[derive(Debug)]
pub(crate) struct StateDef {
    /// The name after `D3DTSS_` (also the [`crate::setup::StateRef`] name).
    pub name: &'static str,
    /// The `D3DTEXTURESTAGESTATETYPE` code.
    pub code: u32,
    pub kind: StateKind,
}

const fn def(name: &'static str, code: u32, kind: StateKind) -> StateDef {
    StateDef { name, code, kind }
}

use super::sampler::SamplerSlot as S;
use Channel::{Alpha, Color};
use StateKind::{Arg, Float, Op, Sampler};

/// Every texture stage state texstage recognises (D3D9 codes; DX7/DX8 agree).
pub(crate) const STAGE_STATES: &[StateDef] = &[
    def("COLOROP", 1, Op(Color)),
    def("COLORARG1", 2, Arg(Color, 1)),
    def("COLORARG2", 3, Arg(Color, 2)),
    def("ALPHAOP", 4, Op(Alpha)),
    def("ALPHAARG1", 5, Arg(Alpha, 1)),
    def("ALPHAARG2", 6, Arg(Alpha, 2)),
    def("BUMPENVMAT00", 7, Float(FloatSlot::Mat(0))),
    def("BUMPENVMAT01", 8, Float(FloatSlot::Mat(1))),
    def("BUMPENVMAT10", 9, Float(FloatSlot::Mat(2))),
    def("BUMPENVMAT11", 10, Float(FloatSlot::Mat(3))),
    def("TEXCOORDINDEX", 11, StateKind::TexCoord),
    def("ADDRESS", 12, Sampler(S::AddressUV)),
    def("ADDRESSU", 13, Sampler(S::AddressU)),
    def("ADDRESSV", 14, Sampler(S::AddressV)),
    def("BORDERCOLOR", 15, Sampler(S::BorderColor)),
    def("MAGFILTER", 16, Sampler(S::MagFilter)),
    def("MINFILTER", 17, Sampler(S::MinFilter)),
    def("MIPFILTER", 18, Sampler(S::MipFilter)),
    def("MIPMAPLODBIAS", 19, Sampler(S::LodBias)),
    def("MAXMIPLEVEL", 20, Sampler(S::MaxMipLevel)),
    def("MAXANISOTROPY", 21, Sampler(S::MaxAnisotropy)),
    def("BUMPENVLSCALE", 22, Float(FloatSlot::LScale)),
    def("BUMPENVLOFFSET", 23, Float(FloatSlot::LOffset)),
    def("TEXTURETRANSFORMFLAGS", 24, StateKind::Transform),
    def("ADDRESSW", 25, Sampler(S::AddressW)),
    def("COLORARG0", 26, Arg(Color, 0)),
    def("ALPHAARG0", 27, Arg(Alpha, 0)),
    def("RESULTARG", 28, StateKind::Result),
    def("CONSTANT", 32, StateKind::Constant),
];

/// The state named `name` (without `D3DTSS_`).
pub(crate) fn state_by_name(name: &str) -> Option<&'static StateDef> {
    STAGE_STATES.iter().find(|d| d.name == name)
}

/// The state with code `code`.
pub(crate) fn state_by_code(code: u32) -> Option<&'static StateDef> {
    STAGE_STATES.iter().find(|d| d.code == code)
}

/// The state of `kind`, for the native syntax.
pub(crate) fn state_of(kind: StateKind) -> Option<&'static StateDef> {
    STAGE_STATES.iter().find(|d| d.kind == kind)
}

/// `D3DRS_TEXTUREFACTOR` (and DX7's `D3DRENDERSTATE_TEXTUREFACTOR`).
pub(crate) const TEXTUREFACTOR_CODE: u32 = 60;

/// `D3DTSS_TCI_*` texture-coordinate flags.
/// `D3DTTFF_*` (`D3DTEXTURETRANSFORMFLAGS`).
pub(crate) const TTFF_FLAGS: &[(&str, u32)] = &[
    ("D3DTTFF_DISABLE", 0),
    ("D3DTTFF_COUNT1", 1),
    ("D3DTTFF_COUNT2", 2),
    ("D3DTTFF_COUNT3", 3),
    ("D3DTTFF_COUNT4", 4),
    ("D3DTTFF_PROJECTED", 256),
];

pub(crate) const TCI_FLAGS: &[(&str, u32)] = &[
    ("D3DTSS_TCI_PASSTHRU", 0),
    ("D3DTSS_TCI_CAMERASPACENORMAL", 0x1_0000),
    ("D3DTSS_TCI_CAMERASPACEPOSITION", 0x2_0000),
    ("D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR", 0x3_0000),
    ("D3DTSS_TCI_SPHEREMAP", 0x4_0000),
];

/// `D3DTA_*` names with their values (sources and modifiers).
pub(crate) fn arg_names() -> Vec<(String, u32)> {
    let mut v: Vec<(String, u32)> = ArgSource::ALL
        .iter()
        .map(|s| (format!("D3DTA_{}", s.d3d_name()), *s as u32))
        .collect();
    v.push(("D3DTA_COMPLEMENT".into(), crate::stage::D3DTA_COMPLEMENT));
    v.push(("D3DTA_ALPHAREPLICATE".into(), crate::stage::D3DTA_ALPHAREPLICATE));
    v.push(("D3DTA_SELECTMASK".into(), crate::stage::D3DTA_SELECTMASK));
    v
}

/// `D3DTOP_*` names.
pub(crate) fn op_names() -> Vec<String> {
    TextureOp::ALL
        .iter()
        .map(|op| format!("D3DTOP_{}", op.d3d_name()))
        .collect()
}

/// `D3DTSS_*` names.
pub(crate) fn state_names() -> Vec<String> {
    STAGE_STATES
        .iter()
        .map(|d| format!("D3DTSS_{}", d.name))
        .collect()
}

/// Edit distance between `a` and `b`, ignoring ASCII case.
fn distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().map(|c| c.to_ascii_uppercase()).collect();
    let b: Vec<char> = b.chars().map(|c| c.to_ascii_uppercase()).collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The candidate closest to `word`, if it is close enough to be a misspelling.
pub(crate) fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let len = word.chars().count();
    if len == 0 || len > 64 {
        return None;
    }
    let limit = (len / 3).max(2);
    let candidates: Vec<&str> = candidates.into_iter().collect();
    let near = candidates
        .iter()
        .map(|c| (distance(word, c), *c))
        .filter(|&(d, c)| d <= limit && d < len.max(c.chars().count()))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c);
    // Else a unique candidate sharing the first three characters (`dot3` -> `dotproduct3`).
    near.or_else(|| {
        let head: String = word.chars().take(3).collect::<String>().to_ascii_uppercase();
        let mut same = candidates
            .iter()
            .filter(|c| len >= 3 && c.to_ascii_uppercase().starts_with(&head));
        match (same.next(), same.next()) {
            (Some(c), None) => Some(*c),
            _ => None,
        }
    })
}

/// "did you mean `X`?" for a close candidate, else "expected one of A, B, ...".
pub(crate) fn suggest(word: &str, candidates: &[String]) -> String {
    match closest(word, candidates.iter().map(String::as_str)) {
        Some(c) => format!("did you mean `{c}`?"),
        None => format!("expected one of {}", candidates.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_are_consistent() {
        for d in STAGE_STATES {
            assert_eq!(state_by_name(d.name).map(|x| x.code), Some(d.code));
            assert_eq!(state_by_code(d.code).map(|x| x.name), Some(d.name));
        }
        assert!(state_of(Arg(Alpha, 0)).is_some_and(|d| d.code == 27));
    }

    #[test]
    fn suggestions_find_misspellings() {
        let ops = op_names();
        assert_eq!(suggest("D3DTOP_MODULTE", &ops), "did you mean `D3DTOP_MODULATE`?");
        assert!(suggest("zzz", &ops).starts_with("expected one of D3DTOP_DISABLE, "));
        assert_eq!(closest("texure", ["texture", "temp"]), Some("texture"));
        assert_eq!(closest("dot3", ["dotproduct3", "disable"]), Some("dotproduct3"));
        assert_eq!(closest("mod", ["modulate", "modulate2x"]), None);
    }
}
