//! Turns evaluated values into model values, checking them as Direct3D
//! would: op codes, `D3DTA_*` words (unknown bits rejected), RESULTARG's two
//! registers, texture-coordinate flags, finite floats, `D3DCOLOR`s.

use crate::stage::{Arg, ArgSource, ResultTarget, TextureOp};

use super::build::{Note, PResult};
use super::expr::{Family, IntVal, Spanned, Val};
use crate::texgen::TexGen;

const OP_HELP: &str = "COLOROP and ALPHAOP take a D3DTOP_* value, e.g. D3DTOP_MODULATE";
const ARG_HELP: &str =
    "an argument is D3DTA_DIFFUSE, CURRENT, TEXTURE, TFACTOR, SPECULAR, TEMP or CONSTANT, \
                        optionally | D3DTA_COMPLEMENT and/or | D3DTA_ALPHAREPLICATE";
const TCI_HELP: &str = "TEXCOORDINDEX takes a coordinate set number, optionally | D3DTSS_TCI_PASSTHRU, CAMERASPACENORMAL, CAMERASPACEPOSITION or CAMERASPACEREFLECTIONVECTOR";
const COLOR_HELP: &str = "write a D3DCOLOR such as 0x80ff8040 or D3DCOLOR_ARGB(128, 255, 128, 64)";

pub(crate) fn family_error(i: &IntVal, fallback: super::build::Pos, expected: &str) -> Note {
    match &i.named {
        Some((name, pos)) => Note::new(
            *pos,
            format!(
                "`{}` is {}, not {expected}",
                super::lexer::clip(name),
                i.family.describe()
            ),
        ),
        None => Note::new(
            fallback,
            format!("expected {expected}, found {}", i.family.describe()),
        ),
    }
}

/// The integer, if it is a plain number or of family `allow`.
pub(crate) fn int_of(v: &Spanned, allow: Family, expected: &str, help: &str) -> PResult<u32> {
    match &v.val {
        Val::Float(x) => {
            Err(Note::new(v.pos, format!("expected {expected}, found the float {x}")).help(help))
        }
        Val::Int(i) if i.family == Family::Plain || i.family == allow => Ok(i.value),
        Val::Int(i) => Err(family_error(i, v.pos, expected).help(help)),
    }
}

/// A `D3DTOP_*` value.
pub(crate) fn as_op(v: &Spanned) -> PResult<TextureOp> {
    let n = int_of(v, Family::Op, "a texture op (D3DTOP_*)", OP_HELP)?;
    TextureOp::from_code(n).ok_or_else(|| {
        Note::new(v.pos, format!("{n} is not a texture op code"))
            .help("D3DTOP_* codes run from 1 (D3DTOP_DISABLE) to 26 (D3DTOP_LERP)")
    })
}

/// A `D3DTA_*` word.
pub(crate) fn as_arg(v: &Spanned) -> PResult<Arg> {
    let n = int_of(v, Family::Arg, "an argument (D3DTA_*)", ARG_HELP)?;
    Arg::from_d3d(n).ok_or_else(|| {
        let extra = n & !0x3f;
        let note = if extra != 0 {
            Note::new(v.pos, format!("argument {n:#x} has unknown bits {extra:#x}"))
        } else {
            Note::new(
                v.pos,
                format!("argument {n:#x} selects no source (select bits {:#x})", n & 0xf),
            )
        };
        note.help(ARG_HELP)
    })
}

/// How an argument is spelt in Direct3D code.
pub(crate) fn describe_arg(a: Arg) -> String {
    let mut s = format!("D3DTA_{}", a.source.d3d_name());
    if a.complement {
        s.push_str(" | D3DTA_COMPLEMENT");
    }
    if a.alpha_replicate {
        s.push_str(" | D3DTA_ALPHAREPLICATE");
    }
    s
}

/// The RESULTARG register for an argument: CURRENT or TEMP, no modifiers.
pub(crate) fn result_of(a: Arg, pos: super::build::Pos) -> PResult<ResultTarget> {
    match (a.source, a.complement || a.alpha_replicate) {
        (ArgSource::Current, false) => Ok(ResultTarget::Current),
        (ArgSource::Temp, false) => Ok(ResultTarget::Temp),
        _ => Err(Note::new(
            pos,
            format!(
                "RESULTARG must be D3DTA_CURRENT or D3DTA_TEMP, found {}",
                describe_arg(a)
            ),
        )
        .help("a stage writes its result to the current register or to the temporary one")),
    }
}

