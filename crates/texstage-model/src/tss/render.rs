//! Render states (`D3DRENDERSTATETYPE`): the ones texstage models, their
//! D3D9 codes and DX7 aliases, the value names (`D3DCMP_*`, `D3DBLEND_*`,
//! `D3DBLENDOP_*`, `D3DFOG_*`, `D3DCOLORWRITEENABLE_*`), and the checks of
//! a written value, shared by both syntaxes.

use crate::legacy::TextureMapBlend;
use crate::post_cascade::{Blend, BlendOp, CompareFunc, FogMode, ShadeMode, COLORWRITEENABLE_NAMES};
use crate::setup::StateRef;

use super::build::{Builder, Note, PResult, Pos};
use super::expr::{Family, Spanned, Want};
use super::states::suggest;
use super::values::{as_color, as_float, int_of};

/// A modelled render state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RenderField {
    TextureFactor,
    SpecularEnable,
    AlphaTestEnable,
    AlphaRef,
    AlphaFunc,
    AlphaBlendEnable,
    SrcBlend,
    DestBlend,
    BlendOp,
    BlendFactor,
    ColorWriteEnable,
    FogEnable,
    FogColor,
    FogTableMode,
    FogVertexMode,
    FogStart,
    FogEnd,
    FogDensity,
    ShadeMode,
    DitherEnable,
    /// `D3DRENDERSTATE_TEXTUREMAPBLEND` (Direct3D 5/6): writes stage 0.
    TextureMapBlend,
    ColorKeyEnable,
}

/// What kind of value a render state takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RenderKind {
    Color,
    Bool,
    AlphaRef,
    Cmp,
    Blend,
    BlendOp,
    Fog,
    Float,
    WriteMask,
    Shade,
    TextureBlend,
}

/// One `D3DRS_*` state texstage models.
#[derive(Debug)]
pub(crate) struct RenderDef {
    /// The D3D9 name after `D3DRS_` (also the [`StateRef`] name).
    pub name: &'static str,
    /// The `D3DRENDERSTATETYPE` code.
    pub code: u32,
    pub field: RenderField,
}

const fn def(name: &'static str, code: u32, field: RenderField) -> RenderDef {
    RenderDef { name, code, field }
}

/// The modelled render states (D3D9 codes, `d3d9types.h`; DX7 agrees).
pub(crate) const RENDER_STATES: &[RenderDef] = &[
    def("SHADEMODE", 9, RenderField::ShadeMode),
    def("ALPHATESTENABLE", 15, RenderField::AlphaTestEnable),
    def("SRCBLEND", 19, RenderField::SrcBlend),
    def("DESTBLEND", 20, RenderField::DestBlend),
    def("ALPHAREF", 24, RenderField::AlphaRef),
    def("ALPHAFUNC", 25, RenderField::AlphaFunc),
    def("ALPHABLENDENABLE", 27, RenderField::AlphaBlendEnable),
    def("DITHERENABLE", 26, RenderField::DitherEnable),
    // Direct3D 5/6 (d3dtypes.h); Direct3D 7 still has COLORKEYENABLE.
    def("TEXTUREMAPBLEND", 21, RenderField::TextureMapBlend),
    def("COLORKEYENABLE", 41, RenderField::ColorKeyEnable),
    def("FOGENABLE", 28, RenderField::FogEnable),
    def("SPECULARENABLE", 29, RenderField::SpecularEnable),
    def("FOGCOLOR", 34, RenderField::FogColor),
    def("FOGTABLEMODE", 35, RenderField::FogTableMode),
    def("FOGSTART", 36, RenderField::FogStart),
    def("FOGEND", 37, RenderField::FogEnd),
    def("FOGDENSITY", 38, RenderField::FogDensity),
    def(
        "TEXTUREFACTOR",
        super::states::TEXTUREFACTOR_CODE,
        RenderField::TextureFactor,
    ),
    def("FOGVERTEXMODE", 140, RenderField::FogVertexMode),
    def("COLORWRITEENABLE", 168, RenderField::ColorWriteEnable),
    def("BLENDOP", 171, RenderField::BlendOp),
    def("BLENDFACTOR", 193, RenderField::BlendFactor),
];

/// DX7 names (`D3DRENDERSTATE_FOGTABLESTART`, ...) for the same states.
const DX7_ALIASES: &[(&str, &str)] = &[
    ("FOGTABLESTART", "FOGSTART"),
    ("FOGTABLEEND", "FOGEND"),
    ("FOGTABLEDENSITY", "FOGDENSITY"),
];

