//! A CPU rasteriser of texstage's own vertices ([`HostVertex`]), so the
//! reference can evaluate exactly the pixels the GPU shades: for a pixel centre it finds
//! the covering triangle and interpolates every attribute perspective-
//! correctly (barycentrics divided by clip w), as Vulkan does.
//!
//! Where triangles overlap, the one drawn last wins: Direct3D without a
//! z-buffer (`D3DRS_ZENABLE` FALSE; MSDN "Depth Buffers (Direct3D 9)"),
//! and Vulkan's primitive order ("Primitive Order" in the Vulkan spec)
//! with no depth attachment, which is how texstage draws (meshes come far
//! to near). Coverage at shared edges follows no fill rule, so
//! comparisons should skip pixels on triangle edges; interior pixels are
//! what the tests compare.
//!
//! Pixel (x, y) is sampled at (x + 0.5, y + 0.5) in Vulkan's convention
//! and at (x, y) in Direct3D 9's ([`RasterOptions::centre`]; the GPU gets
//! the same by a half-pixel viewport shift). With flat shading
//! ([`RasterOptions::flat`]) diffuse and specular are the first vertex's
//! of each triangle (D3DSHADE_FLAT; MSDN "Flat Shading (Direct3D 9)").
//!
//! Texture-coordinate derivatives are coarse 2×2-quad differences, as
//! lavapipe takes them: every pixel of the quad whose top-left pixel is
//! (x & !1, y & !1) gets that pixel's right and lower neighbour minus it,
//! on the covering triangle's (perspective-correct) plane.

use crate::{Derivatives, PixelInputs};
use texstage_model::scene::PixelCentre;
use texstage_model::{HostVertex, VertexSlot, MAX_STAGES};

/// The interpolated inputs at one pixel, and how far the pixel centre is
/// from the nearest triangle edge (in pixels), for skipping edge pixels.
/// A capture of the GPU's own interpolants produces the same type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Diffuse, specular and texture coordinates at the pixel centre.
    pub inputs: PixelInputs,
    /// Distance in pixels from the pixel centre to the closest edge.
    pub edge_distance: f32,
    /// Screen-space derivatives of each texture-coordinate set (all four components).
    pub texcoord_derivatives: [Derivatives; MAX_STAGES],
}

impl Sample {
    /// True within one pixel of a triangle edge, where the CPU
    /// rasteriser's coverage (no fill rule) and the GPU's may differ.
    pub fn is_near_edge(&self) -> bool {
        self.edge_distance < 1.0
    }
}

/// How pixels are sampled and colours interpolated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct RasterOptions {
    /// The pixel-centre convention.
    pub centre: PixelCentre,
    /// Flat shading: diffuse and specular from each triangle's first vertex.
    pub flat: bool,
}

impl RasterOptions {
    /// Where pixel `p`'s sample lies: `p + offset`.
    fn offset(&self) -> f32 {
        match self.centre {
            PixelCentre::HalfIntegers => 0.5,
            PixelCentre::Integers => 0.0,
        }
    }
}

struct ScreenVertex {
    x: f32,
    y: f32,
    inv_w: f32,
    /// Window-space depth z/w (viewport depth range 0..1).
    z: f32,
}

fn to_screen(v: &HostVertex, size: [u32; 2]) -> Option<ScreenVertex> {
    let [x, y, z, w] = v.position;
    if !(w.is_finite() && w > 0.0) {
        return None;
    }
    // Direct3D clip space: y up; pixel rows go down.
    let ndc_x = x / w;
    let ndc_y = y / w;
    Some(ScreenVertex {
        x: (ndc_x * 0.5 + 0.5) * size[0] as f32,
        y: (0.5 - ndc_y * 0.5) * size[1] as f32,
        inv_w: 1.0 / w,
        z: z / w,
    })
}

/// Interpolates the triangle list `vertices` at the centre of pixel (px, py).
pub fn sample_at(vertices: &[HostVertex], size: [u32; 2], px: u32, py: u32) -> Option<Sample> {
    sample_at_with(vertices, size, px, py, RasterOptions::default())
}

/// [`sample_at`] with the given options.
pub fn sample_at_with(
    vertices: &[HostVertex],
    size: [u32; 2],
    px: u32,
    py: u32,
    options: RasterOptions,
) -> Option<Sample> {
    vertices.chunks_exact(3).rev().find_map(|tri| {
        let screen = screen_triangle(tri, size)?;
        sample_triangle(tri, &screen, px, py, options)
    })
}

/// Interpolants for every pixel of a `size` target (row-major; `None`
/// where no triangle covers the pixel centre). Linear in pixels: each
/// triangle only visits the pixels of its bounding box.
pub fn rasterize(vertices: &[HostVertex], size: [u32; 2]) -> Vec<Option<Sample>> {
    rasterize_with(vertices, size, RasterOptions::default())
}

