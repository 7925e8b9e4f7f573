//! Golden images: `NAME.png` beside `NAME.toml`, whose tags say what made
//! it (the device, driver and version; none for an exact-tier golden,
//! whose image is the same on every conformant driver) and its hash, which
//! a check compares before it decodes the PNG.
//!
//! Goldens are written only by [`Golden::write`], which `texstage check
//! --bless` calls for the entries that differ; nothing else touches the
//! golden folder.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// What made a golden, as its `.toml` records it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoldenTags {
    /// `fnv1a64:` and 16 hex digits of the RGBA8 bytes (after the size).
    pub hash: String,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The tier it was drawn at.
    pub tier: String,
    /// The exact tier's goldens hold for any conformant driver: no device tag.
    pub driver_independent: bool,
    /// `deviceName` (absent for exact-tier goldens).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub device: Option<String>,
    /// `driverName` and `driverInfo` (absent for exact-tier goldens).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub driver: Option<String>,
    /// The device's Vulkan version (absent for exact-tier goldens).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub api_version: Option<String>,
}

/// A golden image read back.
#[derive(Debug, Clone, PartialEq)]
pub struct Golden {
    /// Its tags.
    pub tags: GoldenTags,
    /// RGBA8 pixels, rows top first.
    pub rgba8: Vec<u8>,
}

/// A golden that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum GoldenError {
    /// No golden yet: a failure, never written without `--bless`.
    #[error("{path}: no golden image; run `texstage check --bless {name}` to make one, after looking at the render")]
    Missing {
        /// The PNG that is missing.
        path: PathBuf,
        /// The entry's name.
        name: String,
    },
    /// The PNG or its tags cannot be read.
    #[error("{path}: the golden is unreadable ({message}); restore it from version control or re-bless it")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The golden's size is not the entry's.
    #[error("{path}: the golden is {found_w}x{found_h}, the check draws {want_w}x{want_h}; re-bless it or fix the manifest's size")]
    WrongSize {
        /// The PNG.
        path: PathBuf,
        /// Its width.
        found_w: u32,
        /// Its height.
        found_h: u32,
        /// The entry's width.
        want_w: u32,
        /// The entry's height.
        want_h: u32,
    },
    /// Writing failed.
    #[error("{path}: cannot write the golden: {message}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
}

