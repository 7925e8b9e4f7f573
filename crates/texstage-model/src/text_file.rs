//! Reading the text files a user names (stage setups, scenes, profiles,
//! check manifests) with their failures said plainly: only regular files
//! (a device such as `/dev/zero`, a pipe or a folder is refused before
//! reading), at most [`MAX_TEXT_FILE_BYTES`], and UTF-8 text, an invalid
//! byte reported with its line and column.

use std::io::Read as _;
use std::path::Path;

/// The largest setup, scene, profile or manifest file read: 4 MiB, 400
/// times the largest shipped one.
pub const MAX_TEXT_FILE_BYTES: u64 = 4 << 20;

/// The text of `path`, or an `io::Error` whose message says what is wrong
/// and what to do (the caller puts the path in front).
pub fn read(path: &Path) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind};
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let what = if meta.is_dir() {
            "a folder"
        } else {
            "not a regular file (a device or a pipe)"
        };
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("{what}; give a text file"),
        ));
    }
    let too_large = || {
        Error::new(
            ErrorKind::InvalidData,
            format!(
                "larger than {} MiB, the most texstage reads of a setup, scene, profile or manifest",
                MAX_TEXT_FILE_BYTES >> 20
            ),
        )
    };
    if meta.len() > MAX_TEXT_FILE_BYTES {
        return Err(too_large());
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // The file may grow while it is read: never take more than the limit.
    std::fs::File::open(path)?
        .take(MAX_TEXT_FILE_BYTES + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_TEXT_FILE_BYTES {
        return Err(too_large());
    }
    String::from_utf8(bytes).map_err(|e| {
        let bad = e.utf8_error().valid_up_to();
        let before = &e.as_bytes()[..bad];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let col = String::from_utf8_lossy(&before[line_start..]).chars().count() + 1;
        Error::new(
            ErrorKind::InvalidData,
            format!(
                "not UTF-8 text: byte 0x{:02x} at line {line}, column {col}; save the file as UTF-8",
                e.as_bytes()[bad]
            ),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_folders_large_and_non_utf8_files_are_refused_with_a_reason() {
        let dir = tempfile::tempdir().unwrap();
        let e = read(dir.path()).unwrap_err().to_string();
        assert!(e.contains("a folder"), "{e}");
        #[cfg(unix)]
        {
            let e = read(Path::new("/dev/zero")).unwrap_err().to_string();
            assert!(e.contains("not a regular file"), "{e}");
        }
        let big = dir.path().join("big.tss");
        std::fs::write(&big, vec![b' '; (MAX_TEXT_FILE_BYTES + 1) as usize]).unwrap();
        assert!(read(&big).unwrap_err().to_string().contains("larger than 4 MiB"));
        let bad = dir.path().join("bad.tss");
        std::fs::write(&bad, b"// ok\nSetTexture(0, \"caf\xe9.png\");\n").unwrap();
        let e = read(&bad).unwrap_err().to_string();
        assert!(e.contains("byte 0xe9 at line 2, column 19"), "{e}");
        let good = dir.path().join("good.tss");
        std::fs::write(&good, "stage 0 { color = texture }\n").unwrap();
        assert_eq!(read(&good).unwrap(), "stage 0 { color = texture }\n");
    }
}
