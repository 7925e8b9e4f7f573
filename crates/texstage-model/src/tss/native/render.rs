//! Render-state settings of the native syntax (outside `stage` blocks;
//! described in [`crate::tss`]): one key per Direct3D state, plus the
//! compound `alphatest`, `blend`, `fog` and `colorwrite`.

use crate::legacy::TextureMapBlend;
use crate::post_cascade::{Blend, BlendOp, CompareFunc, FogMode, ShadeMode};

use super::super::build::{Note, PResult, Pos};
use super::super::expr::Want;
use super::super::lexer::{clip, Tok};
use super::super::render::{check, render_of, without_article, RenderField, RenderValue};
use super::super::states::suggest;
use super::Parser;

/// The render-state keys (lower case).
pub(super) const KEYS: &[&str] = &[
    "shademode",
    "ditherenable",
    "dither",
    "specularenable",
    "specular",
    "alphatest",
    "alphatestenable",
    "alpharef",
    "alphafunc",
    "blend",
    "alphablendenable",
    "srcblend",
    "destblend",
    "blendop",
    "blendfactor",
    "colorwrite",
    "colorwriteenable",
    "fog",
    "fogenable",
    "fogcolor",
    "fogtablemode",
    "fogvertexmode",
    "fogstart",
    "fogend",
    "fogdensity",
    "texturemapblend",
    "colorkeyenable",
];

/// True for a render-state key, any case.
pub(super) fn is_render_key(lower: &str) -> bool {
    KEYS.contains(&lower)
}

fn lower_names<T: Copy>(all: &[T], name: fn(T) -> &'static str) -> Vec<String> {
    all.iter().map(|&v| name(v).to_ascii_lowercase()).collect()
}

const BOOL_HELP: &str = "write true or false (also on/off, 1/0)";

impl Parser<'_, '_> {
    /// After a render-state key at `kpos`: `= value`.
    pub(super) fn render_setting(&mut self, key: &str, kpos: Pos) -> PResult<()> {
        let lower = key.to_ascii_lowercase();
        self.c.expect("=", &format!("after `{key}`"))?;
        use RenderField as F;
        match lower.as_str() {
            "specularenable" | "specular" => self.bool_setting(F::SpecularEnable),
            "alphatestenable" => self.bool_setting(F::AlphaTestEnable),
            "alphablendenable" => self.bool_setting(F::AlphaBlendEnable),
            "fogenable" => self.bool_setting(F::FogEnable),
            "ditherenable" | "dither" => self.bool_setting(F::DitherEnable),
            "colorkeyenable" => self.bool_setting(F::ColorKeyEnable),
            "texturemapblend" => {
                let (m, pos) = self.named(
                    "a texture blend mode",
                    TextureMapBlend::from_name,
                    lower_names(&TextureMapBlend::ALL, TextureMapBlend::d3d_name),
                )?;
                if m.stage_writes(true).is_none() {
                    self.b.warn(Note::new(
                        pos,
                        format!(
                            "texturemapblend = {} is not modelled: no texture stage states express it; \
                             stage 0 is left as it was",
                            m.d3d_name().to_ascii_lowercase()
                        ),
                    ));
                }
                self.b
                    .set_render_field(F::TextureMapBlend, RenderValue::TextureBlend(m), pos);
                Ok(())
            }
            "shademode" => {
                let (m, pos) = self.named(
                    "a shade mode",
                    ShadeMode::from_name,
                    lower_names(ShadeMode::ALL, ShadeMode::d3d_name),
                )?;
                self.b.set_render_field(F::ShadeMode, RenderValue::Shade(m), pos);
                Ok(())
            }
            "alpharef" => self.checked(F::AlphaRef, Want::Render),
            "blendfactor" => self.checked(F::BlendFactor, Want::Color),
            "fogcolor" => self.checked(F::FogColor, Want::Color),
            "fogstart" => self.checked(F::FogStart, Want::Number),
            "fogend" => self.checked(F::FogEnd, Want::Number),
            "fogdensity" => self.checked(F::FogDensity, Want::Number),
            "alphafunc" => {
                let (f, pos) = self.cmp_name()?;
                self.b.set_render_field(F::AlphaFunc, RenderValue::Cmp(f), pos);
                Ok(())
            }
            "srcblend" | "destblend" => {
                let (b, pos) = self.blend_name()?;
                let field = if lower == "srcblend" {
                    F::SrcBlend
                } else {
                    F::DestBlend
                };
                self.b.set_render_field(field, RenderValue::Blend(b), pos);
                Ok(())
            }
            "blendop" => {
                let (op, pos) = self.named(
                    "a blend op",
                    BlendOp::from_name,
                    lower_names(BlendOp::ALL, BlendOp::d3d_name),
                )?;
                self.b.set_render_field(F::BlendOp, RenderValue::BlendOp(op), pos);
                Ok(())
            }
            "fogtablemode" | "fogvertexmode" => {
                let (m, pos) = self.named(
                    "a fog mode",
                    FogMode::from_name,
                    lower_names(FogMode::ALL, FogMode::d3d_name),
                )?;
                let field = if lower == "fogtablemode" {
                    F::FogTableMode
                } else {
                    F::FogVertexMode
                };
                self.b.set_render_field(field, RenderValue::Fog(m), pos);
                Ok(())
            }
            "colorwrite" | "colorwriteenable" => self.color_write(),
            "alphatest" => self.alpha_test(),
            "blend" => self.blend(),
            "fog" => self.fog(),
            _ => Err(Note::new(kpos, format!("unknown setting `{}`", clip(key)))),
        }
    }

