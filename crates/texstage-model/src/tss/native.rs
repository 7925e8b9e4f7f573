//! The native `.tss` syntax (described, with an example, in [`super`]).

mod render;
mod sampler;
mod transform;

use crate::stage::{Arg, ArgSource, TextureOp};

use super::build::{all_errors, stage_index, stopped_note, Builder, Note, PResult, Pos, Written};
use super::cursor::Cursor;
use super::expr::{value, Env, Spanned, Vars, Want};
use super::lexer::{clip, lex, Mode, Tok};
use super::states::{closest, state_of, suggest, Channel, FloatSlot, StateKind};
use super::values::{as_color, as_float, as_texcoord, result_of, unmodelled_texgen};
use crate::diag::MAX_ERRORS_PER_FILE;

/// Settings allowed outside a stage block (besides `stage`).
const GLOBAL_KEYS: &[&str] = &["tfactor", "texturefactor"];

/// Settings allowed inside `stage N { ... }`.
const STAGE_KEYS: &[&str] = &[
    "texture",
    "color",
    "alpha",
    "colorop",
    "alphaop",
    "colorarg0",
    "colorarg1",
    "colorarg2",
    "alphaarg0",
    "alphaarg1",
    "alphaarg2",
    "result",
    "resultarg",
    "texcoord",
    "texcoordindex",
    "bumpenvmat",
    "bumpenvmat00",
    "bumpenvmat01",
    "bumpenvmat10",
    "bumpenvmat11",
    "lscale",
    "bumpenvlscale",
    "loffset",
    "bumpenvloffset",
    "constant",
    "transform",
    "texturetransformflags",
    "texmatrix",
];

/// True for a word that starts a native setting (`tfactor`, `color`, ...), any case.
pub(crate) fn is_key(word: &str) -> bool {
    let w = word.to_ascii_lowercase();
    GLOBAL_KEYS.contains(&w.as_str())
        || STAGE_KEYS.contains(&w.as_str())
        || render::is_render_key(&w)
        || sampler::is_sampler_key(&w)
}

fn strings(words: &[&str]) -> Vec<String> {
    words.iter().map(|w| w.to_string()).collect()
}

/// Parses native-syntax text into `b`. A setting in error is reported
/// and reading goes on after it (see [`Parser::recover`]), so every bad
/// setting is reported at once (up to [`MAX_ERRORS_PER_FILE`]); a lexical
/// error or a malformed `stage N {` header ends the parse.
pub(crate) fn parse(src: &str, b: &mut Builder) -> Result<(), Vec<Note>> {
    let toks = lex(src, Mode::Native).map_err(|e| vec![e])?;
    let end = toks.last().map_or(Pos { line: 1, col: 1 }, |t| t.end);
    let mut parser = Parser {
        c: Cursor::new(&toks, end, "the end of the file"),
        b,
        errors: Vec::new(),
    };
    let run = parser.run();
    all_errors(parser.errors, run)
}

struct Parser<'t, 'b> {
    c: Cursor<'t>,
    b: &'b mut Builder,
    /// The settings in error so far.
    errors: Vec<Note>,
}

impl Parser<'_, '_> {
    fn run(&mut self) -> PResult<()> {
        while let Some(t) = self.c.peek() {
            if t.is(";") {
                self.c.bump();
                continue;
            }
            if t.ident().is_some_and(|k| k.eq_ignore_ascii_case("stage")) {
                self.c.bump();
                self.stage_block()?;
                continue;
            }
            let start = self.c.index();
            if let Err(e) = self.global_setting() {
                self.failed(e, start, t.pos.line)?;
            }
        }
        Ok(())
    }

    /// Records a setting's error and skips to where the next setting
    /// starts; fails once [`MAX_ERRORS_PER_FILE`] errors are recorded.
    fn failed(&mut self, e: Note, start: usize, line: u32) -> PResult<()> {
        let at = e.pos;
        self.errors.push(e);
        if self.errors.len() >= MAX_ERRORS_PER_FILE {
            return Err(stopped_note(at));
        }
        self.recover(start, line);
        Ok(())
    }

