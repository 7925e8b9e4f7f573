//! Texture-coordinate set sizes (`D3DFVF_TEXCOORDSIZE1..4`) and the values
//! Direct3D gives the components a vertex does not carry.
//!
//! Direct3D feeds a coordinate with fewer than four components to the
//! texture transform with a 1 right after the last given component and 0
//! beyond it: 1 component (u, 1, 0, 0), 2 components (u, v, 1, 0), 3
//! components (u, v, w, 1). That is why 2D texture translations sit in
//! `_31`/`_32`. Vulkan (and OpenGL) instead fill a short attribute with
//! (·, 0, 0, 1); Wine's `compute_texture_matrix` swaps matrix rows to
//! emulate Direct3D, DXVK moves the component (docs/sources.md
//! d.14). texstage's host vertex always carries four floats per set, so
//! the host writes Direct3D's values itself ([`complete`]) and no shader
//! change is needed.

use serde::Deserialize;

/// Components per coordinate set, sets 0..=7 (default 4: as written).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TexCoordSizes(pub [u8; 8]);

impl Default for TexCoordSizes {
    fn default() -> Self {
        Self([4; 8])
    }
}

impl<'de> Deserialize<'de> for TexCoordSizes {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Vec::<i64>::deserialize(d)?;
        if v.len() > 8 {
            return Err(serde::de::Error::custom(format!(
                "texcoord_sizes lists {} sets; Direct3D has 8 (0..=7)",
                v.len()
            )));
        }
        let mut sizes = [4u8; 8];
        for (slot, &n) in sizes.iter_mut().zip(&v) {
            *slot = match u8::try_from(n) {
                Ok(n @ 1..=4) => n,
                _ => {
                    return Err(serde::de::Error::custom(format!(
                        "a texture-coordinate set has 1 to 4 components, found {n}"
                    )))
                }
            };
        }
        Ok(Self(sizes))
    }
}

/// The four components Direct3D passes on for a set of `size` components
/// whose first `size` values are those of `c` (the rest of `c` is ignored).
pub fn complete(size: u8, c: [f32; 4]) -> [f32; 4] {
    let size = usize::from(size.clamp(1, 4));
    std::array::from_fn(|i| match i.cmp(&size) {
        std::cmp::Ordering::Less => c[i],
        std::cmp::Ordering::Equal => 1.0,
        std::cmp::Ordering::Greater => 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_components_follow_direct3d() {
        let c = [0.25, 0.5, 0.75, 2.0];
        assert_eq!(complete(1, c), [0.25, 1.0, 0.0, 0.0]);
        assert_eq!(complete(2, c), [0.25, 0.5, 1.0, 0.0]);
        assert_eq!(complete(3, c), [0.25, 0.5, 0.75, 1.0]);
        assert_eq!(complete(4, c), c);
    }

    #[derive(Deserialize)]
    struct T {
        s: TexCoordSizes,
    }

    #[test]
    fn sizes_parse_and_reject_bad_counts() {
        let t: T = toml::from_str("s = [2, 3]").expect("parses");
        assert_eq!(t.s.0, [2, 3, 4, 4, 4, 4, 4, 4]);
        for bad in ["s = [0]", "s = [5]", "s = [-1]", "s = [1,1,1,1,1,1,1,1,1]"] {
            assert!(toml::from_str::<T>(bad).is_err(), "{bad}");
        }
    }
}
