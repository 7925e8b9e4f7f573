//! Writing what a user asked for without ever losing what was there: an
//! output path is checked before any work (a `.png` name, not a folder, not
//! an existing file unless replacing is allowed), and written through a
//! temporary file in the same folder that is flushed to disk and then
//! renamed into place — so a failure at any point (an encoder error, a
//! full disk, Ctrl-C) leaves the old file intact and no partial file, and
//! a file that appeared during a long render is not replaced without
//! `--force` (the final step is a no-clobber link).

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::textures::{png_pixels, PngChannels};

/// Whether an existing file may be replaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Replace {
    /// An existing file is an error (the default without `--force`).
    Never,
    /// An existing file is replaced atomically (`--force`).
    Allowed,
}

impl Replace {
    /// [`Replace::Allowed`] when `force`.
    pub fn from_force(force: bool) -> Self {
        if force {
            Replace::Allowed
        } else {
            Replace::Never
        }
    }
}

/// An output that cannot or must not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Not a `.png` name.
    #[error("{path}: texstage writes PNG images only; name the output *.png")]
    NotPng {
        /// The path given.
        path: PathBuf,
    },
    /// A folder.
    #[error("{path}: is a directory; give a file name ending in .png")]
    IsDirectory {
        /// The path given.
        path: PathBuf,
    },
    /// Exists, and replacing was not allowed.
    #[error("{path}: already exists; pass --force to replace it")]
    Exists {
        /// The path given.
        path: PathBuf,
    },
    /// The file system refused.
    #[error("{path}: cannot write ({source}); the previous file, if any, is unchanged")]
    Io {
        /// The path being written.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The PNG encoder refused.
    #[error("{path}: cannot encode the PNG ({message}); nothing was written")]
    Encode {
        /// The path being written.
        path: PathBuf,
        /// Why.
        message: String,
    },
}

/// Checks, before any work, that `path` can take a PNG: its name ends in
/// `.png` (any case), it is not a folder, and it does not exist unless
/// `replace` allows it.
pub fn check_png_output(path: &Path, replace: Replace) -> Result<(), OutputError> {
    if path.is_dir() {
        return Err(OutputError::IsDirectory {
            path: path.to_path_buf(),
        });
    }
    let png = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png {
        return Err(OutputError::NotPng {
            path: path.to_path_buf(),
        });
    }
    if replace == Replace::Never && path.exists() {
        return Err(OutputError::Exists {
            path: path.to_path_buf(),
        });
    }
    Ok(())
}

/// Writes `bytes` to `path` through a flushed temporary file in the same
/// folder (created if missing), renamed into place: replacing an existing
/// file only when `replace` allows it, checked at the rename itself.
pub fn write_atomic(path: &Path, bytes: &[u8], replace: Replace) -> Result<(), OutputError> {
    let io = |source: std::io::Error| OutputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(io)?;
    let mut tmp = tempfile::Builder::new()
        .prefix(".texstage-")
        .suffix(".part")
        .tempfile_in(dir)
        .map_err(io)?;
    tmp.write_all(bytes).map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    match replace {
        Replace::Allowed => tmp.persist(path).map(drop).map_err(|e| io(e.error)),
        Replace::Never => tmp.persist_noclobber(path).map(drop).map_err(|e| {
            if e.error.kind() == std::io::ErrorKind::AlreadyExists {
                OutputError::Exists {
                    path: path.to_path_buf(),
                }
            } else {
                io(e.error)
            }
        }),
    }
}

/// `rgba8` (the channels `channels` keeps) encoded as a PNG in memory,
/// then [`write_atomic`].
pub fn write_png(
    path: &Path,
    width: u32,
    height: u32,
    rgba8: &[u8],
    channels: PngChannels,
    replace: Replace,
) -> Result<(), OutputError> {
    use image::ImageEncoder as _;
    let color = match channels {
        PngChannels::Rgb => image::ExtendedColorType::Rgb8,
        PngChannels::Rgba => image::ExtendedColorType::Rgba8,
    };
    // The encoder panics on a buffer of the wrong length: say so instead.
    let want = u64::from(width) * u64::from(height) * 4;
    if rgba8.len() as u64 != want || width == 0 || height == 0 {
        return Err(OutputError::Encode {
            path: path.to_path_buf(),
            message: format!("{width}x{height} needs {want} RGBA bytes, {} given", rgba8.len()),
        });
    }
    let mut encoded = Vec::new();
    image::codecs::png::PngEncoder::new(&mut encoded)
        .write_image(&png_pixels(rgba8, channels), width, height, color)
        .map_err(|e| OutputError::Encode {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    write_atomic(path, &encoded, replace)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_checked_before_work() {
        let dir = tempfile::tempdir().unwrap();
        let msg = |p: &Path, r| check_png_output(p, r).unwrap_err().to_string();
        assert!(msg(&dir.path().join("a.jpg"), Replace::Allowed).contains("PNG images only"));
        assert!(msg(&dir.path().join("noext"), Replace::Allowed).contains("PNG images only"));
        assert!(msg(dir.path(), Replace::Allowed).contains("is a directory"));
        let existing = dir.path().join("old.PNG");
        std::fs::write(&existing, b"old").unwrap();
        assert!(msg(&existing, Replace::Never).contains("--force"));
        check_png_output(&existing, Replace::Allowed).unwrap();
        check_png_output(&dir.path().join("new.png"), Replace::Never).unwrap();
    }

    #[test]
    fn a_file_that_appears_during_the_work_is_not_replaced_without_force() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out.png");
        check_png_output(&out, Replace::Never).unwrap();
        // ... a long render; meanwhile someone writes the file.
        std::fs::write(&out, b"theirs").unwrap();
        let e = write_png(&out, 1, 1, &[1, 2, 3, 255], PngChannels::Rgba, Replace::Never).unwrap_err();
        assert!(matches!(e, OutputError::Exists { .. }), "{e}");
        assert_eq!(std::fs::read(&out).unwrap(), b"theirs");
        // With --force it is replaced whole, and no temporary file stays behind.
        write_png(&out, 1, 1, &[1, 2, 3, 255], PngChannels::Rgba, Replace::Allowed).unwrap();
        assert_eq!(
            image::open(&out).unwrap().to_rgba8().into_raw(),
            vec![1, 2, 3, 255]
        );
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1);
    }

    #[test]
    fn a_failing_encode_leaves_the_old_file_intact() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out.png");
        std::fs::write(&out, b"old").unwrap();
        // Four pixels claimed, one given: the encoder refuses.
        let e = write_png(&out, 2, 2, &[0; 4], PngChannels::Rgba, Replace::Allowed).unwrap_err();
        assert!(matches!(e, OutputError::Encode { .. }), "{e}");
        assert_eq!(std::fs::read(&out).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
