//! Regenerates the procedural textures in `scenes/textures/`:
//! `cargo run -p texstage --example make_textures -- scenes/textures`.
//!
//! bricks.png (surface colour), height.png (the lecture's height coding:
//! 0.5 = the surface plane), normal.png (tangent-space normals from the
//! height field, encoded x ↦ 0.5x + 0.5), bump.png (EMBM du/dv: the height
//! gradient as two's-complement signed bytes in R and G, luminance in B, as
//! texstage reads a bump stage's RGBA8 texture) and env.png (a sky with a
//! sun, the environment EMBM perturbs). Deterministic: the same bytes on
//! every run.

use std::path::PathBuf;

const SIZE: u32 = 256;
const BRICK_W: f32 = 64.0;
const BRICK_H: f32 = 32.0;
const MORTAR: f32 = 3.0;

fn hash(x: u32, y: u32) -> f32 {
    let mut h = x.wrapping_mul(0x9e37_79b9) ^ y.wrapping_mul(0x85eb_ca6b);
    h ^= h >> 15;
    h = h.wrapping_mul(0xc2b2_ae35);
    h ^= h >> 13;
    (h & 0xffff) as f32 / 65535.0
}

/// Height in 0..1 at texel (x, y), tiling with period SIZE.
fn height(x: f32, y: f32) -> f32 {
    let row = (y / BRICK_H).floor();
    let offset = if row as i32 % 2 == 0 { 0.0 } else { BRICK_W / 2.0 };
    let bx = (x + offset).rem_euclid(BRICK_W);
    let by = y.rem_euclid(BRICK_H);
    // Distance to the nearest mortar line, in texels.
    let d = bx.min(BRICK_W - bx).min(by).min(BRICK_H - by);
    if d < MORTAR {
        0.25
    } else {
        // A bevel over 4 texels up to the brick face at 0.75.
        let t = ((d - MORTAR) / 4.0).min(1.0);
        0.25 + 0.5 * (t * (2.0 - t))
    }
}

fn brick_id(x: f32, y: f32) -> (u32, u32) {
    let row = (y / BRICK_H).floor();
    let offset = if row as i32 % 2 == 0 { 0.0 } else { BRICK_W / 2.0 };
    (((x + offset) / BRICK_W).floor() as u32, row as u32)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir: PathBuf = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "scenes/textures".into())
        .into();
    std::fs::create_dir_all(&dir)?;
    let mut bricks = image::RgbaImage::new(SIZE, SIZE);
    let mut heights = image::RgbaImage::new(SIZE, SIZE);
    let mut normals = image::RgbaImage::new(SIZE, SIZE);
    let mut bump = image::RgbaImage::new(SIZE, SIZE);
    let mut env = image::RgbaImage::new(SIZE, SIZE);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (fx, fy) = (x as f32 + 0.5, y as f32 + 0.5);
            let h = height(fx, fy);
            let hv = (h * 255.0).round() as u8;
            heights.put_pixel(x, y, image::Rgba([hv, hv, hv, 255]));
            let (bi, bj) = brick_id(fx, fy);
            let grain = 0.85 + 0.15 * hash(x, y);
            let tint = 0.8 + 0.2 * hash(bi.wrapping_add(17), bj.wrapping_add(5));
            let rgb = if h <= 0.25 {
                [0.55, 0.53, 0.50]
            } else {
                [0.72 * tint, 0.30 * tint, 0.22 * tint]
            };
            let c = rgb.map(|v| (v * grain * 255.0).round().clamp(0.0, 255.0) as u8);
            bricks.put_pixel(x, y, image::Rgba([c[0], c[1], c[2], 255]));
            // Central differences; the v axis grows downwards (B = +v).
            let k = 6.0;
            let du = (height(fx + 1.0, fy) - height(fx - 1.0, fy)) * 0.5 * k;
            let dv = (height(fx, fy + 1.0) - height(fx, fy - 1.0)) * 0.5 * k;
            let n = [-du, -dv, 1.0];
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            let e = n.map(|v| ((v / len) * 127.5 + 127.5).round().clamp(0.0, 255.0) as u8);
            normals.put_pixel(x, y, image::Rgba([e[0], e[1], e[2], 255]));
            // du, dv in [-1, 1] as signed bytes (V8U8-style, -1 = 0x81, +1 = 0x7f);
            // luminance darker in the mortar.
            let signed = |v: f32| ((v.clamp(-1.0, 1.0) * 127.0).round() as i8) as u8;
            let lum = if h <= 0.25 { 150 } else { 255 };
            bump.put_pixel(x, y, image::Rgba([signed(-du), signed(-dv), lum, 255]));
            // Environment: a vertical sky gradient with a sun at (0.7, 0.3).
            let (u, v) = (fx / SIZE as f32, fy / SIZE as f32);
            let d = ((u - 0.7).powi(2) + (v - 0.3).powi(2)).sqrt();
            let sun = (1.0 - d / 0.12).clamp(0.0, 1.0).powf(0.7);
            let sky = [0.25 + 0.35 * v, 0.45 + 0.3 * v, 0.85 - 0.2 * v];
            let c = sky.map(|k| ((k + sun).min(1.0) * 255.0).round() as u8);
            env.put_pixel(x, y, image::Rgba([c[0], c[1], c[2], 255]));
        }
    }
    bricks.save(dir.join("bricks.png"))?;
    heights.save(dir.join("height.png"))?;
    normals.save(dir.join("normal.png"))?;
    bump.save(dir.join("bump.png"))?;
    env.save(dir.join("env.png"))?;
    println!(
        "wrote bricks.png, height.png, normal.png, bump.png, env.png to {}",
        dir.display()
    );
    Ok(())
}
