//! The light marker: where the scene's light is, drawn on its picture, so
//! "lit from the wrong side" can be judged. A point light is its position
//! projected by the scene's camera (a ring with a cross); a directional
//! light is an arrow from the projected world origin towards the light
//! (the origin plus the direction, projected), ending in a ring. A light
//! outside the picture (or behind the eye) is drawn where the line from
//! the picture's centre towards it leaves the picture, as a ring on the
//! border with an arrow pointing out.

use glam::{Vec2, Vec3, Vec4};
use texstage_model::scene::{Scene, Shape};

use crate::sheet::SheetImage;

/// Ring colour: yellow, the sun.
const RING: [u8; 3] = [255, 220, 40];
/// Outline under the ring, so it shows on light and dark pictures alike.
const OUTLINE: [u8; 3] = [0, 0, 0];
/// Ring radius in pixels.
const RADIUS: f32 = 7.0;

/// The light as it appears on a `size` picture of `scene`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightMark {
    /// A point light at this pixel (`inside`: within the picture; else
    /// the pixel is where the line towards it leaves the picture).
    Point {
        /// Pixel position.
        at: Vec2,
        /// Whether the light itself is in the picture.
        inside: bool,
    },
    /// A directional light: an arrow from `from` towards the light, its head at `to`.
    Direction {
        /// The projected world origin.
        from: Vec2,
        /// The projected origin plus the direction.
        to: Vec2,
    },
}

/// Projects world `p` to pixels of a `size` picture of `scene` (`None`
/// behind the eye). Without a camera the geometry is drawn in clip space,
/// so x and y are the clip coordinates.
fn project(scene: &Scene, size: [u32; 2], p: Vec3) -> Option<Vec2> {
    let clip = if scene.camera.is_none() || scene.geometry.shape == Shape::FullscreenQuad {
        Vec4::new(p.x, p.y, 0.5, 1.0)
    } else {
        crate::geometry::view_projection(scene) * p.extend(1.0)
    };
    (clip.w > 1e-6).then(|| {
        let ndc = Vec2::new(clip.x, clip.y) / clip.w;
        Vec2::new(
            (ndc.x * 0.5 + 0.5) * size[0] as f32,
            (0.5 - ndc.y * 0.5) * size[1] as f32,
        )
    })
}

/// Where `scene`'s light is on a `size` picture; `None` for the light
/// straight overhead that a scene without `[light]` has.
pub fn light_mark(scene: &Scene, size: [u32; 2]) -> Option<LightMark> {
    let centre = Vec2::new(size[0] as f32, size[1] as f32) * 0.5;
    if let Some(p) = scene.light.position {
        let p = Vec3::from(p);
        return Some(match project(scene, size, p) {
            Some(at) if inside(at, size) => LightMark::Point { at, inside: true },
            Some(at) => LightMark::Point {
                at: to_border(centre, at, size),
                inside: false,
            },
            // Behind the eye: towards its direction seen from the eye's side.
            None => {
                let mirrored = project(scene, size, -p).unwrap_or(centre);
                LightMark::Point {
                    at: to_border(centre, 2.0 * centre - mirrored, size),
                    inside: false,
                }
            }
        });
    }
    let d = Vec3::from(scene.light.direction?);
    let from = project(scene, size, Vec3::ZERO)?;
    let reach = 0.6 * size[0].min(size[1]) as f32 * 0.5;
    let tip = project(scene, size, d.normalize_or_zero() * 0.5)?;
    let along = (tip - from).normalize_or_zero();
    // Straight at the eye: no direction on the picture; a ring at the origin.
    let to = if along == Vec2::ZERO {
        from
    } else {
        from + along * reach
    };
    Some(LightMark::Direction { from, to })
}

fn inside(p: Vec2, size: [u32; 2]) -> bool {
    p.x >= 0.0 && p.y >= 0.0 && p.x < size[0] as f32 && p.y < size[1] as f32
}

