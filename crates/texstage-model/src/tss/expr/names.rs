//! Names in expressions: C's float constants, every Direct3D constant
//! texstage knows (with its [`Family`]) and the error for a name that
//! means nothing where it is written.

use super::super::build::{Note, Pos};
use super::super::lexer::clip;
use super::super::states::{arg_names, op_names, suggest, TCI_FLAGS, TTFF_FLAGS};
use super::{Family, Want};
use crate::stage::TextureOp;

/// `NAN`, `INFINITY`, `FLT_MAX` (C's `<math.h>`/`<float.h>`; any case and `inf` in the native syntax).
pub(super) fn float_constant(name: &str, native: bool) -> Option<f64> {
    let name = if native {
        name.to_ascii_uppercase()
    } else {
        name.to_string()
    };
    match name.as_str() {
        "NAN" => Some(f64::NAN),
        "INFINITY" | "HUGE_VALF" | "HUGE_VAL" => Some(f64::INFINITY),
        "INF" if native => Some(f64::INFINITY),
        "FLT_MAX" => Some(f64::from(f32::MAX)),
        _ => None,
    }
}

/// A Direct3D constant name: its value and family.
pub(super) fn constant(name: &str) -> Option<(u32, Family)> {
    if let Some(rest) = name.strip_prefix("D3DTOP_") {
        return TextureOp::from_name(rest).map(|op| (op.code(), Family::Op));
    }
    if name.starts_with("D3DTA_") {
        return arg_names()
            .into_iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| (v, Family::Arg));
    }
    if let Some(&(_, v)) = TCI_FLAGS.iter().find(|(n, _)| *n == name) {
        return Some((v, Family::Tci));
    }
    if let Some(&(_, v)) = TTFF_FLAGS.iter().find(|(n, _)| *n == name) {
        return Some((v, Family::Ttff));
    }
    if let Some(found) = crate::tss::render::constant(name) {
        return Some(found);
    }
    if let Some(found) = crate::tss::sampler::constant(name) {
        return Some(found);
    }
    match name {
        "FALSE" | "false" => Some((0, Family::Plain)),
        "TRUE" | "true" => Some((1, Family::Plain)),
        _ => None,
    }
}

/// The error for a name that means nothing here, with a suggestion.
pub(crate) fn unknown_name(name: &str, pos: Pos, want: Want, native: bool) -> Note {
    let want = if name.starts_with("D3DTOP_") {
        Want::Op
    } else if name.starts_with("D3DTA_") {
        Want::Arg
    } else if name.starts_with("D3DTSS_TCI_") {
        Want::TexCoord
    } else {
        want
    };
    let shown = clip(name);
    if let Some(note) = crate::tss::render::unknown_constant(name, pos) {
        return note;
    }
    if let Some(note) = crate::tss::sampler::unknown_constant(name, pos) {
        return note;
    }
    match want {
        Want::Op => Note::new(pos, format!("unknown texture op `{shown}`")).help(suggest(name, &op_names())),
        Want::Arg => {
            let names: Vec<String> = arg_names().into_iter().map(|(n, _)| n).collect();
            Note::new(pos, format!("unknown argument `{shown}`")).help(suggest(name, &names))
        }
        Want::TexCoord => {
            let names: Vec<String> = TCI_FLAGS.iter().map(|(n, _)| n.to_string()).collect();
            Note::new(pos, format!("unknown texture-coordinate flag `{shown}`"))
                .help(format!("write the coordinate set number, optionally | a flag; {}", suggest(name, &names)))
        }
        Want::Float | Want::Number => Note::new(pos, format!("unknown variable `{shown}`")).help(if native {
            "write a number such as 0.5".to_string()
        } else {
            format!("declare it earlier in the pasted code (`float {shown} = 0.5f;`) or write the value, e.g. F2DW(0.5f)")
        }),
        Want::Color => Note::new(pos, format!("unknown name `{shown}`")).help(if native {
            "write a colour such as 0x80ff8040 or argb(128, 255, 128, 64)".to_string()
        } else {
            format!("write a value such as 0x80ff8040 or D3DCOLOR_ARGB(128, 255, 128, 64), or declare `DWORD {shown} = ...;` earlier")
        }),
        Want::Index => Note::new(pos, format!("unknown name `{shown}`")).help("write the stage number, 0 to 7"),
        Want::Render => Note::new(pos, format!("unknown name `{shown}`")).help(
            "write TRUE/FALSE, a number, or a D3DCMP_*, D3DBLEND_*, D3DBLENDOP_*, D3DFOG_* or \
             D3DCOLORWRITEENABLE_* name",
        ),
        Want::Sampler => Note::new(pos, format!("unknown name `{shown}`")).help(
            "sampler values are D3DTADDRESS_* (addressing), D3DTEXF_* (filters), D3DCOLORs and numbers",
        ),
    }
}
