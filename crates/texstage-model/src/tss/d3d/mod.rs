//! Pasted Direct3D 7/8/9 code: `SetTextureStageState`, `SetRenderState`,
//! `SetTexture` calls (with any receiver, DXUT-style wrappers and the C
//! `IDirect3DDevice9_*` macros), `float`/`DWORD` declarations their values
//! may use, and everything else reported as a warning.
//!
//! Statements end at `;`. Braces only group: the statements inside a block
//! are read in order, and `if`/`for`/`while`/`switch`/`else`/`do` (and a
//! function header before `{`) are reported as not modelled, never silently
//! honoured or dropped.

mod calls;
mod colorkey;
mod fvf;
mod macros;
pub use macros::{MAX_DEPTH as MAX_MACRO_DEPTH, MAX_EXPANDED_TOKENS};
mod render;
mod samplers;
mod transform;

use super::build::{all_errors, stopped_note, Builder, Note, PResult, Pos};
use super::cursor::Cursor;
use super::expr::{value, Env, Family, IntVal, Val, Var, Vars, Want};
use super::lexer::{clip, lex, Mode, Tok, Token};
use crate::diag::MAX_ERRORS_PER_FILE;

use calls::Call;

const END: &str = "the end of the statement";
const READS: &str = "texstage reads SetTextureStageState, SetRenderState and SetTexture(stage, \"file\")";

/// Parses pasted Direct3D code into `b`. A statement in error is
/// reported and the next one read, so every bad statement is reported at
/// once (up to [`MAX_ERRORS_PER_FILE`]); a lexical or preprocessor error,
/// or an unclosed control header, ends the parse.
pub(crate) fn parse(src: &str, b: &mut Builder) -> Result<(), Vec<Note>> {
    let toks = macros::expand(lex(src, Mode::C).map_err(|e| vec![e])?).map_err(|e| vec![e])?;
    let mut parser = Parser {
        toks: &toks,
        i: 0,
        vars: Vars::new(),
        mats: std::collections::BTreeMap::new(),
        b,
        errors: Vec::new(),
    };
    let run = parser.run();
    all_errors(parser.errors, run)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Method {
    TextureStageState,
    RenderState,
    Texture,
    SamplerState,
    Transform,
    Fvf,
    /// texstage's `SetColorKey(stage, flags, low, high)` (see `colorkey`).
    ColorKey,
}

/// The device method a name calls, and whether it is the C macro form
/// (`IDirect3DDevice9_SetTexture(dev, ...)`, device first).
fn method(name: &str) -> Option<(Method, bool)> {
    let (bare, macro_form) = match name.split_once('_') {
        Some((pre, rest)) if pre.starts_with("IDirect3DDevice") => (rest, true),
        _ => (name, false),
    };
    let m = match bare {
        "SetTextureStageState" => Method::TextureStageState,
        "SetRenderState" => Method::RenderState,
        "SetTexture" => Method::Texture,
        "SetSamplerState" => Method::SamplerState,
        "SetTransform" => Method::Transform,
        // Direct3D 8 set the FVF through SetVertexShader(fvf code).
        "SetFVF" | "SetVertexShader" => Method::Fvf,
        "SetColorKey" => Method::ColorKey,
        _ => return None,
    };
    Some((m, macro_form))
}

/// The first device call in a statement: its index, method and form.
fn find_method(stmt: &[Token]) -> Option<(usize, Method, bool)> {
    stmt.iter().enumerate().find_map(|(k, t)| {
        let (m, mac) = method(t.ident()?)?;
        stmt.get(k + 1).filter(|n| n.is("(")).map(|_| (k, m, mac))
    })
}

/// A short rendering of some tokens, for messages, spaced as written.
fn snippet(toks: &[Token]) -> String {
    let mut s = String::new();
    let mut prev: Option<&Token> = None;
    for t in toks.iter().take(16) {
        if let Some(p) = prev {
            if p.end.line != t.pos.line || t.pos.col > p.end.col {
                s.push(' ');
            }
        }
        match &t.tok {
            Tok::Ident(x) | Tok::Directive(x) => s.push_str(x),
            Tok::Int(n) => s.push_str(&n.to_string()),
            Tok::Float(x) => s.push_str(&x.to_string()),
            Tok::Str(x) => s.push_str(&format!("{x:?}")),
            Tok::Punct(p) => s.push_str(p),
        }
        prev = Some(t);
    }
    if toks.len() > 16 {
        s.push_str(" …");
    }
    clip(&s)
}

const CONTROL: &[&str] = &["if", "while", "for", "switch", "else", "do"];

struct Parser<'a> {
    toks: &'a [Token],
    i: usize,
    vars: Vars,
    /// Matrices declared so far (`D3DXMATRIX m(...)`), `_11 .. _44`.
    mats: std::collections::BTreeMap<String, [f32; 16]>,
    b: &'a mut Builder,
    /// The statements in error so far.
    errors: Vec<Note>,
}

