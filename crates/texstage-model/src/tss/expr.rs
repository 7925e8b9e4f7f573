//! The small C expression language values are written in, shared by both
//! syntaxes: integer literals, `D3DTOP_*` / `D3DTA_*` / `D3DTSS_TCI_*`
//! names, `|`, parentheses, casts such as `(DWORD)`, float literals with a
//! sign, `F2DW(x)` / `FtoDW(x)`, `*(DWORD*)&f`, the `D3DCOLOR_*` macros and
//! variables declared earlier in the pasted code.
//!
//! Integers carry a [`Family`] (which kind of name produced them), so a
//! `D3DTA_TEXTURE` written where an op belongs is an error rather than
//! silently becoming `D3DTOP_SELECTARG1`. Nesting is capped so deeply
//! parenthesised input cannot exhaust the stack.

use std::collections::BTreeMap;

use crate::stage::TextureOp;

use super::build::{Note, PResult, Pos};
use super::cursor::Cursor;
use super::lexer::{clip, Tok};
use super::states::{arg_names, op_names, suggest, TCI_FLAGS, TTFF_FLAGS};

/// Which kind of name an integer came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Family {
    /// A number (or only numbers).
    Plain,
    /// `D3DTOP_*`.
    Op,
    /// `D3DTA_*`.
    Arg,
    /// `D3DTSS_TCI_*`.
    Tci,
    /// `D3DTTFF_*`.
    Ttff,
    /// `D3DCMP_*`.
    Cmp,
    /// `D3DBLEND_*`.
    Blend,
    /// `D3DBLENDOP_*`.
    BlendOp,
    /// `D3DFOG_*`.
    Fog,
    /// `D3DSHADE_*`.
    Shade,
    /// `D3DCOLORWRITEENABLE_*`.
    ColorWrite,
    /// `D3DTADDRESS_*`, `D3DTEXF_*` and DX7's `D3DTFG_*`/`D3DTFN_*`/`D3DTFP_*`.
    Sampler,
}

impl Family {
    pub fn describe(self) -> &'static str {
        match self {
            Family::Plain => "a number",
            Family::Op => "a texture op (D3DTOP_*)",
            Family::Arg => "an argument (D3DTA_*)",
            Family::Tci => "a texture-coordinate flag (D3DTSS_TCI_*)",
            Family::Ttff => "a texture-transform flag (D3DTTFF_*)",
            Family::Cmp => "a compare function (D3DCMP_*)",
            Family::Blend => "a blend factor (D3DBLEND_*)",
            Family::BlendOp => "a blend op (D3DBLENDOP_*)",
            Family::Fog => "a fog mode (D3DFOG_*)",
            Family::Shade => "a shade mode (D3DSHADE_*)",
            Family::ColorWrite => "a colour-write flag (D3DCOLORWRITEENABLE_*)",
            Family::Sampler => "a sampler value (D3DTADDRESS_*, D3DTEXF_*)",
        }
    }
}

/// An integer value, its family, and the first name that gave it the family.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct IntVal {
    pub value: u32,
    pub family: Family,
    pub named: Option<(String, Pos)>,
}

/// An evaluated value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Val {
    Int(IntVal),
    Float(f64),
}

/// A value and where its expression starts.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Spanned {
    pub val: Val,
    pub pos: Pos,
}

/// A variable declared in pasted code.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Var {
    Float(f32),
    Int(IntVal),
    /// Declared, but its initialiser (at this position) could not be evaluated.
    Unknown(Pos),
}

/// Variables by name.
pub(crate) type Vars = BTreeMap<String, Var>;

/// What the value is for (only shapes error messages).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Want {
    Op,
    Arg,
    TexCoord,
    Color,
    /// A float state: in Direct3D code an integer there is a bit pattern.
    Float,
    /// A number read as a float (`F2DW(-1)`, `float f = 2;`, native floats): integers are values.
    Number,
    Index,
    /// A render-state value (`TRUE`, `D3DCMP_*`, `D3DBLEND_*`, ...).
    Render,
    /// A sampler state's value (address mode, filter, colour, number).
    Sampler,
}

/// What names mean while evaluating.
pub(crate) struct Env<'v> {
    pub vars: &'v Vars,
    /// The native syntax: `argb(...)` without the `D3DCOLOR_` prefix.
    pub native: bool,
}

const MAX_DEPTH: usize = 32;

fn plain(value: u32) -> Val {
    Val::Int(IntVal {
        value,
        family: Family::Plain,
        named: None,
    })
}

/// Evaluates one value expression.
pub(crate) fn value(c: &mut Cursor<'_>, env: &Env<'_>, want: Want) -> PResult<Spanned> {
    let pos = c.pos();
    let val = or_expr(c, env, want, 0)?;
    Ok(Spanned { val, pos })
}

