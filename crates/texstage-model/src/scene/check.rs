//! Turns the raw scene ([`super::raw`]) into the checked [`Scene`]: ranges,
//! finite floats, keys that do not apply to the shape, texture entries,
//! the pass count. Every error is located at the span of the value it is
//! about (or at the key that value is written under, for a key that must
//! not be there), with a help line; nothing is located by searching the
//! text.

use std::ops::Range;
use std::path::Path;

use toml::Spanned;

use super::geometry::{EmbossOffset, Geometry, Shape, MAX_DIVISIONS, MIN_SEGMENTS};
use super::raw::{RawCamera, RawFallback, RawGeometry, RawLight, RawPass, RawScene, RawTextures};
use super::value::{ColorValue, HexColor};
use super::view::{Camera, Light};
use super::{line_col, Fallback, Pass, Scene, SceneError, TextureColorKey, MAX_FALLBACKS, MAX_PASSES};
use crate::diag::{Diagnostic, Diagnostics, Severity, SourceLocation};
use crate::scene_texture::TextureSource;
use crate::texture::MAX_TEXTURE_DIMENSION;

/// A `[textures]` table checked: the entries by stage, and their colour keys.
type Textures = (Vec<(usize, TextureSource)>, Vec<TextureColorKey>);

/// The scene text being checked and the file it names in errors.
pub(super) struct Checker<'a> {
    text: &'a str,
    file: &'a Path,
}

/// Where the key of a `key = value` pair starts, given where its value
/// starts; the value's own start when no `key =` precedes it (a table
/// header, an array element).
fn key_start(text: &str, value_start: usize) -> usize {
    let before = text[..value_start].trim_end_matches([' ', '\t']);
    let Some(lhs) = before.strip_suffix('=') else {
        return value_start;
    };
    let lhs = lhs.trim_end_matches([' ', '\t']);
    let key_len: usize = lhs
        .chars()
        .rev()
        .take_while(|c| !c.is_whitespace() && !matches!(c, '{' | ','))
        .map(char::len_utf8)
        .sum();
    lhs.len() - key_len
}

impl<'a> Checker<'a> {
    pub(super) fn new(text: &'a str, file: &'a Path) -> Self {
        Self { text, file }
    }

    /// An error at byte `offset` of the text.
    pub(super) fn error_at(&self, offset: usize, message: String, help: impl Into<String>) -> SceneError {
        let (line, col) = line_col(self.text, offset);
        SceneError::Invalid(Diagnostics::one(
            Diagnostic {
                severity: Severity::Error,
                location: SourceLocation::new(self.file, line, col),
                message,
                help: Some(help.into()),
                source_line: None,
            }
            .with_source(self.text),
        ))
    }

    /// An error about the value written at `span`.
    fn at_value(&self, span: Range<usize>, message: String, help: impl Into<String>) -> SceneError {
        self.error_at(span.start, message, help)
    }

    /// An error about the key the value at `span` is written under.
    fn at_key(&self, span: Range<usize>, message: String, help: impl Into<String>) -> SceneError {
        self.error_at(key_start(self.text, span.start), message, help)
    }

