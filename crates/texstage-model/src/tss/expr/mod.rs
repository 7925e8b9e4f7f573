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

use super::build::{Note, PResult, Pos};
use super::cursor::Cursor;
use super::lexer::{clip, Tok};

mod color;
mod names;
mod types;

use color::{color, color_macro};
pub(crate) use names::unknown_name;
use names::{constant, float_constant};
pub(crate) use types::{Env, Family, IntVal, Spanned, Val, Var, Vars, Want};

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
            // A denormal written as a float is refused (values.rs, is_denormal).
            if crate::tss::is_denormal(f) {
                return Err(Note::new(
                    pos,
                    format!(
                        "`{}` of {f:e}: a denormal float, which cards and Vulkan drivers flush to 0",
                        clip(name)
                    ),
                )
                .help("write 0, or a number of magnitude at least 1.2e-38 (f32's smallest normal)"));
            }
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