/// A `D3DTSS_RESULTARG` value.
pub(crate) fn as_result(v: &Spanned) -> PResult<ResultTarget> {
    result_of(as_arg(v)?, v.pos)
}

/// A `TEXCOORDINDEX` value: the coordinate set (low 16 bits) and the texgen flag (high 16 bits).
pub(crate) fn as_texcoord(v: &Spanned) -> PResult<(u32, TexGen)> {
    let n = int_of(v, Family::Tci, "a texture-coordinate index", TCI_HELP)?;
    let flags = n & 0xffff_0000;
    match TexGen::from_flags(flags) {
        Some(g) => Ok((n & 0xffff, g)),
        None => Err(Note::new(v.pos, format!("unknown texture-coordinate flags {flags:#x}")).help(TCI_HELP)),
    }
}

/// The warning for a texgen flag texstage does not generate (SPHEREMAP),
/// and the flag it uses instead (PASSTHRU); `None` for the modelled flags.
pub(crate) fn unmodelled_texgen(g: TexGen, index: u32, pos: super::build::Pos) -> Option<Note> {
    (g == TexGen::SphereMap).then(|| {
        Note::new(
            pos,
            format!(
                "texgen (D3DTSS_TCI_{}) not modelled yet; set {index} is used as is",
                g.d3d_name()
            ),
        )
    })
}

/// A `D3DTSS_TEXTURETRANSFORMFLAGS` value: DISABLE, COUNT1..COUNT4, optionally `| D3DTTFF_PROJECTED`.
pub(crate) fn as_transform_flags(v: &Spanned) -> PResult<u32> {
    const HELP: &str =
        "write D3DTTFF_DISABLE or D3DTTFF_COUNT1..D3DTTFF_COUNT4, optionally | D3DTTFF_PROJECTED";
    let n = int_of(v, Family::Ttff, "texture-transform flags (D3DTTFF_*)", HELP)?;
    if crate::stage::TextureTransform::valid_flags(n) {
        Ok(n)
    } else {
        Err(Note::new(v.pos, format!("unknown texture-transform flags {n:#x}")).help(HELP))
    }
}

/// A nonzero f32 below the smallest normal (a subnormal): refused at load,
/// as NaN and ±Inf are (docs/extremes.md: a driver may flush it to 0, the
/// CPU would keep it, so the same file would draw two ways).
pub fn is_denormal(f: f32) -> bool {
    f != 0.0 && f.abs() < f32::MIN_POSITIVE
}

/// A float state. With `int_is_bits` (Direct3D code) an integer is the
/// DWORD bit pattern, as Direct3D reads it; otherwise it is the number.
pub(crate) fn as_float(v: &Spanned, int_is_bits: bool, state: &str) -> PResult<f32> {
    let f = match &v.val {
        Val::Float(x) => *x as f32,
        Val::Int(i) if i.family == Family::Plain => {
            if int_is_bits {
                f32::from_bits(i.value)
            } else {
                i.value as f32
            }
        }
        Val::Int(i) => return Err(family_error(i, v.pos, "a float").help("write a float, e.g. F2DW(0.5f)")),
    };
    // A DWORD written as an integer is its bit pattern (a small one is a
    // denormal, already warned about as Direct3D reads it); a denormal
    // written as a float is refused.
    let written_as_float = matches!(v.val, Val::Float(_));
    if f.is_finite() && !(written_as_float && is_denormal(f)) {
        return Ok(f);
    }
    if f.is_finite() {
        return Err(Note::new(
            v.pos,
            format!("{state} is a denormal float, {f:e}: cards and Vulkan drivers flush it to 0"),
        )
        .help("write 0, or a number of magnitude at least 1.2e-38 (f32's smallest normal)"));
    }
    let how = match &v.val {
        Val::Int(i) if int_is_bits => format!(" (the DWORD {:#010x} is the bit pattern of {f})", i.value),
        _ => String::new(),
    };
    let help = if int_is_bits {
        "write a finite float, e.g. F2DW(1.0f)"
    } else {
        "write a finite number, e.g. 1.0"
    };
    Err(Note::new(v.pos, format!("{state} must be finite, found {f}{how}")).help(help))
}

/// A `D3DCOLOR`.
pub(crate) fn as_color(v: &Spanned) -> PResult<u32> {
    int_of(v, Family::Plain, "a D3DCOLOR (0xAARRGGBB)", COLOR_HELP)
}

/// A stage number (not yet range-checked).
pub(crate) fn as_index(v: &Spanned) -> PResult<u32> {
    int_of(
        v,
        Family::Plain,
        "a stage number",
        "write the stage number, 0 to 7",
    )
}