    /// Fails at `span` when one of `values` is NaN, infinite or a denormal
    /// (docs/extremes.md: a driver may flush a denormal to 0, the CPU keeps it).
    fn finite(&self, key: &str, span: Range<usize>, values: &[f32]) -> Result<(), SceneError> {
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(self.at_value(
                span,
                format!("{key} holds a non-finite value ({v})"),
                "write a finite number",
            ));
        }
        match values.iter().find(|v| crate::tss::is_denormal(**v)) {
            Some(v) => Err(self.at_value(
                span,
                format!("{key} holds a denormal value ({v:e}): cards and Vulkan drivers flush it to 0"),
                "write 0, or a number of magnitude at least 1.2e-38 (f32's smallest normal)",
            )),
            None => Ok(()),
        }
    }

    /// An optional array of floats, checked finite, or `default`.
    fn floats<const N: usize>(
        &self,
        key: &str,
        value: &Option<Spanned<[f32; N]>>,
        default: [f32; N],
    ) -> Result<[f32; N], SceneError> {
        let Some(v) = value else { return Ok(default) };
        self.finite(key, v.span(), v.get_ref())?;
        Ok(*v.get_ref())
    }

    /// An optional float, checked finite, or `default`.
    fn float(&self, key: &str, value: &Option<Spanned<f32>>, default: f32) -> Result<f32, SceneError> {
        let Some(v) = value else { return Ok(default) };
        self.finite(key, v.span(), &[*v.get_ref()])?;
        Ok(*v.get_ref())
    }

    /// An optional colour, its floats checked finite, or `default`.
    fn colour(
        &self,
        key: &str,
        value: &Option<Spanned<ColorValue>>,
        default: ColorValue,
    ) -> Result<ColorValue, SceneError> {
        let Some(v) = value else { return Ok(default) };
        let unit = v.get_ref().to_unit();
        self.finite(key, v.span(), &unit)?;
        if let Some(c) = unit.iter().find(|c| !(0.0..=1.0).contains(*c)) {
            return Err(self.at_value(
                v.span(),
                format!("{key} holds {c}, outside 0..1"),
                super::value::COLOR_FORMS,
            ));
        }
        Ok(*v.get_ref())
    }

    /// The value of a section's check, or `None` with its errors added to `errors`.
    fn keep<T>(&self, errors: &mut Vec<Diagnostic>, checked: Result<T, SceneError>) -> Option<T> {
        match checked {
            Ok(v) => Some(v),
            Err(SceneError::Invalid(all)) => {
                errors.extend(all.iter().cloned());
                None
            }
            Err(other) => {
                errors.push(Diagnostic::error(
                    SourceLocation::new(self.file, 1, 1),
                    other.to_string(),
                    None,
                ));
                None
            }
        }
    }

    /// The whole scene; `base_dir` and `file` are filled by the caller.
    /// Each section is checked even when one before it failed, so every
    /// section's first error is reported at once.
    pub(super) fn scene(&self, raw: RawScene) -> Result<Scene, SceneError> {
        let mut errors = Vec::new();
        let size = self.keep(&mut errors, self.size(raw.size.as_ref()));
        let clear = self.keep(
            &mut errors,
            self.colour("clear", &raw.clear, ColorValue::Hex(HexColor(0xff00_0000))),
        );
        let geometry = self.keep(&mut errors, self.geometry(raw.geometry.as_ref()));
        let camera = self.keep(
            &mut errors,
            raw.camera.as_ref().map(|c| self.camera(c)).transpose(),
        );
        let light = self.keep(
            &mut errors,
            raw.light.as_ref().map_or(Ok(Light::default()), |l| self.light(l)),
        );
        let textures = self.keep(&mut errors, self.textures(&raw.textures));
        let further_passes = self.keep(&mut errors, self.passes(&raw.passes));
        let fallbacks = self.keep(&mut errors, self.fallbacks(&raw.fallback));
        let (
            Some(size),
            Some(clear),
            Some(geometry),
            Some(camera),
            Some(light),
            Some((texture_sources, texture_color_keys)),
            Some(further_passes),
            Some(fallbacks),
        ) = (
            size,
            clear,
            geometry,
            camera,
            light,
            textures,
            further_passes,
            fallbacks,
        )
        else {
            return Err(SceneError::Invalid(Diagnostics::from_vec(errors).unwrap_or_else(
                || {
                    Diagnostics::one(Diagnostic::error(
                        SourceLocation::new(self.file, 1, 1),
                        "the scene failed its checks without a message",
                        None,
                    ))
                },
            )));
        };
        let technique = raw.technique.clone().unwrap_or_else(|| {
            raw.setup
                .file_stem()
                .map_or_else(|| "as written".to_string(), |s| s.to_string_lossy().into_owned())
        });
        let animation = match &raw.animation {
            None => super::view::Animation::default(),
            Some(a) => {
                let a = a.get_ref();
                super::view::Animation {
                    spin_deg_per_frame: self.floats("spin_deg_per_frame", &a.spin_deg_per_frame, [0.0; 3])?,
                    bump_matrix_deg_per_frame: self.float(
                        "bump_matrix_deg_per_frame",
                        &a.bump_matrix_deg_per_frame,
                        0.0,
                    )?,
                }
            }
        };
        Ok(Scene {
            technique,
            fallbacks,
            animation,
            frame: 0,
            setup: raw.setup,
            size,
            clear,
            api: raw.api,
            format: raw.format,
            geometry,
            camera,
            light,
            texture_sources,
            texture_color_keys,
            further_passes,
            base_dir: Default::default(),
            file: Default::default(),
        })
    }

    /// The render-target size, or 256×256.
    fn size(&self, value: Option<&Spanned<[u32; 2]>>) -> Result<[u32; 2], SceneError> {
        let Some(s) = value else { return Ok([256, 256]) };
        let [w, h] = *s.get_ref();
        if w == 0 || h == 0 || w > MAX_TEXTURE_DIMENSION || h > MAX_TEXTURE_DIMENSION {
            return Err(self.at_value(
                s.span(),
                format!("render-target size {w}x{h} is out of range"),
                format!("use 1..={MAX_TEXTURE_DIMENSION} for width and height"),
            ));
        }
        Ok([w, h])
    }

    /// The `[[fallback]]` entries: at most [`MAX_FALLBACKS`], names unique.
    fn fallbacks(&self, raw: &[Spanned<RawFallback>]) -> Result<Vec<Fallback>, SceneError> {
        if let Some(extra) = raw.get(MAX_FALLBACKS) {
            return Err(self.at_value(
                extra.span(),
                format!("{} fallbacks; a scene lists at most {MAX_FALLBACKS}", raw.len()),
                "keep the techniques a card of the period would pick between",
            ));
        }
        let mut fallbacks: Vec<Fallback> = Vec::new();
        for f in raw {
            let fallback = self.fallback(f.get_ref())?;
            if fallbacks.iter().any(|g| g.name == fallback.name) {
                return Err(self.at_value(
                    f.get_ref().name.span(),
                    format!("a second fallback named {:?}", fallback.name),
                    "give each fallback its own name",
                ));
            }
            fallbacks.push(fallback);
        }
        Ok(fallbacks)
    }

    fn passes(&self, raw: &[Spanned<RawPass>]) -> Result<Vec<Pass>, SceneError> {
        if let Some(extra) = raw.get(MAX_PASSES) {
            return Err(self.at_value(
                extra.span(),
                format!("{} passes; texstage draws at most {MAX_PASSES}", raw.len()),
                "merge passes, or split the scene",
            ));
        }
        raw.iter().map(|p| self.pass(p.get_ref())).collect()
    }

    fn fallback(&self, raw: &RawFallback) -> Result<Fallback, SceneError> {
        let name = raw.name.get_ref().trim().to_string();
        if name.is_empty() {
            return Err(self.at_value(
                raw.name.span(),
                "a fallback with an empty name".to_string(),
                "name the technique, e.g. \"emboss\"",
            ));
        }
        let (texture_sources, texture_color_keys) = self.textures(&raw.textures)?;
        Ok(Fallback {
            name,
            setup: raw.setup.clone(),
            geometry: self.own_geometry(raw.geometry.as_ref())?,
            light: raw.light.as_ref().map(|l| self.light(l)).transpose()?,
            texture_sources,
            texture_color_keys,
            passes: self.passes(&raw.passes)?,
        })
    }

    /// A pass's or fallback's own `geometry` table, if it has one.
    fn own_geometry(&self, raw: Option<&Spanned<RawGeometry>>) -> Result<Option<Geometry>, SceneError> {
        raw.map(|g| self.geometry(Some(g))).transpose()
    }

    fn pass(&self, raw: &RawPass) -> Result<Pass, SceneError> {
        let (texture_sources, texture_color_keys) = self.textures(&raw.textures)?;
        Ok(Pass {
            setup: raw.setup.clone(),
            geometry: self.own_geometry(raw.geometry.as_ref())?,
            texture_sources,
            texture_color_keys,
        })
    }

    /// A `[geometry]` table (absent: the defaults).
    fn geometry(&self, raw: Option<&Spanned<RawGeometry>>) -> Result<Geometry, SceneError> {
        let d = Geometry::default();
        let Some(raw) = raw else { return Ok(d) };
        let g = raw.get_ref();
        let divisions = match &g.divisions {
            None => d.divisions,
            Some(v) => {
                let n = *v.get_ref();
                if n == 0 || n > MAX_DIVISIONS {
                    return Err(self.at_value(
                        v.span(),
                        format!("divisions = {n} is out of range"),
                        format!("use 1..={MAX_DIVISIONS}"),
                    ));
                }
                n
            }
        };
        let emboss = match &g.emboss {
            None => None,
            Some(e) => {
                let e = e.get_ref();
                let set = *e.set.get_ref();
                if set == 0 || usize::from(set) >= crate::MAX_STAGES {
                    return Err(self.at_value(
                        e.set.span(),
                        format!("emboss set {set} is out of range"),
                        "use a texture-coordinate set 1..=7",
                    ));
                }
                let scale = self.float("scale", &Some(e.scale.clone()), 0.0)?;
                Some(EmbossOffset { set, scale })
            }
        };
        let light_in_texcoord = match &g.light_in_texcoord {
            Some(s) if *s.get_ref() > 7 => {
                return Err(self.at_value(
                    s.span(),
                    format!("light_in_texcoord = {} is not a coordinate set", s.get_ref()),
                    "use a set from 0 to 7",
                ))
            }
            s => s.as_ref().map(|s| *s.get_ref()),
        };
        let shape = match (&g.shape, &g.obj) {
            (None, Some(_)) => Shape::Obj,
            (Some(s), Some(o)) if *s.get_ref() != Shape::Obj => {
                return Err(self.at_key(
                    o.span(),
                    format!("obj is given but shape is {:?}", s.get_ref()),
                    "leave shape out (or write shape = \"obj\") to draw the OBJ file",
                ))
            }
            (Some(s), None) if *s.get_ref() == Shape::Obj => {
                return Err(self.at_value(
                    s.span(),
                    "shape = \"obj\" needs obj = \"file.obj\"".into(),
                    "name the OBJ file, relative to the scene file",
                ))
            }
            (s, _) => s.as_ref().map_or(d.shape, |s| *s.get_ref()),
        };
        let segments = match &g.segments {
            None => d.segments,
            Some(v) => {
                let [a, b] = *v.get_ref();
                if [a, b].iter().any(|n| !(MIN_SEGMENTS..=MAX_DIVISIONS).contains(n)) {
                    return Err(self.at_value(
                        v.span(),
                        format!("segments = [{a}, {b}] is out of range"),
                        format!("use {MIN_SEGMENTS}..={MAX_DIVISIONS} for each"),
                    ));
                }
                [a, b]
            }
        };
        let radius = self.float("radius", &g.radius, d.radius)?;
        let tube_radius = self.float("tube_radius", &g.tube_radius, d.tube_radius)?;
        if let Some(r) = g.radius.as_ref().filter(|_| radius <= 0.0) {
            return Err(self.at_value(
                r.span(),
                format!("radius = {radius} is not positive"),
                "use a radius > 0",
            ));
        }
        if let Some(span) = g
            .tube_radius
            .as_ref()
            .map(Spanned::span)
            .or(g.radius.as_ref().map(Spanned::span))
        {
            if shape == Shape::Torus && !(tube_radius > 0.0 && tube_radius < radius) {
                return Err(self.at_value(
                    span,
                    format!(
                        "tube_radius = {tube_radius} with radius = {radius}: the torus would not be a ring"
                    ),
                    "use 0 < tube_radius < radius",
                ));
            }
        }
        let obj = match &g.obj {
            None => None,
            Some(o) => {
                let base = self.file.parent().unwrap_or(Path::new(""));
                let mesh = super::obj::load(&base.join(o.get_ref()), o.get_ref()).map_err(|e| {
                    self.at_value(o.span(), e.to_string(), "give a Wavefront OBJ file with positions (v), texture coordinates (vt) and faces (f)")
                })?;
                Some(std::sync::Arc::new(mesh))
            }
        };
        let geometry = Geometry {
            shape,
            divisions,
            extent: self.float("extent", &g.extent, d.extent)?,
            segments,
            radius,
            tube_radius,
            obj,
            diffuse: self.colour("diffuse", &g.diffuse, d.diffuse)?,
            specular: self.colour("specular", &g.specular, d.specular)?,
            uv_scale: self.floats("uv_scale", &g.uv_scale, d.uv_scale)?,
            light_in_diffuse: g.light_in_diffuse.as_ref().is_some_and(|v| *v.get_ref()),
            emboss,
            rotate_deg: self.floats("rotate_deg", &g.rotate_deg, d.rotate_deg)?,
            texcoord_sizes: g
                .texcoord_sizes
                .as_ref()
                .map_or(d.texcoord_sizes, |v| *v.get_ref()),
            vertices: g.vertices.iter().map(|v| v.get_ref().clone()).collect(),
            light_in_texcoord,
        };
        self.vertices(raw, &geometry)?;
        Ok(geometry)
    }

    /// The explicit vertices against the shape, located at the vertex (or
    /// the key) the problem is about.
    fn vertices(&self, raw: &Spanned<RawGeometry>, geometry: &Geometry) -> Result<(), SceneError> {
        let g = raw.get_ref();
        let Some(primitive) = geometry.shape.primitive() else {
            if let Some(v) = g.vertices.first() {
                return Err(self.at_value(
                    v.span(),
                    format!("vertices are given but shape is {:?}", geometry.shape),
                    "set shape = \"triangles\" or \"strip\" to draw them",
                ));
            }
            return Ok(());
        };
        // Only a written shape has a primitive, so its span is there.
        let shape_span = g.shape.as_ref().map_or(raw.span(), Spanned::span);
        let generated_only = [
            (
                "light_in_diffuse",
                g.light_in_diffuse
                    .as_ref()
                    .filter(|v| *v.get_ref())
                    .map(Spanned::span),
            ),
            ("emboss", g.emboss.as_ref().map(Spanned::span)),
            (
                "texcoord_sizes",
                g.texcoord_sizes
                    .as_ref()
                    .filter(|v| *v.get_ref() != Default::default())
                    .map(Spanned::span),
            ),
            (
                "rotate_deg",
                g.rotate_deg
                    .as_ref()
                    .filter(|v| *v.get_ref() != [0.0; 3])
                    .map(Spanned::span),
            ),
        ];
        if let Some((key, Some(span))) = generated_only.into_iter().find(|(_, s)| s.is_some()) {
            return Err(self.at_key(
                span,
                format!("{key} applies to generated quads, not to explicit vertices"),
                "give each vertex its own colours and coordinates (tex = [[u, v], ...])",
            ));
        }
        if geometry.vertices.is_empty() {
            return Err(self.at_key(
                shape_span,
                format!("shape {:?} needs [[geometry.vertices]]", geometry.shape),
                "add vertices: [[geometry.vertices]] with xyzrhw = [x, y, z, rhw] or position = [x, y, z]",
            ));
        }
        crate::vertices::check_vertices(&geometry.vertices, primitive).map_err(|p| match p.vertex {
            Some(i) => self.at_value(g.vertices[i].span(), p.message, p.help),
            None => self.at_key(shape_span.clone(), p.message, p.help),
        })
    }

    fn camera(&self, raw: &Spanned<RawCamera>) -> Result<Camera, SceneError> {
        let c = raw.get_ref();
        self.finite("camera", c.eye.span(), c.eye.get_ref())?;
        let fov_y_deg = self.float("fov_y_deg", &c.fov_y_deg, 45.0)?;
        if let Some(f) = c
            .fov_y_deg
            .as_ref()
            .filter(|_| !(1.0..=179.0).contains(&fov_y_deg))
        {
            return Err(self.at_value(
                f.span(),
                format!("fov_y_deg = {fov_y_deg} is out of range"),
                "use 1..=179 degrees",
            ));
        }
        let eye = *c.eye.get_ref();
        let target = self.floats("camera", &c.target, [0.0; 3])?;
        let up = self.floats("camera", &c.up, [0.0, 1.0, 0.0])?;
        // A look-at needs a direction (eye ≠ target) and an up not along
        // it: otherwise the view matrix is NaN and nothing is drawn.
        let view = [target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]];
        let length = |v: [f32; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if length(view) <= 1e-6 * length(eye).max(1.0) {
            return Err(self.at_value(
                c.eye.span(),
                format!("camera eye {eye:?} is at its target {target:?}: the camera looks nowhere"),
                "move the eye away from the target (target defaults to [0, 0, 0])",
            ));
        }
        let cross = [
            view[1] * up[2] - view[2] * up[1],
            view[2] * up[0] - view[0] * up[2],
            view[0] * up[1] - view[1] * up[0],
        ];
        if length(cross) <= 1e-6 * length(view) * length(up) {
            let span = c.up.as_ref().map_or_else(|| c.eye.span(), |u| u.span());
            return Err(self.at_value(
                span,
                format!("camera up {up:?} is along the view direction {view:?}"),
                "give an up vector not parallel to target - eye (up defaults to [0, 1, 0])",
            ));
        }
        Ok(Camera {
            eye,
            target,
            up,
            fov_y_deg,
        })
    }

    fn light(&self, raw: &Spanned<RawLight>) -> Result<Light, SceneError> {
        let l = raw.get_ref();
        let position = l
            .position
            .as_ref()
            .map(|_| self.floats("light", &l.position, [0.0; 3]));
        let direction = l
            .direction
            .as_ref()
            .map(|_| self.floats("light", &l.direction, [0.0; 3]));
        if position.is_some() && direction.is_some() {
            return Err(self.at_value(
                raw.span(),
                "the light has both a position and a direction".into(),
                "keep one of them",
            ));
        }
        let orbit = match &l.orbit {
            None => None,
            Some(o) => {
                let o = o.get_ref();
                self.finite("axis", o.axis.span(), o.axis.get_ref())?;
                let degrees_per_frame =
                    self.float("degrees_per_frame", &Some(o.degrees_per_frame.clone()), 0.0)?;
                let [x, y, z] = *o.axis.get_ref();
                let len = (x * x + y * y + z * z).sqrt();
                if !(len > 1e-6 && len.is_finite()) {
                    return Err(self.at_value(
                        o.axis.span(),
                        format!("orbit axis [{x}, {y}, {z}] has no direction"),
                        "give a non-zero axis, e.g. [0, 0, 1]",
                    ));
                }
                Some(super::view::Orbit {
                    axis: [x / len, y / len, z / len],
                    degrees_per_frame,
                })
            }
        };
        Ok(Light {
            position: position.transpose()?,
            direction: direction.transpose()?,
            tfactor: l.tfactor,
            space: l.space,
            orbit,
        })
    }

    /// A `[textures]` table (the scene's or a pass's), checked and decoded,
    /// by stage.
    /// The entries by stage, and their colour keys.
    fn textures(&self, raw: &RawTextures) -> Result<Textures, SceneError> {
        let mut out = Vec::with_capacity(raw.len());
        let mut keys = Vec::new();
        for (key, entry) in raw {
            let stage = match key.parse::<usize>() {
                Ok(n) if n < crate::MAX_STAGES => n,
                // Point at the entry itself (its value's span).
                _ => {
                    return Err(self.at_value(
                        entry.span(),
                        format!("texture key {key:?} is not a stage index"),
                        "use \"0\" to \"7\"",
                    ))
                }
            };
            let source = entry.get_ref().resolve().map_err(|e| {
                let span = e.span.unwrap_or(entry.span());
                self.at_value(span, e.message, e.help)
            })?;
            out.push((stage, source));
            let key = entry.get_ref().color_key().map_err(|e| {
                let span = e.span.unwrap_or(entry.span());
                self.at_value(span, e.message, e.help)
            })?;
            if let Some((key, span)) = key {
                let (line, col) = line_col(self.text, span.start);
                keys.push(TextureColorKey {
                    stage,
                    key,
                    location: SourceLocation::new(self.file, line, col),
                });
            }
        }
        Ok((out, keys))
    }
}
