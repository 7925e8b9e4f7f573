//! The texture-stage model shared by every layer of texstage.
//!
//! - [`stage`]: Direct3D 7–9 texture-stage state (ops, arguments, per-stage
//!   values) with Direct3D's own numeric codes and defaults.
//! - [`setup`]: a whole stage setup — eight stages, render state, textures —
//!   plus where in its source file each value was written.
//! - [`tss`]: the `.tss` stage-setup parser (pasted Direct3D code and the
//!   native syntax), both producing one [`setup::StageSetup`].
//! - [`sampler`]: per-stage sampler state (addressing, filters, mipmaps).
//! - [`binding`]: what each stage has bound (kind, mip levels, sampler),
//!   built once when a scene is prepared.
//! - [`scene`]: TOML scene files (geometry, camera, light, textures);
//!   [`scene_texture`] is one texture entry (PNG path or inline texels).
//! - [`format`](mod@format): Direct3D texture formats and their decoding ([`dxt`]).
//! - [`post_cascade`]: the render state applied after the cascade
//!   (specular add, fog, alpha test, blending, colour write mask).
//! - [`vertices`]: a scene's explicit vertices (XYZRHW or clip/world space).
//! - [`host_vertex`]: [`HostVertex`], the one vertex layout every draw uploads;
//!   [`assembly`] turns a list or strip of them into triangles.
//! - [`render_target`]: what the target format does to the clear value and
//!   the render state.
//! - [`color`]: `D3DCOLOR` packing helpers.
//! - [`validate_device`]: ValidateDevice against a profile; [`multipass`]
//!   splits what a card cannot run in one pass, where blending allows;
//!   [`adapt`] converts what it cannot store (formats, sizes, framebuffer).
//! - [`profile`]: hardware profiles, one data file per period card, every
//!   field sourced or marked assumed.
//! - [`legacy`]: the Direct3D 5/6 states (TEXTUREMAPBLEND, source colour keys).
//!
//! Nothing here assumes float arithmetic for the combiner: colours are kept
//! as Direct3D kept them (`D3DCOLOR` words, 8-bit texels), so an integer
//! tier can consume the same model. This crate has no GPU dependency.
#![forbid(unsafe_code)]
// No panics on input: library code returns errors (the tests may unwrap).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic, clippy::unreachable)
)]

pub mod adapt;
pub mod assembly;
pub mod binding;
pub mod color;
pub mod cube;
pub mod diag;
#[cfg(test)]
mod doc_blocks;
pub mod dxt;
pub mod format;
pub mod fvf;
pub mod half;
pub mod host_vertex;
pub mod legacy;
pub mod multipass;
pub mod post_cascade;
pub mod profile;
pub mod render_target;
pub mod sampler;
pub mod scene;
pub mod scene_cube;
pub mod scene_texture;
pub mod setup;
pub mod stage;
pub mod texcoord;
pub mod texgen;
pub mod text_file;
pub mod texture;
pub mod tss;
pub mod validate_device;
pub mod vertices;

pub use binding::{Bindings, StageBinding, StageKinds, TextureKind};
pub use diag::{Diagnostic, Severity, SourceLocation};
pub use host_vertex::{HostVertex, VertexSlot};
pub use setup::{RenderState, StageSetup};
pub use stage::{Arg, ArgSource, ResultTarget, Stage, TextureOp, MAX_STAGES};
pub use texture::TextureImage;
