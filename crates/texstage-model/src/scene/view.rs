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
