//! One texture stage's state, with Direct3D's numeric codes and defaults.
//!
//! Codes are those of `d3d9types.h` (`D3DTEXTUREOP`, `D3DTA_*`,
//! `D3DTEXTURESTAGESTATETYPE`); DX7 and DX8 use the same values for the
//! states modelled here. Defaults follow the Direct3D documentation of
//! `D3DTEXTURESTAGESTATETYPE`: stage 0 colour MODULATE and alpha SELECTARG1,
//! every other stage DISABLE; ARG1 = TEXTURE, ARG2 = CURRENT, ARG0 = CURRENT;
//! TEXCOORDINDEX = the stage's own index; bump-env values 0.

/// The number of texture stages Direct3D 7–9 expose.
pub const MAX_STAGES: usize = 8;

macro_rules! texture_ops {
    ($($variant:ident = $code:literal, $name:literal, $args:expr;)*) => {
        /// A `D3DTEXTUREOP`.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum TextureOp {
            $(
                #[doc = concat!("`D3DTOP_", $name, "`")]
                $variant = $code,
            )*
        }

        impl TextureOp {
            /// Every op, in code order.
            pub const ALL: &'static [TextureOp] = &[$(TextureOp::$variant),*];

            /// The Direct3D code (`D3DTOP_*` value).
            pub fn code(self) -> u32 {
                self as u32
            }

            /// The op for a Direct3D code.
            pub fn from_code(code: u32) -> Option<Self> {
                match code {
                    $($code => Some(TextureOp::$variant),)*
                    _ => None,
                }
            }

            /// The name after `D3DTOP_`, e.g. `"MODULATE2X"`.
            pub fn d3d_name(self) -> &'static str {
                match self {
                    $(TextureOp::$variant => $name,)*
                }
            }

            /// The op named `name`, with or without the `D3DTOP_` prefix, any case.
            pub fn from_name(name: &str) -> Option<Self> {
                let upper = name.to_ascii_uppercase();
                let bare = upper.strip_prefix("D3DTOP_").unwrap_or(&upper);
                match bare {
                    $($name => Some(TextureOp::$variant),)*
                    _ => None,
                }
            }

            /// Which of ARG0, ARG1, ARG2 the op reads (index 0 = ARG0).
            pub fn reads_args(self) -> [bool; 3] {
                match self {
                    $(TextureOp::$variant => $args,)*
                }
            }
        }
    };
}

const A1: [bool; 3] = [false, true, false];
const A2: [bool; 3] = [false, false, true];
const A12: [bool; 3] = [false, true, true];
const A012: [bool; 3] = [true, true, true];
const NONE: [bool; 3] = [false, false, false];

texture_ops! {
    Disable = 1, "DISABLE", NONE;
    SelectArg1 = 2, "SELECTARG1", A1;
    SelectArg2 = 3, "SELECTARG2", A2;
    Modulate = 4, "MODULATE", A12;
    Modulate2x = 5, "MODULATE2X", A12;
    Modulate4x = 6, "MODULATE4X", A12;
    Add = 7, "ADD", A12;
    AddSigned = 8, "ADDSIGNED", A12;
    AddSigned2x = 9, "ADDSIGNED2X", A12;
    Subtract = 10, "SUBTRACT", A12;
    AddSmooth = 11, "ADDSMOOTH", A12;
    BlendDiffuseAlpha = 12, "BLENDDIFFUSEALPHA", A12;
    BlendTextureAlpha = 13, "BLENDTEXTUREALPHA", A12;
    BlendFactorAlpha = 14, "BLENDFACTORALPHA", A12;
    BlendTextureAlphaPm = 15, "BLENDTEXTUREALPHAPM", A12;
    BlendCurrentAlpha = 16, "BLENDCURRENTALPHA", A12;
    PreModulate = 17, "PREMODULATE", A1;
    ModulateAlphaAddColor = 18, "MODULATEALPHA_ADDCOLOR", A12;
    ModulateColorAddAlpha = 19, "MODULATECOLOR_ADDALPHA", A12;
    ModulateInvAlphaAddColor = 20, "MODULATEINVALPHA_ADDCOLOR", A12;
    ModulateInvColorAddAlpha = 21, "MODULATEINVCOLOR_ADDALPHA", A12;
    BumpEnvMap = 22, "BUMPENVMAP", NONE;
    BumpEnvMapLuminance = 23, "BUMPENVMAPLUMINANCE", NONE;
    DotProduct3 = 24, "DOTPRODUCT3", A12;
    MultiplyAdd = 25, "MULTIPLYADD", A012;
    Lerp = 26, "LERP", A012;
}

impl TextureOp {
    /// `BUMPENVMAP` or `BUMPENVMAPLUMINANCE`: the stage perturbs the next
    /// stage's coordinates instead of combining.
    pub fn is_bump(self) -> bool {
        matches!(self, TextureOp::BumpEnvMap | TextureOp::BumpEnvMapLuminance)
    }

