//! Turns a raw profile ([`super::raw`]) into a checked [`Profile`]: every
//! field sourced (known registry keys) or marked assumed, every op, arg,
//! format and filter name known, every number in range. Each error is
//! located at the field it is about, with a help line.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;

use toml::Spanned;

use super::raw::{RawCube, RawDither, RawProfile, RawProvenance, RawValue};
use super::sources::{registry_parsed, SourceEntry};
use super::{
    ArgRule, ClampPoint, CombinerPrecision, DitherPattern, FilterCaps, OpPlacement, OpSet, Profile,
    ProfileError, Provenance, Sourced,
};
use crate::diag::{Diagnostic, Diagnostics, Severity, SourceLocation};
use crate::format::TextureFormat;
use crate::sampler::MipFilter;
use crate::scene::{line_col, TargetFormat};
use crate::stage::{ArgSource, TextureOp, MAX_STAGES};
use crate::texture::MAX_TEXTURE_DIMENSION;

struct Checker<'a> {
    text: &'a str,
    file: &'a Path,
    sources: &'a BTreeMap<String, SourceEntry>,
}

type Checked<T> = Result<T, ProfileError>;

/// The value of a section's check, or `None` with its errors added to `errors`.
fn keep<T>(errors: &mut Vec<Diagnostic>, checked: Checked<T>) -> Option<T> {
    match checked {
        Ok(v) => Some(v),
        Err(ProfileError::Invalid(all)) => {
            errors.extend(all.iter().cloned());
            None
        }
        Err(other) => {
            errors.push(Diagnostic::error(
                SourceLocation::new("", 1, 1),
                other.to_string(),
                None,
            ));
            None
        }
    }
}

