//! The values expressions evaluate to ([`Val`], integers tagged with the
//! [`Family`] of name that produced them), variables declared in pasted
//! code, and what a value is wanted for ([`Want`], which shapes errors).

use std::collections::BTreeMap;

use super::super::build::Pos;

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
    /// `D3DTBLEND_*` (Direct3D 5/6).
    TextureBlend,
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
            Family::TextureBlend => "a texture blend mode (D3DTBLEND_*)",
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
