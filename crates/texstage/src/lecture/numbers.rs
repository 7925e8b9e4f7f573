//! The numbers behind the lecture's claims (`texstage numbers`), each
//! computed here from the CPU reference (`texstage_reference`) and the
//! geometry, never written down:
//!
//! - [`cube_face_error`]: how far a normalisation cube map of N² faces
//!   (Kilgard's, [`CubeTexture::normalization`], 8-bit) bends the vector
//!   it returns, over a grid of directions on all six faces, sampled by
//!   the reference's cube sampler with POINT and LINEAR filtering and read
//!   back as DOTPRODUCT3 reads a texel (2·t − 1 per component).
//! - [`light_vector_error`]: the lecture's "light vector in the diffuse
//!   colour shortens between vertices" against "renormalise it with a cube
//!   map", per pixel of a scene's mesh as the reference rasteriser
//!   interpolates it. The direction each is measured against is the
//!   interpolated unnormalised vector's (L − P in each vertex's tangent
//!   frame): exact on a flat quad, whose frame is constant; on a mesh both
//!   methods share the per-vertex frames, so that is what either could
//!   reach.
//! - [`image_difference`]: two scenes' CPU reference frames against each
//!   other, in 1/255 steps (the emboss ADD two-pass against ADDSIGNED
//!   one-pass).

use glam::Vec3;
use texstage_model::cube::{face_direction, CubeTexture};
use texstage_model::scene::Scene;
use texstage_reference::cube::sample_cube;
use texstage_reference::frame::rasterize;
use texstage_reference::{Filter, SamplerState};

use crate::accuracy::AccuracyError;
use crate::measure::ReferenceImage;
use crate::RenderError;

/// The most grid steps along a face's side that [`cube_face_error`]
/// samples: 2N steps (texel centres and edges) up to N = 128, then every
/// (2N/256)-th point, which still includes the face centre and corners.
pub const MAX_FACE_STEPS: u32 = 256;

/// How a normalisation cube map of one face size bends the light vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubeFaceError {
    /// Face edge in texels.
    pub size: u32,
    /// Directions sampled (all six faces).
    pub directions: usize,
    /// Largest angle between a direction and the POINT-sampled vector, degrees.
    pub point_max_deg: f64,
    /// Largest angle with LINEAR filtering, degrees.
    pub linear_max_deg: f64,
    /// Mean angle with LINEAR filtering, weighted by solid angle, degrees.
    pub linear_mean_deg: f64,
    /// Shortest LINEAR-filtered vector (bilinear blending of unit vectors
    /// shortens them between texel centres).
    pub linear_min_length: f64,
}

/// A texel as DOTPRODUCT3 reads it: 2·t − 1 per colour channel.
fn dot3_vector(texel: [f32; 4]) -> Vec3 {
    Vec3::new(texel[0], texel[1], texel[2]) * 2.0 - Vec3::ONE
}

/// The angle between `a` and the unit vector `b`, degrees (90° for a zero `a`).
fn angle_deg(a: Vec3, b: Vec3) -> f64 {
    let a = a.normalize_or_zero();
    if a == Vec3::ZERO {
        return 90.0;
    }
    f64::from(a.dot(b).clamp(-1.0, 1.0)).acos().to_degrees()
}

