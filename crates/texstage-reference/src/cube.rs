//! The reference's own cube-map sampling: face selection, the face's
//! (s, t), and point or bilinear filtering inside the face.
//!
//! Face selection and the face coordinates follow the table of the Vulkan
//! specification, "Cube Map Face Selection and Transformations" (the major
//! axis picks the face; sc, tc, ma per face; s = (sc/|ma| + 1)/2,
//! t = (tc/|ma| + 1)/2). Direct3D 9's faces (`D3DCUBEMAP_FACES`, +X −X +Y
//! −Y +Z −Z) are Vulkan's layers 0–5 in the same order and with the same
//! orientation when each face is stored top row first: Kilgard's
//! normalisation-cube code (appendix of his paper; docs/sources.md h.1,
//! "The normalisation cube map") gives "+X: (1, −t, −s)", which is this table's +X row.
//!
//! A cube image here is the six faces stacked top to bottom in that order
//! (`width` = face size, `height` = 6 × face size), as
//! `texstage_model::cube::CubeTexture::stacked` builds it.
//!
//! Edges: Vulkan filters cube maps seamlessly, and so does the reference:
//! a bilinear footprint texel beyond a face edge is read from the adjacent
//! face (Vulkan specification, "Cube Map Edge Handling": the texel's
//! direction re-selects the face), and beyond a corner it is the average of
//! the three texels at that corner. Direct3D 9 cards clamped inside each
//! face instead; texstage follows Vulkan (and Direct3D 10's seamless cube
//! filtering), documented in docs/scene-format.md, "Cube textures".
//!
//! Mip chains ([`sample_cube_levels`]): each level is six stacked faces
//! (`texstage_model::cube::cube_mip_levels`, every face box-filtered on its
//! own). The level of detail follows the Vulkan specification, "Cube Map
//! Derivative Transformations" (in "Cube Map Face Selection and
//! Transformations"): the screen-space derivatives of the direction give
//! those of the face coordinates through the major axis chosen for the
//! pixel,
//! ∂s_face/∂x = ½ · (|r_A| · ∂s_c/∂x − s_c · ∂|r_A|/∂x) / r_A²
//! (likewise t_face and ∂/∂y), and these are (u, v) derivatives of a
//! size×size image for "Scale Factor Operation, Level-of-Detail Operation"
//! ([`crate::lod`]). The spec writes ∂r_A; with r_A the signed major
//! component, |r_A|'s derivative is sign(r_A)·∂r_A, used here. Filter and
//! level blending are the 2D ones (`crate::lod::filter_levels`). This is
//! the spec's exact λ; lavapipe's, for LINEAR mips, is measured to be a
//! piecewise-linear log2 up to 0.043 lower (docs/scene-format.md, "Cube
//! textures"), which the GPU tests bound rather than model.

use texstage_model::texture::TextureImage;

use crate::texture::{Filter, SamplerState};

/// A cube direction as the float tiers sample it (docs/extremes.md, "Cube
/// directions"; the GPU's `ts_cube_dir` in shaders/texstage_fast.glsl): a
/// NaN or infinite component, or a major axis that is zero or not a normal
/// float, reads as +X (the face's centre); a denormal component reads 0
/// (Vulkan lets a driver flush denormals). Scaling a direction by a power
/// of two, as the GPU does beyond 2^±64, changes neither its face nor its
/// (s, t), so the reference needs no such step.
pub fn defined_direction(dir: [f32; 3]) -> [f32; 3] {
    const PLUS_X: [f32; 3] = [1.0, 0.0, 0.0];
    if dir.iter().any(|c| !c.is_finite()) {
        return PLUS_X;
    }
    let d = dir.map(|c| if c.abs() < f32::MIN_POSITIVE { 0.0 } else { c });
    if d.iter().all(|c| *c == 0.0) {
        return PLUS_X;
    }
    d
}

/// The face a direction selects (0 = +X … 5 = −Z) and its (s, t) in 0..1.
///
/// Ties between equal-magnitude axes are implementation-dependent in
/// Vulkan; the reference prefers x, then y, then z.
pub fn face_coords(dir: [f32; 3]) -> (usize, f32, f32) {
    let (face, sc, tc, ma) = face_selection(dir).apply(dir);
    if ma == 0.0 {
        return (0, 0.5, 0.5);
    }
    (face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0))
}

