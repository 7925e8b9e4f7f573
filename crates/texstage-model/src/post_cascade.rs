//! The render state Direct3D applies after the texture-stage cascade: the
//! specular add, fog, the alpha test, blending and the colour write mask.
//!
//! Codes and defaults are those of `d3d9types.h` (`D3DCMPFUNC`, `D3DBLEND`,
//! `D3DBLENDOP`, `D3DFOGMODE`, `D3DCOLORWRITEENABLE_*`) and of the Direct3D 9
//! documentation of `D3DRENDERSTATETYPE`; DX7 (`D3DRENDERSTATE_*`) uses the
//! same values for the states it has. The fields live in
//! [`crate::setup::RenderState`]; the methods here resolve the states that
//! depend on each other (BOTHSRCALPHA, table vs vertex fog, ALWAYS), so the
//! shader generator, the pipeline builder and the reference read them alike.

use crate::setup::RenderState;

macro_rules! d3d_enum {
    ($(#[$meta:meta])* $ty:ident, $prefix:literal, { $($variant:ident = $code:literal, $name:literal;)* }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum $ty {
            $(
                #[doc = concat!("`", $prefix, $name, "` = ", stringify!($code))]
                $variant = $code,
            )*
        }

        impl $ty {
            /// Every value, in code order.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),*];
            /// The prefix of the Direct3D names (`D3DCMP_`, ...).
            pub const PREFIX: &'static str = $prefix;

            /// The Direct3D code.
            pub fn code(self) -> u32 {
                self as u32
            }

            /// The value for a Direct3D code.
            pub fn from_code(code: u32) -> Option<Self> {
                match code {
                    $($code => Some($ty::$variant),)*
                    _ => None,
                }
            }

            /// The name after the prefix, e.g. `"GREATER"`.
            pub fn d3d_name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name,)*
                }
            }

            /// The value named `name`, with or without the prefix, any case.
            pub fn from_name(name: &str) -> Option<Self> {
                let upper = name.to_ascii_uppercase();
                let bare = upper.strip_prefix($prefix).unwrap_or(&upper);
                match bare {
                    $($name => Some($ty::$variant),)*
                    _ => None,
                }
            }
        }
    };
}

d3d_enum!(
    /// A `D3DCMPFUNC`, as `D3DRS_ALPHAFUNC` takes it.
    CompareFunc, "D3DCMP_", {
    Never = 1, "NEVER";
    Less = 2, "LESS";
    Equal = 3, "EQUAL";
    LessEqual = 4, "LESSEQUAL";
    Greater = 5, "GREATER";
    NotEqual = 6, "NOTEQUAL";
    GreaterEqual = 7, "GREATEREQUAL";
    Always = 8, "ALWAYS";
});

d3d_enum!(
    /// A `D3DBLEND` factor (`D3DRS_SRCBLEND`, `D3DRS_DESTBLEND`).
    Blend, "D3DBLEND_", {
    Zero = 1, "ZERO";
    One = 2, "ONE";
    SrcColor = 3, "SRCCOLOR";
    InvSrcColor = 4, "INVSRCCOLOR";
    SrcAlpha = 5, "SRCALPHA";
    InvSrcAlpha = 6, "INVSRCALPHA";
    DestAlpha = 7, "DESTALPHA";
    InvDestAlpha = 8, "INVDESTALPHA";
    DestColor = 9, "DESTCOLOR";
    InvDestColor = 10, "INVDESTCOLOR";
    SrcAlphaSat = 11, "SRCALPHASAT";
    BothSrcAlpha = 12, "BOTHSRCALPHA";
    BothInvSrcAlpha = 13, "BOTHINVSRCALPHA";
    BlendFactor = 14, "BLENDFACTOR";
    InvBlendFactor = 15, "INVBLENDFACTOR";
});

d3d_enum!(
    /// A `D3DBLENDOP` (`D3DRS_BLENDOP`).
    BlendOp, "D3DBLENDOP_", {
    Add = 1, "ADD";
    Subtract = 2, "SUBTRACT";
    RevSubtract = 3, "REVSUBTRACT";
    Min = 4, "MIN";
    Max = 5, "MAX";
});

d3d_enum!(
    /// A `D3DFOGMODE` (`D3DRS_FOGTABLEMODE`, `D3DRS_FOGVERTEXMODE`).
    FogMode, "D3DFOG_", {
    None = 0, "NONE";
    Exp = 1, "EXP";
    Exp2 = 2, "EXP2";
    Linear = 3, "LINEAR";
});

d3d_enum!(
    /// A `D3DSHADEMODE` (`D3DRS_SHADEMODE`, default GOURAUD). PHONG is "not
    /// supported" by Direct3D 9 (MSDN "D3DSHADEMODE"), which shades it as
    /// GOURAUD; texstage does the same ([`ShadeMode::is_flat`]).
    ShadeMode, "D3DSHADE_", {
    Flat = 1, "FLAT";
    Gouraud = 2, "GOURAUD";
    Phong = 3, "PHONG";
});