/// FNV-1a (64-bit) of the size and the bytes: a stable hash (unlike
/// `std`'s, which may change between Rust releases) for the tags.
pub fn image_hash(width: u32, height: u32, rgba8: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in width
        .to_le_bytes()
        .iter()
        .chain(&height.to_le_bytes())
        .chain(rgba8)
    {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

/// The PNG and tag paths of entry `name` under `dir`.
pub fn paths(dir: &Path, name: &str) -> (PathBuf, PathBuf) {
    let base = dir.join(name);
    (base.with_extension("png"), base.with_extension("toml"))
}

impl Golden {
    /// The tags of `name` under `dir` alone (the hash a check compares
    /// first), `None` when there are none.
    pub fn read_tags(dir: &Path, name: &str) -> Result<Option<GoldenTags>, GoldenError> {
        let (png, toml_path) = paths(dir, name);
        if !toml_path.exists() {
            if png.exists() {
                return Err(GoldenError::Corrupt {
                    path: toml_path,
                    message: "the tags file beside the PNG is missing".into(),
                });
            }
            return Ok(None);
        }
        let text = std::fs::read_to_string(&toml_path).map_err(|e| GoldenError::Corrupt {
            path: toml_path.clone(),
            message: e.to_string(),
        })?;
        toml::from_str(&text).map(Some).map_err(|e| GoldenError::Corrupt {
            path: toml_path,
            message: e.to_string(),
        })
    }

    /// Reads the golden of `name` under `dir`, checking it is `size`.
    pub fn read(dir: &Path, name: &str, size: [u32; 2]) -> Result<Self, GoldenError> {
        let (png, _) = paths(dir, name);
        let tags = Self::read_tags(dir, name)?.ok_or_else(|| GoldenError::Missing {
            path: png.clone(),
            name: name.to_string(),
        })?;
        let image = image::open(&png).map_err(|e| GoldenError::Corrupt {
            path: png.clone(),
            message: e.to_string(),
        })?;
        let rgba = image.to_rgba8();
        let (w, h) = rgba.dimensions();
        if [w, h] != size || [tags.width, tags.height] != size {
            return Err(GoldenError::WrongSize {
                path: png,
                found_w: w,
                found_h: h,
                want_w: size[0],
                want_h: size[1],
            });
        }
        Ok(Self {
            tags,
            rgba8: rgba.into_raw(),
        })
    }

    /// Writes `rgba8` as the golden of `name` under `dir` with `tags`
    /// (creating folders).
    pub fn write(dir: &Path, name: &str, tags: &GoldenTags, rgba8: &[u8]) -> Result<(), GoldenError> {
        let (png, toml_path) = paths(dir, name);
        let fail = |path: &Path, message: String| GoldenError::Write {
            path: path.to_path_buf(),
            message,
        };
        if let Some(parent) = png.parent() {
            std::fs::create_dir_all(parent).map_err(|e| fail(parent, e.to_string()))?;
        }
        // Through a flushed temporary file: a failed bless leaves the old golden whole.
        crate::output::write_png(
            &png,
            tags.width,
            tags.height,
            rgba8,
            crate::textures::PngChannels::Rgba,
            crate::output::Replace::Allowed,
        )
        .map_err(|e| fail(&png, e.to_string()))?;
        let text = toml::to_string(tags).map_err(|e| fail(&toml_path, e.to_string()))?;
        let header = "# Written by `texstage check --bless`: what made the golden image beside it.\n";
        crate::output::write_atomic(
            &toml_path,
            format!("{header}{text}").as_bytes(),
            crate::output::Replace::Allowed,
        )
        .map_err(|e| fail(&toml_path, e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tags(w: u32, h: u32, px: &[u8]) -> GoldenTags {
        GoldenTags {
            hash: image_hash(w, h, px),
            width: w,
            height: h,
            tier: "fast".into(),
            driver_independent: false,
            device: Some("test".into()),
            driver: None,
            api_version: None,
        }
    }

    #[test]
    fn a_golden_round_trips_and_bad_ones_are_clear_errors() {
        let dir = tempfile::tempdir().unwrap();
        let px: Vec<u8> = (0..4 * 4 * 4).map(|i| i as u8).collect();
        Golden::write(dir.path(), "s/a", &tags(4, 4, &px), &px).unwrap();
        let g = Golden::read(dir.path(), "s/a", [4, 4]).unwrap();
        assert_eq!(g.rgba8, px);
        assert_eq!(g.tags.hash, image_hash(4, 4, &px));
        // Wrong size.
        let e = Golden::read(dir.path(), "s/a", [8, 4]).unwrap_err().to_string();
        assert!(e.contains("is 4x4, the check draws 8x4"), "{e}");
        // Missing.
        let e = Golden::read(dir.path(), "s/b", [4, 4]).unwrap_err().to_string();
        assert!(e.contains("no golden image") && e.contains("--bless s/b"), "{e}");
        // Truncated PNG.
        let (png, _) = paths(dir.path(), "s/a");
        let bytes = std::fs::read(&png).unwrap();
        std::fs::write(&png, &bytes[..bytes.len() / 2]).unwrap();
        let e = Golden::read(dir.path(), "s/a", [4, 4]).unwrap_err().to_string();
        assert!(e.contains("unreadable"), "{e}");
        // Hashes differ for one changed byte and for a different size.
        let mut other = px.clone();
        other[5] ^= 1;
        assert_ne!(image_hash(4, 4, &px), image_hash(4, 4, &other));
        assert_ne!(image_hash(4, 4, &px), image_hash(8, 2, &px));
    }
}
