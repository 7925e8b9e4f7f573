//! The sweep's cases of the lecture's own operations at their ends
//! (issue 13, "measured and fine today: keep as tests"): the emboss
//! offset's scale, a directional light from the zenith to below the
//! surface, a point light at a vertex, DOTPRODUCT3 of 0x00 … 0xFF, the
//! bump offset's du/dv at −128 … 127, BUMPENVMAPLUMINANCE's LSCALE and
//! LOFFSET into saturation, and 1×1 textures under every address mode.
//! Each has an f64 ideal from Direct3D's formula, so the report shows
//! where a tier or card leaves it.

use std::fmt::Write as _;

use super::cases::{
    dot3_ideal, lit_quad, num, pattern, pattern_texel, quad_scene, unit, unit_uv, DOT3_DIFFUSE, FLAT_NORMAL,
    FLAT_NORMAL_TEXEL, SELECT_TEXTURE,
};
use super::defined::*;
use super::{Case, Ideal};

/// The direction towards a distant light `deg` degrees above the quad's
/// plane, in the x–z plane.
fn elevation_dir(deg: f64) -> [f64; 3] {
    let r = deg.to_radians();
    [r.cos(), 0.0, r.sin()]
}

fn light_elevation(deg: f64) -> Vec<(&'static str, String)> {
    let d = elevation_dir(deg);
    let light = format!("direction = [{}, {}, {}]", num(d[0]), num(d[1]), num(d[2]));
    let scene = lit_quad(
        &light,
        "light_in_diffuse = true\n",
        &format!("[textures.0]\n{FLAT_NORMAL}"),
    );
    vec![("scene.toml", scene), ("setup.tss", DOT3_DIFFUSE.to_string())]
}

fn light_elevation_ideal(deg: f64) -> [f64; 4] {
    // Tangent space (L·T, L·B, L·N) with B = −y: the direction's y is 0.
    dot3_ideal(FLAT_NORMAL_TEXEL, unit(elevation_dir(deg)))
}

/// The quad's top-left vertex, where the point light of [`light_at_vertex`] stands.
const VERTEX: [f64; 2] = [-1.0, 1.0];

fn light_at_vertex(h: f64) -> Vec<(&'static str, String)> {
    let light = format!("position = [{}, {}, {}]", num(VERTEX[0]), num(VERTEX[1]), num(h));
    let scene = lit_quad(
        &light,
        "light_in_diffuse = true\n",
        &format!("[textures.0]\n{FLAT_NORMAL}"),
    );
    vec![("scene.toml", scene), ("setup.tss", DOT3_DIFFUSE.to_string())]
}

fn light_at_vertex_ideal(h: f64, x: f64, y: f64) -> [f64; 4] {
    let p = [2.0 * x - 1.0, 1.0 - 2.0 * y];
    let l = [VERTEX[0] - p[0], VERTEX[1] - p[1], h];
    dot3_ideal(FLAT_NORMAL_TEXEL, unit([l[0], -l[1], l[2]]))
}

/// The height ramp of the emboss case, texel column i: 0x20 + 0x40·i
/// (grey, each row alike).
fn ramp_texel(i: u32) -> u32 {
    let h = 0x20 + 0x40 * i;
    0xff00_0000 | (h << 16) | (h << 8) | h
}

fn ramp(stage: u8) -> String {
    let row: Vec<String> = (0..4).map(|i| format!("0x{:08X}", ramp_texel(i))).collect();
    let row = format!("[{}]", row.join(", "));
    format!(
        "[textures.{stage}]\nformat = \"A8R8G8B8\"\ntexels = [{}]\n",
        [row.as_str(); 4].join(", ")
    )
}

/// The emboss light: towards (1, 0, 1), so the offset runs along +u.
const EMBOSS_LIGHT: [f64; 3] = [1.0, 0.0, 1.0];

fn emboss_scale(scale: f64) -> Vec<(&'static str, String)> {
    let setup =
        "stage 0 {\n    color = selectarg1(texture)\n    alpha = selectarg1(diffuse)\n    texcoord = 0\n    \
        filter = linear\n    address = clamp\n}\nstage 1 {\n    color = addsigned(1-texture, current)\n    \
        alpha = selectarg1(current)\n    texcoord = 1\n    filter = linear\n    address = clamp\n}\n";
    let light = format!(
        "direction = [{}, {}, {}]",
        num(EMBOSS_LIGHT[0]),
        num(EMBOSS_LIGHT[1]),
        num(EMBOSS_LIGHT[2])
    );
    let geometry = format!("emboss = {{ set = 1, scale = {} }}\n", num(scale));
    let scene = lit_quad(&light, &geometry, &format!("{}\n{}", ramp(0), ramp(1)));
    vec![("scene.toml", scene), ("setup.tss", setup.to_string())]
}

