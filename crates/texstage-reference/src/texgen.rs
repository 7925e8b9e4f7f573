//! The reference's own per-vertex texture-coordinate generation
//! (`D3DTSS_TCI_*`), from a vertex's camera-space position and normal.
//!
//! Direct3D 9, "Texture Coordinate Processing" / `D3DTSS_TCI`: the
//! generated coordinate has three components (x, y, z); as any
//! 3-component coordinate it enters the texture transform as
//! (x, y, z, 1) (texcoord.rs, Direct3D's missing components).
//!
//! - CAMERASPACENORMAL: the camera-space normal, as transformed
//!   (D3DRS_NORMALIZENORMALS defaults to FALSE, so not renormalised).
//! - CAMERASPACEPOSITION: the camera-space position.
//! - CAMERASPACEREFLECTIONVECTOR with D3DRS_LOCALVIEWER = TRUE (the
//!   default): R = 2(E·N)N − E, E the unit vector from the vertex to the
//!   eye at the camera-space origin, E = −normalize(P). Wine's
//!   fixed-function vertex shader writes the same as `reflect(normalize(P), N)`
//!   (I − 2(N·I)N with I = −E).
//!
//! Camera space is Direct3D's: x right, y up, z away from the eye
//! (left-handed); the host's geometry builds it (crates/texstage geometry.rs).

use texstage_model::texgen::TexGen;

/// The coordinate `mode` generates for a vertex at camera-space `position`
/// with camera-space `normal`; `None` for PASSTHRU and SPHEREMAP (the
/// vertex's own set is used).
pub fn generate(mode: TexGen, position: [f32; 3], normal: [f32; 3]) -> Option<[f32; 4]> {
    let [x, y, z] = match mode {
        TexGen::CameraSpaceNormal => normal,
        TexGen::CameraSpacePosition => position,
        TexGen::CameraSpaceReflectionVector => reflection(position, normal),
        TexGen::PassThru | TexGen::SphereMap => return None,
    };
    Some([x, y, z, 1.0])
}

fn reflection(p: [f32; 3], n: [f32; 3]) -> [f32; 3] {
    let len = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    if len == 0.0 {
        return [0.0; 3];
    }
    let e = p.map(|c| -c / len);
    let en = e[0] * n[0] + e[1] * n[1] + e[2] * n[2];
    std::array::from_fn(|i| 2.0 * en * n[i] - e[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_of_a_head_on_view_points_back_at_the_eye() {
        // Vertex straight ahead (0, 0, 2), normal towards the eye (0, 0, -1):
        // E = (0, 0, -1), E·N = 1, R = 2N - E = (0, 0, -1).
        let r = generate(
            TexGen::CameraSpaceReflectionVector,
            [0.0, 0.0, 2.0],
            [0.0, 0.0, -1.0],
        );
        assert_eq!(r, Some([0.0, 0.0, -1.0, 1.0]));
    }

    #[test]
    fn reflection_off_axis_mirrors_the_eye_vector() {
        // P = (1, 0, 1): E = (-1, 0, -1)/√2; N = (0, 0, -1): E·N = 1/√2;
        // R = 2(1/√2)(0,0,-1) - E = (1/√2, 0, -1/√2): the ray continues to +x.
        let r = generate(
            TexGen::CameraSpaceReflectionVector,
            [1.0, 0.0, 1.0],
            [0.0, 0.0, -1.0],
        )
        .unwrap();
        let h = std::f32::consts::FRAC_1_SQRT_2;
        assert!(
            (r[0] - h).abs() < 1e-6 && r[1].abs() < 1e-6 && (r[2] + h).abs() < 1e-6,
            "{r:?}"
        );
    }

    #[test]
    fn normal_and_position_pass_through_with_w_one() {
        let (p, n) = ([0.5, -0.25, 3.0], [0.0, 0.6, -0.8]);
        assert_eq!(
            generate(TexGen::CameraSpacePosition, p, n),
            Some([0.5, -0.25, 3.0, 1.0])
        );
        assert_eq!(
            generate(TexGen::CameraSpaceNormal, p, n),
            Some([0.0, 0.6, -0.8, 1.0])
        );
        assert_eq!(generate(TexGen::PassThru, p, n), None);
    }
}