fn expected(want: Want, native: bool) -> &'static str {
    match (want, native) {
        (Want::Op, _) => "a texture op (D3DTOP_*)",
        (Want::Arg, _) => "an argument (D3DTA_*)",
        (Want::TexCoord, _) => "a texture-coordinate index",
        (Want::Color, false) => "a D3DCOLOR value such as 0x80ff8040 or D3DCOLOR_ARGB(128, 255, 128, 64)",
        (Want::Color, true) => "a colour such as 0x80ff8040 or argb(128, 255, 128, 64)",
        (Want::Float | Want::Number, _) => "a float value",
        (Want::Index, _) => "a stage number",
        (Want::Render, _) => "a render-state value",
        (Want::Sampler, _) => "a sampler state value such as D3DTADDRESS_CLAMP or D3DTEXF_LINEAR",
    }
}

fn or_expr(c: &mut Cursor<'_>, env: &Env<'_>, want: Want, depth: usize) -> PResult<Val> {
    let mut lhs = unary(c, env, want, depth)?;
    while let Some(bar) = c.eat("|") {
        let rhs = unary(c, env, want, depth)?;
        lhs = combine(lhs, rhs, bar.pos)?;
    }
    Ok(lhs)
}

fn combine(l: Val, r: Val, bar: Pos) -> PResult<Val> {
    let (Val::Int(a), Val::Int(b)) = (l, r) else {
        return Err(Note::new(bar, "`|` combines integers and names, not floats")
            .help("write the flags on both sides of `|` as D3DTA_* names or integers"));
    };
    let (family, named) = match (a.family, b.family) {
        (_, Family::Plain) => (a.family, a.named),
        (Family::Plain, _) => (b.family, b.named),
        (x, y) if x == y => (x, a.named),
        _ => {
            let (bn, bpos) = b.named.unwrap_or_else(|| (String::new(), bar));
            let an = a.named.map(|(n, _)| n).unwrap_or_default();
            return Err(Note::new(
                bpos,
                format!(
                    "cannot combine `{bn}` ({}) with `{an}` ({})",
                    b.family.describe(),
                    a.family.describe()
                ),
            )
            .help("each state takes one kind of value"));
        }
    };
    Ok(Val::Int(IntVal {
        value: a.value | b.value,
        family,
        named,
    }))
}

fn too_deep(pos: Pos) -> Note {
    Note::new(pos, "expression nested too deeply").help("remove some parentheses")
}

fn unary(c: &mut Cursor<'_>, env: &Env<'_>, want: Want, depth: usize) -> PResult<Val> {
    if depth > MAX_DEPTH {
        return Err(too_deep(c.pos()));
    }
    let Some(t) = c.peek() else {
        return Err(c.error_expected(expected(want, env.native)));
    };
    match &t.tok {
        Tok::Punct("-") => {
            c.bump();
            match unary(c, env, want, depth + 1)? {
                Val::Float(x) => Ok(Val::Float(-x)),
                Val::Int(i) if i.value == 0 => Ok(Val::Int(i)),
                Val::Int(i) if i.family == Family::Plain && (want == Want::Number || env.native) => {
                    Ok(Val::Float(-f64::from(i.value)))
                }
                Val::Int(_) => {
                    let help = if want == Want::Float {
                        "write a float, e.g. -1.0f"
                    } else {
                        "Direct3D state values are unsigned DWORDs"
                    };
                    Err(Note::new(t.pos, "a negative integer is not a Direct3D value here").help(help))
                }
            }
        }
        Tok::Punct("+") => {
            c.bump();
            unary(c, env, want, depth + 1)
        }
        Tok::Punct("*") => {
            c.bump();
            deref(c, env, depth + 1)
        }
        Tok::Punct("(") => {
            if let Some(n) = cast_len(c) {
                for _ in 0..n {
                    c.bump();
                }
                return unary(c, env, want, depth + 1);
            }
            c.bump();
            let v = or_expr(c, env, want, depth + 1)?;
            c.expect(")", "to close the parenthesis")?;
            Ok(v)
        }
        Tok::Int(n) => {
            c.bump();
            Ok(plain(*n))
        }
        Tok::Float(x) => {
            c.bump();
            Ok(Val::Float(*x))
        }
        Tok::Ident(name) => {
            c.bump();
            ident(c, env, want, name, t.pos, depth)
        }
        _ => Err(c.error_expected(expected(want, env.native))),
    }
}

/// C type names a cast may use.
fn is_type_word(s: &str) -> bool {
    matches!(
        s,
        "DWORD"
            | "UINT"
            | "ULONG"
            | "INT"
            | "LONG"
            | "BYTE"
            | "WORD"
            | "FLOAT"
            | "float"
            | "double"
            | "int"
            | "unsigned"
            | "signed"
            | "long"
            | "short"
            | "char"
            | "const"
            | "D3DCOLOR"
            | "LPDWORD"
            | "PDWORD"
            | "uint32_t"
            | "int32_t"
            | "u32"
            | "UINT32"
            | "DWORD32"
    ) || (s.len() > 3
        && s.starts_with("D3D")
        && s.chars().all(|c| c.is_ascii_uppercase() || c.is_ascii_digit()))
}