    /// True for the ops that combine their arguments into a result (every
    /// op but DISABLE and the two bump ops).
    pub fn combines(self) -> bool {
        self != TextureOp::Disable && !self.is_bump()
    }
}

macro_rules! arg_sources {
    ($($variant:ident = $code:literal, $name:literal;)*) => {
        /// The register an argument selects (`D3DTA_SELECTMASK` bits).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum ArgSource {
            $(
                #[doc = concat!("`D3DTA_", $name, "`")]
                $variant = $code,
            )*
        }

        impl ArgSource {
            /// Every source, in code order.
            pub const ALL: &'static [ArgSource] = &[$(ArgSource::$variant),*];

            /// The source for a `D3DTA_*` select value (already masked).
            pub fn from_code(code: u32) -> Option<Self> {
                match code {
                    $($code => Some(ArgSource::$variant),)*
                    _ => None,
                }
            }

            /// The name after `D3DTA_`.
            pub fn d3d_name(self) -> &'static str {
                match self {
                    $(ArgSource::$variant => $name,)*
                }
            }

            /// The source named `name`, with or without `D3DTA_`, any case.
            pub fn from_name(name: &str) -> Option<Self> {
                let upper = name.to_ascii_uppercase();
                let bare = upper.strip_prefix("D3DTA_").unwrap_or(&upper);
                match bare {
                    $($name => Some(ArgSource::$variant),)*
                    _ => None,
                }
            }
        }
    };
}

arg_sources! {
    Diffuse = 0, "DIFFUSE";
    Current = 1, "CURRENT";
    Texture = 2, "TEXTURE";
    TFactor = 3, "TFACTOR";
    Specular = 4, "SPECULAR";
    Temp = 5, "TEMP";
    Constant = 6, "CONSTANT";
}

/// `D3DTA_SELECTMASK`.
pub const D3DTA_SELECTMASK: u32 = 0x0000_000f;
/// `D3DTA_COMPLEMENT`.
pub const D3DTA_COMPLEMENT: u32 = 0x0000_0010;
/// `D3DTA_ALPHAREPLICATE`.
pub const D3DTA_ALPHAREPLICATE: u32 = 0x0000_0020;

/// One stage argument: a source register and its modifiers.
///
/// Direct3D applies COMPLEMENT (1 − x) and then ALPHAREPLICATE (x.aaaa);
/// the two commute, since the alpha of a complement is the complement of
/// the alpha.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Arg {
    /// The register read.
    pub source: ArgSource,
    /// `D3DTA_COMPLEMENT`.
    pub complement: bool,
    /// `D3DTA_ALPHAREPLICATE`.
    pub alpha_replicate: bool,
}

impl Arg {
    /// An argument with no modifiers.
    pub const fn plain(source: ArgSource) -> Self {
        Self {
            source,
            complement: false,
            alpha_replicate: false,
        }
    }

    /// Decodes a `D3DTA_*` word. Bits other than the select mask and the two
    /// modifiers are rejected (returns `None`), as is an unknown source.
    pub fn from_d3d(word: u32) -> Option<Self> {
        if word & !(D3DTA_SELECTMASK | D3DTA_COMPLEMENT | D3DTA_ALPHAREPLICATE) != 0 {
            return None;
        }
        Some(Self {
            source: ArgSource::from_code(word & D3DTA_SELECTMASK)?,
            complement: word & D3DTA_COMPLEMENT != 0,
            alpha_replicate: word & D3DTA_ALPHAREPLICATE != 0,
        })
    }

    /// The `D3DTA_*` word for this argument.
    pub fn to_d3d(self) -> u32 {
        let mut w = self.source as u32;
        if self.complement {
            w |= D3DTA_COMPLEMENT;
        }
        if self.alpha_replicate {
            w |= D3DTA_ALPHAREPLICATE;
        }
        w
    }
}

/// Where a stage writes its result (`D3DTSS_RESULTARG`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum ResultTarget {
    /// `D3DTA_CURRENT` (the default).
    #[default]
    Current,
    /// `D3DTA_TEMP`.
    Temp,
}

/// One channel's (colour or alpha) combiner setting of a stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Combiner {
    /// The op.
    pub op: TextureOp,
    /// ARG0, ARG1, ARG2 (index 0 = ARG0).
    pub args: [Arg; 3],
}

/// One texture stage's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    /// `D3DTSS_COLOROP` and `D3DTSS_COLORARG0/1/2`.
    pub color: Combiner,
    /// `D3DTSS_ALPHAOP` and `D3DTSS_ALPHAARG0/1/2`.
    pub alpha: Combiner,
    /// `D3DTSS_RESULTARG`.
    pub result: ResultTarget,
    /// `D3DTSS_TEXCOORDINDEX`: the texture-coordinate set this stage samples
    /// with (low 16 bits).
    pub texcoord_index: u32,
    /// The texgen flag of `D3DTSS_TEXCOORDINDEX` (high 16 bits); with a
    /// generating flag `texcoord_index` is unused.
    pub texgen: crate::texgen::TexGen,
    /// `D3DTSS_BUMPENVMAT00, 01, 10, 11`, in that order.
    pub bump_env_mat: [f32; 4],
    /// `D3DTSS_BUMPENVLSCALE`.
    pub bump_env_lscale: f32,
    /// `D3DTSS_BUMPENVLOFFSET`.
    pub bump_env_loffset: f32,
    /// `D3DTSS_CONSTANT`, a `D3DCOLOR`.
    pub constant: u32,
    /// `D3DTSS_TEXTURETRANSFORMFLAGS` and the stage's texture matrix.
    pub transform: TextureTransform,
}