    /// `off`, `false`, `none` (or `0`) at the cursor: consumed, with its position.
    fn off(&mut self) -> Option<Pos> {
        let t = self.c.peek()?;
        let is_off = match &t.tok {
            Tok::Ident(s) => ["off", "false", "none"].iter().any(|w| s.eq_ignore_ascii_case(w)),
            Tok::Int(0) => true,
            _ => false,
        };
        is_off.then(|| {
            self.c.bump();
            t.pos
        })
    }

    fn bool_value(&mut self) -> PResult<(bool, Pos)> {
        let pos = self.c.pos();
        let v = match self.c.peek_tok() {
            Some(Tok::Ident(s)) if s.eq_ignore_ascii_case("true") || s.eq_ignore_ascii_case("on") => true,
            Some(Tok::Ident(s)) if s.eq_ignore_ascii_case("false") || s.eq_ignore_ascii_case("off") => false,
            Some(Tok::Int(n)) if *n <= 1 => *n == 1,
            _ => return Err(self.c.error_expected("true or false").help(BOOL_HELP)),
        };
        self.c.bump();
        Ok((v, pos))
    }

    fn bool_setting(&mut self, field: RenderField) -> PResult<()> {
        let (v, pos) = self.bool_value()?;
        self.b.set_render_field(field, RenderValue::Bool(v), pos);
        Ok(())
    }

    /// A value checked as the Direct3D state would be (numbers are numbers).
    fn checked(&mut self, field: RenderField, want: Want) -> PResult<()> {
        let Some(def) = render_of(field) else {
            return Ok(());
        };
        let v = self.value(want)?;
        let mut warnings = Vec::new();
        let checked = check(def, &v, false, &mut |n| warnings.push(n))?;
        for w in warnings {
            self.b.warn(w);
        }
        self.b.set_render(def, checked, v.pos);
        Ok(())
    }

    /// A name of one of the D3D value enums, without its prefix, any case.
    fn named<T>(
        &mut self,
        what: &str,
        from_name: fn(&str) -> Option<T>,
        names: Vec<String>,
    ) -> PResult<(T, Pos)> {
        let Some((name, pos)) = self.c.ident() else {
            return Err(self
                .c
                .error_expected(what)
                .help(format!("expected one of {}", names.join(", "))));
        };
        from_name(name).map(|v| (v, pos)).ok_or_else(|| {
            Note::new(pos, format!("unknown {} `{}`", without_article(what), clip(name)))
                .help(suggest(name, &names))
        })
    }

    fn cmp_name(&mut self) -> PResult<(CompareFunc, Pos)> {
        self.named(
            "a compare function",
            CompareFunc::from_name,
            lower_names(CompareFunc::ALL, CompareFunc::d3d_name),
        )
    }

    fn blend_name(&mut self) -> PResult<(Blend, Pos)> {
        self.named(
            "a blend factor",
            Blend::from_name,
            lower_names(Blend::ALL, Blend::d3d_name),
        )
    }

    /// `off` | `func` | `func(ref)`.
    fn alpha_test(&mut self) -> PResult<()> {
        if let Some(pos) = self.off() {
            self.b
                .set_render_field(RenderField::AlphaTestEnable, RenderValue::Bool(false), pos);
            return Ok(());
        }
        let (f, pos) = self.cmp_name()?;
        self.b
            .set_render_field(RenderField::AlphaTestEnable, RenderValue::Bool(true), pos);
        self.b
            .set_render_field(RenderField::AlphaFunc, RenderValue::Cmp(f), pos);
        if self.c.eat("(").is_some() {
            self.checked(RenderField::AlphaRef, Want::Render)?;
            self.c
                .expect(")", &format!("to close `{}(`", f.d3d_name().to_ascii_lowercase()))?;
        }
        Ok(())
    }