/// [`CubeFaceError`] for faces of `size`² texels.
pub fn cube_face_error(size: u32) -> CubeFaceError {
    let size = size.max(1);
    let cube = CubeTexture::normalization(size).stacked();
    let point = SamplerState {
        mag_filter: Filter::Point,
        min_filter: Filter::Point,
        ..SamplerState::default()
    };
    let linear = SamplerState {
        mag_filter: Filter::Linear,
        min_filter: Filter::Linear,
        ..SamplerState::default()
    };
    let steps = (2 * size).min(MAX_FACE_STEPS);
    let mut out = CubeFaceError {
        size,
        directions: 0,
        point_max_deg: 0.0,
        linear_max_deg: 0.0,
        linear_mean_deg: 0.0,
        linear_min_length: f64::INFINITY,
    };
    let (mut weighted, mut weights) = (0.0f64, 0.0f64);
    for face in 0..6 {
        for j in 0..=steps {
            for i in 0..=steps {
                let s = -1.0 + 2.0 * f64::from(i) / f64::from(steps);
                let t = -1.0 + 2.0 * f64::from(j) / f64::from(steps);
                let d = face_direction(face, s, t);
                let dir = Vec3::new(d[0] as f32, d[1] as f32, d[2] as f32).normalize();
                let p = dot3_vector(sample_cube(&cube, &point, dir.to_array()));
                let l = dot3_vector(sample_cube(&cube, &linear, dir.to_array()));
                out.point_max_deg = out.point_max_deg.max(angle_deg(p, dir));
                let linear_angle = angle_deg(l, dir);
                out.linear_max_deg = out.linear_max_deg.max(linear_angle);
                out.linear_min_length = out.linear_min_length.min(f64::from(l.length()));
                // Solid angle of a face-grid cell: (1 + s² + t²)^(−3/2).
                let w = (1.0 + s * s + t * t).powf(-1.5);
                weighted += w * linear_angle;
                weights += w;
                out.directions += 1;
            }
        }
    }
    out.linear_mean_deg = weighted / weights;
    out
}

/// Max and mean of a per-pixel quantity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MaxMean {
    /// Largest value.
    pub max: f64,
    /// Mean over the pixels.
    pub mean: f64,
}

impl MaxMean {
    fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Self::default();
        }
        Self {
            max: values.iter().copied().fold(0.0, f64::max),
            mean: values.iter().sum::<f64>() / values.len() as f64,
        }
    }
}

/// The per-pixel light vector of one scene's geometry, put in the diffuse
/// colour (encoded 0.5 + 0.5·L per vertex, interpolated) against a texture
/// coordinate looked up in a normalisation cube map.
#[derive(Debug, Clone, PartialEq)]
pub struct LightVectorError {
    /// Pixels covered.
    pub pixels: usize,
    /// Length error of the diffuse vector, 1 − |L| (it only shortens).
    pub diffuse_length: MaxMean,
    /// Angle error of the diffuse vector, degrees.
    pub diffuse_angle: MaxMean,
    /// Length error of the cube-map vector, |1 − |L||.
    pub cube_length: MaxMean,
    /// Angle error of the cube-map vector, degrees.
    pub cube_angle: MaxMean,
    /// The cube's face size.
    pub cube_size: u32,
    /// Per pixel (row-major), the diffuse vector's length (`None` where uncovered).
    pub diffuse_lengths: Vec<Option<f32>>,
    /// Per pixel, the cube-map vector's length.
    pub cube_lengths: Vec<Option<f32>>,
}

/// The coordinate set the light vector goes in for [`light_vector_error`]:
/// set 7, which no shipped scene reads.
const LIGHT_SET: u8 = 7;