impl RenderField {
    pub fn kind(self) -> RenderKind {
        use RenderField::*;
        match self {
            TextureFactor | BlendFactor | FogColor => RenderKind::Color,
            SpecularEnable | AlphaTestEnable | AlphaBlendEnable | FogEnable | DitherEnable
            | ColorKeyEnable => RenderKind::Bool,
            TextureMapBlend => RenderKind::TextureBlend,
            ShadeMode => RenderKind::Shade,
            AlphaRef => RenderKind::AlphaRef,
            AlphaFunc => RenderKind::Cmp,
            SrcBlend | DestBlend => RenderKind::Blend,
            BlendOp => RenderKind::BlendOp,
            FogTableMode | FogVertexMode => RenderKind::Fog,
            FogStart | FogEnd | FogDensity => RenderKind::Float,
            ColorWriteEnable => RenderKind::WriteMask,
        }
    }
}

/// The state named `bare` (without `D3DRS_` / `D3DRENDERSTATE_`).
pub(crate) fn render_by_name(bare: &str) -> Option<&'static RenderDef> {
    let name = DX7_ALIASES
        .iter()
        .find(|(alias, _)| *alias == bare)
        .map_or(bare, |(_, name)| name);
    RENDER_STATES.iter().find(|d| d.name == name)
}

/// The state of `field`.
pub(crate) fn render_of(field: RenderField) -> Option<&'static RenderDef> {
    RENDER_STATES.iter().find(|d| d.field == field)
}

/// The state with code `code`.
pub(crate) fn render_by_code(code: u32) -> Option<&'static RenderDef> {
    RENDER_STATES.iter().find(|d| d.code == code)
}

/// `D3DRS_*` names of the modelled states, for suggestions.
pub(crate) fn render_names() -> Vec<String> {
    RENDER_STATES
        .iter()
        .map(|d| format!("D3DRS_{}", d.name))
        .collect()
}

/// The value names of each family, with their values.
fn family_names(family: Family) -> Vec<(String, u32)> {
    fn named<T: Copy>(
        all: &[T],
        prefix: &str,
        name: fn(T) -> &'static str,
        code: fn(T) -> u32,
    ) -> Vec<(String, u32)> {
        all.iter()
            .map(|&v| (format!("{prefix}{}", name(v)), code(v)))
            .collect()
    }
    match family {
        Family::Cmp => named(
            CompareFunc::ALL,
            CompareFunc::PREFIX,
            CompareFunc::d3d_name,
            CompareFunc::code,
        ),
        Family::Blend => named(Blend::ALL, Blend::PREFIX, Blend::d3d_name, Blend::code),
        Family::BlendOp => named(BlendOp::ALL, BlendOp::PREFIX, BlendOp::d3d_name, BlendOp::code),
        Family::Fog => named(FogMode::ALL, FogMode::PREFIX, FogMode::d3d_name, FogMode::code),
        Family::Shade => named(
            ShadeMode::ALL,
            ShadeMode::PREFIX,
            ShadeMode::d3d_name,
            ShadeMode::code,
        ),
        Family::TextureBlend => named(
            &TextureMapBlend::ALL,
            TextureMapBlend::PREFIX,
            TextureMapBlend::d3d_name,
            TextureMapBlend::code,
        ),
        Family::ColorWrite => COLORWRITEENABLE_NAMES
            .iter()
            .map(|(n, v)| (n.to_string(), *v))
            .collect(),
        _ => Vec::new(),
    }
}

/// The family whose names start like `name`. `D3DBLENDOP_` is tested
/// before `D3DBLEND_`, which is not its prefix anyway.
fn family_of(name: &str) -> Option<Family> {
    [
        (CompareFunc::PREFIX, Family::Cmp),
        (BlendOp::PREFIX, Family::BlendOp),
        (Blend::PREFIX, Family::Blend),
        (FogMode::PREFIX, Family::Fog),
        (ShadeMode::PREFIX, Family::Shade),
        (TextureMapBlend::PREFIX, Family::TextureBlend),
        ("D3DCOLORWRITEENABLE_", Family::ColorWrite),
    ]
    .into_iter()
    .find(|(prefix, _)| name.starts_with(prefix))
    .map(|(_, f)| f)
}

/// A render-state value name: its value and family.
pub(crate) fn constant(name: &str) -> Option<(u32, Family)> {
    let family = family_of(name)?;
    family_names(family)
        .into_iter()
        .find(|(n, _)| n == name)
        .map(|(_, v)| (v, family))
}

/// The error for a misspelt render-state value name (`D3DCMP_GRATER`).
pub(crate) fn unknown_constant(name: &str, pos: Pos) -> Option<Note> {
    let family = family_of(name)?;
    let names: Vec<String> = family_names(family).into_iter().map(|(n, _)| n).collect();
    let what = family.describe().split(" (").next().unwrap_or("name");
    Some(
        Note::new(
            pos,
            format!("unknown {} `{}`", without_article(what), super::lexer::clip(name)),
        )
        .help(suggest(name, &names)),
    )
}

