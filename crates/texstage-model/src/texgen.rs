//! Texture-coordinate generation: the high 16 bits of
//! `D3DTSS_TEXCOORDINDEX` (`D3DTSS_TCI_*`).
//!
//! Direct3D 9 ("Texture Coordinate Processing", `D3DTSS_TCI`): with a
//! texgen flag the stage ignores the vertex's coordinate set (the low bits
//! still name a set, which is unused) and takes a 3-component coordinate
//! computed per vertex in camera space: the vertex normal, the vertex
//! position, or the reflection of the eye vector about the normal. The
//! result goes through the stage's texture transform like any coordinate,
//! and is then interpolated (Direct3D texgen is per vertex).

/// A `D3DTSS_TCI_*` flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum TexGen {
    /// `D3DTSS_TCI_PASSTHRU` (0): the set's coordinates as the vertex gives them.
    #[default]
    PassThru,
    /// `D3DTSS_TCI_CAMERASPACENORMAL` (0x10000): the camera-space vertex normal.
    CameraSpaceNormal,
    /// `D3DTSS_TCI_CAMERASPACEPOSITION` (0x20000): the camera-space vertex position.
    CameraSpacePosition,
    /// `D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR` (0x30000): the camera-space
    /// reflection vector.
    CameraSpaceReflectionVector,
    /// `D3DTSS_TCI_SPHEREMAP` (0x40000): not modelled (the parser warns and
    /// keeps PASSTHRU).
    SphereMap,
}

impl TexGen {
    /// The flag for the high 16 bits of a TEXCOORDINDEX value (already masked).
    pub fn from_flags(flags: u32) -> Option<Self> {
        Some(match flags {
            0 => TexGen::PassThru,
            0x1_0000 => TexGen::CameraSpaceNormal,
            0x2_0000 => TexGen::CameraSpacePosition,
            0x3_0000 => TexGen::CameraSpaceReflectionVector,
            0x4_0000 => TexGen::SphereMap,
            _ => return None,
        })
    }

    /// The flag's name after `D3DTSS_TCI_`.
    pub fn d3d_name(self) -> &'static str {
        match self {
            TexGen::PassThru => "PASSTHRU",
            TexGen::CameraSpaceNormal => "CAMERASPACENORMAL",
            TexGen::CameraSpacePosition => "CAMERASPACEPOSITION",
            TexGen::CameraSpaceReflectionVector => "CAMERASPACEREFLECTIONVECTOR",
            TexGen::SphereMap => "SPHEREMAP",
        }
    }

    /// True for the three camera-space modes texstage generates.
    pub fn generates(self) -> bool {
        matches!(
            self,
            TexGen::CameraSpaceNormal | TexGen::CameraSpacePosition | TexGen::CameraSpaceReflectionVector
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_decode_as_d3d9types_defines_them() {
        assert_eq!(TexGen::from_flags(0), Some(TexGen::PassThru));
        assert_eq!(
            TexGen::from_flags(0x3_0000),
            Some(TexGen::CameraSpaceReflectionVector)
        );
        assert_eq!(TexGen::from_flags(0x5_0000), None);
        assert!(TexGen::CameraSpaceNormal.generates() && !TexGen::SphereMap.generates());
    }
}
