//! What the end-to-end CLI tests share: running the built binary and a
//! scratch directory under the target directory.

#![allow(dead_code)]

use std::process::{Command, Output};

/// `texstage ARGS`, without backtraces in its errors.
pub fn texstage(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_texstage"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("run texstage")
}

/// A shipped scene file (`scenes/NAME`) as a command-line argument.
pub fn scene(name: &str) -> String {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
        .display()
        .to_string()
}

/// The process's stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The process's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh scratch directory under the target directory, named after the
/// test and removed when the guard drops.
pub fn scratch(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(name)
        .tempdir_in(env!("CARGO_TARGET_TMPDIR"))
        .expect("create scratch dir")
}