/// The ramp read with LINEAR and CLAMP at u, in 8-bit steps.
fn ramp_at(u: f64) -> f64 {
    let i = (u * 4.0 - 0.5).clamp(0.0, 3.0);
    32.0 + 64.0 * i
}

fn emboss_ideal(scale: f64, x: f64, _y: f64) -> [f64; 4] {
    // ADDSIGNED(1 − h(u + s·L̂u), h(u)) = h(u) + (1 − h(u + s·L̂u)) − ½.
    let lu = unit(EMBOSS_LIGHT)[0];
    let v = (ramp_at(x) + 255.0 - ramp_at(x + scale * lu) - 127.5).clamp(0.0, 255.0);
    [v, v, v, 255.0]
}

/// A byte `0xffVVVVVV` as a scene colour.
fn grey(v: f64) -> String {
    let b = v as u32;
    format!("0xff{b:02x}{b:02x}{b:02x}")
}

fn dot3_with_white(v: f64) -> Vec<(&'static str, String)> {
    let setup = "tfactor = 0xffffffff\nstage 0 {\n    color = dotproduct3(diffuse, tfactor)\n    alpha = selectarg1(diffuse)\n}\n";
    let scene = quad_scene("A8R8G8B8", unit_uv([0.0, 0.0], 0), &grey(v), "");
    vec![("scene.toml", scene), ("setup.tss", setup.to_string())]
}

fn dot3_with_white_ideal(v: f64) -> [f64; 4] {
    // 4·3·(v/255 − ½)(1 − ½), saturated.
    let d = (255.0 * 6.0 * (v / 255.0 - 0.5)).clamp(0.0, 255.0);
    [d, d, d, d]
}