    /// After an error in a setting that began at token `start` on `line`:
    /// skips the rest of it, up to and including a `;` or `,` outside
    /// brackets, or up to (not including) a `}` outside brackets or the
    /// first token on a later line, consuming at least one token.
    fn recover(&mut self, start: usize, line: u32) {
        if self.c.index() == start {
            self.c.bump();
        }
        let mut depth = 0usize;
        while let Some(t) = self.c.peek() {
            match &t.tok {
                Tok::Punct("(" | "[") => depth += 1,
                Tok::Punct(")" | "]") => depth = depth.saturating_sub(1),
                Tok::Punct(";" | ",") if depth == 0 => {
                    self.c.bump();
                    return;
                }
                Tok::Punct("}") if depth == 0 => return,
                _ if depth == 0 && t.pos.line > line => return,
                _ => {}
            }
            self.c.bump();
        }
    }

    /// One setting outside the stage blocks: `tfactor = ...` or render state.
    fn global_setting(&mut self) -> PResult<()> {
        let Some((key, pos)) = self.c.ident() else {
            return Err(self.c.error_expected("`stage N { ... }` or `tfactor = ...`"));
        };
        let lower = key.to_ascii_lowercase();
        if GLOBAL_KEYS.contains(&lower.as_str()) {
            self.c.expect("=", &format!("after `{key}`"))?;
            let v = self.value(Want::Color)?;
            let color = as_color(&v)?;
            self.b.set_tfactor(color, v.pos);
            Ok(())
        } else if render::is_render_key(&lower) {
            self.render_setting(key, pos)
        } else if STAGE_KEYS.contains(&lower.as_str()) || sampler::is_sampler_key(&lower) {
            Err(
                Note::new(pos, format!("`{key}` must be inside a `stage N {{ ... }}` block"))
                    .help(format!("write e.g. `stage 0 {{ {key} = ... }}`")),
            )
        } else {
            let mut keys = strings(GLOBAL_KEYS);
            keys.push("stage".into());
            keys.extend(strings(render::KEYS));
            Err(Note::new(pos, format!("unknown setting `{}`", clip(key))).help(suggest(key, &keys)))
        }
    }

    fn value(&mut self, want: Want) -> PResult<Spanned> {
        let vars = Vars::new();
        value(
            &mut self.c,
            &Env {
                vars: &vars,
                native: true,
            },
            want,
        )
    }

    fn write(&mut self, stage: usize, kind: StateKind, value: Written, pos: Pos) {
        if let Some(def) = state_of(kind) {
            self.b.write(stage, def, value, pos);
        }
    }

    /// After `stage`: `N { settings }`.
    fn stage_block(&mut self) -> PResult<()> {
        let Some((n, npos)) = self.c.peek().and_then(|t| match t.tok {
            Tok::Int(n) => Some((n, t.pos)),
            _ => None,
        }) else {
            return Err(self.c.error_expected("a stage number after `stage`"));
        };
        self.c.bump();
        let stage = stage_index(n, npos)?;
        let open = self.c.expect("{", &format!("after `stage {n}`"))?.pos;
        let unclosed =
            |help: &str| Note::new(open, format!("unclosed `{{` of `stage {stage}`")).help(help.to_string());
        loop {
            let Some(t) = self.c.peek() else {
                return Err(unclosed("add `}` after the stage's settings"));
            };
            if t.is("}") {
                self.c.bump();
                return Ok(());
            }
            if t.is(";") || t.is(",") {
                self.c.bump();
                continue;
            }
            if t.ident().is_some_and(|k| k.eq_ignore_ascii_case("stage")) {
                return Err(unclosed("add `}` before the next `stage`"));
            }
            let start = self.c.index();
            let result = match self.c.ident() {
                Some((key, kpos)) => self.setting(stage, key, kpos),
                None => Err(self
                    .c
                    .error_expected("a setting such as `color = modulate(texture, current)`, or `}`")),
            };
            if let Err(e) = result {
                self.failed(e, start, t.pos.line)?;
            }
        }
    }

