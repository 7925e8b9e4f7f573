//! The `.tss` stage-setup parser: pasted Direct3D 7/8/9 code, or the
//! native syntax, both producing one [`StageSetup`].
//!
//! The syntax is chosen per file by [`detect_syntax`]: a file whose first
//! word (after comments) is `stage N` or a native setting followed by `=`
//! (`tfactor = ...`, `color = ...`) is native; anything else is read as
//! Direct3D code. Mixing both in one file is not supported.
//!
//! Every value written records its location in [`StageSetup::origins`];
//! everything recognised but not modelled, and every statement that is not
//! a stage-setup call, becomes a located warning in
//! [`StageSetup::warnings`]; nothing is dropped silently. Errors name
//! `file:line:col` of the offending token and suggest a fix.
//!
//! # Direct3D code
//!
//! Pasted verbatim, one statement per `;`:
//!
//! ```text
//! // DX8 DotProduct3 sample, with the light vector in the texture factor
//! float fScale = 4.0f;
//! m_pd3dDevice->SetRenderState( D3DRS_TEXTUREFACTOR, D3DCOLOR_ARGB(255, 128, 128, 255) );
//! m_pd3dDevice->SetTexture( 0, "normal.png" );
//! m_pd3dDevice->SetTextureStageState( 0, D3DTSS_COLOROP,   D3DTOP_DOTPRODUCT3 );
//! m_pd3dDevice->SetTextureStageState( 0, D3DTSS_COLORARG1, D3DTA_TEXTURE );
//! m_pd3dDevice->SetTextureStageState( 0, D3DTSS_COLORARG2, D3DTA_TFACTOR );
//! lpD3DDev->SetTextureStageState( 1, D3DTSS_COLORARG1, D3DTA_TEXTURE | D3DTA_COMPLEMENT );
//! V( pd3dDevice->SetTextureStageState( 1, D3DTSS_BUMPENVLSCALE, *(DWORD*)&fScale ) );
//! IDirect3DDevice9_SetTextureStageState( dev, 1, D3DTSS_BUMPENVMAT00, F2DW(0.5f) );
//! ```
//!
//! - Calls: `SetTextureStageState`, `SetRenderState` (`D3DRS_TEXTUREFACTOR`
//!   or DX7's `D3DRENDERSTATE_TEXTUREFACTOR`; other render states warn) and
//!   `SetTexture(stage, "file")` (relative to the `.tss` file; `NULL`, `0`
//!   or `nullptr` unbinds; a texture variable warns and leaves it unbound).
//!   Any receiver (`p->`, `d.`, chains), `hr = `, `HRESULT hr = `, `V(...)`
//!   wrappers and the C `IDirect3DDevice9_*(dev, ...)` macros are accepted.
//!   `SetSamplerState` and every other call or statement warn.
//! - States: every `D3DTSS_*` the model holds, by name or D3D9 code; the
//!   DX7-era sampler states and `TEXTURETRANSFORMFLAGS` warn.
//! - Values: `D3DTOP_*`, `D3DTA_*` combined with `|`, `D3DTSS_TCI_*`
//!   (texgen flags warn; the low 16 bits are the set), decimal/hex/octal
//!   numbers with `u`/`l` suffixes, parentheses, casts, the `D3DCOLOR_ARGB`,
//!   `_RGBA`, `_XRGB`, `_COLORVALUE` macros; for float states `F2DW(x)`,
//!   `FtoDW(x)`, `*(DWORD*)&f` (with `float f = ...;` declared earlier),
//!   plain floats, and raw integers as the DWORD bit pattern. Non-finite
//!   floats are errors.
//! - `//` and `/* */` comments; `#` lines are preprocessor lines (warned).
//!
//! # Native syntax
//!
//! ```text
//! # comments start with # (or //, or /* */)
//! tfactor = 0x80ff8040                 # or argb(128, 255, 128, 64), rgba(..), xrgb(..), colorvalue(..)
//!
//! stage 0 {
//!     texture  = "normal.png"          # relative to this file; or none
//!     color    = dotproduct3(texture, tfactor)
//!     alpha    = selectarg1(texture)   # or just: alpha = texture
//!     result   = temp                  # or current
//!     texcoord = 1                     # coordinate set 0..7
//!     bumpenvmat = [1.0, 0.0, 0.0, 1.0]  # m00 m01 m10 m11 (or bumpenvmat00 = ...)
//!     lscale   = 1.0
//!     loffset  = 0.0
//!     constant = 0xffffffff
//! }
//! stage 1 {
//!     color = addsigned(1-texture, current)   # 1-x: complement
//!     alpha = lerp(tfactor.a, texture, current)  # x.a / x.alpha: alpha replicate
//!     colorarg0 = temp                 # one argument alone (also colorop = modulate)
//! }
//! ```
//!
//! - `color = op(args)` / `alpha = op(args)`: op names are Direct3D's
//!   without `D3DTOP_`, any case. The positional arguments fill the
//!   arguments the op reads: SELECTARG1 and PREMODULATE take (arg1),
//!   SELECTARG2 (arg2), MULTIPLYADD and LERP (arg0, arg1, arg2), DISABLE and
//!   the BUMPENVMAP ops none (`color = disable`), the rest (arg1, arg2). An
//!   op without parentheses sets the op only; a bare argument means
//!   `selectarg1(arg)`. Arguments not given keep their values.
//! - Arguments: `diffuse`, `current`, `texture`, `tfactor`, `specular`,
//!   `temp`, `constant`, with `1-` (complement) and `.a`/`.alpha` (alpha
//!   replicate) in any combination: `1-texture.a`.
//! - Other settings: `colorop`, `alphaop`, `colorarg0..2`, `alphaarg0..2`,
//!   `result`/`resultarg`, `texcoord`/`texcoordindex`, `bumpenvmat`,
//!   `bumpenvmat00/01/10/11`, `lscale`/`bumpenvlscale`,
//!   `loffset`/`bumpenvloffset`, `constant`; `tfactor`/`texturefactor`
//!   outside the blocks. Keys are case-insensitive; `;` and `,` may
//!   separate settings. Floats are numbers (`1` means 1.0 here, not a bit
//!   pattern). A stage block may appear more than once; later values win.

