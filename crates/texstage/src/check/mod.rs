//! Render checks (`texstage check`): a manifest of scene × profile × tier ×
//! shader kind × size ([`manifest`]), each render compared with its golden
//! image under `ci/golden/` ([`golden`]) by the metric its tier calls for
//! ([`metric`]: exact → bit-identical, quantized → a per-channel integer
//! threshold and a count of pixels allowed over it, fast → FLIP's mean and
//! a percentile), and the reports a CI job keeps ([`report`]: a table,
//! JSON, JUnit XML, an HTML page with the images side by side).
//!
//! Everything here is pure (files in, files out); the command in
//! `src/cmd/check.rs` runs the entries on one renderer in one process.

pub mod golden;
pub mod manifest;
pub mod metric;
pub mod report;

pub use golden::{Golden, GoldenError, GoldenTags};
pub use manifest::{CheckEntry, Manifest, ManifestError};
pub use metric::{Metric, MetricOutcome};