/// (face, s_c, t_c, |r_A|) of `dir` from the face table (x before y
/// before z on ties): the exact tier's fixed-point face position reads them.
pub(crate) fn face_axes(dir: [f32; 3]) -> (usize, f32, f32, f32) {
    face_selection(dir).apply(dir)
}

/// One row of the Vulkan face table: the face, and which components of
/// the direction (with which signs) are s_c, t_c and |r_A|.
#[derive(Debug, Clone, Copy)]
struct FaceRow {
    face: usize,
    /// (component, sign) of s_c, t_c and r_A.
    sc: (usize, f32),
    tc: (usize, f32),
    ma: (usize, f32),
}

impl FaceRow {
    /// (face, s_c, t_c, |r_A|) of `v` (a direction or, being linear, one
    /// of its derivatives).
    fn apply(self, v: [f32; 3]) -> (usize, f32, f32, f32) {
        let pick = |(i, sign): (usize, f32)| sign * v[i];
        (self.face, pick(self.sc), pick(self.tc), pick(self.ma))
    }
}

/// The face table row `dir`'s major axis selects.
fn face_selection(dir: [f32; 3]) -> FaceRow {
    let [rx, ry, rz] = dir;
    let (ax, ay, az) = (rx.abs(), ry.abs(), rz.abs());
    let row = |face, sc, tc, ma| FaceRow { face, sc, tc, ma };
    // (face, sc, tc, ma) from the Vulkan table; ma's sign makes it |r_A|.
    if ax >= ay && ax >= az {
        if rx >= 0.0 {
            row(0, (2, -1.0), (1, -1.0), (0, 1.0))
        } else {
            row(1, (2, 1.0), (1, -1.0), (0, -1.0))
        }
    } else if ay >= az {
        if ry >= 0.0 {
            row(2, (0, 1.0), (2, 1.0), (1, 1.0))
        } else {
            row(3, (0, 1.0), (2, -1.0), (1, -1.0))
        }
    } else if rz >= 0.0 {
        row(4, (0, 1.0), (1, -1.0), (2, 1.0))
    } else {
        row(5, (0, -1.0), (1, -1.0), (2, -1.0))
    }
}

/// Screen-space derivatives of a cube direction: (∂r/∂x, ∂r/∂y).
pub type DirectionDerivatives = ([f32; 3], [f32; 3]);

/// (∂s_face, ∂t_face) along one screen axis for direction `dir` with
/// derivative `d` (module notes: Vulkan "Cube Map Derivative
/// Transformations"). 0 for a zero direction.
pub fn face_derivatives(dir: [f32; 3], d: [f32; 3]) -> [f32; 2] {
    let row = face_selection(dir);
    let (_, sc, tc, ma) = row.apply(dir);
    let (_, dsc, dtc, dma) = row.apply(d);
    let (sc, tc, ma, dsc, dtc, dma) = (
        f64::from(sc),
        f64::from(tc),
        f64::from(ma),
        f64::from(dsc),
        f64::from(dtc),
        f64::from(dma),
    );
    if ma == 0.0 {
        return [0.0; 2];
    }
    let ma2 = ma * ma;
    [
        (0.5 * (ma * dsc - sc * dma) / ma2) as f32,
        (0.5 * (ma * dtc - tc * dma) / ma2) as f32,
    ]
}

/// Samples the cube chain `levels` (level 0 first, each six stacked
/// faces) in direction `dir`; with `derivatives` the level of detail and
/// filter follow the module notes, without them level 0 with MAGFILTER.
pub fn sample_cube_levels(
    levels: &[TextureImage],
    sampler: &SamplerState,
    dir: [f32; 3],
    derivatives: Option<&DirectionDerivatives>,
) -> [f32; 4] {
    let Some(base) = levels.first() else {
        return [0.0, 0.0, 0.0, 1.0];
    };
    let dir = defined_direction(dir);
    let lambda = derivatives.map(|(dx, dy)| {
        let (fx, fy) = (face_derivatives(dir, *dx), face_derivatives(dir, *dy));
        let d = crate::lod::Derivatives {
            dx: [fx[0], fx[1], 0.0, 0.0],
            dy: [fy[0], fy[1], 0.0, 0.0],
        };
        crate::lod::lod(sampler, &d, base.width, base.width, levels.len())
    });
    let last = levels.len() - 1;
    crate::lod::filter_levels(sampler, lambda, last, |level, filter| {
        sample_face_filtered(&levels[level.min(last)], filter, dir)
    })
}