/// "a blend factor" -> "blend factor".
pub(crate) fn without_article(what: &str) -> &str {
    what.strip_prefix("an ")
        .or_else(|| what.strip_prefix("a "))
        .unwrap_or(what)
}

/// What to ask the expression evaluator for.
pub(crate) fn want(kind: RenderKind) -> Want {
    match kind {
        RenderKind::Color => Want::Color,
        RenderKind::Float => Want::Float,
        _ => Want::Render,
    }
}

/// A checked render-state value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum RenderValue {
    Bool(bool),
    Word(u32),
    Cmp(CompareFunc),
    Blend(Blend),
    BlendOp(BlendOp),
    Fog(FogMode),
    Shade(ShadeMode),
    TextureBlend(TextureMapBlend),
    Float(f32),
}

fn enum_value<T>(v: &Spanned, family: Family, state: &str, from_code: fn(u32) -> Option<T>) -> PResult<T> {
    let names = family_names(family);
    let list = || {
        names
            .iter()
            .map(|(n, c)| format!("{n} = {c}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let what = family.describe();
    let n = int_of(v, family, what, &format!("{state} takes {}", list()))?;
    from_code(n).ok_or_else(|| {
        Note::new(v.pos, format!("{n} is not {what}, as {state} needs"))
            .help(format!("{state} takes {}", list()))
    })
}

/// Checks the value written to `def`. `int_is_bits`: in Direct3D code an
/// integer written to a float state is its DWORD bit pattern. Warnings (a
/// BOOL other than 0 or 1, BOTH* as DESTBLEND) go to `warn`.
pub(crate) fn check(
    def: &RenderDef,
    v: &Spanned,
    int_is_bits: bool,
    warn: &mut dyn FnMut(Note),
) -> PResult<RenderValue> {
    let state = format!("D3DRS_{}", def.name);
    Ok(match def.field.kind() {
        RenderKind::Color => RenderValue::Word(as_color(v)?),
        RenderKind::Float => RenderValue::Float(as_float(v, int_is_bits, def.name)?),
        RenderKind::Bool => {
            let n = int_of(
                v,
                Family::Plain,
                "TRUE or FALSE",
                &format!("{state} takes TRUE or FALSE"),
            )?;
            if n > 1 {
                warn(Note::new(
                    v.pos,
                    format!("{state} = {n} is read as TRUE, as Direct3D reads any non-zero BOOL"),
                ));
            }
            RenderValue::Bool(n != 0)
        }
        RenderKind::AlphaRef => {
            let n = int_of(
                v,
                Family::Plain,
                "a reference alpha 0..255",
                "ALPHAREF is 0x00 to 0xFF",
            )?;
            if n > 0xff {
                return Err(Note::new(v.pos, format!("ALPHAREF {n:#x} is out of range"))
                    .help("D3DRS_ALPHAREF is an 8-bit value, 0x00 to 0xFF"));
            }
            RenderValue::Word(n)
        }
        RenderKind::Cmp => RenderValue::Cmp(enum_value(v, Family::Cmp, &state, CompareFunc::from_code)?),
        RenderKind::Blend => {
            let b = enum_value(v, Family::Blend, &state, Blend::from_code)?;
            if def.field == RenderField::DestBlend
                && matches!(b, Blend::BothSrcAlpha | Blend::BothInvSrcAlpha)
            {
                let single = if b == Blend::BothSrcAlpha {
                    "SRCALPHA"
                } else {
                    "INVSRCALPHA"
                };
                warn(
                    Note::new(
                        v.pos,
                        format!("D3DBLEND_{} is only defined for D3DRS_SRCBLEND; as DESTBLEND it is read as D3DBLEND_{single}", b.d3d_name()),
                    )
                    .help(format!("write D3DRS_SRCBLEND = D3DBLEND_{}, which sets both factors", b.d3d_name())),
                );
            }
            RenderValue::Blend(b)
        }
        RenderKind::BlendOp => {
            RenderValue::BlendOp(enum_value(v, Family::BlendOp, &state, BlendOp::from_code)?)
        }
        RenderKind::Fog => RenderValue::Fog(enum_value(v, Family::Fog, &state, FogMode::from_code)?),
        RenderKind::Shade => RenderValue::Shade(enum_value(v, Family::Shade, &state, ShadeMode::from_code)?),
        RenderKind::TextureBlend => {
            let state = "D3DRENDERSTATE_TEXTUREMAPBLEND";
            let m = enum_value(v, Family::TextureBlend, state, TextureMapBlend::from_code)?;
            if m.stage_writes(true).is_none() {
                warn(
                    Note::new(
                        v.pos,
                        format!(
                            "D3DTBLEND_{} is not modelled: no texture stage states express it \
                             (it tests the low bit of the texture's alpha); stage 0 is left as it was",
                            m.d3d_name()
                        ),
                    )
                    .help(
                        "Wine's ddraw leaves the stages alone for it too; write the stage-0 states you want",
                    ),
                );
            }
            RenderValue::TextureBlend(m)
        }
        RenderKind::WriteMask => {
            let help =
                "COLORWRITEENABLE takes D3DCOLORWRITEENABLE_RED | _GREEN | _BLUE | _ALPHA (0x0 to 0xF)";
            let n = int_of(v, Family::ColorWrite, "colour-write flags", help)?;
            if n & !0xf != 0 {
                return Err(Note::new(
                    v.pos,
                    format!("COLORWRITEENABLE {n:#x} has unknown bits {:#x}", n & !0xf),
                )
                .help(help));
            }
            RenderValue::Word(n)
        }
    })
}

impl Builder {
    /// Writes one render state and records where.
    pub fn set_render(&mut self, def: &'static RenderDef, value: RenderValue, pos: Pos) {
        let r = &mut self.setup.render;
        match (def.field, value) {
            (RenderField::TextureFactor, RenderValue::Word(w)) => r.texture_factor = w,
            (RenderField::BlendFactor, RenderValue::Word(w)) => r.blend_factor = w,
            (RenderField::FogColor, RenderValue::Word(w)) => r.fog_color = w,
            (RenderField::AlphaRef, RenderValue::Word(w)) => r.alpha_ref = w,
            (RenderField::ColorWriteEnable, RenderValue::Word(w)) => r.color_write_enable = w,
            (RenderField::SpecularEnable, RenderValue::Bool(b)) => r.specular_enable = b,
            (RenderField::AlphaTestEnable, RenderValue::Bool(b)) => r.alpha_test_enable = b,
            (RenderField::AlphaBlendEnable, RenderValue::Bool(b)) => r.alpha_blend_enable = b,
            (RenderField::FogEnable, RenderValue::Bool(b)) => r.fog_enable = b,
            (RenderField::AlphaFunc, RenderValue::Cmp(f)) => r.alpha_func = f,
            (RenderField::SrcBlend, RenderValue::Blend(b)) => r.src_blend = b,
            (RenderField::DestBlend, RenderValue::Blend(b)) => r.dest_blend = b,
            (RenderField::BlendOp, RenderValue::BlendOp(o)) => r.blend_op = o,
            (RenderField::FogTableMode, RenderValue::Fog(m)) => r.fog_table_mode = m,
            (RenderField::FogVertexMode, RenderValue::Fog(m)) => r.fog_vertex_mode = m,
            (RenderField::FogStart, RenderValue::Float(f)) => r.fog_start = f,
            (RenderField::FogEnd, RenderValue::Float(f)) => r.fog_end = f,
            (RenderField::FogDensity, RenderValue::Float(f)) => r.fog_density = f,
            (RenderField::ShadeMode, RenderValue::Shade(m)) => r.shade_mode = m,
            (RenderField::DitherEnable, RenderValue::Bool(b)) => r.dither_enable = b,
            (RenderField::ColorKeyEnable, RenderValue::Bool(b)) => r.color_key_enable = b,
            (RenderField::TextureMapBlend, RenderValue::TextureBlend(m)) => {
                self.set_texture_map_blend(m, pos);
                return;
            }
            _ => return,
        }
        self.record(StateRef::render(def.name), pos);
    }

    /// Writes the state of `field` (native syntax helpers).
    pub fn set_render_field(&mut self, field: RenderField, value: RenderValue, pos: Pos) {
        if let Some(def) = render_of(field) {
            self.set_render(def, value, pos);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_are_consistent() {
        for d in RENDER_STATES {
            assert_eq!(render_by_name(d.name).map(|x| x.code), Some(d.code));
            assert_eq!(render_by_code(d.code).map(|x| x.name), Some(d.name));
            assert_eq!(render_of(d.field).map(|x| x.name), Some(d.name));
        }
        assert_eq!(render_by_name("FOGTABLEDENSITY").map(|d| d.code), Some(38));
        assert_eq!(constant("D3DCMP_GREATER"), Some((5, Family::Cmp)));
        assert_eq!(constant("D3DBLENDOP_MAX"), Some((5, Family::BlendOp)));
        assert_eq!(constant("D3DBLEND_INVBLENDFACTOR"), Some((15, Family::Blend)));
        assert_eq!(constant("D3DFOG_EXP2"), Some((2, Family::Fog)));
        assert_eq!(
            constant("D3DCOLORWRITEENABLE_ALPHA"),
            Some((8, Family::ColorWrite))
        );
        assert_eq!(constant("D3DCMP_GRATER"), None);
        let n = unknown_constant("D3DCMP_GRATER", Pos { line: 1, col: 1 }).unwrap();
        assert_eq!(n.help.as_deref(), Some("did you mean `D3DCMP_GREATER`?"));
    }
}