    /// `off` | `op(src, dst)` | `op(bothsrcalpha)`.
    fn blend(&mut self) -> PResult<()> {
        if let Some(pos) = self.off() {
            self.b
                .set_render_field(RenderField::AlphaBlendEnable, RenderValue::Bool(false), pos);
            return Ok(());
        }
        let (op, pos) = self.named(
            "a blend op such as `add(srcalpha, invsrcalpha)`",
            BlendOp::from_name,
            lower_names(BlendOp::ALL, BlendOp::d3d_name),
        )?;
        let open = self
            .c
            .expect("(", "after the blend op: `add(srcalpha, invsrcalpha)`")?
            .pos;
        let (src, spos) = self.blend_name()?;
        let dst = if self.c.eat(",").is_some() {
            Some(self.blend_name()?)
        } else {
            None
        };
        self.c.expect(")", "to close the blend")?;
        let both = matches!(src, Blend::BothSrcAlpha | Blend::BothInvSrcAlpha);
        if dst.is_none() && !both {
            return Err(Note::new(open, "the blend takes (source factor, destination factor)")
                .help("write e.g. blend = add(srcalpha, invsrcalpha); only bothsrcalpha and bothinvsrcalpha stand alone"));
        }
        self.b
            .set_render_field(RenderField::AlphaBlendEnable, RenderValue::Bool(true), pos);
        self.b
            .set_render_field(RenderField::BlendOp, RenderValue::BlendOp(op), pos);
        self.b
            .set_render_field(RenderField::SrcBlend, RenderValue::Blend(src), spos);
        if let Some((d, dpos)) = dst {
            if matches!(d, Blend::BothSrcAlpha | Blend::BothInvSrcAlpha) {
                return Err(Note::new(
                    dpos,
                    format!("`{}` is only a source factor", d.d3d_name().to_ascii_lowercase()),
                )
                .help("write it first: it sets both factors"));
            }
            self.b
                .set_render_field(RenderField::DestBlend, RenderValue::Blend(d), dpos);
        }
        Ok(())
    }

    /// `rgba`, any subset of the letters, `none`, or a number 0..15.
    fn color_write(&mut self) -> PResult<()> {
        let pos = self.c.pos();
        if let Some(Tok::Ident(s)) = self.c.peek_tok() {
            let lower = s.to_ascii_lowercase();
            let mut mask = 0u32;
            if lower != "none" {
                for ch in lower.chars() {
                    let bit = match ch {
                        'r' => 1,
                        'g' => 2,
                        'b' => 4,
                        'a' => 8,
                        _ => {
                            return Err(Note::new(pos, format!("unknown colour-write mask `{}`", clip(s)))
                                .help("write the channels written, e.g. rgba, rgb, a, or none"));
                        }
                    };
                    mask |= bit;
                }
            }
            self.c.bump();
            self.b
                .set_render_field(RenderField::ColorWriteEnable, RenderValue::Word(mask), pos);
            return Ok(());
        }
        self.checked(RenderField::ColorWriteEnable, Want::Render)
    }

    /// `off` | `vertex` | `linear(start, end)` | `exp(density)` | `exp2(density)`.
    fn fog(&mut self) -> PResult<()> {
        if let Some(pos) = self.off() {
            self.b
                .set_render_field(RenderField::FogEnable, RenderValue::Bool(false), pos);
            return Ok(());
        }
        let names: Vec<String> = ["vertex", "linear", "exp", "exp2", "off"]
            .map(String::from)
            .to_vec();
        let Some((name, pos)) = self.c.ident() else {
            return Err(self
                .c
                .error_expected("a fog such as `linear(0.2, 0.9)`")
                .help(format!("expected one of {}", names.join(", "))));
        };
        let lower = name.to_ascii_lowercase();
        let mode = match lower.as_str() {
            "vertex" => FogMode::None,
            "linear" => FogMode::Linear,
            "exp" => FogMode::Exp,
            "exp2" => FogMode::Exp2,
            _ => {
                return Err(
                    Note::new(pos, format!("unknown fog `{}`", clip(name))).help(suggest(name, &names))
                );
            }
        };
        self.b
            .set_render_field(RenderField::FogEnable, RenderValue::Bool(true), pos);
        self.b
            .set_render_field(RenderField::FogTableMode, RenderValue::Fog(mode), pos);
        if mode == FogMode::None {
            self.b
                .set_render_field(RenderField::FogVertexMode, RenderValue::Fog(FogMode::None), pos);
            return Ok(());
        }
        if self.c.eat("(").is_none() {
            return Ok(());
        }
        if mode == FogMode::Linear {
            self.checked(RenderField::FogStart, Want::Number)?;
            self.c.expect(",", "after the fog start: `linear(start, end)`")?;
            self.checked(RenderField::FogEnd, Want::Number)?;
        } else {
            self.checked(RenderField::FogDensity, Want::Number)?;
        }
        self.c.expect(")", &format!("to close `{lower}(`"))?;
        Ok(())
    }
}