/// Samples the stacked cube `image` in direction `dir` with `sampler`'s
/// MAGFILTER (see the module notes): level 0 of [`sample_cube_levels`]
/// without derivatives.
pub fn sample_cube(image: &TextureImage, sampler: &SamplerState, dir: [f32; 3]) -> [f32; 4] {
    sample_face_filtered(image, sampler.mag_filter, dir)
}

/// One level (six stacked faces) sampled in direction `dir` with `filter`.
fn sample_face_filtered(image: &TextureImage, filter: Filter, dir: [f32; 3]) -> [f32; 4] {
    let size = image.width;
    if size == 0 || image.height != 6 * size {
        return [0.0, 0.0, 0.0, 1.0];
    }
    let (face, s, t) = face_coords(dir);
    let fetch = |x: i64, y: i64| seamless_texel(image, size, face, x, y);
    let n = f64::from(size);
    match filter {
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

/// Texel (x, y) of `face`, where x or y may be one texel outside the face:
/// then the texel of the adjacent face that the texel centre's direction
/// selects; outside in both, the average of the three corner texels.
fn seamless_texel(image: &TextureImage, size: u32, face: usize, x: i64, y: i64) -> [f32; 4] {
    let n = i64::from(size);
    let inside = |v: i64| (0..n).contains(&v);
    let read = |f: usize, x: i64, y: i64| {
        image
            .texel_f32(
                x.clamp(0, n - 1) as u32,
                f as u32 * size + y.clamp(0, n - 1) as u32,
            )
            .unwrap_or([0.0; 4])
    };
    let across = |x: i64, y: i64| {
        // The texel centre as face coordinates in -1..1 (beyond ±1 outside).
        let sc = 2.0 * (x as f32 + 0.5) / size as f32 - 1.0;
        let tc = 2.0 * (y as f32 + 0.5) / size as f32 - 1.0;
        let (f, s, t) = face_coords(direction(face, sc, tc));
        let texel = |c: f32| ((c * size as f32).floor() as i64).clamp(0, n - 1);
        read(f, texel(s), texel(t))
    };
    match (inside(x), inside(y)) {
        (true, true) => read(face, x, y),
        (false, true) | (true, false) => across(x, y),
        (false, false) => {
            let (cx, cy) = (x.clamp(0, n - 1), y.clamp(0, n - 1));
            let (a, b, c) = (read(face, cx, cy), across(x, cy), across(cx, y));
            std::array::from_fn(|k| (a[k] + b[k] + c[k]) / 3.0)
        }
    }
}

/// The direction through face coordinates (sc, tc) of `face`: the face
/// table solved for (rx, ry, rz) with |ma| = 1. The model's normalisation
/// cube generator has its own copy (`texstage_model::cube::face_direction`)
/// on purpose: the oracle does not borrow the table it checks.
fn direction(face: usize, sc: f32, tc: f32) -> [f32; 3] {
    match face {
        0 => [1.0, -tc, -sc],
        1 => [-1.0, -tc, sc],
        2 => [sc, 1.0, tc],
        3 => [sc, -1.0, -tc],
        4 => [sc, -tc, 1.0],
        _ => [-sc, -tc, -1.0],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 2×2 faces stacked; face f, texel i holds red 40 f + i.
    fn numbered_cube() -> TextureImage {
        let mut rgba8 = Vec::new();
        for f in 0..6u8 {
            for i in 0..4u8 {
                rgba8.extend([40 * f + i, 0, 0, 255]);
            }
        }
        TextureImage {
            width: 2,
            height: 12,
            rgba8,
            rgba16f: Vec::new(),
        }
    }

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
    fn texels_beyond_an_edge_come_from_the_adjacent_face() {
        let img = numbered_cube();
        let red = |face, x, y| (seamless_texel(&img, 2, face, x, y)[0] * 255.0).round() as u8;
        // Right of +X (sc > 1: z < 0 wins) is -Z's left column (sc' = -rx < 0):
        // +X texel (2, 0) -> -Z texel (0, 0) = 200.
        assert_eq!(red(0, 2, 0), 200);
        // Above +Z (tc < -1: y > 0 wins) is +Y's bottom row (tc' = rz > 0):
        // +Z texel (1, -1) -> +Y texel (1, 1) = 83.
        assert_eq!(red(4, 1, -1), 83);
        // A corner averages three texels: +Z (-1, -1) -> +Z (0, 0) = 160,
        // -X beyond x (texel (1, 0) = 41), +Y beyond y (+Y (0, 1) = 82).
        assert_eq!(red(4, -1, -1), ((160.0 + 41.0 + 82.0) / 3.0f32).round() as u8);
    }

    #[test]
    fn point_sampling_reads_the_selected_face() {
        let img = numbered_cube();
        let s = SamplerState::default();
        let red = |d| (sample_cube(&img, &s, d)[0] * 255.0).round() as u8;
        // -Z face, (s, t) = (0.25, 0.25): texel 0.
        assert_eq!(red([0.5, 0.5, -1.0]), 200);
        // +Y face, (0.75, 0.75): texel 3.
        assert_eq!(red([0.5, 1.0, 0.5]), 83);
    }

    #[test]
    fn face_derivatives_follow_the_quotient_rule() {
        // +Z: s_c = rx, t_c = -ry, r_A = rz. At (0.5, 0, 1):
        // moving along x: ∂s = ½ (1·1 − 0.5·0)/1 = 0.5, ∂t = 0;
        // moving along z: ∂s = ½ (1·0 − 0.5·1)/1 = −0.25.
        assert_eq!(face_derivatives([0.5, 0.0, 1.0], [1.0, 0.0, 0.0]), [0.5, 0.0]);
        assert_eq!(face_derivatives([0.5, 0.0, 1.0], [0.0, 0.0, 1.0]), [-0.25, 0.0]);
        // -X (r_A = rx < 0, |r_A| = -rx; s_c = rz, t_c = -ry): at (-2, 1, 0.5),
        // moving along x by +1 shrinks |r_A|: ∂s = ½ (2·0 − 0.5·(−1))/4 = 1/16,
        // ∂t = ½ (2·0 − (−1)·(−1))/4 = −1/8. A finite difference agrees.
        let (dir, d) = ([-2.0f32, 1.0, 0.5], [1.0f32, 0.0, 0.0]);
        assert_eq!(face_derivatives(dir, d), [0.0625, -0.125]);
        let h = 1e-3f32;
        let (_, s0, t0) = face_coords(dir);
        let (_, s1, t1) = face_coords([dir[0] + h, dir[1], dir[2]]);
        assert!(((s1 - s0) / h - 0.0625).abs() < 1e-3 && ((t1 - t0) / h + 0.125).abs() < 1e-3);
    }

    #[test]
    fn mipmapped_cubes_pick_the_level_of_the_face_footprint() {
        // 4x4 faces red, 2x2 green, 1x1 blue (all faces alike).
        let level = |size: u32, c: [u8; 4]| TextureImage::solid(size, 6 * size, c);
        let chain = [
            level(4, [255, 0, 0, 255]),
            level(2, [0, 255, 0, 255]),
            level(1, [0, 0, 255, 255]),
        ];
        let s = SamplerState {
            mip_filter: crate::texture::MipFilter::Point,
            ..SamplerState::default()
        };
        // +Z centre: ∂s/∂x = ½ ∂rx; a step of 1 in rx per pixel is 0.5 face
        // = 2 texels per pixel: λ = 1, green; 0.25 per pixel: λ = -1, red.
        let at = |step: f32| {
            let d = ([step, 0.0, 0.0], [0.0, step, 0.0]);
            sample_cube_levels(&chain, &s, [0.0, 0.0, 1.0], Some(&d))
        };
        assert_eq!(at(1.0), [0.0, 1.0, 0.0, 1.0]);
        assert_eq!(at(0.25), [1.0, 0.0, 0.0, 1.0]);
        assert_eq!(at(8.0), [0.0, 0.0, 1.0, 1.0]);
        assert_eq!(
            sample_cube_levels(&chain, &s, [0.0, 0.0, 1.0], None),
            [1.0, 0.0, 0.0, 1.0]
        );
    }
}
