//! The checked camera and light of a scene (`[camera]`, `[light]`).

use serde::Deserialize;

/// A perspective camera (right-handed, y up), every component finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: [f32; 3],
    /// Point looked at (default the origin).
    pub target: [f32; 3],
    /// Up vector (default +y).
    pub up: [f32; 3],
    /// Vertical field of view in degrees, 1..=179 (default 45).
    pub fov_y_deg: f32,
}

/// The scene's one light: a point light, a directional one, or neither
/// (the light straight overhead); never both.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Light {
    /// A point light's world position.
    pub position: Option<[f32; 3]>,
    /// A directional light: the direction towards the light.
    pub direction: Option<[f32; 3]>,
    /// Store the encoded tangent-space light vector in TEXTUREFACTOR.
    pub tfactor: bool,
    /// The space the light vector is expressed in before it is encoded:
    /// `"tangent"` (right) or `"world"` (the lecture's rotation problem: the
    /// vector no longer matches a tangent-space normal map once the object turns).
    pub space: LightSpace,
    /// `orbit`: the light turned about an axis through the world origin by
    /// a fixed angle each animation frame ([`Light::at_frame`]).
    pub orbit: Option<Orbit>,
}

/// `[light] orbit = { axis, degrees_per_frame }`: frame k turns the
/// light's position (about the world origin) or direction by
/// k × `degrees_per_frame` about `axis`, right-handed (counter-clockwise
/// looking down the axis towards the origin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// The axis, unit length.
    pub axis: [f32; 3],
    /// Degrees a frame, finite.
    pub degrees_per_frame: f32,
}

impl Orbit {
    /// `v` turned by `degrees` about the axis (Rodrigues' rotation formula).
    pub fn rotate(&self, v: [f32; 3], degrees: f32) -> [f32; 3] {
        let (s, c) = degrees.to_radians().sin_cos();
        let k = self.axis;
        let dot = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
        let cross = [
            k[1] * v[2] - k[2] * v[1],
            k[2] * v[0] - k[0] * v[2],
            k[0] * v[1] - k[1] * v[0],
        ];
        std::array::from_fn(|i| v[i] * c + cross[i] * s + k[i] * dot * (1.0 - c))
    }
}

impl Light {
    /// The light at animation frame `frame` (itself at frame 0, or without `orbit`).
    pub fn at_frame(&self, frame: u32) -> Light {
        let Some(o) = self.orbit else { return *self };
        if frame == 0 {
            return *self;
        }
        // The angle reduced to one turn first, so a late frame keeps f32 precision.
        let degrees = (f64::from(frame) * f64::from(o.degrees_per_frame)).rem_euclid(360.0) as f32;
        Light {
            position: self.position.map(|p| o.rotate(p, degrees)),
            direction: self.direction.map(|d| o.rotate(d, degrees)),
            ..*self
        }
    }
}

/// See [`Light::space`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LightSpace {
    /// Transformed into the surface's tangent space.
    #[default]
    Tangent,
    /// Left in world space.
    World,
}
