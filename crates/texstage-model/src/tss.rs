//! The `.tss` stage-setup parser (stub: filled in by the parser work).

use std::path::Path;

use crate::diag::Diagnostic;
use crate::setup::StageSetup;

/// A `.tss` file could not be parsed.
#[derive(Debug, thiserror::Error)]
pub enum TssError {
    /// The file could not be read.
    #[error("{path}: cannot read stage setup: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file has an error at a location.
    #[error("{0}")]
    Syntax(Diagnostic),
}

/// Parses `.tss` text; `file` names it in diagnostics and is the base for texture paths.
pub fn parse_tss(_source: &str, _file: &Path) -> Result<StageSetup, TssError> {
    Ok(StageSetup::default())
}

/// Reads and parses a `.tss` file.
pub fn load_tss(path: &Path) -> Result<StageSetup, TssError> {
    let text = std::fs::read_to_string(path)
        .map_err(|source| TssError::Io { path: path.to_path_buf(), source })?;
    parse_tss(&text, path)
}
