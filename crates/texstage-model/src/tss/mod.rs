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
//! m_pd3dDevice->SetSamplerState( 0, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR );
//! lpD3DDev->SetTextureStageState( 1, D3DTSS_ADDRESS, D3DTADDRESS_CLAMP );  // DX7: U and V
//! ```
//!
//! - Calls: `SetTextureStageState`, `SetRenderState` (the render states
//!   of [Render state](#render-state), `D3DRS_*` or DX7's
//!   `D3DRENDERSTATE_*`, by name or code; other render states warn) and
//!   `SetTexture(stage, "file")` (relative to the `.tss` file; `NULL`, `0`
//!   or `nullptr` unbinds; a texture variable warns and leaves it unbound).
//!   Any receiver (`p->`, `d.`, chains), `hr = `, `HRESULT hr = `, `V(...)`
//!   wrappers and the C `IDirect3DDevice9_*(dev, ...)` macros are accepted.
//!   `SetSamplerState(sampler, D3DSAMP_*, value)` sets stage `sampler`'s
//!   sampler state (samplers 8-15, `D3DDMAPSAMPLER` and the vertex texture
//!   samplers warn and are ignored). Every other call or statement warns.
//! - States: every `D3DTSS_*` the model holds, by name or D3D9 code,
//!   including the DX7/DX8 sampler states (`ADDRESS` sets U and V,
//!   `ADDRESSU/V/W`, `BORDERCOLOR`, `MAGFILTER`, `MINFILTER`, `MIPFILTER`,
//!   `MIPMAPLODBIAS`, `MAXMIPLEVEL`, `MAXANISOTROPY`); `TEXTURETRANSFORMFLAGS`
//!   and `D3DSAMP_SRGBTEXTURE/ELEMENTINDEX/DMAPOFFSET` warn.
//! - Values: `D3DTOP_*`, `D3DTA_*` combined with `|`, `D3DTSS_TCI_*`
//!   (the camera-space texgen flags are kept, SPHEREMAP warns; the low 16 bits are the set), `D3DTADDRESS_*`,
//!   `D3DTEXF_*` and DX7's `D3DTFG_*`/`D3DTFN_*`/`D3DTFP_*` (decoded by
//!   their own numbering; a raw number on a filter state is a `D3DTEXF_*`
//!   code, whichever call wrote it; ANISOTROPIC, PYRAMIDALQUAD,
//!   GAUSSIANQUAD and the DX7 cubic filters warn and read as LINEAR,
//!   MAG/MINFILTER NONE warns and reads as POINT), decimal/hex/octal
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
//! stage 2 {                            # sampler state (Direct3D's defaults: point, wrap, no mips)
//!     filter   = linear                # magfilter and minfilter: point or linear
//!     address  = clamp                 # addressu and addressv: wrap, mirror, clamp, border, mirroronce
//!     addressu = wrap
//!     border   = 0xff00ff00            # the D3DCOLOR that address border reads
//!     mipfilter = linear               # none, point or linear
//!     lodbias  = -0.5                  # or mipmaplodbias
//!     maxmiplevel = 0                  # the most detailed level used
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
//!   `loffset`/`bumpenvloffset`, `constant`; sampler state: `filter`
//!   (MAG and MIN), `magfilter`, `minfilter`, `mipfilter`, `address` (U and
//!   V), `addressu/v/w`, `border`/`bordercolor`, `lodbias`/`mipmaplodbias`,
//!   `maxmiplevel`, `maxanisotropy`, whose filter and address values are
//!   bare words or Direct3D names (`anisotropic` warns, as in Direct3D
//!   code); texture-coordinate transforms: `transform` /
//!   `texturetransformflags` (`count1..count4`, `| projected`, `disable`)
//!   and `texmatrix = [16 numbers]` (see `native/transform.rs`);
//!   `tfactor`/`texturefactor`
//!   outside the blocks. Keys are case-insensitive; `;` and `,` may
//!   separate settings. Floats are numbers (`1` means 1.0 here, not a bit
//!   pattern). A stage block may appear more than once; later values win.
//!
//! # Render state
//!
//! What is applied after the cascade (`docs/render-state.md` has the
//! semantics). In Direct3D code: `D3DRS_TEXTUREFACTOR`, `SPECULARENABLE`,
//! `ALPHATESTENABLE`, `ALPHAREF` (0..0xFF), `ALPHAFUNC` (`D3DCMP_*`),
//! `ALPHABLENDENABLE`, `SRCBLEND`, `DESTBLEND` (`D3DBLEND_*`), `BLENDOP`
//! (`D3DBLENDOP_*`), `BLENDFACTOR`, `COLORWRITEENABLE`
//! (`D3DCOLORWRITEENABLE_*` combined with `|`), `FOGENABLE`, `FOGCOLOR`,
//! `FOGTABLEMODE`, `FOGVERTEXMODE` (`D3DFOG_*`), `FOGSTART`, `FOGEND`,
//! `FOGDENSITY` (floats as DWORD bit patterns, as for stage floats; DX7's
//! `FOGTABLESTART/END/DENSITY` too). BOOLs are `TRUE`/`FALSE` (`true`,
//! `false`, numbers; a non-zero other than 1 warns). A value outside its
//! enumeration is a located error; `D3DBLEND_BOTH*` as DESTBLEND warns.
//! In the native syntax, outside the stage blocks:
//!
//! ```text
//! specular  = true                     # specularenable; true/false, on/off, 1/0
//! alphatest = greater(128)             # func(ref), func alone, or off
//! blend     = add(srcalpha, invsrcalpha)   # op(src, dst), op(bothsrcalpha), or off
//! blendfactor = 0x80808080
//! colorwrite = rgb                     # any of r g b a, none, or 0..15
//! fog       = linear(0.2, 0.9)         # linear(start, end), exp(density), exp2(density),
//!                                      # vertex (factor = specular alpha), or off
//! fogcolor  = 0xff808080
//! ```
//!
//! Each Direct3D state also has its own key, its name without `D3DRS_` in
//! lower case (`alphatestenable`, `alpharef`, `alphafunc = greaterequal`,
//! `srcblend = destcolor`, `fogvertexmode = linear`, `fogdensity = 0.5`,
//! ...); enumeration values are their names without the prefix.

mod build;
mod cursor;
mod d3d;
mod expr;
mod lexer;
mod native;
mod render;
mod sampler;
mod states;
mod values;

#[cfg(test)]
mod tests_d3d;
#[cfg(test)]
mod tests_errors;
#[cfg(test)]
mod tests_fvf;
#[cfg(test)]
mod tests_native;
#[cfg(test)]
mod tests_prop;
#[cfg(test)]
mod tests_render;
#[cfg(test)]
mod tests_sampler;
#[cfg(test)]
mod tests_transform;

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
