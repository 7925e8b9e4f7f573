//! GPU tests (lavapipe is enough). Every test creates its own
//! `Context` with `ValidationMode::Required` and fails if the validation
//! canary recorded anything. Deliberate validation errors live in the
//! separate `canary` test binary so they cannot leak into these.

#[path = "../common/mod.rs"]
mod common;

mod device;
mod draw;
mod invalid;
mod levels;
mod pipeline_cache;
mod samplers;