/// [`LightVectorError`] for `scene`'s geometry, camera and light at the
/// scene's size, with a linear-filtered normalisation cube of
/// `cube_size`² faces.
pub fn light_vector_error(scene: &Scene, cube_size: u32) -> LightVectorError {
    let mut scene = scene.clone();
    scene.geometry.light_in_diffuse = true;
    scene.geometry.light_in_texcoord = Some(LIGHT_SET);
    scene.geometry.texcoord_sizes.0[usize::from(LIGHT_SET)] = 4;
    let vertices = crate::geometry::build(&scene);
    let samples = rasterize(&vertices, scene.size);
    let cube = CubeTexture::normalization(cube_size).stacked();
    let linear = SamplerState {
        mag_filter: Filter::Linear,
        min_filter: Filter::Linear,
        ..SamplerState::default()
    };
    let (mut dl, mut da, mut cl, mut ca) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut cube_lengths = Vec::with_capacity(samples.len());
    let diffuse_lengths = samples
        .iter()
        .map(|s| {
            cube_lengths.push(None);
            let s = s.as_ref()?;
            let t = s.inputs.texcoords[usize::from(LIGHT_SET)];
            let truth = Vec3::new(t[0], t[1], t[2]).normalize_or_zero();
            if truth == Vec3::ZERO {
                return None;
            }
            let d = dot3_vector(s.inputs.diffuse);
            let c = dot3_vector(sample_cube(&cube, &linear, truth.to_array()));
            dl.push(1.0 - f64::from(d.length()));
            da.push(angle_deg(d, truth));
            cl.push((1.0 - f64::from(c.length())).abs());
            ca.push(angle_deg(c, truth));
            if let Some(last) = cube_lengths.last_mut() {
                *last = Some(c.length());
            }
            Some(d.length())
        })
        .collect();
    LightVectorError {
        pixels: dl.len(),
        diffuse_length: MaxMean::of(&dl),
        diffuse_angle: MaxMean::of(&da),
        cube_length: MaxMean::of(&cl),
        cube_angle: MaxMean::of(&ca),
        cube_size,
        diffuse_lengths,
        cube_lengths,
    }
}

/// Two frames' difference in 1/255 steps over the pixels both compare.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepDifference {
    /// Pixels compared.
    pub pixels: usize,
    /// Largest per-channel (RGB) difference, steps.
    pub max: f64,
    /// Mean of each pixel's largest RGB difference, steps.
    pub mean: f64,
    /// Pixels whose 8-bit values (rounded) differ at all.
    pub differing: usize,
}

/// Why a frame could not be drawn by the reference.
#[derive(Debug, thiserror::Error)]
pub enum NumbersError {
    /// A scene's passes could not be prepared.
    #[error(transparent)]
    Prepare(#[from] RenderError),
    /// The reference could not draw a frame.
    #[error(transparent)]
    Reference(#[from] AccuracyError),
    /// The two scenes are not the same size.
    #[error("{a} is {a_size:?} and {b} is {b_size:?}: compare scenes of one size")]
    SizeMismatch {
        /// The first scene.
        a: String,
        /// Its size.
        a_size: [u32; 2],
        /// The second scene.
        b: String,
        /// Its size.
        b_size: [u32; 2],
    },
}

/// The CPU float reference's frame of `scene`, every pass as written.
pub fn reference_frame(scene: &Scene) -> Result<ReferenceImage, NumbersError> {
    let passes = crate::prepare::prepare_passes(scene)?;
    Ok(ReferenceImage::float_reference(scene, &passes)?)
}

/// The CPU reference frames of `a` and `b` against each other: pixel by
/// pixel the largest RGB difference, where both compare the pixel (covered,
/// not next to a triangle edge).
pub fn image_difference(a: &Scene, b: &Scene) -> Result<StepDifference, NumbersError> {
    if a.size != b.size {
        return Err(NumbersError::SizeMismatch {
            a: a.file.display().to_string(),
            a_size: a.size,
            b: b.file.display().to_string(),
            b_size: b.size,
        });
    }
    let (fa, fb) = (reference_frame(a)?, reference_frame(b)?);
    Ok(frame_difference(&fa, &fb))
}

/// [`image_difference`] of two reference frames of one size.
pub fn frame_difference(a: &ReferenceImage, b: &ReferenceImage) -> StepDifference {
    let mut out = StepDifference::default();
    let mut sum = 0.0;
    for (p, q) in a.values.iter().zip(&b.values) {
        let (Some(p), Some(q)) = (p, q) else { continue };
        let d = (0..3)
            .map(|c| (f64::from(p[c]) - f64::from(q[c])).abs() * 255.0)
            .fold(0.0, f64::max);
        let byte = |v: f32| (v * 255.0).round() as i32;
        if (0..3).any(|c| byte(p[c]) != byte(q[c])) {
            out.differing += 1;
        }
        out.max = out.max.max(d);
        sum += d;
        out.pixels += 1;
    }
    out.mean = sum / out.pixels.max(1) as f64;
    out
}
