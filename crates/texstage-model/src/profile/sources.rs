//! The source registry: every key a profile field may cite, with the
//! public document, driver or game source it stands for and its class of
//! evidence (`crates/texstage-model/profiles/sources.toml`).

use std::collections::BTreeMap;

use serde::Deserialize;

/// One source.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SourceEntry {
    /// The citation: a public URL, or a repository and file (and function).
    pub cite: String,
    /// The class of evidence: "driver source", "game source", "developer
    /// document", "press", "forum", "specification".
    pub class: String,
}

const REGISTRY: &str = include_str!("../../profiles/sources.toml");

/// Every source key with its entry.
///
/// # Panics
/// Never for the shipped registry, which the tests parse.
pub fn registry() -> BTreeMap<String, SourceEntry> {
    registry_parsed().clone()
}

/// The registry, parsed once per process (every profile parse checks its
/// keys against it).
// Built-in data compiled into the binary, not input: the tests parse it.
#[allow(clippy::panic)]
pub(super) fn registry_parsed() -> &'static BTreeMap<String, SourceEntry> {
    static PARSED: std::sync::OnceLock<BTreeMap<String, SourceEntry>> = std::sync::OnceLock::new();
    PARSED.get_or_init(|| toml::from_str(REGISTRY).unwrap_or_else(|e| panic!("profiles/sources.toml: {e}")))
}
