//! texstage: Direct3D 7–9 fixed-function texture stages, compiled to SPIR-V
//! and drawn through Vulkan (lavapipe by default).
//!
//! This crate is the glue the `texstage` binary and the GPU tests share:
//! [`geometry`] builds a scene's generated quads, [`vertices`] its explicit
//! vertices and the setup's vertex format, [`textures`] loads its PNGs,
//! [`prepare`](mod@prepare) loads a scene's passes and binds their textures once,
//! [`render`] runs key → shader ([`shader_cache`]) → pipeline → draw,
//! [`target`] and [`host_data`] are what a draw hands the device,
//! [`pipeline_state`] maps blending and the colour write mask to Vulkan,
//! [`samplers`] maps each stage binding to Vulkan texture data,
//! [`uber_state`] packs a key into the ubershader's block and binds its slots,
//! [`card`] draws a scene as a hardware profile would (technique, passes,
//! adapted textures), [`capture`] reads back the GPU's own interpolants, and [`accuracy`]
//! measures an image against the CPU reference's frame
//! (`texstage_reference::frame`), [`measure`] adds PSNR, the differing share
//! and heat maps for `texstage bench`; [`sheet`] lays several cards' renders of
//! one scene out side by side with heat maps of their differences.
#![forbid(unsafe_code)]
// No panics on input: library code returns errors (the tests may unwrap).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic, clippy::unreachable)
)]

pub mod accuracy;
pub mod apng;
pub mod cache;
pub mod capture;
pub mod card;
pub mod check;
pub mod error;
pub mod exact;
pub mod extremes;
pub mod geometry;
pub mod host_data;
pub mod lecture;
pub mod measure;
pub mod mesh;
pub mod output;
pub mod pipeline_state;
pub mod prepare;
pub mod render;
pub mod samplers;
pub mod shader_cache;
pub mod sheet;
pub mod target;
pub mod textures;
pub mod uber_state;
pub mod vertices;

pub use render::{prepare, DrawDesc, PreparedSetup, RenderError, Rendered, Renderer};