/// [`rasterize`] with the given options.
pub fn rasterize_with(
    vertices: &[HostVertex],
    size: [u32; 2],
    options: RasterOptions,
) -> Vec<Option<Sample>> {
    rasterize_rows_with(vertices, size, 0..size[1], options)
}

/// [`rasterize_with`] for the rows `rows` of a `size` target only
/// (row-major from row `rows.start`; rows past the target are empty), so a
/// comparison can walk a large target band by band: a [`Sample`] is about
/// 430 bytes, 29 GB for every pixel of 8192².
pub fn rasterize_rows_with(
    vertices: &[HostVertex],
    size: [u32; 2],
    rows: std::ops::Range<u32>,
    options: RasterOptions,
) -> Vec<Option<Sample>> {
    let rows = rows.start.min(size[1])..rows.end.min(size[1]);
    let mut out = vec![None; size[0] as usize * rows.len()];
    for tri in vertices.chunks_exact(3) {
        let Some(screen) = screen_triangle(tri, size) else {
            continue;
        };
        let xs = screen.iter().map(|v| v.x);
        let ys = screen.iter().map(|v| v.y);
        let clamp = |v: f32, max: u32| (v.max(0.0) as u32).min(max);
        let (x0, x1) = (
            clamp(xs.clone().fold(f32::MAX, f32::min).floor(), size[0]),
            clamp(xs.fold(f32::MIN, f32::max).ceil() + 1.0, size[0]),
        );
        let (y0, y1) = (
            clamp(ys.clone().fold(f32::MAX, f32::min).floor(), size[1]).max(rows.start),
            clamp(ys.fold(f32::MIN, f32::max).ceil() + 1.0, size[1]).min(rows.end),
        );
        for y in y0..y1 {
            for x in x0..x1 {
                // The last triangle covering the pixel wins, as Direct3D without a
                // z-buffer and Vulkan's primitive order draw it.
                if let Some(s) = sample_triangle(tri, &screen, x, y, options) {
                    out[(y - rows.start) as usize * size[0] as usize + x as usize] = Some(s);
                }
            }
        }
    }
    out
}

fn screen_triangle(tri: &[HostVertex], size: [u32; 2]) -> Option<[ScreenVertex; 3]> {
    Some([
        to_screen(&tri[0], size)?,
        to_screen(&tri[1], size)?,
        to_screen(&tri[2], size)?,
    ])
}

fn sample_triangle(
    tri: &[HostVertex],
    screen: &[ScreenVertex; 3],
    px: u32,
    py: u32,
    options: RasterOptions,
) -> Option<Sample> {
    let offset = options.offset();
    let (cx, cy) = (px as f32 + offset, py as f32 + offset);
    let verts = [&tri[0], &tri[1], &tri[2]];
    let [a, b, c] = screen;
    let area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if area.abs() < 1e-12 {
        return None;
    }
    let edge =
        |p: &ScreenVertex, q: &ScreenVertex| ((q.x - p.x) * (cy - p.y) - (q.y - p.y) * (cx - p.x)) / area;
    let (wa, wb, wc) = (edge(b, c), edge(c, a), edge(a, b));
    if wa < 0.0 || wb < 0.0 || wc < 0.0 {
        return None;
    }
    let len = |p: &ScreenVertex, q: &ScreenVertex| ((q.x - p.x).powi(2) + (q.y - p.y).powi(2)).sqrt();
    // Screen-space distance to each edge = barycentric × (2·area / edge length).
    let twice_area = area.abs();
    let edge_distance = (wa * twice_area / len(b, c))
        .min(wb * twice_area / len(c, a))
        .min(wc * twice_area / len(a, b));
    // Perspective-correct weights.
    let (pa, pb, pc) = (wa * a.inv_w, wb * b.inv_w, wc * c.inv_w);
    let sum = pa + pb + pc;
    let lerp = |slot: VertexSlot| -> [f32; 4] {
        let [a, b, c] = verts.map(|v| v.slot(slot));
        std::array::from_fn(|k| (pa * a[k] + pb * b[k] + pc * c[k]) / sum)
    };
    let (diffuse, specular) = if options.flat {
        (verts[0].diffuse, verts[0].specular)
    } else {
        (lerp(VertexSlot::Diffuse), lerp(VertexSlot::Specular))
    };
    let inputs = PixelInputs {
        diffuse,
        specular,
        texcoords: std::array::from_fn(|set| lerp(VertexSlot::TexCoord(set as u8))),
        // Depth is interpolated linearly in screen space, not perspective-correctly.
        depth: wa * a.z + wb * b.z + wc * c.z,
    };
    Some(Sample {
        inputs,
        edge_distance,
        texcoord_derivatives: quad_derivatives(verts, screen, area, [px, py], offset),
    })
}