impl Parser<'_> {
    fn run(&mut self) -> PResult<()> {
        let toks = self.toks;
        while let Some(t) = toks.get(self.i) {
            match &t.tok {
                Tok::Directive(text) => {
                    self.directive(text, t.pos);
                    self.i += 1;
                }
                Tok::Punct(";" | "{" | "}") => self.i += 1,
                Tok::Ident(kw) if CONTROL.contains(&kw.as_str()) => self.control(kw, t.pos)?,
                _ => {
                    // The statement's tokens are consumed before it is read,
                    // so after its error the next statement starts clean.
                    if let Err(e) = self.statement_tokens() {
                        self.errors.push(e);
                        if self.errors.len() >= MAX_ERRORS_PER_FILE {
                            return Err(stopped_note(t.pos));
                        }
                    }
                }
            }
        }
        Ok(())
    }

    fn directive(&mut self, text: &str, pos: Pos) {
        self.b.warn(Note::new(
            pos,
            format!("preprocessor line `{}` is not modelled; ignored", clip(text)),
        ));
    }

    /// `if (...)`, `for (...)`, `else`, ...: reported, and the controlled statements read as usual.
    fn control(&mut self, kw: &str, pos: Pos) -> PResult<()> {
        let toks = self.toks;
        self.i += 1;
        let mut condition = None;
        if kw != "else" && kw != "do" && toks.get(self.i).is_some_and(|t| t.is("(")) {
            let open = self.i;
            let mut depth = 0usize;
            let close = (open..toks.len()).find(|&j| {
                match toks.get(j).map(|t| &t.tok) {
                    Some(Tok::Punct("(")) => depth += 1,
                    Some(Tok::Punct(")")) => depth = depth.saturating_sub(1),
                    _ => return false,
                }
                depth == 0
            });
            let Some(close) = close else {
                return Err(Note::new(toks[open].pos, "unclosed `(`").help("add the matching `)`"));
            };
            let inner = toks.get(open + 1..close).unwrap_or_default();
            if kw != "for" && find_method(inner).is_some() {
                condition = Some((inner, toks[close].pos));
            }
            self.i = close + 1;
        }
        let what = if condition.is_some() {
            "the call in its condition and the statements it controls"
        } else {
            "the statements it controls"
        };
        self.b.warn(Note::new(
            pos,
            format!("`{kw}` is not modelled: {what} are applied unconditionally"),
        ));
        if let Some((inner, end)) = condition {
            self.statement(inner, end)?;
        }
        Ok(())
    }

    /// Gathers one statement's tokens up to its `;` and reads it.
    fn statement_tokens(&mut self) -> PResult<()> {
        let toks = self.toks;
        let mut stmt: Vec<Token> = Vec::new();
        let (mut paren, mut brace) = (0usize, 0usize);
        loop {
            let Some(t) = toks.get(self.i) else {
                let at = stmt.last().map_or(Pos { line: 1, col: 1 }, |l| l.end);
                return Err(Note::new(at, "expected `;` at the end of this statement")
                    .help("end each statement with `;`"));
            };
            match &t.tok {
                Tok::Punct(";") => {
                    self.i += 1;
                    return self.statement(&stmt, t.pos);
                }
                Tok::Directive(text) => {
                    self.directive(text, t.pos);
                    self.i += 1;
                    continue;
                }
                Tok::Punct("(" | "[") => paren += 1,
                Tok::Punct(")" | "]") => paren = paren.saturating_sub(1),
                Tok::Punct("{") if brace == 0 && paren == 0 && stmt.last().is_some_and(|l| l.is(")")) => {
                    let at = stmt.first().map_or(t.pos, |f| f.pos);
                    self.b.warn(Note::new(
                        at,
                        format!(
                            "`{}` is not modelled; ignored (the statements in its block are read)",
                            snippet(&stmt)
                        ),
                    ));
                    return Ok(());
                }
                Tok::Punct("{") => brace += 1,
                Tok::Punct("}") if brace > 0 => brace -= 1,
                Tok::Punct("}") => {
                    let at = stmt.last().map_or(t.pos, |l| l.end);
                    return Err(Note::new(at, "expected `;` before `}`").help("end each statement with `;`"));
                }
                _ => {}
            }
            stmt.push(t.clone());
            self.i += 1;
        }
    }

    /// One statement (without its `;`, which is at `end`).
    fn statement(&mut self, stmt: &[Token], end: Pos) -> PResult<()> {
        let Some(first) = stmt.first() else { return Ok(()) };
        if let Some((k, m, macro_form)) = find_method(stmt) {
            return self.call(stmt, k, m, macro_form, end);
        }
        if self.matrix_declaration(stmt, end)? {
            return Ok(());
        }
        if self.declaration(stmt, end) {
            return Ok(());
        }
        if let (Some(name), Some(eq)) = (first.ident(), stmt.get(1)) {
            if eq.is("=") && self.vars.contains_key(name) {
                self.vars.insert(name.to_string(), Var::Unknown(first.pos));
                self.b.warn(Note::new(
                    first.pos,
                    format!(
                        "assignment to `{}` is not modelled; its value is unknown from here on",
                        clip(name)
                    ),
                ));
                return Ok(());
            }
        }
        let call = stmt.iter().enumerate().find_map(|(k, t)| {
            let name = t.ident()?;
            stmt.get(k + 1).filter(|n| n.is("(")).map(|_| (name, t.pos))
        });
        let note = match call {
            Some((name, pos)) => Note::new(pos, format!("call to `{}` is not modelled; ignored", clip(name))),
            None => Note::new(
                first.pos,
                format!("statement `{}` is not modelled; ignored", snippet(stmt)),
            ),
        };
        self.b.warn(note.help(READS));
        Ok(())
    }

    /// A device call at `stmt[k]`, possibly wrapped: `hr = ...`, `V(...)`.
    fn call(&mut self, stmt: &[Token], k: usize, m: Method, macro_form: bool, end: Pos) -> PResult<()> {
        let prefix = stmt.get(..k).unwrap_or_default();
        let Some(name_tok) = stmt.get(k) else {
            return Ok(());
        };
        let name = name_tok.ident().unwrap_or_default();
        let opens = prefix.iter().fold(0usize, |d, t| {
            if t.is("(") {
                d + 1
            } else if t.is(")") {
                d.saturating_sub(1)
            } else {
                d
            }
        });
        self.missing_semicolon_before(stmt, k)?;
        let clean = prefix
            .iter()
            .all(|t| matches!(&t.tok, Tok::Ident(_) | Tok::Punct("=" | "(" | "->" | "." | "::")));
        if let (false, Some(first)) = (clean, prefix.first()) {
            self.b.warn(Note::new(
                first.pos,
                "the code around this call is not modelled; the call is applied as if it stood alone",
            ));
        }
        let mut c = Cursor::new(stmt.get(k + 1..).unwrap_or_default(), end, END);
        c.expect("(", &format!("after `{name}`"))?;
        let base = match m {
            Method::TextureStageState => "stage, state, value",
            Method::SamplerState => "sampler, state, value",
            Method::RenderState => "state, value",
            Method::Texture => "stage, texture",
            Method::Transform => "state, matrix",
            Method::Fvf => "fvf",
            Method::ColorKey => "stage, flags, low, high",
        };
        let params = if macro_form {
            format!("device, {base}")
        } else {
            base.to_string()
        };
        let call = Call {
            name,
            params: &params,
        };
        if macro_form {
            c.skip_arg();
            call.comma(&mut c, "the device")?;
        }
        match m {
            Method::TextureStageState => self.texture_stage_state(&mut c, &call)?,
            Method::RenderState => self.render_state(&mut c, &call)?,
            Method::Texture => self.texture(&mut c, &call)?,
            Method::SamplerState => self.sampler_state(&mut c, &call)?,
            Method::Transform => self.set_transform(&mut c, &call)?,
            Method::Fvf => self.set_fvf(&mut c, &call)?,
            Method::ColorKey => self.set_color_key(&mut c, &call)?,
        }
        for _ in 0..opens {
            c.expect(")", "to close the parenthesis around the call")?;
        }
        match c.peek() {
            None => Ok(()),
            Some(t) if t.is(")") => Err(Note::new(t.pos, "unmatched `)`").help("remove it")),
            Some(_) => Err(c
                .error_expected("`;` after the call")
                .help("end each statement with `;`")),
        }
    }

    /// A statement's end before the receiver of the call at `stmt[k]`, on an
    /// earlier line (`float f = 0.5f` then `p->SetTexture(...)`): a missing `;`.
    fn missing_semicolon_before(&self, stmt: &[Token], k: usize) -> PResult<()> {
        // Walk back over the receiver chain `a->b.c::`.
        let mut start = k;
        while start >= 2
            && stmt
                .get(start - 1)
                .is_some_and(|t| t.is("->") || t.is(".") || t.is("::"))
            && stmt.get(start - 2).is_some_and(|t| t.ident().is_some())
        {
            start -= 2;
        }
        let (Some(before), Some(first)) = (start.checked_sub(1).and_then(|j| stmt.get(j)), stmt.get(start))
        else {
            return Ok(());
        };
        let ends_statement = match &before.tok {
            Tok::Ident(s) => !matches!(s.as_str(), "return" | "else" | "case" | "default" | "do"),
            Tok::Int(_) | Tok::Float(_) | Tok::Str(_) | Tok::Punct(")" | "]") => true,
            _ => false,
        };
        if ends_statement && before.end.line < first.pos.line {
            return Err(Note::new(before.end, "expected `;` at the end of this statement")
                .help("end each statement with `;`"));
        }
        Ok(())
    }

    /// `float f = 0.5f;`, `const FLOAT a = 1, b = -2.0f;`, `DWORD dw = 0x80ff8040;`.
    /// False when the statement is not a declaration of that shape.
    fn declaration(&mut self, stmt: &[Token], end: Pos) -> bool {
        let mut c = Cursor::new(stmt, end, END);
        while c
            .peek()
            .and_then(Token::ident)
            .is_some_and(|s| matches!(s, "const" | "static" | "constexpr" | "volatile"))
        {
            c.bump();
        }
        let Some((ty, _)) = c.ident() else { return false };
        let float = match ty {
            "float" | "FLOAT" | "double" | "DOUBLE" => true,
            "unsigned" => {
                if c.peek()
                    .and_then(Token::ident)
                    .is_some_and(|s| s == "int" || s == "long")
                {
                    c.bump();
                }
                false
            }
            "DWORD" | "D3DCOLOR" | "UINT" | "ULONG" | "INT" | "int" | "long" | "LONG" | "uint32_t" => false,
            _ => return false,
        };
        let declarator = |c: &Cursor<'_>| {
            c.peek().and_then(Token::ident).is_some()
                && match c.nth(1) {
                    None => true,
                    Some(t) => t.is("=") || t.is(","),
                }
        };
        if !declarator(&c) {
            return false;
        }
        while let Some((name, npos)) = c.ident() {
            let var = if c.eat("=").is_some() {
                let env = Env {
                    vars: &self.vars,
                    native: false,
                };
                let parsed = value(&mut c, &env, if float { Want::Number } else { Want::Color });
                match parsed.map(|v| (c.at_end() || c.is(","), v.val)) {
                    Ok((true, val)) => declared(val, float),
                    Ok((false, _)) => None,
                    Err(e) => {
                        self.unknown_initialiser(name, npos, &format!(" ({})", e.message));
                        return true;
                    }
                }
            } else {
                None
            };
            match var {
                Some(v) => {
                    self.vars.insert(name.to_string(), v);
                }
                None => {
                    self.unknown_initialiser(name, npos, "");
                    return true;
                }
            }
            if c.eat(",").is_none() || !declarator(&c) {
                break;
            }
        }
        if !c.at_end() {
            self.b.warn(Note::new(
                c.pos(),
                format!(
                    "the rest of this declaration (`{}`) is not modelled; ignored",
                    snippet(c.rest())
                ),
            ));
        }
        true
    }

    fn unknown_initialiser(&mut self, name: &str, pos: Pos, why: &str) {
        self.vars.insert(name.to_string(), Var::Unknown(pos));
        self.b.warn(Note::new(
            pos,
            format!(
                "cannot evaluate the value of `{}`{why}; using it later is an error",
                clip(name)
            ),
        ));
    }
}

/// A declared variable's value, converted to the declared type as C does.
fn declared(val: Val, float: bool) -> Option<Var> {
    match (val, float) {
        (Val::Float(x), true) => Some(Var::Float(x as f32)),
        (
            Val::Int(IntVal {
                value,
                family: Family::Plain,
                ..
            }),
            true,
        ) => Some(Var::Float(value as f32)),
        (Val::Int(_), true) => None,
        (Val::Int(i), false) => Some(Var::Int(i)),
        (Val::Float(x), false) => {
            (x.is_finite() && (0.0..4_294_967_296.0).contains(&x)).then_some(Var::Int(IntVal {
                value: x as u32,
                family: Family::Plain,
                named: None,
            }))
        }
    }
}