impl Checker<'_> {
    fn location(&self, offset: usize) -> SourceLocation {
        let (line, col) = line_col(self.text, offset);
        SourceLocation::new(self.file, line, col)
    }

    fn error(&self, span: Range<usize>, message: String, help: impl Into<String>) -> ProfileError {
        ProfileError::Invalid(Diagnostics::one(
            Diagnostic {
                severity: Severity::Error,
                location: self.location(span.start),
                message,
                help: Some(help.into()),
                source_line: None,
            }
            .with_source(self.text),
        ))
    }

    /// The provenance of a field written at `span`.
    fn provenance(&self, name: &str, span: Range<usize>, raw: &impl RawProvenance) -> Checked<Provenance> {
        match (raw.source(), raw.assumed()) {
            (Some(_), Some(a)) => Err(self.error(
                a.span(),
                format!("{name} has both `source` and `assumed`"),
                "keep `source` when a source says it, `assumed` when none does",
            )),
            (None, None) => Err(self.error(
                span,
                format!("{name} has neither `source` nor `assumed`"),
                "cite a key of profiles/sources.toml (`source = \"m-nv10\"`) or say why the value is assumed (`assumed = \"...\"`)",
            )),
            (None, Some(a)) if a.get_ref().trim().is_empty() => Err(self.error(
                a.span(),
                format!("{name}: `assumed` is empty"),
                "say why the value is assumed",
            )),
            (None, Some(a)) => Ok(Provenance::Assumed(a.get_ref().trim().to_string())),
            (Some(s), None) => {
                let keys = s.get_ref().keys();
                if keys.is_empty() {
                    return Err(self.error(
                        s.span(),
                        format!("{name}: `source` names no key"),
                        "cite at least one key of profiles/sources.toml",
                    ));
                }
                if let Some(unknown) = keys.iter().find(|k| !self.sources.contains_key(*k)) {
                    return Err(self.error(
                        s.span(),
                        format!("{name}: unknown source key {unknown:?}"),
                        format!(
                            "use a key of profiles/sources.toml: {}",
                            self.sources.keys().cloned().collect::<Vec<_>>().join(", ")
                        ),
                    ));
                }
                Ok(Provenance::Sources(keys))
            }
        }
    }

    fn sourced<T>(
        &self,
        name: &str,
        span: Range<usize>,
        raw: &impl RawProvenance,
        value: T,
    ) -> Checked<Sourced<T>> {
        Ok(Sourced {
            value,
            provenance: self.provenance(name, span.clone(), raw)?,
            note: raw.note().cloned(),
            at: self.location(span.start),
        })
    }

    /// A `{ value = n }` field checked to lie in `range`.
    fn number<T>(
        &self,
        name: &str,
        field: &Spanned<RawValue<T>>,
        range: std::ops::RangeInclusive<T>,
    ) -> Checked<Sourced<T>>
    where
        T: Copy + PartialOrd + std::fmt::Display,
    {
        let raw = field.get_ref();
        let v = *raw.value.get_ref();
        if !range.contains(&v) {
            return Err(self.error(
                raw.value.span(),
                format!("{name} = {v} is out of range"),
                format!("use {}..={}", range.start(), range.end()),
            ));
        }
        self.sourced(name, field.span(), raw, v)
    }

    fn op(&self, name: &str, text: &str, span: Range<usize>) -> Checked<TextureOp> {
        TextureOp::from_name(text).ok_or_else(|| {
            self.error(
                span,
                format!("{name}: unknown op {text:?}"),
                "write a D3DTOP_ name, e.g. \"DOTPRODUCT3\"",
            )
        })
    }

    /// `["ALL", "-BUMPENVMAP"]` or a plain list of op names.
    fn ops(&self, name: &str, field: &Spanned<RawValue<Vec<String>>>) -> Checked<Sourced<OpSet>> {
        let raw = field.get_ref();
        let mut set = OpSet::default();
        for item in raw.value.get_ref() {
            let item = item.trim();
            if item.eq_ignore_ascii_case("ALL") {
                set = OpSet::all();
            } else if let Some(removed) = item.strip_prefix('-') {
                set.remove(self.op(name, removed, raw.value.span())?);
            } else {
                set.insert(self.op(name, item, raw.value.span())?);
            }
        }
        self.sourced(name, field.span(), raw, set)
    }

    fn arg_source(&self, name: &str, text: &str, span: Range<usize>) -> Checked<ArgSource> {
        ArgSource::from_name(text).ok_or_else(|| {
            self.error(
                span,
                format!("{name}: unknown argument {text:?}"),
                "write a D3DTA_ name: DIFFUSE, CURRENT, TEXTURE, TFACTOR, SPECULAR, TEMP or CONSTANT",
            )
        })
    }

    fn texture_formats(
        &self,
        name: &str,
        field: &Spanned<RawValue<Vec<String>>>,
        signed: bool,
    ) -> Checked<Sourced<Vec<TextureFormat>>> {
        let raw = field.get_ref();
        let mut out = Vec::new();
        for item in raw.value.get_ref() {
            let f = TextureFormat::parse(item).ok_or_else(|| {
                self.error(
                    raw.value.span(),
                    format!("{name}: unknown texture format {item:?}"),
                    "write a D3DFMT_ name, e.g. \"R5G6B5\"",
                )
            })?;
            if f.is_signed() != signed {
                return Err(self.error(
                    raw.value.span(),
                    format!(
                        "{name}: {f} is {}",
                        if f.is_signed() {
                            "a signed (bump) format"
                        } else {
                            "not a signed (bump) format"
                        }
                    ),
                    "list unsigned formats in texture_formats and signed ones in bump_formats",
                ));
            }
            out.push(f);
        }
        self.sourced(name, field.span(), raw, out)
    }

    fn framebuffer_formats(
        &self,
        field: &Spanned<RawValue<Vec<String>>>,
    ) -> Checked<Sourced<Vec<TargetFormat>>> {
        let raw = field.get_ref();
        let mut out = Vec::new();
        for item in raw.value.get_ref() {
            let f = target_format(item).ok_or_else(|| {
                self.error(
                    raw.value.span(),
                    format!("framebuffer_formats: unknown format {item:?}"),
                    "use A8R8G8B8, X8R8G8B8, R5G6B5, A1R5G5B5 or X1R5G5B5",
                )
            })?;
            out.push(f);
        }
        if out.is_empty() {
            return Err(self.error(
                raw.value.span(),
                "framebuffer_formats is empty".to_string(),
                "list at least one framebuffer format",
            ));
        }
        self.sourced("framebuffer_formats", field.span(), raw, out)
    }

    fn dither(&self, field: &Spanned<RawValue<RawDither>>) -> Checked<Sourced<Option<DitherPattern>>> {
        let raw = field.get_ref();
        let span = raw.value.span();
        let bad = |what: String| {
            self.error(
                span.clone(),
                format!("dither: {what}"),
                "write \"none\", \"bayer2\", \"bayer4\", \"bayer8\" or a square matrix of side 2, 4 or 8 holding 0..side² once each",
            )
        };
        let pattern = match raw.value.get_ref() {
            RawDither::Named(n) => match n.as_str() {
                "none" => None,
                "bayer2" => Some(bayer(1)),
                "bayer4" => Some(bayer(2)),
                "bayer8" => Some(bayer(3)),
                other => return Err(bad(format!("unknown pattern {other:?}"))),
            },
            RawDither::Rows(rows) => {
                let side = rows.len();
                if !matches!(side, 2 | 4 | 8) || rows.iter().any(|r| r.len() != side) {
                    return Err(bad("the matrix is not square of side 2, 4 or 8".to_string()));
                }
                let matrix: Vec<u8> = rows.iter().flatten().copied().collect();
                let mut sorted = matrix.clone();
                sorted.sort_unstable();
                if sorted.iter().enumerate().any(|(i, &v)| v as usize != i) {
                    return Err(bad("the matrix does not hold 0..side² once each".to_string()));
                }
                Some(DitherPattern {
                    side: side as u8,
                    matrix,
                })
            }
        };
        self.sourced("dither", field.span(), raw, pattern)
    }
}