impl ShadeMode {
    /// True for FLAT: diffuse and specular come from each triangle's first
    /// vertex (MSDN "Flat Shading (Direct3D 9)").
    pub fn is_flat(self) -> bool {
        self == ShadeMode::Flat
    }
}

impl CompareFunc {
    /// Whether `value` passes the test against `reference`: `value func reference`
    /// (D3D9 docs of `D3DCMPFUNC`: "accept the new pixel if its value is ...").
    pub fn passes(self, value: u32, reference: u32) -> bool {
        match self {
            CompareFunc::Never => false,
            CompareFunc::Less => value < reference,
            CompareFunc::Equal => value == reference,
            CompareFunc::LessEqual => value <= reference,
            CompareFunc::Greater => value > reference,
            CompareFunc::NotEqual => value != reference,
            CompareFunc::GreaterEqual => value >= reference,
            CompareFunc::Always => true,
        }
    }
}

impl Blend {
    /// True for the factors that read `D3DRS_BLENDFACTOR`.
    pub fn reads_blend_factor(self) -> bool {
        matches!(self, Blend::BlendFactor | Blend::InvBlendFactor)
    }
}

/// `D3DCOLORWRITEENABLE_RED`.
pub const COLORWRITEENABLE_RED: u32 = 1;
/// `D3DCOLORWRITEENABLE_GREEN`.
pub const COLORWRITEENABLE_GREEN: u32 = 2;
/// `D3DCOLORWRITEENABLE_BLUE`.
pub const COLORWRITEENABLE_BLUE: u32 = 4;
/// `D3DCOLORWRITEENABLE_ALPHA`.
pub const COLORWRITEENABLE_ALPHA: u32 = 8;
/// The `D3DCOLORWRITEENABLE_*` names and bits.
pub const COLORWRITEENABLE_NAMES: &[(&str, u32)] = &[
    ("D3DCOLORWRITEENABLE_RED", COLORWRITEENABLE_RED),
    ("D3DCOLORWRITEENABLE_GREEN", COLORWRITEENABLE_GREEN),
    ("D3DCOLORWRITEENABLE_BLUE", COLORWRITEENABLE_BLUE),
    ("D3DCOLORWRITEENABLE_ALPHA", COLORWRITEENABLE_ALPHA),
];

/// The fog factor's formula, once `D3DRS_FOGENABLE` and the two fog modes
/// are resolved ([`RenderState::fog`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FogFormula {
    /// The factor is the interpolated specular alpha: vertex fog with
    /// `D3DRS_FOGVERTEXMODE` = NONE, where the application (or a
    /// pre-transformed vertex) supplies the factor in the specular alpha.
    SpecularAlpha,
    /// `f = (end − z) / (end − start)`.
    Linear,
    /// `f = exp(−density·z)`.
    Exp,
    /// `f = exp(−(density·z)²)`.
    Exp2,
}

/// The effective blend: factors with BOTH(INV)SRCALPHA resolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct EffectiveBlend {
    /// Source factor (never BOTH*).
    pub src: Blend,
    /// Destination factor (never BOTH*).
    pub dst: Blend,
    /// The equation.
    pub op: BlendOp,
}

impl RenderState {
    /// The alpha test, when it can discard: `None` when
    /// `D3DRS_ALPHATESTENABLE` is FALSE or `D3DRS_ALPHAFUNC` is ALWAYS.
    pub fn alpha_test(&self) -> Option<CompareFunc> {
        (self.alpha_test_enable && self.alpha_func != CompareFunc::Always).then_some(self.alpha_func)
    }

    /// `D3DRS_ALPHAREF` as Direct3D reads it: its low 8 bits.
    pub fn alpha_ref8(&self) -> u32 {
        self.alpha_ref & 0xff
    }

    /// The fog that applies, if any. `D3DRS_FOGENABLE` FALSE: none. Else
    /// table (pixel) fog when `D3DRS_FOGTABLEMODE` is not NONE (it takes
    /// precedence over vertex fog, D3D9 docs "Fog"); else vertex fog:
    /// `D3DRS_FOGVERTEXMODE`'s formula, or the specular alpha when NONE.
    ///
    /// texstage has no eye space (vertices are given in clip space), so a
    /// computed vertex mode uses the same formula as table fog on the
    /// pixel's depth; see `docs/render-state.md`.
    pub fn fog(&self) -> Option<FogFormula> {
        if !self.fog_enable {
            return None;
        }
        let mode = if self.fog_table_mode != FogMode::None {
            self.fog_table_mode
        } else {
            self.fog_vertex_mode
        };
        Some(match mode {
            FogMode::None => FogFormula::SpecularAlpha,
            FogMode::Linear => FogFormula::Linear,
            FogMode::Exp => FogFormula::Exp,
            FogMode::Exp2 => FogFormula::Exp2,
        })
    }

