//! The `D3DCOLOR_ARGB` / `_RGBA` / `_XRGB` / `_COLORVALUE` macros (and the
//! native syntax's `argb(...)` etc.), evaluated to a packed `D3DCOLOR`.

use super::super::build::{Note, PResult, Pos};
use super::super::cursor::Cursor;
use super::super::lexer::clip;
use super::{or_expr, plain, Env, Family, Val, Want};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum ColorMacro {
    Argb,
    Rgba,
    Xrgb,
    ColorValue,
}

pub(super) fn color_macro(name: &str, native: bool) -> Option<ColorMacro> {
    let up = name.to_ascii_uppercase();
    let bare = match up.strip_prefix("D3DCOLOR_") {
        Some(b) => b,
        None if native => up.as_str(),
        None => return None,
    };
    match bare {
        "ARGB" => Some(ColorMacro::Argb),
        "RGBA" => Some(ColorMacro::Rgba),
        "XRGB" => Some(ColorMacro::Xrgb),
        "RGB" if native => Some(ColorMacro::Xrgb),
        "COLORVALUE" => Some(ColorMacro::ColorValue),
        _ => None,
    }
}

/// `D3DCOLOR_ARGB(a, r, g, b)` and friends, after the name.
pub(super) fn color(
    c: &mut Cursor<'_>,
    env: &Env<'_>,
    m: ColorMacro,
    name: &str,
    pos: Pos,
    depth: usize,
) -> PResult<Val> {
    let shown = clip(name);
    c.expect("(", &format!("after `{shown}`"))?;
    let mut args = Vec::new();
    if !c.is(")") {
        loop {
            let p = c.pos();
            let want = if m == ColorMacro::ColorValue {
                Want::Number
            } else {
                Want::Color
            };
            args.push((or_expr(c, env, want, depth + 1)?, p));
            if c.eat(",").is_none() {
                break;
            }
        }
    }
    c.expect(")", &format!("to close `{shown}(`"))?;
    let bytes = args
        .iter()
        .map(|(v, p)| component(m, v, *p))
        .collect::<PResult<Vec<u32>>>()?;
    let (a, r, g, b) = match (m, bytes.as_slice()) {
        (ColorMacro::Argb, &[a, r, g, b]) => (a, r, g, b),
        (ColorMacro::Rgba | ColorMacro::ColorValue, &[r, g, b, a]) => (a, r, g, b),
        (ColorMacro::Xrgb, &[r, g, b]) => (255, r, g, b),
        _ => {
            let params = match m {
                ColorMacro::Argb => "a, r, g, b",
                ColorMacro::Xrgb => "r, g, b",
                ColorMacro::Rgba | ColorMacro::ColorValue => "r, g, b, a",
            };
            let n = params.split(", ").count();
            return Err(Note::new(
                pos,
                format!("`{shown}` takes {n} arguments ({params}), found {}", args.len()),
            )
            .help(format!("write {shown}({params})")));
        }
    };
    Ok(plain((a << 24) | (r << 16) | (g << 8) | b))
}

/// One colour component as a byte.
fn component(m: ColorMacro, v: &Val, pos: Pos) -> PResult<u32> {
    if m == ColorMacro::ColorValue {
        let x = match v {
            Val::Float(x) => *x,
            Val::Int(i) if i.family == Family::Plain => f64::from(i.value),
            Val::Int(i) => {
                return Err(Note::new(
                    pos,
                    format!("expected a float 0..1, found {}", i.family.describe()),
                )
                .help("D3DCOLOR_COLORVALUE takes floats from 0.0 to 1.0"));
            }
        };
        if !(0.0..=1.0).contains(&x) {
            return Err(Note::new(pos, format!("colour component {x} is outside 0..1"))
                .help("D3DCOLOR_COLORVALUE takes floats from 0.0 to 1.0"));
        }
        // As the macro does: (DWORD)(x * 255.f), truncating.
        return Ok(((x as f32) * 255.0) as u32);
    }
    match v {
        Val::Int(i) if i.family == Family::Plain && i.value <= 255 => Ok(i.value),
        Val::Int(i) if i.family == Family::Plain => Err(Note::new(
            pos,
            format!("colour component {} is outside 0..255", i.value),
        )
        .help("each component is one byte, 0 to 255")),
        Val::Int(i) => Err(Note::new(
            pos,
            format!(
                "expected a colour component 0..255, found {}",
                i.family.describe()
            ),
        )
        .help("each component is one byte, 0 to 255")),
        Val::Float(_) => Err(
            Note::new(pos, "colour components here are integers 0..255, not floats")
                .help("use D3DCOLOR_COLORVALUE (colorvalue in the native syntax) for floats 0..1"),
        ),
    }
}