/// The Bayer matrix of side 2^`order` (the recursive construction
/// M(2n) = [[4M, 4M+2], [4M+3, 4M+1]]).
pub(super) fn bayer(order: u32) -> DitherPattern {
    let mut m = vec![0u8];
    let mut side = 1usize;
    for _ in 0..order {
        let n = side * 2;
        let mut next = vec![0u8; n * n];
        for y in 0..n {
            for x in 0..n {
                let base = 4 * m[(y % side) * side + x % side];
                let quadrant = match (y / side, x / side) {
                    (0, 0) => 0,
                    (0, _) => 2,
                    (_, 0) => 3,
                    _ => 1,
                };
                next[y * n + x] = base + quadrant;
            }
        }
        m = next;
        side = n;
    }
    DitherPattern {
        side: side as u8,
        matrix: m,
    }
}

fn target_format(name: &str) -> Option<TargetFormat> {
    let upper = name.to_ascii_uppercase();
    Some(match upper.strip_prefix("D3DFMT_").unwrap_or(&upper) {
        "A8R8G8B8" => TargetFormat::A8R8G8B8,
        "X8R8G8B8" => TargetFormat::X8R8G8B8,
        "R5G6B5" => TargetFormat::R5G6B5,
        "A1R5G5B5" => TargetFormat::A1R5G5B5,
        "X1R5G5B5" => TargetFormat::X1R5G5B5,
        _ => return None,
    })
}