    /// The blend, when `D3DRS_ALPHABLENDENABLE` is TRUE. SRCBLEND =
    /// BOTHSRCALPHA means src = SRCALPHA and dst = INVSRCALPHA, whatever
    /// DESTBLEND says; BOTHINVSRCALPHA means src = INVSRCALPHA, dst =
    /// SRCALPHA (D3D9 docs of `D3DBLEND`). The docs allow BOTH* only for
    /// SRCBLEND; as DESTBLEND, texstage reads BOTHSRCALPHA as SRCALPHA and
    /// BOTHINVSRCALPHA as INVSRCALPHA (the parser warns).
    pub fn blend(&self) -> Option<EffectiveBlend> {
        if !self.alpha_blend_enable {
            return None;
        }
        let single = |b: Blend| match b {
            Blend::BothSrcAlpha => Blend::SrcAlpha,
            Blend::BothInvSrcAlpha => Blend::InvSrcAlpha,
            other => other,
        };
        let (src, dst) = match self.src_blend {
            Blend::BothSrcAlpha => (Blend::SrcAlpha, Blend::InvSrcAlpha),
            Blend::BothInvSrcAlpha => (Blend::InvSrcAlpha, Blend::SrcAlpha),
            s => (s, single(self.dest_blend)),
        };
        Some(EffectiveBlend {
            src,
            dst,
            op: self.blend_op,
        })
    }

    /// `D3DRS_COLORWRITEENABLE`'s four bits (R=1, G=2, B=4, A=8).
    pub fn color_write_mask(&self) -> u32 {
        self.color_write_enable & 0xf
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_through_names() {
        for &f in CompareFunc::ALL {
            assert_eq!(CompareFunc::from_code(f.code()), Some(f));
            assert_eq!(
                CompareFunc::from_name(&format!("d3dcmp_{}", f.d3d_name())),
                Some(f)
            );
        }
        for &b in Blend::ALL {
            assert_eq!(Blend::from_code(b.code()), Some(b));
            assert_eq!(Blend::from_name(b.d3d_name()), Some(b));
        }
        assert_eq!(Blend::ALL.len(), 15);
        assert_eq!(
            BlendOp::from_name("D3DBLENDOP_REVSUBTRACT"),
            Some(BlendOp::RevSubtract)
        );
        assert_eq!(FogMode::from_code(3), Some(FogMode::Linear));
        assert_eq!(CompareFunc::from_code(0), None);
        assert_eq!(Blend::from_code(16), None);
    }

    #[test]
    fn defaults_follow_direct3d() {
        let r = RenderState::default();
        assert_eq!(r.alpha_test(), None);
        assert_eq!(r.fog(), None);
        assert_eq!(r.blend(), None);
        assert_eq!(r.color_write_mask(), 0xf);
        assert_eq!(r.src_blend, Blend::One);
        assert_eq!(r.dest_blend, Blend::Zero);
        assert_eq!(r.alpha_func, CompareFunc::Always);
        assert_eq!((r.fog_start, r.fog_end, r.fog_density), (0.0, 1.0, 1.0));
        assert_eq!(r.blend_factor, 0xffff_ffff);
    }

    #[test]
    fn both_src_alpha_overrides_destblend() {
        let r = RenderState {
            alpha_blend_enable: true,
            src_blend: Blend::BothSrcAlpha,
            dest_blend: Blend::DestColor,
            ..RenderState::default()
        };
        let b = r.blend().unwrap();
        assert_eq!((b.src, b.dst), (Blend::SrcAlpha, Blend::InvSrcAlpha));
        let r = RenderState {
            src_blend: Blend::BothInvSrcAlpha,
            ..r
        };
        let b = r.blend().unwrap();
        assert_eq!((b.src, b.dst), (Blend::InvSrcAlpha, Blend::SrcAlpha));
    }

    #[test]
    fn table_fog_takes_precedence_over_vertex_fog() {
        let mut r = RenderState {
            fog_enable: true,
            ..RenderState::default()
        };
        assert_eq!(r.fog(), Some(FogFormula::SpecularAlpha));
        r.fog_vertex_mode = FogMode::Exp;
        assert_eq!(r.fog(), Some(FogFormula::Exp));
        r.fog_table_mode = FogMode::Linear;
        assert_eq!(r.fog(), Some(FogFormula::Linear));
        r.fog_enable = false;
        assert_eq!(r.fog(), None);
    }

    #[test]
    fn compare_funcs_at_the_boundary() {
        use CompareFunc::*;
        let at = |f: CompareFunc| [f.passes(127, 128), f.passes(128, 128), f.passes(129, 128)];
        assert_eq!(at(Never), [false, false, false]);
        assert_eq!(at(Less), [true, false, false]);
        assert_eq!(at(Equal), [false, true, false]);
        assert_eq!(at(LessEqual), [true, true, false]);
        assert_eq!(at(Greater), [false, false, true]);
        assert_eq!(at(NotEqual), [true, false, true]);
        assert_eq!(at(GreaterEqual), [false, true, true]);
        assert_eq!(at(Always), [true, true, true]);
    }
}
