//! The reference's own cube-map sampling: face selection, the face's
//! (s, t), and point or bilinear filtering inside the face.
//!
//! Face selection and the face coordinates follow the table of the Vulkan
//! specification, "Cube Map Face Selection and Transformations" (the major
//! axis picks the face; sc, tc, ma per face; s = (sc/|ma| + 1)/2,
//! t = (tc/|ma| + 1)/2). Direct3D 9's faces (`D3DCUBEMAP_FACES`, +X −X +Y
//! −Y +Z −Z) are Vulkan's layers 0–5 in the same order and with the same
//! orientation when each face is stored top row first: Kilgard's
//! normalisation-cube code (hardware-profiles.md, "Normalisation cube map
//! encoding") gives "+X: (1, −t, −s)", which is this table's +X row.
//!
//! A cube image here is the six faces stacked top to bottom in that order
//! (`width` = face size, `height` = 6 × face size), as
//! `texstage_model::cube::CubeTexture::stacked` builds it.
//!
//! Edges: Vulkan filters cube maps seamlessly (a bilinear footprint that
//! crosses a face edge reads the neighbouring face); Direct3D 9 cards
//! clamped inside the face. The reference clamps inside the face, so the
//! two agree except within half a texel of a face edge; tests and scenes
//! compare away from those texels (docs/scene-format.md, "Cube textures").
//! Only level 0 is sampled and the filter is MAGFILTER (cube stages are
//! expected to set MINFILTER = MAGFILTER and no MIPFILTER).

use texstage_model::texture::TextureImage;

use crate::texture::{Filter, SamplerState};

/// The face a direction selects (0 = +X … 5 = −Z) and its (s, t) in 0..1.
///
/// Ties between equal-magnitude axes are implementation-dependent in
/// Vulkan; the reference prefers x, then y, then z.
pub fn face_coords(dir: [f32; 3]) -> (usize, f32, f32) {
    let [rx, ry, rz] = dir;
    let (ax, ay, az) = (rx.abs(), ry.abs(), rz.abs());
    // (face, sc, tc, ma) from the Vulkan table.
    let (face, sc, tc, ma) = if ax >= ay && ax >= az {
        if rx >= 0.0 {
            (0, rz, -ry, ax)
        } else {
            (1, rz, -ry, ax)
        }
    } else if ay >= az {
        if ry >= 0.0 {
            (2, rx, rz, ay)
        } else {
            (3, rx, -rz, ay)
        }
    } else if rz >= 0.0 {
        (4, rx, -ry, az)
    } else {
        (5, -rx, -ry, az)
    };
    if ma == 0.0 {
        return (0, 0.5, 0.5);
    }
    (face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0))
}

/// Samples the stacked cube `image` in direction `dir` with `sampler`'s
/// MAGFILTER (see the module notes).
pub fn sample_cube(image: &TextureImage, sampler: &SamplerState, dir: [f32; 3]) -> [f32; 4] {
    let size = image.width;
    if size == 0 || image.height != 6 * size {
        return [0.0, 0.0, 0.0, 1.0];
    }
    let (face, s, t) = face_coords(dir);
    let fetch = |x: i64, y: i64| -> [f32; 4] {
        let clamp = |v: i64| v.clamp(0, i64::from(size) - 1) as u32;
        image
            .texel_f32(clamp(x), face as u32 * size + clamp(y))
            .unwrap_or([0.0; 4])
    };
    let n = f64::from(size);
    match sampler.mag_filter {
        Filter::Point => fetch(
            (f64::from(s) * n).floor() as i64,
            (f64::from(t) * n).floor() as i64,
        ),
        Filter::Linear => {
            let (x, y) = (f64::from(s) * n - 0.5, f64::from(t) * n - 0.5);
            let (x0, y0) = (x.floor(), y.floor());
            let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
            let (x0, y0) = (x0 as i64, y0 as i64);
            let (a, b, c, d) = (
                fetch(x0, y0),
                fetch(x0 + 1, y0),
                fetch(x0, y0 + 1),
                fetch(x0 + 1, y0 + 1),
            );
            std::array::from_fn(|k| {
                let top = a[k] + (b[k] - a[k]) * fx;
                let bottom = c[k] + (d[k] - c[k]) * fx;
                top + (bottom - top) * fy
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_directions_hit_face_centres() {
        // By hand from the Vulkan table: each axis is its face's centre.
        let faces = [
            [1.0, 0.0, 0.0],
            [-1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        ];
        for (i, d) in faces.iter().enumerate() {
            assert_eq!(face_coords(*d), (i, 0.5, 0.5), "{d:?}");
        }
    }

    #[test]
    fn face_orientation_follows_the_table() {
        // +X: sc = -rz, tc = -ry. (1, 0.5, 0.5): s = (-0.5 + 1)/2 = 0.25, t = 0.25.
        assert_eq!(face_coords([1.0, 0.5, 0.5]), (0, 0.25, 0.25));
        // -X: sc = +rz: s = 0.75, t = 0.25.
        assert_eq!(face_coords([-1.0, 0.5, 0.5]), (1, 0.75, 0.25));
        // +Y: sc = rx, tc = rz: (0.5, 1, 0.5) -> s = 0.75, t = 0.75.
        assert_eq!(face_coords([0.5, 1.0, 0.5]), (2, 0.75, 0.75));
        // -Y: tc = -rz -> t = 0.25.
        assert_eq!(face_coords([0.5, -1.0, 0.5]), (3, 0.75, 0.25));
        // +Z: sc = rx, tc = -ry: (0.5, 0.5, 1) -> s = 0.75, t = 0.25.
        assert_eq!(face_coords([0.5, 0.5, 1.0]), (4, 0.75, 0.25));
        // -Z: sc = -rx: s = 0.25.
        assert_eq!(face_coords([0.5, 0.5, -1.0]), (5, 0.25, 0.25));
        // The major axis wins whatever the length: (0.2, -3, 0.1) is -Y.
        assert_eq!(face_coords([0.2, -3.0, 0.1]).0, 3);
    }

    #[test]
    fn point_sampling_reads_the_selected_face() {
        // A 2x2-per-face cube whose face f has red = 40 f + texel index.
        let mut rgba8 = Vec::new();
        for f in 0..6u8 {
            for i in 0..4u8 {
                rgba8.extend([40 * f + i, 0, 0, 255]);
            }
        }
        let img = TextureImage {
            width: 2,
            height: 12,
            rgba8,
            rgba16f: Vec::new(),
        };
        let s = SamplerState::default();
        let red = |d| (sample_cube(&img, &s, d)[0] * 255.0).round() as u8;
        // -Z face, (s, t) = (0.25, 0.25): texel 0.
        assert_eq!(red([0.5, 0.5, -1.0]), 200);
        // +Y face, (0.75, 0.75): texel 3.
        assert_eq!(red([0.5, 1.0, 0.5]), 83);
    }
}