    fn setting(&mut self, stage: usize, key: &str, kpos: Pos) -> PResult<()> {
        let lower = key.to_ascii_lowercase();
        if render::is_render_key(&lower) || GLOBAL_KEYS.contains(&lower.as_str()) {
            return Err(
                Note::new(kpos, format!("`{key}` is render state, not a stage setting"))
                    .help(format!("write `{key} = ...` outside the `stage` blocks")),
            );
        }
        if sampler::is_sampler_key(&lower) {
            self.c.expect("=", &format!("after `{key}`"))?;
            return self.sampler_setting(stage, &lower);
        }
        if !STAGE_KEYS.contains(&lower.as_str()) {
            let mut keys = strings(STAGE_KEYS);
            keys.extend(sampler::keys());
            return Err(
                Note::new(kpos, format!("unknown stage setting `{}`", clip(key))).help(suggest(key, &keys))
            );
        }
        self.c.expect("=", &format!("after `{key}`"))?;
        let chan = |s: &str| {
            if s.starts_with("alpha") {
                Channel::Alpha
            } else {
                Channel::Color
            }
        };
        match lower.as_str() {
            "texture" => self.texture(stage),
            "color" | "alpha" => self.combiner(stage, chan(&lower)),
            "colorop" | "alphaop" => {
                let (op, pos) = self.op_name()?;
                self.write(stage, StateKind::Op(chan(&lower)), Written::Op(op), pos);
                Ok(())
            }
            "result" | "resultarg" => {
                let (arg, pos) = self.arg(false)?;
                let r = result_of(arg, pos)?;
                self.write(stage, StateKind::Result, Written::Result(r), pos);
                Ok(())
            }
            "texcoord" | "texcoordindex" => self.texcoord(stage),
            "bumpenvmat" => self.matrix(stage),
            "transform" | "texturetransformflags" => self.transform_flags(stage),
            "texmatrix" => self.texture_matrix(stage),
            "lscale" | "bumpenvlscale" => self.float(stage, FloatSlot::LScale),
            "loffset" | "bumpenvloffset" => self.float(stage, FloatSlot::LOffset),
            "constant" => {
                let v = self.value(Want::Color)?;
                let color = as_color(&v)?;
                self.write(stage, StateKind::Constant, Written::Color(color), v.pos);
                Ok(())
            }
            k => {
                // colorargN, alphaargN, bumpenvmatRC
                let digits: Vec<usize> = k
                    .chars()
                    .filter_map(|c| c.to_digit(10))
                    .map(|d| d as usize)
                    .collect();
                match (k.starts_with("bumpenvmat"), digits.as_slice()) {
                    (true, &[r, col]) => self.float(stage, FloatSlot::Mat(r * 2 + col)),
                    (false, &[n]) => {
                        let (arg, pos) = self.arg(false)?;
                        self.write(stage, StateKind::Arg(chan(k), n), Written::Arg(arg), pos);
                        Ok(())
                    }
                    _ => Err(Note::new(kpos, format!("unknown stage setting `{}`", clip(key)))
                        .help(suggest(key, &strings(STAGE_KEYS)))),
                }
            }
        }
    }

    fn texture(&mut self, stage: usize) -> PResult<()> {
        let pos = self.c.pos();
        match self.c.peek_tok() {
            Some(Tok::Str(s)) => {
                self.c.bump();
                self.b.set_texture(stage, Some(s), pos);
            }
            Some(Tok::Ident(s)) if s.eq_ignore_ascii_case("none") => {
                self.c.bump();
                self.b.set_texture(stage, None, pos);
            }
            _ => return Err(self.c.error_expected("a file name in quotes, or `none`")),
        }
        Ok(())
    }