fn dot3_squared(v: f64) -> Vec<(&'static str, String)> {
    let setup = format!(
        "tfactor = {}\nstage 0 {{\n    color = dotproduct3(diffuse, tfactor)\n    alpha = selectarg1(diffuse)\n}}\n",
        grey(v)
    );
    let scene = quad_scene("A8R8G8B8", unit_uv([0.0, 0.0], 0), &grey(v), "");
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

fn dot3_squared_ideal(v: f64) -> [f64; 4] {
    // 4·3·(v/255 − ½)², saturated: both ends give 3.
    let e = v / 255.0 - 0.5;
    let d = (255.0 * 12.0 * e * e).clamp(0.0, 255.0);
    [d, d, d, d]
}

/// The 4×4 pattern read with LINEAR and WRAP at (u, v), in 8-bit steps.
fn pattern_at(u: f64, v: f64) -> [f64; 3] {
    let (x, y) = (u * 4.0 - 0.5, v * 4.0 - 0.5);
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |i: f64, j: f64| {
        let t = pattern_texel(i.rem_euclid(4.0) as u32, j.rem_euclid(4.0) as u32);
        [(t >> 16) & 0xff, (t >> 8) & 0xff, t & 0xff].map(f64::from)
    };
    let (a, b, c, d) = (
        texel(x0, y0),
        texel(x0 + 1.0, y0),
        texel(x0, y0 + 1.0),
        texel(x0 + 1.0, y0 + 1.0),
    );
    std::array::from_fn(|k| {
        (a[k] * (1.0 - fx) + b[k] * fx) * (1.0 - fy) + (c[k] * (1.0 - fx) + d[k] * fx) * fy
    })
}

/// The bump matrix of the du/dv case: a quarter of the texture per unit offset.
const BUMP_M: f64 = 0.25;

/// The stages after a bump stage: the pattern, its alpha the diffuse colour's.
const PATTERN_STAGE_1: &str =
    "stage 1 {\n    color = selectarg1(texture)\n    alpha = selectarg1(diffuse)\n    \
    filter = linear\n    address = wrap\n}\n";

/// A signed byte as its two's-complement bits.
fn twos(v: f64) -> u32 {
    (v as i32 as u32) & 0xff
}

fn bump_extremes(d: f64) -> Vec<(&'static str, String)> {
    let setup = format!(
        "stage 0 {{\n    color = bumpenvmap\n    alpha = selectarg1(diffuse)\n    filter = linear\n    \
         bumpenvmat = [{m}, 0.0, 0.0, {m}]\n}}\n{PATTERN_STAGE_1}",
        m = num(BUMP_M)
    );
    let texel = (twos(d) << 8) | twos(d);
    let extra = format!(
        "[textures.0]\nformat = \"V8U8\"\ntexels = [[0x{texel:04X}]]\n\n{}",
        pattern(1)
    );
    let scene = quad_scene("A8R8G8B8", unit_uv([0.0, 0.0], 2), "0xffffffff", &extra);
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

fn bump_extremes_ideal(d: f64, x: f64, y: f64) -> [f64; 4] {
    // V8U8 reads max(d/127, −1) (Vulkan SNORM; docs/scene-format.md), and
    // u′ = u + M00·du + M10·dv, v′ = v + M01·du + M11·dv.
    let s = (d / 127.0).max(-1.0);
    let c = pattern_at(x + BUMP_M * s, y + BUMP_M * s);
    [c[0], c[1], c[2], 255.0]
}

/// The luminance byte of the BUMPENVMAPLUMINANCE cases: small, so LSCALE
/// up to 16 stays inside [0, 1] where the exact tier's ±8 holds it.
const LUMINANCE: u32 = 0x10;

fn luminance(lscale: f64, loffset: f64) -> Vec<(&'static str, String)> {
    let setup = format!(
        "stage 0 {{\n    color = bumpenvmapluminance\n    alpha = selectarg1(diffuse)\n    filter = point\n    \
         bumpenvmat = [0.0, 0.0, 0.0, 0.0]\n    lscale = {}\n    loffset = {}\n}}\n{PATTERN_STAGE_1}",
        num(lscale),
        num(loffset)
    );
    let extra = format!(
        "[textures.0]\nformat = \"X8L8V8U8\"\ntexels = [[0x00{LUMINANCE:02X}0000]]\n\n{}",
        pattern(1)
    );
    let scene = quad_scene("A8R8G8B8", unit_uv([0.0, 0.0], 2), "0xffffffff", &extra);
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

fn luminance_ideal(lscale: f64, loffset: f64, x: f64, y: f64) -> [f64; 4] {
    // The next stage's texel × sat(L·LSCALE + LOFFSET).
    let k = (f64::from(LUMINANCE) / 255.0 * lscale + loffset).clamp(0.0, 1.0);
    let c = pattern_at(x, y);
    [c[0] * k, c[1] * k, c[2] * k, 255.0]
}

fn luminance_scale(s: f64) -> Vec<(&'static str, String)> {
    luminance(s, 0.0)
}

fn luminance_scale_ideal(s: f64, x: f64, y: f64) -> [f64; 4] {
    luminance_ideal(s, 0.0, x, y)
}

fn luminance_offset(o: f64) -> Vec<(&'static str, String)> {
    luminance(1.0, o)
}

fn luminance_offset_ideal(o: f64, x: f64, y: f64) -> [f64; 4] {
    luminance_ideal(1.0, o, x, y)
}

/// The one texel of the 1×1 case.
const TINY: u32 = 0xff3c_78b4;

/// The sampler settings of the 1×1 case's parameter.
fn tiny_sampler(which: f64) -> &'static str {
    match which as i32 {
        0 => "filter = linear\n    address = wrap",
        1 => "filter = linear\n    address = mirror",
        2 => "filter = linear\n    address = clamp",
        3 => "filter = linear\n    address = mirroronce",
        4 => "filter = point\n    address = wrap",
        _ => "filter = linear\n    mipfilter = linear\n    address = wrap",
    }
}

fn tiny_texture(which: f64) -> Vec<(&'static str, String)> {
    let mut setup = SELECT_TEXTURE.to_string();
    let _ = write!(setup, "    {}\n}}\n", tiny_sampler(which));
    // (u, v) from −2.5 to 3.5: six repeats, every tap outside [0, 1] somewhere.
    let at = |du: f64, dv: f64| vec![vec![-2.5 + 6.0 * du, -2.5 + 6.0 * dv]];
    let tex = [at(0.0, 0.0), at(1.0, 0.0), at(0.0, 1.0), at(1.0, 1.0)];
    let extra = format!("[textures.0]\nformat = \"A8R8G8B8\"\ntexels = [[0x{TINY:08X}]]\n");
    let scene = quad_scene("A8R8G8B8", tex, "0xffffffff", &extra);
    vec![("scene.toml", scene), ("setup.tss", setup)]
}

fn tiny_ideal(_which: f64) -> [f64; 4] {
    [(TINY >> 16) & 0xff, (TINY >> 8) & 0xff, TINY & 0xff, TINY >> 24].map(f64::from)
}

/// The cases of this module, in the report's order.
pub fn all() -> Vec<Case> {
    let bytes = vec![0.0, 64.0, 127.0, 128.0, 129.0, 160.0, 170.0, 171.0, 192.0, 255.0];
    vec![
        Case {
            name: "emboss_scale",
            title: "Emboss offset scale from 0 to 10 (ADDSIGNED, CLAMP)",
            parameter: "emboss scale",
            values: vec![0.0, 0.002, 0.006, 0.02, 0.1, 1.0, 10.0],
            log_x: true,
            profiles: &["reference", "riva_tnt2", "geforce256"],
            behaviour: BEHAVIOUR_EMBOSS,
            source: SOURCE_EMBOSS,
            choice: false,
            files: emboss_scale,
            ideal: Ideal::Pixel(emboss_ideal),
        },
        Case {
            name: "light_elevation",
            title: "A distant light from the zenith to below the surface (DOT3, light in the diffuse colour)",
            parameter: "elevation above the surface (degrees)",
            values: vec![90.0, 45.0, 10.0, 1.0, 0.1, 0.01, 0.0, -1.0, -10.0, -90.0],
            log_x: false,
            profiles: &["reference", "geforce256", "radeon8500"],
            behaviour: BEHAVIOUR_ELEVATION,
            source: SOURCE_ELEVATION,
            choice: false,
            files: light_elevation,
            ideal: Ideal::Uniform(light_elevation_ideal),
        },
        Case {
            name: "light_at_vertex",
            title: "A point light on a vertex (DOT3, light in the diffuse colour)",
            parameter: "light height above the top-left vertex",
            values: vec![1.0, 0.1, 0.01, 0.0],
            log_x: true,
            profiles: &["reference", "geforce256"],
            behaviour: BEHAVIOUR_AT_VERTEX,
            source: SOURCE_AT_VERTEX,
            choice: true,
            files: light_at_vertex,
            ideal: Ideal::Pixel(light_at_vertex_ideal),
        },
        Case {
            name: "dot3_with_white",
            title: "DOTPRODUCT3 of a grey byte with 0xFF",
            parameter: "the byte",
            values: bytes.clone(),
            log_x: false,
            profiles: &["reference", "geforce256", "radeon8500"],
            behaviour: BEHAVIOUR_DOT3,
            source: SOURCE_DOT3,
            choice: false,
            files: dot3_with_white,
            ideal: Ideal::Uniform(dot3_with_white_ideal),
        },
        Case {
            name: "dot3_squared",
            title: "DOTPRODUCT3 of a grey byte with itself",
            parameter: "the byte",
            values: bytes,
            log_x: false,
            profiles: &["reference", "geforce256", "radeon8500"],
            behaviour: BEHAVIOUR_DOT3,
            source: SOURCE_DOT3,
            choice: false,
            files: dot3_squared,
            ideal: Ideal::Uniform(dot3_squared_ideal),
        },
        Case {
            name: "bump_extremes",
            title: "Bump du = dv from −128 to 127 (V8U8, BUMPENVMAT 0.25)",
            parameter: "du = dv (signed byte)",
            values: vec![-128.0, -127.0, -64.0, -1.0, 0.0, 1.0, 64.0, 127.0],
            log_x: false,
            profiles: &["reference", "g400", "radeon8500"],
            behaviour: BEHAVIOUR_DUDV,
            source: SOURCE_DUDV,
            choice: false,
            files: bump_extremes,
            ideal: Ideal::Pixel(bump_extremes_ideal),
        },
        Case {
            name: "luminance_scale",
            title: "BUMPENVMAPLUMINANCE's LSCALE into saturation (L = 0x10, LOFFSET 0)",
            parameter: "LSCALE",
            values: vec![-4.0, 0.0, 1.0, 4.0, 8.0, 16.0, 64.0],
            log_x: false,
            profiles: &["reference", "radeon8500"],
            behaviour: BEHAVIOUR_LUMINANCE,
            source: SOURCE_LUMINANCE,
            choice: false,
            files: luminance_scale,
            ideal: Ideal::Pixel(luminance_scale_ideal),
        },
        Case {
            name: "luminance_offset",
            title: "BUMPENVMAPLUMINANCE's LOFFSET into saturation (L = 0x10, LSCALE 1)",
            parameter: "LOFFSET",
            values: vec![-2.0, -1.0, -0.0625, 0.0, 0.5, 1.0, 2.0, 16.0],
            log_x: false,
            profiles: &["reference", "radeon8500"],
            behaviour: BEHAVIOUR_LUMINANCE,
            source: SOURCE_LUMINANCE,
            choice: false,
            files: luminance_offset,
            ideal: Ideal::Pixel(luminance_offset_ideal),
        },
        Case {
            name: "tiny_texture",
            title: "A 1×1 texture over six repeats",
            parameter:
                "sampler: 0 LINEAR WRAP, 1 MIRROR, 2 CLAMP, 3 MIRRORONCE, 4 POINT WRAP, 5 LINEAR mipmapped",
            values: vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
            log_x: false,
            profiles: &["reference", "voodoo3", "geforce256"],
            behaviour: BEHAVIOUR_TINY,
            source: SOURCE_TINY,
            choice: false,
            files: tiny_texture,
            ideal: Ideal::Uniform(tiny_ideal),
        },
    ]
}
