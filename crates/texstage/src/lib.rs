//! texstage: Direct3D 7–9 fixed-function texture stages, compiled to SPIR-V
//! and drawn through Vulkan (lavapipe by default).
//!
//! This crate is the glue the `texstage` binary and the GPU tests share:
//! [`geometry`] builds a scene's generated quads, [`vertices`] its explicit
//! vertices and the setup's vertex format, [`textures`] loads its PNGs,
//! [`render`] runs key → shader → pipeline → draw with in-memory caches,
//! [`pipeline_state`] maps blending and the colour write mask to Vulkan,
//! [`samplers`] maps each stage binding to Vulkan texture data.
#![forbid(unsafe_code)]

pub mod accuracy;
pub mod cache;
pub mod capture;
pub mod geometry;
pub mod pipeline_state;
pub mod raster;
pub mod render;
pub mod samplers;
pub mod texgen;
pub mod textures;
pub mod vertices;

pub use render::{prepare, PreparedSetup, RenderError, Rendered, Renderer};
