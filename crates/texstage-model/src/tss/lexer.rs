//! Tokens shared by both `.tss` syntaxes.
//!
//! The lexer works on `char`s (never on byte offsets), so no input can split
//! a UTF-8 sequence, and it counts lines and columns (1-based, columns in
//! characters) with saturating arithmetic. C-style `//` and `/* */`
//! comments are skipped in both syntaxes; `#` starts a comment in the native
//! syntax and a preprocessor line (reported as a [`Tok::Directive`]) in
//! Direct3D code. Numbers follow C: `0x` hex, leading-`0` octal (Direct3D
//! code only), `u`/`l` suffixes on integers, `f` on floats; an integer that
//! does not fit in 32 bits is an error, as is a malformed number.

use super::{Note, Pos};

/// Which syntax is being lexed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Mode {
    /// Pasted C/C++: `#` lines are preprocessor directives, `010` is octal.
    C,
    /// The native syntax: `#` starts a comment, `010` is ten.
    Native,
}

/// One token's kind and value.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Tok {
    /// An identifier or keyword.
    Ident(String),
    /// An integer literal (fits in 32 bits).
    Int(u32),
    /// A floating-point literal.
    Float(f64),
    /// A string literal, escapes resolved.
    Str(String),
    /// Punctuation: `(`, `->`, `|`, ...
    Punct(&'static str),
    /// A preprocessor line (Direct3D code only), text from `#` on.
    Directive(String),
}

/// A token and where it starts and ends (`end` is just past its last character).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Token {
    pub tok: Tok,
    pub pos: Pos,
    pub end: Pos,
}

impl Token {
    /// The identifier, if this is one.
    pub fn ident(&self) -> Option<&str> {
        match &self.tok {
            Tok::Ident(s) => Some(s),
            _ => None,
        }
    }

    /// True when this is the punctuation `p`.
    pub fn is(&self, p: &str) -> bool {
        matches!(&self.tok, Tok::Punct(q) if *q == p)
    }

    /// The token as a message shows it.
    pub fn describe(&self) -> String {
        match &self.tok {
            Tok::Ident(s) => format!("`{}`", clip(s)),
            Tok::Int(n) => format!("`{n}`"),
            Tok::Float(x) => format!("`{x}`"),
            Tok::Str(_) => "a string".into(),
            Tok::Punct(p) => format!("`{p}`"),
            Tok::Directive(_) => "a preprocessor line".into(),
        }
    }
}

/// `s` cut to at most 40 characters for a message.
pub(crate) fn clip(s: &str) -> String {
    if s.chars().count() <= 40 {
        s.to_string()
    } else {
        let mut t: String = s.chars().take(40).collect();
        t.push('…');
        t
    }
}

const PUNCT2: &[&str] = &[
    "->", "::", "<<", ">>", "&&", "||", "==", "!=", "<=", ">=", "++", "--", "+=", "-=", "*=", "/=", "|=",
    "&=", "^=", "%=",
];
const PUNCT1: &[&str] = &[
    "(", ")", "{", "}", "[", "]", ";", ",", ".", "=", "|", "&", "*", "-", "+", "~", "!", "<", ">", "?", ":",
    "%", "^", "/", "#",
];

/// Splits `src` into tokens.
pub(crate) fn lex(src: &str, mode: Mode) -> Result<Vec<Token>, Note> {
    let mut lx = Lexer {
        chars: src.chars().collect(),
        i: 0,
        line: 1,
        col: 1,
        line_start: true,
        mode,
    };
    let mut out = Vec::new();
    while let Some(t) = lx.next_token()? {
        out.push(t);
    }
    Ok(out)
}

struct Lexer {
    chars: Vec<char>,
    i: usize,
    line: u32,
    col: u32,
    /// Only whitespace since the last newline.
    line_start: bool,
    mode: Mode,
}

impl Lexer {
    fn pos(&self) -> Pos {
        Pos {
            line: self.line,
            col: self.col,
        }
    }

    fn peek(&self) -> Option<char> {
        self.chars.get(self.i).copied()
    }

    fn peek_at(&self, n: usize) -> Option<char> {
        self.chars.get(self.i.saturating_add(n)).copied()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.i += 1;
        if c == '\n' {
            self.line = self.line.saturating_add(1);
            self.col = 1;
            self.line_start = true;
        } else {
            self.col = self.col.saturating_add(1);
        }
        Some(c)
    }

    fn skip_to_eol(&mut self) {
        while let Some(c) = self.peek() {
            if c == '\n' {
                break;
            }
            self.bump();
        }
    }

