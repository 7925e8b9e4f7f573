//! The vertex format a setup declares with `SetFVF` (a `D3DFVF_*` word),
//! decoded into what texstage's vertices carry.
//!
//! Bits (d3d9types.h, MSDN "D3DFVF"): position `D3DFVF_XYZ` 0x002,
//! `D3DFVF_XYZRHW` 0x004, `D3DFVF_XYZB1..5` 0x006–0x00E, `D3DFVF_XYZW`
//! 0x4002 (mask 0x400E); `D3DFVF_NORMAL` 0x010, `D3DFVF_PSIZE` 0x020,
//! `D3DFVF_DIFFUSE` 0x040, `D3DFVF_SPECULAR` 0x080; the set count
//! `D3DFVF_TEX0..8` in bits 8–11; and per set n two size bits at
//! 16 + 2n: `D3DFVF_TEXCOORDSIZE2(n)` = 0 (the default), `SIZE3` = 1,
//! `SIZE4` = 2, `SIZE1` = 3.
//!
//! Applying a format to a scene's vertices: what the vertices give but the
//! format omits is dropped, and what the format omits reads as Direct3D's
//! default (diffuse opaque white, specular 0, see [`crate::vertices`]);
//! each declared set keeps the format's number of components and gets
//! Direct3D's values for the rest ([`crate::texcoord::complete`]).

/// The position a vertex format declares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FvfPosition {
    /// `D3DFVF_XYZ` (or XYZB1..5, blend weights ignored): transformed by the pipeline.
    Xyz,
    /// `D3DFVF_XYZW`: homogeneous, transformed by the pipeline.
    Xyzw,
    /// `D3DFVF_XYZRHW`: pre-transformed screen position.
    Xyzrhw,
}

/// A decoded `D3DFVF_*` word.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct VertexFormat {
    /// The word as written.
    pub code: u32,
    /// The position.
    pub position: FvfPosition,
    /// `D3DFVF_NORMAL` (carried, not used by the stages).
    pub normal: bool,
    /// `D3DFVF_DIFFUSE`.
    pub diffuse: bool,
    /// `D3DFVF_SPECULAR`.
    pub specular: bool,
    /// Texture-coordinate sets, `D3DFVF_TEX0..8`.
    pub tex_count: u8,
    /// Components of each set (1–4), from `D3DFVF_TEXCOORDSIZEn`.
    pub tex_sizes: [u8; 8],
}

/// Named `D3DFVF_*` constants (d3d9types.h).
pub const FVF_NAMES: &[(&str, u32)] = &[
    ("D3DFVF_XYZ", 0x002),
    ("D3DFVF_XYZRHW", 0x004),
    ("D3DFVF_XYZB1", 0x006),
    ("D3DFVF_XYZB2", 0x008),
    ("D3DFVF_XYZB3", 0x00a),
    ("D3DFVF_XYZB4", 0x00c),
    ("D3DFVF_XYZB5", 0x00e),
    ("D3DFVF_XYZW", 0x4002),
    ("D3DFVF_NORMAL", 0x010),
    ("D3DFVF_PSIZE", 0x020),
    ("D3DFVF_DIFFUSE", 0x040),
    ("D3DFVF_SPECULAR", 0x080),
    ("D3DFVF_TEX0", 0x000),
    ("D3DFVF_TEX1", 0x100),
    ("D3DFVF_TEX2", 0x200),
    ("D3DFVF_TEX3", 0x300),
    ("D3DFVF_TEX4", 0x400),
    ("D3DFVF_TEX5", 0x500),
    ("D3DFVF_TEX6", 0x600),
    ("D3DFVF_TEX7", 0x700),
    ("D3DFVF_TEX8", 0x800),
    ("D3DFVF_LASTBETA_UBYTE4", 0x1000),
    ("D3DFVF_LASTBETA_D3DCOLOR", 0x8000),
];

/// `D3DFVF_TEXCOORDSIZE{size}(set)`.
pub fn texcoord_size_bits(size: u8, set: u32) -> Option<u32> {
    let code = match size {
        1 => 3,
        2 => 0,
        3 => 1,
        4 => 2,
        _ => return None,
    };
    (set < 8).then(|| code << (set * 2 + 16))
}

impl VertexFormat {
    /// Decodes a `D3DFVF_*` word; the error says what is wrong with it.
    pub fn decode(code: u32) -> Result<Self, String> {
        let position = match code & 0x400e {
            0x002 | 0x006 | 0x008 | 0x00a | 0x00c | 0x00e => FvfPosition::Xyz,
            0x4002 => FvfPosition::Xyzw,
            0x004 => FvfPosition::Xyzrhw,
            0 => return Err(format!("FVF 0x{code:x} declares no position")),
            p => return Err(format!("FVF 0x{code:x} has an invalid position field 0x{p:x}")),
        };
        let tex_count = ((code >> 8) & 0xf) as u8;
        if tex_count > 8 {
            return Err(format!(
                "FVF 0x{code:x} declares {tex_count} texture-coordinate sets (at most 8)"
            ));
        }
        let tex_sizes = std::array::from_fn(|n| match (code >> (16 + 2 * n)) & 3 {
            0 => 2,
            1 => 3,
            2 => 4,
            _ => 1,
        });
        let known = 0x400e | 0x010 | 0x020 | 0x040 | 0x080 | 0xf00 | 0x1000 | 0x8000 | 0xffff_0000;
        if code & !known != 0 {
            return Err(format!("FVF 0x{code:x} has unknown bits 0x{:x}", code & !known));
        }
        Ok(Self {
            code,
            position,
            normal: code & 0x010 != 0,
            diffuse: code & 0x040 != 0,
            specular: code & 0x080 != 0,
            tex_count,
            tex_sizes,
        })
    }

    /// True for `D3DFVF_XYZRHW`.
    pub fn is_pretransformed(&self) -> bool {
        self.position == FvfPosition::Xyzrhw
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_the_sdk_formats() {
        let f = VertexFormat::decode(0x004 | 0x040 | 0x100).unwrap();
        assert_eq!(f.position, FvfPosition::Xyzrhw);
        assert!(f.diffuse && !f.specular && !f.normal);
        assert_eq!((f.tex_count, f.tex_sizes[0]), (1, 2));
        let sizes = texcoord_size_bits(3, 0).unwrap() | texcoord_size_bits(1, 1).unwrap();
        let f = VertexFormat::decode(0x002 | 0x010 | 0x200 | sizes).unwrap();
        assert_eq!((f.position, f.normal), (FvfPosition::Xyz, true));
        assert_eq!(&f.tex_sizes[..3], &[3, 1, 2]);
        // D3DFVF_TEXCOORDSIZE4(7) = 2 << 30.
        assert_eq!(texcoord_size_bits(4, 7), Some(0x8000_0000));
        assert_eq!(VertexFormat::decode(0x4002).unwrap().position, FvfPosition::Xyzw);
        assert!(VertexFormat::decode(0x100).is_err());
        assert!(VertexFormat::decode(0x002 | 0x900).is_err());
        assert!(VertexFormat::decode(0x002 | 0x2000).is_err());
    }
}