mod build;
mod cursor;
mod d3d;
mod expr;
mod lexer;
mod native;
mod states;
mod values;

#[cfg(test)]
mod tests_d3d;
#[cfg(test)]
mod tests_errors;
#[cfg(test)]
mod tests_native;
#[cfg(test)]
mod tests_prop;

use std::path::Path;

use crate::diag::{Diagnostic, Severity};
use crate::setup::StageSetup;

pub(crate) use build::{Note, Pos};

/// A `.tss` file could not be parsed.
#[derive(Debug, thiserror::Error)]
pub enum TssError {
    /// The file could not be read.
    #[error("{path}: cannot read stage setup: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file has an error at a location.
    #[error("{0}")]
    Syntax(Diagnostic),
}

/// The two `.tss` syntaxes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Syntax {
    /// Pasted Direct3D 7/8/9 C/C++ code.
    Direct3D,
    /// The native `stage N { ... }` syntax.
    Native,
}

const C_DIRECTIVES: &[&str] = &[
    "include", "define", "undef", "if", "ifdef", "ifndef", "else", "elif", "endif", "pragma", "error",
    "warning", "line",
];

/// Which syntax `source` is written in: native when its first word, after
/// comments and blank lines, is `stage` followed by a number, or a native
/// setting (`tfactor`, `color`, `texture`, ...) followed by `=`, or when it
/// holds only comments one of which is a `#` comment (not a C directive).
pub fn detect_syntax(source: &str) -> Syntax {
    let cs: Vec<char> = source.chars().collect();
    let mut i = 0;
    let skip_ws = |i: &mut usize| {
        while cs.get(*i).is_some_and(|c| c.is_whitespace()) {
            *i += 1;
        }
    };
    let mut hash_comment = false;
    loop {
        skip_ws(&mut i);
        match (cs.get(i), cs.get(i + 1)) {
            (Some('/'), Some('/')) | (Some('#'), _) => {
                let hash = cs.get(i) == Some(&'#');
                let line_start = i;
                while cs.get(i).is_some_and(|c| *c != '\n') {
                    i += 1;
                }
                if hash {
                    let line: String = cs.get(line_start + 1..i).unwrap_or_default().iter().collect();
                    let word = line
                        .trim_start()
                        .split(|c: char| !c.is_ascii_alphanumeric())
                        .next()
                        .unwrap_or("");
                    hash_comment |= !C_DIRECTIVES.contains(&word);
                }
            }
            (Some('/'), Some('*')) => {
                i += 2;
                while i < cs.len() && !(cs[i] == '*' && cs.get(i + 1) == Some(&'/')) {
                    i += 1;
                }
                i = (i + 2).min(cs.len());
            }
            _ => break,
        }
    }
    let start = i;
    while cs.get(i).is_some_and(|c| c.is_ascii_alphanumeric() || *c == '_') {
        i += 1;
    }
    let word: String = cs.get(start..i).unwrap_or_default().iter().collect();
    skip_ws(&mut i);
    let next = cs.get(i).copied();
    let native = if word.eq_ignore_ascii_case("stage") {
        next.is_some_and(|c| c.is_ascii_digit())
    } else {
        native::is_key(&word) && next == Some('=') && cs.get(i + 1) != Some(&'=')
    };
    if native || (hash_comment && word.is_empty()) {
        Syntax::Native
    } else {
        Syntax::Direct3D
    }
}

/// Parses `.tss` text; `file` names it in diagnostics and is the base for texture paths.
pub fn parse_tss(source: &str, file: &Path) -> Result<StageSetup, TssError> {
    let mut b = build::Builder::new(file);
    let parsed = match detect_syntax(source) {
        Syntax::Native => native::parse(source, &mut b),
        Syntax::Direct3D => d3d::parse(source, &mut b),
    };
    parsed.map_err(|e| TssError::Syntax(e.into_diagnostic(file, Severity::Error)))?;
    Ok(b.finish())
}

/// Reads and parses a `.tss` file.
pub fn load_tss(path: &Path) -> Result<StageSetup, TssError> {
    let text = std::fs::read_to_string(path).map_err(|source| TssError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_tss(&text, path)
}