    /// Skips whitespace and comments; `Err` for an unterminated block comment.
    fn skip_trivia(&mut self) -> Result<(), Note> {
        loop {
            match (self.peek(), self.peek_at(1)) {
                (Some(c), _) if c.is_whitespace() => {
                    self.bump();
                }
                (Some('/'), Some('/')) => self.skip_to_eol(),
                (Some('#'), _) if self.mode == Mode::Native => self.skip_to_eol(),
                (Some('/'), Some('*')) => {
                    let start = self.pos();
                    self.bump();
                    self.bump();
                    loop {
                        match self.bump() {
                            None => {
                                return Err(Note::new(start, "unterminated block comment")
                                    .help("close the comment with `*/`"));
                            }
                            Some('*') if self.peek() == Some('/') => {
                                self.bump();
                                break;
                            }
                            Some(_) => {}
                        }
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    fn next_token(&mut self) -> Result<Option<Token>, Note> {
        self.skip_trivia()?;
        let pos = self.pos();
        let Some(c) = self.peek() else { return Ok(None) };
        let at_line_start = self.line_start;
        self.line_start = false;
        let tok = if c == '#' && at_line_start {
            Tok::Directive(self.directive())
        } else if c == '"' {
            Tok::Str(self.string(pos)?)
        } else if c == '\'' {
            self.char_literal(pos)?
        } else if c.is_ascii_alphabetic() || c == '_' {
            let mut s = String::new();
            while let Some(c) = self.peek().filter(|c| c.is_ascii_alphanumeric() || *c == '_') {
                s.push(c);
                self.bump();
            }
            if matches!(s.as_str(), "L" | "u" | "U" | "u8") && self.peek() == Some('"') {
                Tok::Str(self.string(self.pos())?)
            } else {
                Tok::Ident(s)
            }
        } else if c.is_ascii_digit() || (c == '.' && self.peek_at(1).is_some_and(|d| d.is_ascii_digit())) {
            self.number(pos)?
        } else {
            let two: String = [Some(c), self.peek_at(1)].iter().flatten().collect();
            if let Some(p) = PUNCT2.iter().find(|p| **p == two) {
                self.bump();
                self.bump();
                Tok::Punct(p)
            } else if let Some(p) = PUNCT1.iter().find(|p| p.starts_with(c)) {
                self.bump();
                Tok::Punct(p)
            } else {
                return Err(
                    Note::new(pos, format!("unexpected character `{}`", c.escape_debug()))
                        .help("remove it; only C punctuation, names, numbers and strings may appear"),
                );
            }
        };
        Ok(Some(Token {
            tok,
            pos,
            end: self.pos(),
        }))
    }

    /// A preprocessor line, with `\` continuations.
    fn directive(&mut self) -> String {
        let mut s = String::new();
        while let Some(c) = self.peek() {
            if c == '\n' {
                break;
            }
            if c == '\\' && self.peek_at(1) == Some('\n') {
                self.bump();
                self.bump();
                s.push(' ');
                continue;
            }
            s.push(c);
            self.bump();
        }
        s.trim_end().to_string()
    }

    fn escape(&mut self, open: Pos, what: &str) -> Result<char, Note> {
        match self.bump() {
            None | Some('\n') => {
                Err(Note::new(open, format!("unterminated {what}")).help("close it on the same line"))
            }
            Some('n') => Ok('\n'),
            Some('t') => Ok('\t'),
            Some('r') => Ok('\r'),
            Some('0') => Ok('\0'),
            Some(c @ ('\\' | '"' | '\'')) => Ok(c),
            // Unknown escapes keep the character (the caller keeps the backslash),
            // so `"textures\bricks.png"` means what it looks like.
            Some(c) => Ok(c),
        }
    }

    fn string(&mut self, open: Pos) -> Result<String, Note> {
        self.bump(); // the opening quote
        let mut s = String::new();
        loop {
            match self.peek() {
                None | Some('\n') => {
                    return Err(Note::new(open, "unterminated string")
                        .help("close the string with `\"` on the same line"));
                }
                Some('"') => {
                    self.bump();
                    return Ok(s);
                }
                Some('\\') => {
                    self.bump();
                    let known = matches!(self.peek(), Some('n' | 't' | 'r' | '0' | '\\' | '"' | '\''));
                    if !known {
                        s.push('\\');
                    }
                    s.push(self.escape(open, "string")?);
                }
                Some(c) => {
                    s.push(c);
                    self.bump();
                }
            }
        }
    }

    fn char_literal(&mut self, open: Pos) -> Result<Tok, Note> {
        self.bump();
        let c = match self.bump() {
            None | Some('\n') | Some('\'') => None,
            Some('\\') => Some(self.escape(open, "character literal")?),
            Some(c) => Some(c),
        };
        match (c, self.bump()) {
            (Some(c), Some('\'')) => Ok(Tok::Int(u32::from(c))),
            _ => Err(Note::new(open, "malformed character literal")
                .help("write one character between single quotes, e.g. 'a'")),
        }
    }

    fn number(&mut self, pos: Pos) -> Result<Tok, Note> {
        let mut text = String::new();
        let malformed = |text: &str| {
            Note::new(pos, format!("malformed number `{}`", clip(text)))
                .help("write a decimal (16), hexadecimal (0x10) or floating-point (0.5f) number")
        };
        let too_big = |text: &str| {
            Note::new(pos, format!("number `{}` does not fit in 32 bits", clip(text)))
                .help("Direct3D state values are 32-bit DWORDs: use 0 to 4294967295 (0xFFFFFFFF)")
        };
        if self.peek() == Some('0') && matches!(self.peek_at(1), Some('x' | 'X')) {
            text.push('0');
            self.bump();
            if let Some(x) = self.bump() {
                text.push(x);
            }
            let mut value: Option<u64> = Some(0);
            let mut digits = 0usize;
            while let Some(d) = self.peek().and_then(|c| c.to_digit(16)) {
                text.extend(self.bump());
                digits += 1;
                value = value
                    .and_then(|v| v.checked_mul(16))
                    .and_then(|v| v.checked_add(u64::from(d)));
            }
            self.int_suffix(&mut text);
            if digits == 0
                || self
                    .peek()
                    .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
            {
                self.eat_word(&mut text);
                return Err(malformed(&text));
            }
            return value
                .and_then(|v| u32::try_from(v).ok())
                .map(Tok::Int)
                .ok_or_else(|| too_big(&text));
        }
        let mut is_float = false;
        self.digits(&mut text);
        if self.peek() == Some('.') {
            is_float = true;
            text.extend(self.bump());
            self.digits(&mut text);
        }
        if matches!(self.peek(), Some('e' | 'E')) {
            let signed = matches!(self.peek_at(1), Some('+' | '-'));
            let digit_at = if signed { 2 } else { 1 };
            if self.peek_at(digit_at).is_some_and(|c| c.is_ascii_digit()) {
                is_float = true;
                for _ in 0..digit_at {
                    text.extend(self.bump());
                }
                self.digits(&mut text);
            }
        }
        let body = text.clone();
        if matches!(self.peek(), Some('f' | 'F')) {
            is_float = true;
            text.extend(self.bump());
        } else if is_float && matches!(self.peek(), Some('l' | 'L')) {
            text.extend(self.bump());
        } else if !is_float {
            self.int_suffix(&mut text);
        }
        if self
            .peek()
            .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == '.')
        {
            self.eat_word(&mut text);
            return Err(malformed(&text));
        }
        if is_float {
            let mut norm = body;
            if norm.starts_with('.') {
                norm.insert(0, '0');
            }
            if norm.ends_with('.') {
                norm.push('0');
            }
            return norm.parse::<f64>().map(Tok::Float).map_err(|_| malformed(&text));
        }
        let radix = if self.mode == Mode::C && body.len() > 1 && body.starts_with('0') {
            8
        } else {
            10
        };
        let mut value: Option<u64> = Some(0);
        for c in body.chars() {
            let Some(d) = c.to_digit(radix) else {
                return Err(
                    Note::new(pos, format!("`{}` is not an octal number", clip(&text)))
                        .help("in C a leading 0 means octal; drop the leading zeros"),
                );
            };
            value = value
                .and_then(|v| v.checked_mul(u64::from(radix)))
                .and_then(|v| v.checked_add(u64::from(d)));
        }
        value
            .and_then(|v| u32::try_from(v).ok())
            .map(Tok::Int)
            .ok_or_else(|| too_big(&text))
    }

    fn digits(&mut self, text: &mut String) {
        while let Some(c) = self.peek().filter(char::is_ascii_digit) {
            text.push(c);
            self.bump();
        }
    }

    fn int_suffix(&mut self, text: &mut String) {
        while let Some(c) = self.peek().filter(|c| matches!(c, 'u' | 'U' | 'l' | 'L')) {
            text.push(c);
            self.bump();
        }
    }

    /// Swallows the rest of a malformed number, for the message.
    fn eat_word(&mut self, text: &mut String) {
        while let Some(c) = self
            .peek()
            .filter(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '.')
        {
            text.push(c);
            self.bump();
        }
    }
}