/// `D3DTTFF_PROJECTED`.
pub const D3DTTFF_PROJECTED: u32 = 256;

/// A stage's texture-coordinate transform: `D3DTSS_TEXTURETRANSFORMFLAGS`
/// (`D3DTTFF_DISABLE` = 0, `COUNT1..COUNT4` = 1..4, `| D3DTTFF_PROJECTED`)
/// and `SetTransform(D3DTS_TEXTUREn, &m)`.
///
/// Direct3D 9 (`D3DTEXTURETRANSFORMFLAGS`): the input coordinate
/// (u, v, w, q) is multiplied as a row vector by the matrix
/// (`out = in · M`), COUNTn passes the first n results on, and PROJECTED
/// divides them by the n-th (COUNT3|PROJECTED: u/w, v/w). DISABLE passes
/// the coordinate through untransformed; so does a zero count.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextureTransform {
    /// The flags word, already checked to be COUNT0..4 optionally | PROJECTED.
    pub flags: u32,
    /// `_11 _12 _13 _14 _21 ... _44`: rows of the Direct3D matrix.
    pub matrix: [f32; 16],
}

/// The 4×4 identity, row-major.
pub const IDENTITY: [f32; 16] = [
    1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
];

impl Default for TextureTransform {
    fn default() -> Self {
        Self {
            flags: 0,
            matrix: IDENTITY,
        }
    }
}

impl TextureTransform {
    /// The COUNT (0 = DISABLE).
    pub fn count(&self) -> u32 {
        self.flags & 0xff
    }

    /// `D3DTTFF_PROJECTED` is set (and a count, so it takes effect).
    pub fn projected(&self) -> bool {
        self.flags & D3DTTFF_PROJECTED != 0 && self.count() >= 2
    }

    /// True when a flags word is one Direct3D defines.
    pub fn valid_flags(flags: u32) -> bool {
        flags & !(D3DTTFF_PROJECTED | 0xff) == 0 && flags & 0xff <= 4
    }
}

impl Stage {
    /// Direct3D's default state for stage `index`.
    pub fn default_for(index: usize) -> Self {
        let (color_op, alpha_op) = if index == 0 {
            (TextureOp::Modulate, TextureOp::SelectArg1)
        } else {
            (TextureOp::Disable, TextureOp::Disable)
        };
        let args = [
            Arg::plain(ArgSource::Current),
            Arg::plain(ArgSource::Texture),
            Arg::plain(ArgSource::Current),
        ];
        Self {
            color: Combiner { op: color_op, args },
            alpha: Combiner { op: alpha_op, args },
            result: ResultTarget::Current,
            texcoord_index: index as u32,
            texgen: crate::texgen::TexGen::PassThru,
            bump_env_mat: [0.0; 4],
            bump_env_lscale: 0.0,
            bump_env_loffset: 0.0,
            constant: 0,
            transform: TextureTransform::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn op_codes_round_trip_through_names() {
        for &op in TextureOp::ALL {
            assert_eq!(TextureOp::from_code(op.code()), Some(op));
            assert_eq!(TextureOp::from_name(op.d3d_name()), Some(op));
            let prefixed = format!("d3dtop_{}", op.d3d_name().to_lowercase());
            assert_eq!(TextureOp::from_name(&prefixed), Some(op));
        }
        assert_eq!(TextureOp::ALL.len(), 26);
        assert_eq!(TextureOp::DotProduct3.code(), 24);
        assert_eq!(TextureOp::Lerp.code(), 26);
    }

    #[test]
    fn arg_words_mask_modifiers() {
        let a = Arg::from_d3d(0x2 | D3DTA_COMPLEMENT).unwrap();
        assert_eq!(a.source, ArgSource::Texture);
        assert!(a.complement && !a.alpha_replicate);
        assert_eq!(a.to_d3d(), 0x12);
        assert_eq!(Arg::from_d3d(0x7), None);
        assert_eq!(Arg::from_d3d(0x40 | 0x2), None);
    }

    #[test]
    fn defaults_follow_direct3d() {
        let s0 = Stage::default_for(0);
        assert_eq!(s0.color.op, TextureOp::Modulate);
        assert_eq!(s0.alpha.op, TextureOp::SelectArg1);
        assert_eq!(s0.color.args[1].source, ArgSource::Texture);
        assert_eq!(s0.color.args[2].source, ArgSource::Current);
        let s3 = Stage::default_for(3);
        assert_eq!(s3.color.op, TextureOp::Disable);
        assert_eq!(s3.texcoord_index, 3);
    }
}