pub(super) fn parse(text: &str, file: &Path) -> Result<Profile, ProfileError> {
    let c = Checker {
        text,
        file,
        sources: registry_parsed(),
    };
    let raw: RawProfile = toml::from_str(text).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        c.error(
            offset..offset,
            e.message().to_string(),
            "see docs/profiles.md for the profile format",
        )
    })?;

    // Each section is checked even when one before it failed, so every
    // section's first error is reported at once.
    let mut errors: Vec<Diagnostic> = Vec::new();
    let identity = keep(
        &mut errors,
        (|| -> Checked<_> {
            let name = raw.name.get_ref().clone();
            if name.is_empty()
                || !name
                    .chars()
                    .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit() || ch == '_')
            {
                return Err(c.error(
                    raw.name.span(),
                    format!("name {name:?} is not a short name"),
                    "use lower-case letters, digits and _ (it is what --profile takes)",
                ));
            }
            let year = *raw.year.get_ref();
            if !(1995..=2005).contains(&year) {
                return Err(c.error(
                    raw.year.span(),
                    format!("year {year} is out of range"),
                    "use 1995..=2005",
                ));
            }
            Ok((name, year))
        })(),
    );
    let stages = keep(
        &mut errors,
        (|| -> Checked<_> {
            let max_blend_stages =
                c.number("max_blend_stages", &raw.max_blend_stages, 1..=MAX_STAGES as u8)?;
            let max_simultaneous_textures = c.number(
                "max_simultaneous_textures",
                &raw.max_simultaneous_textures,
                1..=MAX_STAGES as u8,
            )?;
            if max_simultaneous_textures.value > max_blend_stages.value {
                return Err(c.error(
                    raw.max_simultaneous_textures.span(),
                    format!(
                        "max_simultaneous_textures ({}) exceeds max_blend_stages ({})",
                        max_simultaneous_textures.value, max_blend_stages.value
                    ),
                    "a card samples at most one texture per blend stage",
                ));
            }
            let mut op_placement = Vec::new();
            for p in &raw.op_placement {
                let r = p.get_ref();
                let op = c.op("op_placement", r.op.get_ref(), r.op.span())?;
                let stages = r.stages.get_ref().clone();
                if stages.is_empty() || stages.iter().any(|&s| s >= max_blend_stages.value) {
                    return Err(c.error(
                        r.stages.span(),
                        format!(
                            "op_placement {}: stages {stages:?} must be non-empty and below max_blend_stages",
                            op.d3d_name()
                        ),
                        format!("use stages 0..{}", max_blend_stages.value),
                    ));
                }
                op_placement.push(c.sourced("op_placement", p.span(), r, OpPlacement { op, stages })?);
            }
            Ok((max_blend_stages, max_simultaneous_textures, op_placement))
        })(),
    );
    let ops = keep(
        &mut errors,
        (|| -> Checked<_> {
            let color_ops = c.ops("color_ops", &raw.color_ops)?;
            let alpha_ops = c.ops("alpha_ops", &raw.alpha_ops)?;

            let mut arg_rules = Vec::new();
            for a in &raw.arg_rules {
                let r = a.get_ref();
                let op = c.op("arg_rules", r.op.get_ref(), r.op.span())?;
                let arg = *r.arg.get_ref();
                if arg > 2 || !op.reads_args()[arg as usize] {
                    return Err(c.error(
                        r.arg.span(),
                        format!("arg_rules {}: the op does not read ARG{arg}", op.d3d_name()),
                        "name an argument the op reads (0 = ARG0, 1 = ARG1, 2 = ARG2)",
                    ));
                }
                let forbidden = r
                    .forbidden
                    .get_ref()
                    .iter()
                    .map(|s| c.arg_source("arg_rules", s, r.forbidden.span()))
                    .collect::<Checked<Vec<_>>>()?;
                arg_rules.push(c.sourced("arg_rules", a.span(), r, ArgRule { op, arg, forbidden })?);
            }
            Ok((color_ops, alpha_ops, arg_rules))
        })(),
    );
    let args = keep(
        &mut errors,
        (|| -> Checked<_> {
            let args_raw = raw.args.get_ref();
            let mut args = vec![ArgSource::Diffuse, ArgSource::Current, ArgSource::Texture];
            for item in args_raw.value.get_ref() {
                let a = c.arg_source("args", item, args_raw.value.span())?;
                if !args.contains(&a) {
                    args.push(a);
                }
            }
            let args = c.sourced("args", raw.args.span(), args_raw, args)?;
            Ok(args)
        })(),
    );
    let cube_maps = keep(
        &mut errors,
        (|| -> Checked<_> {
            let cube_raw = raw.cube_maps.get_ref();
            let cube = match cube_raw.value.get_ref() {
                RawCube::Flag(false) => None,
                RawCube::Size(n) if n.is_power_of_two() && *n <= MAX_TEXTURE_DIMENSION => Some(*n),
                _ => {
                    return Err(c.error(
                        cube_raw.value.span(),
                        "cube_maps must be false or the largest face size".to_string(),
                        "write `value = false`, or a power of two up to 8192",
                    ))
                }
            };
            let cube_maps = c.sourced("cube_maps", raw.cube_maps.span(), cube_raw, cube)?;
            Ok(cube_maps)
        })(),
    );
    let textures = keep(
        &mut errors,
        (|| -> Checked<_> {
            let max_texture_size = c.number(
                "max_texture_size",
                &raw.max_texture_size,
                8..=MAX_TEXTURE_DIMENSION,
            )?;
            if !max_texture_size.value.is_power_of_two() {
                return Err(c.error(
                    raw.max_texture_size.get_ref().value.span(),
                    "max_texture_size must be a power of two".to_string(),
                    "cards of the period limit textures to 2^n texels a side",
                ));
            }
            let max_texture_aspect = c.number(
                "max_texture_aspect",
                &raw.max_texture_aspect,
                1..=MAX_TEXTURE_DIMENSION,
            )?;
            let texture_formats = c.texture_formats("texture_formats", &raw.texture_formats, false)?;
            if texture_formats.value.is_empty() {
                return Err(c.error(
                    raw.texture_formats.get_ref().value.span(),
                    "texture_formats is empty".to_string(),
                    "list at least one unsigned format",
                ));
            }
            let bump_formats = c.texture_formats("bump_formats", &raw.bump_formats, true)?;
            Ok((
                max_texture_size,
                max_texture_aspect,
                texture_formats,
                bump_formats,
            ))
        })(),
    );
    let framebuffer = keep(
        &mut errors,
        (|| -> Checked<_> {
            let framebuffer_formats = c.framebuffer_formats(&raw.framebuffer_formats)?;
            let dither = c.dither(&raw.dither)?;
            Ok((framebuffer_formats, dither))
        })(),
    );
    let filters = keep(
        &mut errors,
        (|| -> Checked<_> {
            let f = raw.filters.get_ref();
            let mut mip = vec![MipFilter::None];
            for m in f.mip.get_ref() {
                let filter = match m.to_ascii_uppercase().as_str() {
                    "NONE" => MipFilter::None,
                    "POINT" => MipFilter::Point,
                    "LINEAR" => MipFilter::Linear,
                    other => {
                        return Err(c.error(
                            f.mip.span(),
                            format!("filters: unknown mip filter {other:?}"),
                            "use NONE, POINT or LINEAR",
                        ))
                    }
                };
                if !mip.contains(&filter) {
                    mip.push(filter);
                }
            }
            let filters = c.sourced(
                "filters",
                raw.filters.span(),
                f,
                FilterCaps {
                    linear: f.linear,
                    mip,
                    trilinear_single_texture_only: f.trilinear_single_texture_only,
                },
            )?;
            Ok(filters)
        })(),
    );
    let combiner = keep(
        &mut errors,
        (|| -> Checked<_> {
            let k = raw.combiner.get_ref();
            let bits = *k.bits.get_ref();
            if !(4..=32).contains(&bits) {
                return Err(c.error(
                    k.bits.span(),
                    format!("combiner bits = {bits} is out of range"),
                    "use 4..=32",
                ));
            }
            let [range_min, range_max] = *k.range.get_ref();
            if range_min >= range_max || range_max < 1 || range_min > 0 {
                return Err(c.error(
                    k.range.span(),
                    format!("combiner range [{range_min}, {range_max}] is not a range around [0, 1]"),
                    "write [0, 1], [-1, 1] or [-8, 8]",
                ));
            }
            let clamp = match k.clamp.get_ref().as_str() {
                "per_stage" => ClampPoint::PerStage,
                "final" => ClampPoint::Final,
                other => {
                    return Err(c.error(
                        k.clamp.span(),
                        format!("combiner clamp {other:?} is unknown"),
                        "use \"per_stage\" or \"final\"",
                    ))
                }
            };
            let combiner = c.sourced(
                "combiner",
                raw.combiner.span(),
                k,
                CombinerPrecision {
                    bits,
                    range_min,
                    range_max,
                    clamp,
                },
            )?;
            Ok(combiner)
        })(),
    );
    let precision = keep(
        &mut errors,
        (|| -> Checked<_> {
            let bump_env_bits = c.number("bump_env_bits", &raw.bump_env_bits, 4..=32)?;
            let bilinear_weight_bits = c.number("bilinear_weight_bits", &raw.bilinear_weight_bits, 1..=32)?;

            let mut quirks = Vec::new();
            for q in &raw.quirks {
                let r = q.get_ref();
                quirks.push(c.sourced("quirks", q.span(), r, r.text.get_ref().trim().to_string())?);
            }
            Ok((bump_env_bits, bilinear_weight_bits, quirks))
        })(),
    );
    let (
        Some((name, year)),
        Some((max_blend_stages, max_simultaneous_textures, op_placement)),
        Some((color_ops, alpha_ops, arg_rules)),
        Some(args),
        Some(cube_maps),
        Some((max_texture_size, max_texture_aspect, texture_formats, bump_formats)),
        Some((framebuffer_formats, dither)),
        Some(filters),
        Some(combiner),
        Some((bump_env_bits, bilinear_weight_bits, quirks)),
    ) = (
        identity,
        stages,
        ops,
        args,
        cube_maps,
        textures,
        framebuffer,
        filters,
        combiner,
        precision,
    )
    else {
        return Err(ProfileError::Invalid(
            Diagnostics::from_vec(errors).unwrap_or_else(|| {
                Diagnostics::one(Diagnostic::error(
                    c.location(0),
                    "the profile failed its checks without a message",
                    None,
                ))
            }),
        ));
    };

    Ok(Profile {
        name,
        card: raw.card,
        year,
        api: raw.api,
        max_blend_stages,
        max_simultaneous_textures,
        color_ops,
        alpha_ops,
        args,
        op_placement,
        arg_rules,
        cube_maps,
        max_texture_size,
        max_texture_aspect,
        texture_formats,
        bump_formats,
        framebuffer_formats,
        dither,
        filters,
        combiner,
        bump_env_bits,
        bilinear_weight_bits,
        quirks,
        file: file.to_path_buf(),
    })
}
