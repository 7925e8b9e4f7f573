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
    /// `"tangent"` (right: the surface's frame as drawn) or `"world"` (the
    /// lecture's rotation problem: the vector computed for the object at
    /// rest and not updated as it turns, so it matches the tangent-space
    /// normal map at `rotate_deg = [0, 0, 0]` and no longer once the object
    /// turns).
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
    /// Transformed into the surface's tangent space as drawn.
    #[default]
    Tangent,
    /// Transformed into the tangent space of the object at rest, not
    /// updated as it turns.
    World,
}

/// `[animation]`: what turns from frame to frame besides the light (whose
/// `orbit` is the light's own). Frame k adds k × `spin_deg_per_frame` to
/// every geometry's `rotate_deg` (the scene's, each pass's and each
/// fallback's), and turns every bump stage's BUMPENVMAT by k ×
/// `bump_matrix_deg_per_frame` ([`Animation::turn_bump_matrix`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Animation {
    /// Degrees about x, y and z added to `rotate_deg` each frame.
    pub spin_deg_per_frame: [f32; 3],
    /// Degrees the bump matrix turns each frame.
    pub bump_matrix_deg_per_frame: f32,
}

impl Animation {
    /// True when something turns.
    pub fn is_animated(&self) -> bool {
        self.spin_deg_per_frame != [0.0; 3] || self.bump_matrix_deg_per_frame != 0.0
    }

    /// `rotate_deg` at frame `frame`, each angle reduced to one turn.
    pub fn rotate_at(&self, rotate_deg: [f32; 3], frame: u32) -> [f32; 3] {
        std::array::from_fn(|i| {
            (f64::from(rotate_deg[i]) + f64::from(frame) * f64::from(self.spin_deg_per_frame[i]))
                .rem_euclid(360.0) as f32
        })
    }

    /// The bump matrix's turn at frame `frame`, degrees in 0..360.
    pub fn bump_turn_at(&self, frame: u32) -> f32 {
        (f64::from(frame) * f64::from(self.bump_matrix_deg_per_frame)).rem_euclid(360.0) as f32
    }

    /// BUMPENVMAT `m` ([m00, m01, m10, m11]: du' = m00·du + m10·dv,
    /// dv' = m01·du + m11·dv, as Direct3D applies it) followed by a turn of
    /// `degrees` counter-clockwise in (u, v): R·M, so the displacement the
    /// matrix makes turns by `degrees` (as an application animating water
    /// would set it each frame).
    pub fn turn_bump_matrix(m: [f32; 4], degrees: f32) -> [f32; 4] {
        let (s, c) = degrees.to_radians().sin_cos();
        let [m00, m01, m10, m11] = m;
        // Columns (m00, m01) and (m10, m11) are the images of du and dv.
        [
            c * m00 - s * m01,
            s * m00 + c * m01,
            c * m10 - s * m11,
            s * m10 + c * m11,
        ]
    }
}