    /// `op(args)`, `op`, or an argument alone (SELECTARG1).
    fn combiner(&mut self, stage: usize, ch: Channel) -> PResult<()> {
        let Some(t) = self.c.peek() else {
            return Err(self
                .c
                .error_expected("an op such as `modulate(texture, current)`"));
        };
        let Some((name, op)) = t.ident().and_then(|n| Some((n, TextureOp::from_name(n)?))) else {
            if let (Some(name), true) = (t.ident(), self.c.nth(1).is_some_and(|n| n.is("("))) {
                let ops: Vec<String> = TextureOp::ALL
                    .iter()
                    .map(|o| o.d3d_name().to_ascii_lowercase())
                    .collect();
                return Err(Note::new(t.pos, format!("unknown texture op `{}`", clip(name)))
                    .help(suggest(name, &ops)));
            }
            let (arg, pos) = self.arg(true)?;
            self.write(stage, StateKind::Op(ch), Written::Op(TextureOp::SelectArg1), pos);
            self.write(stage, StateKind::Arg(ch, 1), Written::Arg(arg), pos);
            return Ok(());
        };
        self.c.bump();
        self.write(stage, StateKind::Op(ch), Written::Op(op), t.pos);
        if self.c.eat("(").is_none() {
            return Ok(());
        }
        let mut args = Vec::new();
        if !self.c.is(")") {
            loop {
                args.push(self.arg(false)?);
                if self.c.eat(",").is_none() {
                    break;
                }
            }
        }
        self.c.expect(")", &format!("to close `{}(`", clip(name)))?;
        let slots: Vec<usize> = op
            .reads_args()
            .iter()
            .enumerate()
            .filter(|(_, r)| **r)
            .map(|(i, _)| i)
            .collect();
        if args.len() != slots.len() {
            let lname = op.d3d_name().to_ascii_lowercase();
            let params: Vec<String> = slots.iter().map(|i| format!("arg{i}")).collect();
            let takes = match slots.len() {
                0 => "no arguments".to_string(),
                1 => format!("1 argument ({})", params.join(", ")),
                n => format!("{n} arguments ({})", params.join(", ")),
            };
            return Err(
                Note::new(t.pos, format!("`{lname}` takes {takes}, found {}", args.len()))
                    .help(format!("write {lname}({})", params.join(", "))),
            );
        }
        for (slot, (arg, pos)) in slots.into_iter().zip(args) {
            self.write(stage, StateKind::Arg(ch, slot), Written::Arg(arg), pos);
        }
        Ok(())
    }

    fn op_name(&mut self) -> PResult<(TextureOp, Pos)> {
        let Some((name, pos)) = self.c.ident() else {
            return Err(self.c.error_expected("a texture op such as `modulate`"));
        };
        TextureOp::from_name(name).map(|op| (op, pos)).ok_or_else(|| {
            let ops: Vec<String> = TextureOp::ALL
                .iter()
                .map(|o| o.d3d_name().to_ascii_lowercase())
                .collect();
            Note::new(pos, format!("unknown texture op `{}`", clip(name))).help(suggest(name, &ops))
        })
    }

