//! The cases of `texstage sweep` (issue 13), each a scene written from its
//! parameter: a quad over the whole target (clip-space positions,
//! pixel centres at half-integers, `api = "vulkan"`), inline textures, and a native `.tss` setup. The defined behaviours are stated in [`super::Case`]'s
//! `behaviour` and `source`, and in docs/extremes.md.

use std::fmt::Write as _;

use super::defined::*;
use super::{Case, Ideal};

/// The target's side in pixels: small, so the whole sweep runs in seconds.
pub const SIZE: u32 = 16;

/// The 4×4 pattern texture's texel (i, j), as `0xAARRGGBB`.
pub(super) fn pattern_texel(i: u32, j: u32) -> u32 {
    let r = 40 + 60 * i;
    let g = 40 + 60 * j;
    let b = 230 - 30 * (i + j);
    0xff00_0000 | (r << 16) | (g << 8) | b
}

/// `[textures.N]` holding the 4×4 pattern.
pub(super) fn pattern(stage: u8) -> String {
    let rows: Vec<String> = (0..4)
        .map(|j| {
            let row: Vec<String> = (0..4).map(|i| format!("0x{:08X}", pattern_texel(i, j))).collect();
            format!("[{}]", row.join(", "))
        })
        .collect();
    format!(
        "[textures.{stage}]\nformat = \"A8R8G8B8\"\ntexels = [{}]\n",
        rows.join(", ")
    )
}

