//! A cursor over a slice of tokens, with "expected X, found Y" errors.

use super::build::{Note, PResult, Pos};
use super::lexer::{Tok, Token};

/// Reads tokens from a slice; past its end it reports `end` and `end_what`.
pub(crate) struct Cursor<'t> {
    toks: &'t [Token],
    i: usize,
    /// Where the slice ends (the `;` of a statement, or the end of the file).
    end: Pos,
    /// How a message names the end: "the end of the statement", ...
    end_what: &'static str,
}

impl<'t> Cursor<'t> {
    pub fn new(toks: &'t [Token], end: Pos, end_what: &'static str) -> Self {
        Self {
            toks,
            i: 0,
            end,
            end_what,
        }
    }

    /// How many tokens have been read.
    pub fn index(&self) -> usize {
        self.i
    }

    pub fn peek(&self) -> Option<&'t Token> {
        self.toks.get(self.i)
    }

    pub fn peek_tok(&self) -> Option<&'t Tok> {
        self.peek().map(|t| &t.tok)
    }

    pub fn nth(&self, n: usize) -> Option<&'t Token> {
        self.toks.get(self.i.saturating_add(n))
    }

    pub fn bump(&mut self) -> Option<&'t Token> {
        let t = self.toks.get(self.i)?;
        self.i += 1;
        Some(t)
    }

    /// The tokens not read yet.
    pub fn rest(&self) -> &'t [Token] {
        self.toks.get(self.i..).unwrap_or_default()
    }

    pub fn at_end(&self) -> bool {
        self.i >= self.toks.len()
    }

    /// True when the next token is the punctuation `p`.
    pub fn is(&self, p: &str) -> bool {
        self.peek().is_some_and(|t| t.is(p))
    }

    /// Consumes the punctuation `p` if it is next.
    pub fn eat(&mut self, p: &str) -> Option<&'t Token> {
        if self.is(p) {
            self.bump()
        } else {
            None
        }
    }

    /// Where the next token starts (or the end).
    pub fn pos(&self) -> Pos {
        self.peek().map_or(self.end, |t| t.pos)
    }

    /// The next token as a message names it.
    pub fn found(&self) -> String {
        self.peek()
            .map_or_else(|| self.end_what.to_string(), Token::describe)
    }

    /// Where a missing token belongs: at the next token when it is on the
    /// same line as the previous one, else just after the previous token.
    pub fn missing_pos(&self) -> Pos {
        let prev = self.i.checked_sub(1).and_then(|j| self.toks.get(j));
        match (prev, self.peek()) {
            (Some(p), Some(n)) if n.pos.line != p.end.line => p.end,
            (Some(p), None) if self.end.line != p.end.line => p.end,
            _ => self.pos(),
        }
    }

    /// Consumes `p` or fails with "expected `p` {context}, found ...".
    pub fn expect(&mut self, p: &str, context: &str) -> PResult<&'t Token> {
        if let Some(t) = self.eat(p) {
            return Ok(t);
        }
        Err(self
            .error_expected(&format!("`{p}` {context}"))
            .help(format!("insert `{p}` here")))
    }

    /// "expected {what}, found ..." at [`Cursor::missing_pos`], with help "write {what} here".
    pub fn error_expected(&self, what: &str) -> Note {
        Note::new(
            self.missing_pos(),
            format!("expected {what}, found {}", self.found()),
        )
        .help(format!("write {what} here"))
    }

    /// Consumes an identifier.
    pub fn ident(&mut self) -> Option<(&'t str, Pos)> {
        let t = self.peek()?;
        let s = t.ident()?;
        self.i += 1;
        Some((s, t.pos))
    }

    /// Skips one argument (tokens up to a `,` or `)` outside brackets) and returns it.
    pub fn skip_arg(&mut self) -> &'t [Token] {
        let start = self.i;
        let mut depth = 0usize;
        while let Some(t) = self.peek() {
            match &t.tok {
                Tok::Punct(")" | "]" | "}" | ",") if depth == 0 => break,
                Tok::Punct("(" | "[" | "{") => depth += 1,
                Tok::Punct(")" | "]" | "}") => depth -= 1,
                _ => {}
            }
            self.i += 1;
        }
        self.toks.get(start..self.i).unwrap_or_default()
    }
}