    /// `texture`, `1-texture`, `texture.a`, `1-texture.alpha`.
    fn arg(&mut self, also_ops: bool) -> PResult<(Arg, Pos)> {
        let pos = self.c.pos();
        let mut complement = false;
        if let Some(Tok::Int(n)) = self.c.peek_tok() {
            if *n == 1 && self.c.nth(1).is_some_and(|t| t.is("-")) {
                self.c.bump();
                self.c.bump();
                complement = true;
            } else {
                return Err(
                    Note::new(pos, format!("expected an argument, found the number {n}")).help(
                        "write a register such as `texture`, `1-texture` (complement) or `texture.a` (alpha)",
                    ),
                );
            }
        }
        let Some((name, npos)) = self.c.ident() else {
            return Err(self
                .c
                .error_expected("an argument such as `texture`, `1-texture` or `texture.a`"));
        };
        let Some(source) = ArgSource::from_name(name) else {
            let mut names: Vec<String> = ArgSource::ALL
                .iter()
                .map(|s| s.d3d_name().to_ascii_lowercase())
                .collect();
            let what = if also_ops && !complement {
                names.extend(TextureOp::ALL.iter().map(|o| o.d3d_name().to_ascii_lowercase()));
                "op or argument"
            } else {
                "argument"
            };
            let help = match closest(name, names.iter().map(String::as_str)) {
                Some(c) => format!("did you mean `{c}`?"),
                None => {
                    "an argument is diffuse, current, texture, tfactor, specular, temp or constant".into()
                }
            };
            return Err(Note::new(npos, format!("unknown {what} `{}`", clip(name))).help(help));
        };
        let mut alpha_replicate = false;
        if self.c.eat(".").is_some() {
            match self.c.peek().and_then(|t| t.ident()) {
                Some(s) if s.eq_ignore_ascii_case("a") || s.eq_ignore_ascii_case("alpha") => {
                    self.c.bump();
                    alpha_replicate = true;
                }
                _ => {
                    return Err(Note::new(
                        self.c.pos(),
                        format!("expected `a` or `alpha` after `.`, found {}", self.c.found()),
                    )
                    .help("`.a` (or `.alpha`) replicates the alpha; there are no other swizzles"));
                }
            }
        }
        Ok((
            Arg {
                source,
                complement,
                alpha_replicate,
            },
            pos,
        ))
    }

    fn texcoord(&mut self, stage: usize) -> PResult<()> {
        let v = self.value(Want::TexCoord)?;
        let (index, texgen) = as_texcoord(&v)?;
        if index > 7 {
            return Err(
                Note::new(v.pos, format!("texture-coordinate set {index} is out of range"))
                    .help("Direct3D 7-9 vertices carry coordinate sets 0 to 7"),
            );
        }
        if let Some(note) = unmodelled_texgen(texgen, index, v.pos) {
            self.b.warn(note);
        }
        let texgen = if texgen.generates() {
            texgen
        } else {
            crate::texgen::TexGen::PassThru
        };
        self.write(
            stage,
            StateKind::TexCoord,
            Written::TexCoord(index, texgen),
            v.pos,
        );
        Ok(())
    }

    fn float(&mut self, stage: usize, slot: FloatSlot) -> PResult<()> {
        let name = state_of(StateKind::Float(slot)).map_or("value", |d| d.name);
        let v = self.value(Want::Number)?;
        let f = as_float(&v, false, name)?;
        self.write(stage, StateKind::Float(slot), Written::Float(f), v.pos);
        Ok(())
    }

    /// `[m00, m01, m10, m11]`.
    fn matrix(&mut self, stage: usize) -> PResult<()> {
        let open = self
            .c
            .expect("[", "to start the matrix `[m00, m01, m10, m11]`")?
            .pos;
        let mut vals = Vec::new();
        if !self.c.is("]") {
            loop {
                let v = self.value(Want::Number)?;
                let name =
                    state_of(StateKind::Float(FloatSlot::Mat(vals.len().min(3)))).map_or("value", |d| d.name);
                vals.push((as_float(&v, false, name)?, v.pos));
                if self.c.eat(",").is_none() {
                    break;
                }
            }
        }
        self.c.expect("]", "to close the matrix")?;
        if vals.len() != 4 {
            return Err(Note::new(
                open,
                format!(
                    "bumpenvmat takes 4 numbers [m00, m01, m10, m11], found {}",
                    vals.len()
                ),
            )
            .help("write e.g. bumpenvmat = [1.0, 0.0, 0.0, 1.0]"));
        }
        for (i, (f, pos)) in vals.into_iter().enumerate() {
            self.write(stage, StateKind::Float(FloatSlot::Mat(i)), Written::Float(f), pos);
        }
        Ok(())
    }
}