/// At `(`: the number of tokens of a cast such as `(DWORD)` or `(DWORD *)`, if it is one.
pub(crate) fn cast_len(c: &Cursor<'_>) -> Option<usize> {
    if !c.is("(") {
        return None;
    }
    let mut n = 1;
    let mut words = 0;
    loop {
        let t = c.nth(n)?;
        match &t.tok {
            Tok::Ident(s) if is_type_word(s) => words += 1,
            Tok::Punct("*") if words > 0 => {}
            Tok::Punct(")") if words > 0 => return Some(n + 1),
            _ => return None,
        }
        n += 1;
    }
}

/// After `*`: `(DWORD*)&f`, `((DWORD*)&f)`, `(DWORD*)(&f)`: reinterprets `f` as a DWORD.
fn deref(c: &mut Cursor<'_>, env: &Env<'_>, depth: usize) -> PResult<Val> {
    if depth > MAX_DEPTH {
        return Err(too_deep(c.pos()));
    }
    if c.eat("&").is_some() {
        let Some((name, pos)) = c.ident() else {
            return Err(c.error_expected("a variable name after `&`"));
        };
        return match variable(env, name, pos, Want::Float)? {
            Val::Float(x) => Ok(plain((x as f32).to_bits())),
            int => Ok(int),
        };
    }
    if c.is("(") {
        if let Some(n) = cast_len(c) {
            for _ in 0..n {
                c.bump();
            }
            return deref(c, env, depth + 1);
        }
        c.bump();
        let v = deref(c, env, depth + 1)?;
        c.expect(")", "to close the parenthesis")?;
        return Ok(v);
    }
    Err(c.error_expected("`(DWORD*)&variable` after `*`"))
}

fn variable(env: &Env<'_>, name: &str, pos: Pos, want: Want) -> PResult<Val> {
    match env.vars.get(name) {
        Some(Var::Float(f)) => Ok(Val::Float(f64::from(*f))),
        Some(Var::Int(i)) => Ok(Val::Int(i.clone())),
        Some(Var::Unknown(decl)) => Err(Note::new(pos, format!("the value of `{}` is unknown", clip(name))).help(
            format!(
                "its declaration on line {} gives no value texstage can evaluate; write the value here instead",
                decl.line
            ),
        )),
        None => Err(unknown_name(name, pos, want, env.native)),
    }
}

/// The `F2DW`-style helpers of the DirectX SDK samples.
fn is_float_to_dword(name: &str) -> bool {
    matches!(
        name.to_ascii_uppercase().as_str(),
        "F2DW"
            | "FTODW"
            | "F2DWORD"
            | "FTODWORD"
            | "FLOATTODWORD"
            | "FLOAT2DWORD"
            | "FLOAT_TO_DWORD"
            | "FLOATASDWORD"
    )
}

fn ident(c: &mut Cursor<'_>, env: &Env<'_>, want: Want, name: &str, pos: Pos, depth: usize) -> PResult<Val> {
    if c.is("(") {
        if !env.native && is_float_to_dword(name) {
            c.bump();
            let arg = or_expr(c, env, Want::Number, depth + 1)?;
            c.expect(")", &format!("to close `{}(`", clip(name)))?;
            let f = match arg {
                Val::Float(x) => x as f32,
                Val::Int(IntVal {
                    value,
                    family: Family::Plain,
                    ..
                }) => value as f32,
                Val::Int(i) => {
                    return Err(Note::new(
                        pos,
                        format!("`{}` takes a float, not {}", clip(name), i.family.describe()),
                    )
                    .help("write e.g. F2DW(0.5f)"));
                }
            };
            return Ok(plain(f.to_bits()));
        }
        if let Some(m) = color_macro(name, env.native) {
            return color(c, env, m, name, pos, depth);
        }
        let help = if env.native {
            "colours may use argb(a, r, g, b), rgba(r, g, b, a), xrgb(r, g, b) or colorvalue(r, g, b, a); \
             floats are plain numbers"
        } else {
            "values may use D3DCOLOR_ARGB, D3DCOLOR_RGBA, D3DCOLOR_XRGB, D3DCOLOR_COLORVALUE and F2DW/FtoDW"
        };
        return Err(Note::new(pos, format!("unknown function `{}`", clip(name))).help(help));
    }
    if let Some((value, family)) = constant(name) {
        return Ok(Val::Int(IntVal {
            value,
            family,
            named: Some((name.to_string(), pos)),
        }));
    }
    if let Some(x) = float_constant(name, env.native) {
        return Ok(Val::Float(x));
    }
    variable(env, name, pos, want)
}

/// `NAN`, `INFINITY`, `FLT_MAX` (C's `<math.h>`/`<float.h>`; any case and `inf` in the native syntax).
fn float_constant(name: &str, native: bool) -> Option<f64> {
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
fn constant(name: &str) -> Option<(u32, Family)> {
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
    if let Some(found) = super::render::constant(name) {
        return Some(found);
    }
    if let Some(found) = super::sampler::constant(name) {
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
    if let Some(note) = super::render::unknown_constant(name, pos) {
        return note;
    }
    if let Some(note) = super::sampler::unknown_constant(name, pos) {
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

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ColorMacro {
    Argb,
    Rgba,
    Xrgb,
    ColorValue,
}

fn color_macro(name: &str, native: bool) -> Option<ColorMacro> {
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
fn color(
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