/// Where the line from `centre` to `p` leaves the picture, RADIUS inside it.
fn to_border(centre: Vec2, p: Vec2, size: [u32; 2]) -> Vec2 {
    let d = p - centre;
    let half = Vec2::new(size[0] as f32, size[1] as f32) * 0.5 - Vec2::splat(RADIUS + 2.0);
    let t = [
        (d.x.abs() > 0.0).then(|| half.x / d.x.abs()),
        (d.y.abs() > 0.0).then(|| half.y / d.y.abs()),
    ]
    .into_iter()
    .flatten()
    .fold(f32::INFINITY, f32::min);
    if t.is_finite() {
        centre + d * t.min(1.0)
    } else {
        centre
    }
}

/// A line of `width` pixels from `a` to `b` in `colour`.
fn line(image: &mut SheetImage, a: Vec2, b: Vec2, width: f32, colour: [u8; 3]) {
    let steps = (b - a).length().ceil().max(1.0) as u32;
    for i in 0..=steps {
        let p = a + (b - a) * (i as f32 / steps as f32);
        disc(image, p, width * 0.5, colour);
    }
}

/// A filled disc of `radius` at `p`.
fn disc(image: &mut SheetImage, p: Vec2, radius: f32, colour: [u8; 3]) {
    let r = radius.ceil() as i64;
    for dy in -r..=r {
        for dx in -r..=r {
            if (dx * dx + dy * dy) as f32 <= radius * radius + 0.25 {
                let (x, y) = (p.x.round() as i64 + dx, p.y.round() as i64 + dy);
                if x >= 0 && y >= 0 {
                    image.set_pixel(x as u32, y as u32, colour);
                }
            }
        }
    }
}

/// A ring of `radius` at `p`, `width` pixels thick.
fn ring(image: &mut SheetImage, p: Vec2, radius: f32, width: f32, colour: [u8; 3]) {
    let r = (radius + width).ceil() as i64;
    for dy in -r..=r {
        for dx in -r..=r {
            let d = ((dx * dx + dy * dy) as f32).sqrt();
            if (d - radius).abs() <= width * 0.5 {
                let (x, y) = (p.x.round() as i64 + dx, p.y.round() as i64 + dy);
                if x >= 0 && y >= 0 {
                    image.set_pixel(x as u32, y as u32, colour);
                }
            }
        }
    }
}

/// An arrow head at `tip` pointing along `dir` (unit).
fn arrow_head(image: &mut SheetImage, tip: Vec2, dir: Vec2, width: f32, colour: [u8; 3]) {
    let side = Vec2::new(-dir.y, dir.x);
    for s in [1.0, -1.0] {
        line(image, tip, tip - dir * 9.0 + side * 6.0 * s, width, colour);
    }
}

/// The marker for `mark`, outlined in black.
pub fn draw(image: &mut SheetImage, mark: &LightMark) {
    for (width, colour) in [(5.0, OUTLINE), (2.0, RING)] {
        match *mark {
            LightMark::Point { at, inside } => {
                ring(image, at, RADIUS, width, colour);
                let c = RADIUS * 0.6;
                line(
                    image,
                    at - Vec2::new(c, 0.0),
                    at + Vec2::new(c, 0.0),
                    width * 0.5,
                    colour,
                );
                line(
                    image,
                    at - Vec2::new(0.0, c),
                    at + Vec2::new(0.0, c),
                    width * 0.5,
                    colour,
                );
                if !inside {
                    let centre = Vec2::new(image.width as f32, image.height as f32) * 0.5;
                    let out = (at - centre).normalize_or_zero();
                    if out != Vec2::ZERO {
                        let base = at + out * (RADIUS + 2.0);
                        let tip = base + out * 8.0;
                        line(image, base, tip, width * 0.5, colour);
                        arrow_head(image, tip, out, width * 0.5, colour);
                    }
                }
            }
            LightMark::Direction { from, to } => {
                let dir = (to - from).normalize_or_zero();
                if dir != Vec2::ZERO {
                    line(image, from, to - dir * RADIUS, width * 0.5, colour);
                }
                ring(image, to, RADIUS, width, colour);
            }
        }
    }
}

/// `rgba8` (`size`, RGBA8) with `scene`'s light marker drawn on it.
pub fn marked(scene: &Scene, size: [u32; 2], rgba8: &[u8]) -> SheetImage {
    let mut image = SheetImage::new(size[0], size[1], [0, 0, 0]);
    image.blit_rgb(0, 0, size[0], size[1], rgba8);
    if let Some(mark) = light_mark(scene, size) {
        draw(&mut image, &mark);
    }
    image
}