/// Coarse derivatives of every set (u, v, w, q) for the 2×2 quad holding
/// `pixel` (sampled at pixel + `offset`), on the plane of the triangle `verts`.
fn quad_derivatives(
    verts: [&HostVertex; 3],
    screen: &[ScreenVertex; 3],
    area: f32,
    pixel: [u32; 2],
    offset: f32,
) -> [Derivatives; MAX_STAGES] {
    let [a, b, c] = screen;
    let uv_at = |x: f32, y: f32| -> [[f32; 4]; MAX_STAGES] {
        let edge =
            |p: &ScreenVertex, q: &ScreenVertex| ((q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x)) / area;
        let (pa, pb, pc) = (edge(b, c) * a.inv_w, edge(c, a) * b.inv_w, edge(a, b) * c.inv_w);
        let sum = pa + pb + pc;
        std::array::from_fn(|set| {
            let [a, b, c] = verts.map(|v| v.texcoords[set]);
            std::array::from_fn(|k| (pa * a[k] + pb * b[k] + pc * c[k]) / sum)
        })
    };
    let corner = |p: u32| (p & !1) as f32 + offset;
    let (qx, qy) = (corner(pixel[0]), corner(pixel[1]));
    let (t00, t10, t01) = (uv_at(qx, qy), uv_at(qx + 1.0, qy), uv_at(qx, qy + 1.0));
    std::array::from_fn(|set| Derivatives {
        dx: std::array::from_fn(|k| t10[set][k] - t00[set][k]),
        dy: std::array::from_fn(|k| t01[set][k] - t00[set][k]),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(x: f32, y: f32, w: f32, u: f32) -> Vec<HostVertex> {
        let mut v = HostVertex {
            position: [x * w, y * w, 0.0, w],
            diffuse: [1.0, 0.5, 0.25, 1.0],
            ..Default::default()
        };
        v.texcoords[0][0] = u;
        vec![v]
    }

    #[test]
    fn the_last_covering_triangle_wins() {
        // Two full-target triangles, u = 0 then u = 1: the later one is
        // what a draw without a depth buffer leaves.
        let mut data = vertex(-1.0, -1.0, 1.0, 0.0);
        data.extend(vertex(3.0, -1.0, 1.0, 0.0));
        data.extend(vertex(-1.0, 3.0, 1.0, 0.0));
        data.extend(vertex(-1.0, -1.0, 1.0, 1.0));
        data.extend(vertex(3.0, -1.0, 1.0, 1.0));
        data.extend(vertex(-1.0, 3.0, 1.0, 1.0));
        let at = sample_at(&data, [8, 8], 3, 3).unwrap();
        assert_eq!(at.inputs.texcoords[0][0], 1.0);
        let all = rasterize(&data, [8, 8]);
        assert!(all.iter().all(|s| s.unwrap().inputs.texcoords[0][0] == 1.0));
    }

    #[test]
    fn interpolation_is_perspective_correct() {
        // A triangle whose right edge is twice as far away (w = 2): at the
        // screen midpoint u is 1/3, not 1/2.
        let mut data = vertex(-1.0, -1.0, 1.0, 0.0);
        data.extend(vertex(1.0, -1.0, 2.0, 1.0));
        data.extend(vertex(-1.0, 1.0, 1.0, 0.0));
        let s = sample_at(&data, [64, 64], 31, 63)
            .map(|s| s.inputs.texcoords[0][0])
            .unwrap();
        let expected = {
            let x = 32.0 / 64.0; // screen fraction along the bottom edge
            (x / 2.0) / ((1.0 - x) + x / 2.0)
        };
        assert!((s - expected).abs() < 0.02, "{s} vs {expected}");
    }

    #[test]
    fn derivatives_are_quad_differences() {
        // u runs 0..1 over the 64 pixels of an affine triangle: du/dx = 1/64.
        let mut data = vertex(-1.0, -1.0, 1.0, 0.0);
        data.extend(vertex(1.0, -1.0, 1.0, 1.0));
        data.extend(vertex(-1.0, 1.0, 1.0, 0.0));
        let d = sample_at(&data, [64, 64], 3, 60).unwrap().texcoord_derivatives[0];
        assert!((d.dx[0] - 1.0 / 64.0).abs() < 1e-6, "{d:?}");
        assert!(d.dy[0].abs() < 1e-6 && d.dx[1].abs() < 1e-6, "{d:?}");
        // w (for cube maps) is differentiated too: w = 2u here, dw/dx = 2/64.
        let mut data = vertex(-1.0, -1.0, 1.0, 0.0);
        data.extend(vertex(1.0, -1.0, 1.0, 1.0));
        data.extend(vertex(-1.0, 1.0, 1.0, 0.0));
        for v in &mut data {
            v.texcoords[0][2] = 2.0 * v.texcoords[0][0];
        }
        let d = sample_at(&data, [64, 64], 3, 60).unwrap().texcoord_derivatives[0];
        assert!(
            (d.dx[2] - 2.0 / 64.0).abs() < 1e-6 && d.dy[2].abs() < 1e-6,
            "{d:?}"
        );
        // Under perspective both pixels of a quad share the quad's difference.
        let mut data = vertex(-1.0, -1.0, 1.0, 0.0);
        data.extend(vertex(1.0, -1.0, 2.0, 1.0));
        data.extend(vertex(-1.0, 1.0, 1.0, 0.0));
        let at = |x| sample_at(&data, [64, 64], x, 62).unwrap().texcoord_derivatives[0];
        assert_eq!(at(30), at(31));
        assert_ne!(at(30), at(32));
    }

    #[test]
    fn pixels_outside_every_triangle_have_no_sample() {
        let mut data = vertex(-1.0, -1.0, 1.0, 0.0);
        data.extend(vertex(0.0, -1.0, 1.0, 1.0));
        data.extend(vertex(-1.0, 0.0, 1.0, 0.0));
        assert!(sample_at(&data, [8, 8], 7, 0).is_none());
        assert!(sample_at(&data, [8, 8], 0, 7).is_some());
    }

    #[test]
    fn rasterize_agrees_with_sample_at() {
        let mut data = vertex(-1.0, -1.0, 1.0, 0.0);
        data.extend(vertex(1.0, -1.0, 2.0, 1.0));
        data.extend(vertex(-1.0, 1.0, 1.0, 0.0));
        let all = rasterize(&data, [16, 16]);
        for y in 0..16 {
            for x in 0..16 {
                let a = all[(y * 16 + x) as usize].map(|s| s.inputs.texcoords[0]);
                let b = sample_at(&data, [16, 16], x, y).map(|s| s.inputs.texcoords[0]);
                assert_eq!(a, b, "pixel ({x}, {y})");
            }
        }
    }

    #[test]
    fn bands_of_rows_are_the_rows_of_the_whole_target() {
        let mut data = vertex(-1.0, -1.0, 1.0, 0.0);
        data.extend(vertex(1.0, -1.0, 2.0, 1.0));
        data.extend(vertex(-1.0, 1.0, 1.0, 0.0));
        let all = rasterize(&data, [16, 12]);
        let options = RasterOptions::default();
        for band in [0..5, 5..12, 3..4, 11..40, 12..20] {
            let rows = rasterize_rows_with(&data, [16, 12], band.clone(), options);
            let (start, end) = (band.start.min(12) as usize, band.end.min(12) as usize);
            assert_eq!(rows, all[start * 16..end * 16], "rows {band:?}");
        }
    }

    #[test]
    fn one_pixel_of_a_huge_target_costs_one_pixel() {
        // 8192² would be 29 GB of samples rasterised whole; one pixel is one sample.
        let mut data = vertex(-1.0, -1.0, 1.0, 0.0);
        data.extend(vertex(1.0, -1.0, 2.0, 1.0));
        data.extend(vertex(-1.0, 1.0, 1.0, 0.0));
        let s = sample_at(&data, [8192, 8192], 1, 8190).expect("covered");
        assert!(s.inputs.texcoords[0][0] < 0.01);
        let band = rasterize_rows_with(&data, [8192, 8192], 8190..8191, RasterOptions::default());
        assert_eq!(band.len(), 8192);
        assert_eq!(band[1], Some(s));
    }

    #[test]
    fn integer_centres_sample_half_a_pixel_earlier_and_flat_takes_the_first_vertex() {
        // u runs 0..1 across 8 pixels: Vulkan's pixel 0 reads 1/16, Direct3D 9's 0.
        let mut data = vertex(-1.0, -1.0, 1.0, 0.0);
        data.extend(vertex(1.0, -1.0, 1.0, 1.0));
        data.extend(vertex(-1.0, 1.0, 1.0, 0.0));
        data[1].diffuse[0] = 0.0; // vertex 1's diffuse red
        let at = |centre, flat| {
            let options = RasterOptions { centre, flat };
            sample_at_with(&data, [8, 8], 1, 6, options).unwrap().inputs
        };
        let half = at(PixelCentre::HalfIntegers, false);
        let whole = at(PixelCentre::Integers, false);
        assert!((half.texcoords[0][0] - 1.5 / 8.0).abs() < 1e-5, "{half:?}");
        assert!((whole.texcoords[0][0] - 1.0 / 8.0).abs() < 1e-5, "{whole:?}");
        assert!(half.diffuse[0] < 1.0);
        assert_eq!(at(PixelCentre::HalfIntegers, true).diffuse, [1.0, 0.5, 0.25, 1.0]);
    }
}