/// A TOML float that reads back as `v` (f32 `v` printed with Rust's
/// shortest round-trip form, always with a decimal point or exponent).
pub(super) fn num(v: f64) -> String {
    let f = v as f32;
    let s = format!("{f:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// The scene text of a full-target quad: `format`, the setup file
/// `setup.tss`, the corners' texture sets (top-left, top-right,
/// bottom-left, bottom-right; each a list of sets), a diffuse colour,
/// then `extra` (textures, passes).
pub(super) fn quad_scene(format: &str, tex: [Vec<Vec<f64>>; 4], diffuse: &str, extra: &str) -> String {
    // Clip-space positions (no camera): a texture matrix applies to them,
    // not to pre-transformed (XYZRHW) vertices.
    // Direct3D's clip space: y up, (−1, 1) the top-left corner.
    let corners = [(-1.0, 1.0), (1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];
    let mut out = format!(
        "setup = \"setup.tss\"\nsize = [{SIZE}, {SIZE}]\nformat = \"{format}\"\n\
         clear = \"0xff000000\"\napi = \"vulkan\"\n\n[geometry]\nshape = \"strip\"\n"
    );
    for ((x, y), sets) in corners.iter().zip(&tex) {
        let sets: Vec<String> = sets
            .iter()
            .map(|set| format!("[{}]", set.iter().map(|&c| num(c)).collect::<Vec<_>>().join(", ")))
            .collect();
        let _ = write!(
            out,
            "\n[[geometry.vertices]]\nposition = [{x:?}, {y:?}, 0.5]\ndiffuse = \"{diffuse}\"\n"
        );
        if !sets.is_empty() {
            let _ = writeln!(out, "tex = [{}]", sets.join(", "));
        }
    }
    out.push('\n');
    out.push_str(extra);
    out
}

/// Corner texture sets with (u, v) running from `lo` to `lo + 1` across the
/// quad, `n` identical sets.
pub(super) fn unit_uv(lo: [f64; 2], n: usize) -> [Vec<Vec<f64>>; 4] {
    let at = |du: f64, dv: f64| vec![vec![lo[0] + du, lo[1] + dv]; n];
    [at(0.0, 0.0), at(1.0, 0.0), at(0.0, 1.0), at(1.0, 1.0)]
}

pub(super) const SELECT_TEXTURE: &str =
    "stage 0 {\n    color = selectarg1(texture)\n    alpha = selectarg1(texture)\n";

fn large_coords(offset: f64) -> Vec<(&'static str, String)> {
    let setup = format!("{SELECT_TEXTURE}    filter = linear\n    address = wrap\n}}\n");
    let scene = quad_scene(
        "A8R8G8B8",
        unit_uv([offset, offset], 1),
        "0xffffffff",
        &pattern(0),
    );
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

/// A scene file may not hold a denormal (they are refused at load), so
/// a denormal w is made in the shader and the reference: the vertex's w
/// is √w and the texture matrix's _33 is √w too, their f32 product w.
/// A normal w is written as it is, with _33 = 1 (the product exact on
/// both sides: the GPU multiplies per vertex, the reference per pixel).
fn sqrt_split(w: f64) -> (f64, f64) {
    if w == 0.0 || (w as f32).is_normal() {
        (w, 1.0)
    } else {
        (w.sqrt(), w.sqrt())
    }
}

fn projected_setup(m33: f64) -> String {
    format!(
        "{SELECT_TEXTURE}    filter = linear\n    address = wrap\n    transform = count3 | projected\n    \
         texmatrix = [1,0,0,0, 0,1,0,0, 0,0,{},0, 0,0,0,1]\n}}\n",
        num(m33)
    )
}

fn projected_w(w: f64) -> Vec<(&'static str, String)> {
    let (a, b) = sqrt_split(w);
    let at = |u: f64, v: f64| vec![vec![u, v, a]];
    let tex = [at(0.0, 0.0), at(1.0, 0.0), at(0.0, 1.0), at(1.0, 1.0)];
    let scene = quad_scene("A8R8G8B8", tex, "0xffffffff", &pattern(0));
    vec![("scene.toml", scene), ("setup.tss", projected_setup(b))]
}

fn projected_w_crossing(w: f64) -> Vec<(&'static str, String)> {
    let (a, b) = sqrt_split(w);
    let at = |u: f64, v: f64, w: f64| vec![vec![u, v, w]];
    let tex = [
        at(0.0, 0.0, -a),
        at(1.0, 0.0, a),
        at(0.0, 1.0, -a),
        at(1.0, 1.0, a),
    ];
    let scene = quad_scene("A8R8G8B8", tex, "0xffffffff", &pattern(0));
    vec![("scene.toml", scene), ("setup.tss", projected_setup(b))]
}

/// V8U8 bump texels (packed: V in the high byte, U in the low one).
const BUMP_TEXELS: &str = "[textures.0]\nformat = \"V8U8\"\ntexels = [[0xF810, 0x0810], [0x10F8, 0x0000]]\n";

fn bump_scale(m: f64) -> Vec<(&'static str, String)> {
    let setup = format!(
        "stage 0 {{\n    color = bumpenvmap\n    alpha = selectarg1(diffuse)\n    filter = linear\n    \
         bumpenvmat = [{m}, 0.0, 0.0, {m}]\n}}\nstage 1 {{\n    color = selectarg1(texture)\n    \
         alpha = selectarg1(texture)\n    filter = linear\n    address = wrap\n}}\n",
        m = num(m)
    );
    let extra = format!("{BUMP_TEXELS}\n{}", pattern(1));
    let scene = quad_scene("A8R8G8B8", unit_uv([0.0, 0.0], 2), "0xffffffff", &extra);
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

/// The direction at a corner of the cube cases (before scaling).
fn cube_corner(du: f64, dv: f64) -> [f64; 3] {
    [0.3 + 0.2 * du, -0.2 + 0.2 * dv, 0.9]
}

fn cube_direction(scale: f64) -> Vec<(&'static str, String)> {
    // The scale is split between the vertices and the texture matrix, so
    // a denormal direction is made by the f32 product (see `sqrt_split`).
    let (a, b) = sqrt_split(scale);
    let b = num(b);
    let setup = format!(
        "{SELECT_TEXTURE}    filter = point\n    transform = count3\n    \
         texmatrix = [{b},0,0,0, 0,{b},0,0, 0,0,{b},0, 0,0,0,1]\n}}\n"
    );
    let at = |du: f64, dv: f64| vec![cube_corner(du, dv).map(|c| c * a).to_vec()];
    let tex = [at(0.0, 0.0), at(1.0, 0.0), at(0.0, 1.0), at(1.0, 1.0)];
    let extra = "[textures.0]\nkind = \"cube\"\ngenerate = \"normalization_cube\"\nsize = 16\n";
    let scene = quad_scene("A8R8G8B8", tex, "0xffffffff", extra);
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

/// Directions exactly on a cube edge or corner (ties between axes), and
/// just beside one: `which` picks (1, t, 0) for t = 1 − 2⁻¹⁰, 1, 1 + 2⁻¹⁰
/// (the +X/+Y edge), then (1, 1, 1) (a corner) and (−1, 1, −1).
fn cube_seam_dir(which: f64) -> [f64; 3] {
    let e = 1.0 / 1024.0;
    match which as i32 {
        0 => [1.0, 1.0 - e, 0.0],
        1 => [1.0, 1.0, 0.0],
        2 => [1.0, 1.0 + e, 0.0],
        3 => [1.0, 1.0, 1.0],
        _ => [-1.0, 1.0, -1.0],
    }
}

fn cube_seam(which: f64) -> Vec<(&'static str, String)> {
    let setup = format!("{SELECT_TEXTURE}    filter = linear\n}}\n");
    let d = cube_seam_dir(which).to_vec();
    let tex = [vec![d.clone()], vec![d.clone()], vec![d.clone()], vec![d]];
    let extra = "[textures.0]\nkind = \"cube\"\ngenerate = \"normalization_cube\"\nsize = 16\n";
    let scene = quad_scene("A8R8G8B8", tex, "0xffffffff", extra);
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

fn cube_seam_ideal(which: f64) -> [f64; 4] {
    normalization_texel(cube_seam_dir(which))
}

/// A normalisation cube's ideal texel for the direction `d`: 128 + 127·d̂
/// per component, alpha 255.
fn normalization_texel(d: [f64; 3]) -> [f64; 4] {
    let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let e = |c: f64| 128.0 + 127.0 * c / len;
    [e(d[0]), e(d[1]), e(d[2]), 255.0]
}

/// The pattern over `span` repeats across the 16-pixel quad, mipmapped.
fn minification(span: f64) -> Vec<(&'static str, String)> {
    let setup =
        format!("{SELECT_TEXTURE}    filter = linear\n    mipfilter = linear\n    address = wrap\n}}\n");
    let at = |du: f64, dv: f64| vec![vec![du * span, dv * span]];
    let tex = [at(0.0, 0.0), at(1.0, 0.0), at(0.0, 1.0), at(1.0, 1.0)];
    let scene = quad_scene("A8R8G8B8", tex, "0xffffffff", &pattern(0));
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

/// The 4×4 pattern's mean: its 1×1 mip level, what a minified lookup tends to.
fn pattern_mean(_span: f64) -> [f64; 4] {
    let (mut r, mut g, mut b) = (0.0, 0.0, 0.0);
    for j in 0..4 {
        for i in 0..4 {
            let t = pattern_texel(i, j);
            r += f64::from((t >> 16) & 0xff);
            g += f64::from((t >> 8) & 0xff);
            b += f64::from(t & 0xff);
        }
    }
    [r / 16.0, g / 16.0, b / 16.0, 255.0]
}

/// The normalisation cube's ideal at a pixel: 128 + 127·d̂ of the
/// direction interpolated there (the corner directions of [`norm_cube`]).
fn norm_cube_dir(x: f64, y: f64) -> [f64; 3] {
    [-0.9 + 1.8 * x, 0.8 - 1.6 * y, 0.6]
}

fn norm_cube(size: f64) -> Vec<(&'static str, String)> {
    let setup = format!("{SELECT_TEXTURE}    filter = linear\n}}\n");
    let at = |x: f64, y: f64| vec![norm_cube_dir(x, y).to_vec()];
    let tex = [at(0.0, 0.0), at(1.0, 0.0), at(0.0, 1.0), at(1.0, 1.0)];
    let extra = format!(
        "[textures.0]\nkind = \"cube\"\ngenerate = \"normalization_cube\"\nsize = {}\n",
        size as u32
    );
    let scene = quad_scene("A8R8G8B8", tex, "0xffffffff", &extra);
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

fn norm_cube_ideal(_size: f64, x: f64, y: f64) -> [f64; 4] {
    normalization_texel(norm_cube_dir(x, y))
}

/// The flat normal map's texel (0x8080FF): DOT3 reads it as (0, 0, 1)
/// up to the 0x80 bias.
pub(super) const FLAT_NORMAL: &str = "format = \"A8R8G8B8\"\ntexels = [[0xFF8080FF]]\n";

/// One quad of two triangles over the target (clip space: pixel (x, y) in
/// unit coordinates lies at (2x − 1, 1 − 2y, 0), set-0 (u, v) = (x, y);
/// the tangent frame T = +x, B = −y, N = +z) lit by `light` (the lines of
/// a `[light]` table).
pub(super) fn lit_quad(light: &str, geometry_extra: &str, textures: &str) -> String {
    format!(
        "setup = \"setup.tss\"\nsize = [{SIZE}, {SIZE}]\napi = \"vulkan\"\n\n[geometry]\n\
         shape = \"tessellated_quad\"\ndivisions = 1\nextent = 2.0\n{geometry_extra}\n\
         [light]\n{light}\n\n{textures}"
    )
}

/// [`lit_quad`] with a point light `h` above its centre, the midpoint of
/// the shared diagonal: the diagonal's two vertices see it 2·atan(√2/h) apart.
fn light_scene(h: f64, geometry_extra: &str, textures: &str) -> String {
    lit_quad(
        &format!("position = [0.0, 0.0, {}]", num(h)),
        geometry_extra,
        textures,
    )
}

/// DOT3 of the normal map with the light in the diffuse colour.
pub(super) const DOT3_DIFFUSE: &str = "stage 0 {\n    color = dotproduct3(texture, diffuse)\n    alpha = selectarg1(diffuse)\n    filter = point\n}\n";

fn light_interpolated(h: f64) -> Vec<(&'static str, String)> {
    let textures = format!("[textures.0]\n{FLAT_NORMAL}");
    let scene = light_scene(h, "light_in_diffuse = true\n", &textures);
    vec![("scene.toml", scene), ("setup.tss", DOT3_DIFFUSE.to_string())]
}

fn light_normcube(h: f64) -> Vec<(&'static str, String)> {
    let setup = "stage 0 {\n    color = selectarg1(texture)\n    alpha = selectarg1(diffuse)\n    filter = linear\n}\n\
        stage 1 {\n    color = dotproduct3(texture, current)\n    alpha = selectarg1(current)\n    filter = point\n}\n";
    let textures = format!(
        "[textures.0]\nkind = \"cube\"\ngenerate = \"normalization_cube\"\nsize = 32\n\n[textures.1]\n{FLAT_NORMAL}"
    );
    let scene = light_scene(h, "light_in_texcoord = 0\n", &textures);
    vec![("scene.toml", scene), ("setup.tss", setup.to_string())]
}

/// N·L̂ at the pixel, as DOT3 of the flat normal texel and the ideal unit
/// light vector encoded 0.5·L̂ + 0.5 computes it in f64 (the quad's
/// tangent frame is the world's: T = +x, B = −y, N = +z; pixel (x, y) in
/// unit coordinates lies at (2x − 1, 1 − 2y, 0)).
fn light_ideal(h: f64, x: f64, y: f64) -> [f64; 4] {
    let p = [2.0 * x - 1.0, 1.0 - 2.0 * y, 0.0];
    let l = [0.0 - p[0], 0.0 - p[1], h - p[2]];
    // Tangent space: (L·T, L·B, L·N) with B = −y.
    dot3_ideal(FLAT_NORMAL_TEXEL, unit([l[0], -l[1], l[2]]))
}

/// The flat normal map's texel bytes (R, G, B).
pub(super) const FLAT_NORMAL_TEXEL: [f64; 3] = [128.0, 128.0, 255.0];

/// `v` over its length; the zero vector is the light overhead, +Z (as
/// docs/extremes.md defines it).
pub(super) fn unit(v: [f64; 3]) -> [f64; 3] {
    let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if len == 0.0 {
        return [0.0, 0.0, 1.0];
    }
    v.map(|c| c / len)
}

/// DOTPRODUCT3 of a normal-map texel (bytes R, G, B) and a unit
/// tangent-space vector `l` encoded 0.5·l + 0.5, in f64: Direct3D's
/// `4·Σ (a − ½)(b − ½)`, saturated, replicated to all four channels.
pub(super) fn dot3_ideal(texel: [f64; 3], l: [f64; 3]) -> [f64; 4] {
    let dot: f64 = (0..3).map(|i| (texel[i] / 255.0 - 0.5) * (0.5 * l[i])).sum();
    let v = (255.0 * 4.0 * dot).clamp(0.0, 255.0);
    [v, v, v, v]
}

/// `n` passes of `pass.tss` after the scene's own `setup.tss`.
fn passes(n: usize, setup: &str) -> String {
    (0..n)
        .map(|_| format!("[[passes]]\nsetup = \"{setup}\"\n"))
        .collect()
}

fn additive_r5g6b5(n: f64) -> Vec<(&'static str, String)> {
    let setup = "tfactor = 0xff050505\nblend = add(one, one)\ndither = on\n\
        stage 0 {\n    color = selectarg1(tfactor)\n    alpha = selectarg1(tfactor)\n}\n"
        .to_string();
    let scene = quad_scene(
        "R5G6B5",
        unit_uv([0.0, 0.0], 0),
        "0xffffffff",
        &passes(n as usize - 1, "setup.tss"),
    );
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

fn additive_ideal(n: f64) -> [f64; 4] {
    let v = (5.0 * n).min(255.0);
    [v, v, v, 255.0]
}

/// The modulated passes' base colour, 0xAARRGGBB as bytes.
const BASE: [f64; 3] = [200.0, 160.0, 240.0];

fn destcolor_r5g6b5(n: f64) -> Vec<(&'static str, String)> {
    let base = "stage 0 {\n    color = selectarg1(diffuse)\n    alpha = selectarg1(diffuse)\n}\n".to_string();
    let modulate = "tfactor = 0xffc0c0c0\nblend = add(destcolor, zero)\ndither = on\n\
        stage 0 {\n    color = selectarg1(tfactor)\n    alpha = selectarg1(tfactor)\n}\n"
        .to_string();
    let scene = quad_scene(
        "R5G6B5",
        unit_uv([0.0, 0.0], 0),
        "0xffc8a0f0",
        &passes(n as usize, "modulate.tss"),
    );
    vec![
        ("scene.toml", scene),
        ("setup.tss", base),
        ("modulate.tss", modulate),
    ]
}

fn destcolor_ideal(n: f64) -> [f64; 4] {
    let k = (192.0f64 / 255.0).powi(n as i32);
    [BASE[0] * k, BASE[1] * k, BASE[2] * k, 255.0]
}

/// `n` stages of `op(first, tfactor)`, the first reading DIFFUSE, the rest CURRENT.
fn chain(op: &str, n: usize, diffuse: &str, tfactor: &str) -> Vec<(&'static str, String)> {
    let mut setup = format!("tfactor = {tfactor}\n");
    for s in 0..n {
        let first = if s == 0 { "diffuse" } else { "current" };
        let alpha = if s == 0 {
            "selectarg1(diffuse)"
        } else {
            "selectarg1(current)"
        };
        let _ = write!(
            setup,
            "stage {s} {{\n    color = {op}({first}, tfactor)\n    alpha = {alpha}\n}}\n"
        );
    }
    let scene = quad_scene("A8R8G8B8", unit_uv([0.0, 0.0], 0), diffuse, "");
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

fn modulate4x_chain(n: f64) -> Vec<(&'static str, String)> {
    chain("modulate4x", n as usize, "0xff808080", "0xff404040")
}

fn modulate4x_ideal(n: f64) -> [f64; 4] {
    let v = 128.0 * (256.0f64 / 255.0).powi(n as i32);
    [v, v, v, 255.0]
}

fn addsigned_chain(n: f64) -> Vec<(&'static str, String)> {
    chain("addsigned", n as usize, "0xff808080", "0xff808080")
}

fn addsigned_ideal(n: f64) -> [f64; 4] {
    // Each stage adds 128/255 − 1/2 (f64): half a step.
    let v = 128.0 + 0.5 * n;
    [v, v, v, 255.0]
}

fn addsigned2x_chain(n: f64) -> Vec<(&'static str, String)> {
    chain("addsigned2x", n as usize, "0xff808080", "0xff404040")
}

fn addsigned2x_ideal(n: f64) -> [f64; 4] {
    // x ← sat(2·(x + 64/255 − ½)) from 128/255 (f64): the fixed point
    // 2·(½ − 64/255) = 0.498 lies just below the start, so it runs away.
    let mut x: f64 = 128.0 / 255.0;
    for _ in 0..n as usize {
        x = (2.0 * (x + 64.0 / 255.0 - 0.5)).clamp(0.0, 1.0);
    }
    let v = 255.0 * x;
    [v, v, v, 255.0]
}

fn subtract_then_add(n: f64) -> Vec<(&'static str, String)> {
    // n SUBTRACT stages of 0x40 from 0x80, then one ADD of 0x80 · n back.
    let n = n as usize;
    let mut setup = "tfactor = 0xff404040\n".to_string();
    for s in 0..n {
        let first = if s == 0 { "diffuse" } else { "current" };
        let _ = write!(
            setup,
            "stage {s} {{\n    color = subtract({first}, tfactor)\n    alpha = selectarg1(diffuse)\n}}\n"
        );
    }
    for s in n..2 * n {
        let _ = write!(
            setup,
            "stage {s} {{\n    color = add(current, tfactor)\n    alpha = selectarg1(diffuse)\n}}\n"
        );
    }
    let scene = quad_scene("A8R8G8B8", unit_uv([0.0, 0.0], 0), "0xff808080", "");
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

fn subtract_ideal(_n: f64) -> [f64; 4] {
    // Signed arithmetic: 0x80 − n·0x40 + n·0x40 = 0x80.
    [128.0, 128.0, 128.0, 255.0]
}

/// Every case the sweep draws, in the report's order: the cases where
/// the maths runs out, then the lecture's operations at their ends
/// ([`super::stage_cases`]), then a mesh's tangent frames
/// ([`super::frame_cases`]).
pub fn all() -> Vec<Case> {
    let mut cases = vec![
        Case {
            name: "projected_w",
            title: "Projected coordinates with w → 0",
            parameter: "w (every vertex)",
            values: vec![1.0, 1e-3, 1e-6, 1e-20, 2e-38, 1e-38, 0.0],
            log_x: true,
            profiles: &["reference", "geforce256"],
            behaviour: BEHAVIOUR_W,
            source: SOURCE_W,
            choice: true,
            files: projected_w,
            ideal: Ideal::None,
        },
        Case {
            name: "projected_w_crossing",
            title: "Projected coordinates where w crosses 0",
            parameter: "|w| at the left and right edges (−w, +w)",
            values: vec![1.0, 1e-3, 1e-6, 1e-20],
            log_x: true,
            profiles: &["reference"],
            behaviour: BEHAVIOUR_W,
            source: SOURCE_W,
            choice: true,
            files: projected_w_crossing,
            ideal: Ideal::None,
        },
        Case {
            name: "large_coords",
            title: "Large texture coordinates (WRAP, LINEAR)",
            parameter: "integer offset added to (u, v)",
            values: vec![0.0, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7],
            log_x: true,
            profiles: &["reference", "geforce256"],
            behaviour: BEHAVIOUR_COORDS,
            source: SOURCE_COORDS,
            choice: true,
            files: large_coords,
            ideal: Ideal::Baseline(0.0),
        },
        Case {
            name: "bump_scale",
            title: "BUMPENVMAT far beyond the bump range (WRAP)",
            parameter: "BUMPENVMAT00 = BUMPENVMAT11",
            values: vec![1.0, 1e3, 1e6, 1e12, 3e38],
            log_x: true,
            profiles: &["reference", "radeon8500"],
            behaviour: BEHAVIOUR_BUMP,
            source: SOURCE_BUMP,
            choice: true,
            files: bump_scale,
            ideal: Ideal::None,
        },
        Case {
            name: "cube_direction",
            title: "Cube directions of extreme length",
            parameter: "scale of the direction",
            values: vec![0.0, 1e-40, 1e-38, 1e-30, 1.0, 1e30, 1e37, 8.5e37, 3e38],
            log_x: true,
            profiles: &["reference", "geforce256"],
            behaviour: BEHAVIOUR_CUBE,
            source: SOURCE_CUBE,
            choice: true,
            files: cube_direction,
            ideal: Ideal::Baseline(1.0),
        },
        Case {
            name: "cube_seam",
            title: "Cube lookups on an edge and a corner",
            parameter:
                "direction: 0 (1, 1−2⁻¹⁰, 0), 1 (1, 1, 0), 2 (1, 1+2⁻¹⁰, 0), 3 (1, 1, 1), 4 (−1, 1, −1)",
            values: vec![0.0, 1.0, 2.0, 3.0, 4.0],
            log_x: false,
            profiles: &["reference"],
            behaviour: BEHAVIOUR_SEAM,
            source: SOURCE_SEAM,
            choice: false,
            files: cube_seam,
            ideal: Ideal::Uniform(cube_seam_ideal),
        },
        Case {
            name: "minification",
            title: "Extreme minification (LINEAR, mipmapped)",
            parameter: "texture repeats across 16 pixels",
            values: vec![1.0, 16.0, 256.0, 4096.0, 65536.0, 1e6],
            log_x: true,
            profiles: &["reference"],
            behaviour: BEHAVIOUR_MIN,
            source: SOURCE_MIN,
            choice: false,
            files: minification,
            ideal: Ideal::Uniform(pattern_mean),
        },
        Case {
            name: "norm_cube",
            title: "Normalisation cube resolution (LINEAR)",
            parameter: "face size",
            values: vec![1.0, 2.0, 4.0, 16.0, 32.0],
            log_x: true,
            profiles: &["reference", "geforce256"],
            behaviour: BEHAVIOUR_NORM_CUBE,
            source: SOURCE_NORM_CUBE,
            choice: true,
            files: norm_cube,
            ideal: Ideal::Pixel(norm_cube_ideal),
        },
        Case {
            name: "light_interpolated",
            title: "A point light just above a triangle edge, the vector interpolated",
            parameter: "light height above the diagonal's midpoint",
            values: vec![1.0, 0.1, 0.01, 0.001],
            log_x: true,
            profiles: &["reference", "geforce256"],
            behaviour: BEHAVIOUR_LIGHT,
            source: SOURCE_LIGHT,
            choice: false,
            files: light_interpolated,
            ideal: Ideal::Pixel(light_ideal),
        },
        Case {
            name: "light_normcube",
            title: "The same light through a 32² normalisation cube",
            parameter: "light height above the diagonal's midpoint",
            values: vec![1.0, 0.1, 0.01, 0.001],
            log_x: true,
            profiles: &["reference", "geforce256"],
            behaviour: BEHAVIOUR_LIGHT,
            source: SOURCE_LIGHT,
            choice: false,
            files: light_normcube,
            ideal: Ideal::Pixel(light_ideal),
        },
        Case {
            name: "additive_r5g6b5",
            title: "Additive passes of 0x05 into R5G6B5",
            parameter: "passes",
            values: vec![1.0, 2.0, 3.0, 4.0, 6.0, 8.0],
            log_x: false,
            profiles: &["reference", "riva_tnt2", "voodoo3"],
            behaviour: BEHAVIOUR_FB16,
            source: SOURCE_FB16,
            choice: false,
            files: additive_r5g6b5,
            ideal: Ideal::Uniform(additive_ideal),
        },
        Case {
            name: "destcolor_r5g6b5",
            title: "DESTCOLOR × 0xC0 passes into R5G6B5",
            parameter: "modulating passes",
            values: vec![1.0, 2.0, 3.0, 4.0],
            log_x: false,
            profiles: &["reference", "riva_tnt2", "voodoo3"],
            behaviour: BEHAVIOUR_FB16,
            source: SOURCE_FB16,
            choice: false,
            files: destcolor_r5g6b5,
            ideal: Ideal::Uniform(destcolor_ideal),
        },
        Case {
            name: "modulate4x_chain",
            title: "MODULATE4X(·, 0x40) chains from 0x80",
            parameter: "stages",
            values: vec![1.0, 2.0, 4.0, 8.0],
            log_x: false,
            profiles: &["reference", "riva_tnt2", "geforce256", "radeon8500"],
            behaviour: BEHAVIOUR_CHAIN,
            source: SOURCE_CHAIN,
            choice: false,
            files: modulate4x_chain,
            ideal: Ideal::Uniform(modulate4x_ideal),
        },
        Case {
            name: "addsigned_chain",
            title: "ADDSIGNED(·, 0x80) chains from 0x80",
            parameter: "stages",
            values: vec![1.0, 2.0, 4.0, 8.0],
            log_x: false,
            profiles: &["reference", "riva_tnt2", "geforce256", "radeon8500"],
            behaviour: BEHAVIOUR_CHAIN,
            source: SOURCE_CHAIN,
            choice: false,
            files: addsigned_chain,
            ideal: Ideal::Uniform(addsigned_ideal),
        },
        Case {
            name: "addsigned2x_chain",
            title: "ADDSIGNED2X(·, 0x40) chains from 0x80",
            parameter: "stages",
            values: vec![1.0, 2.0, 4.0, 8.0],
            log_x: false,
            profiles: &["reference", "riva_tnt2", "geforce256", "radeon8500"],
            behaviour: BEHAVIOUR_CHAIN,
            source: SOURCE_CHAIN,
            choice: false,
            files: addsigned2x_chain,
            ideal: Ideal::Uniform(addsigned2x_ideal),
        },
        Case {
            name: "subtract_chain",
            title: "SUBTRACT 0x40 n times from 0x80, then ADD 0x40 n times",
            parameter: "n",
            values: vec![1.0, 2.0, 3.0, 4.0],
            log_x: false,
            profiles: &["riva_tnt2", "geforce256", "radeon8500"],
            behaviour: BEHAVIOUR_CHAIN,
            source: SOURCE_CHAIN,
            choice: false,
            files: subtract_then_add,
            ideal: Ideal::Uniform(subtract_ideal),
        },
    ];
    cases.extend(super::stage_cases::all());
    cases.extend(super::frame_cases::all());
    cases
}
