//! The Vulkan layer of texstage: instance, device, pipelines, one
//! offscreen draw with readback. The only crate in the workspace with
//! `unsafe`; no `ash::vk` type appears in its public API.
//!
//! ## Shape
//! - [`Context::new`] loads `libvulkan` at run time, creates the instance
//!   (optionally with `VK_LAYER_KHRONOS_validation` and a debug messenger
//!   feeding [`take_validation_messages`]), picks a device and opens it.
//! - [`Context::create_pipeline`] reflects both SPIR-V modules, checks them
//!   against the requested layout, and builds a [`Pipeline`] through the
//!   context's one `VkPipelineCache` (seeded from
//!   [`ContextDesc::pipeline_cache`] when its header matches the device;
//!   [`Context::pipeline_cache_data`] reads it back for the next run).
//! - [`Context::draw`] validates [`DrawInputs`], uploads, renders into a
//!   target of the pipeline's [`TargetFormat`] (UNORM, or the
//!   `R8G8B8A8_UINT` levels target whose shader may read the target as it
//!   was before the draw) `frames` times and returns the last image as
//!   [`RenderOutput`] (rows top to bottom, clip-space y = -1 at the top).
//! - [`WindowTarget`] (only for a context made with a
//!   [`ContextDesc::presentation`]) shows such an output in a window:
//!   surface and swapchain, a copy into the acquired image, present.
//!
//! ## Safety model
//! Each `unsafe {}` block wraps a single Vulkan call and carries a
//! `// SAFETY:` comment. Resource wrappers hold an `Arc` of the device's
//! shared state and destroy themselves in `Drop`; this is sound because
//! every submission is fence-waited before its resources can be dropped.
//! Inputs are validated before any call (`validate.rs`), and the shaders'
//! declared interface must match the pipeline layout (`spirv.rs`). What
//! remains trusted is that the SPIR-V is well formed (the validation layer
//! checks that when enabled).
//!
//! ## Modules
//! `instance` (loader, instance, messenger), `adapter` (physical devices,
//! [`DeviceInfo`]), `device` (logical device, queue, memory types),
//! `context`, `buffer`, `image` (images, samplers, framebuffers),
//! `descriptor`, `pipeline`, `pipeline_cache` (header check, create, read
//! back), `command` (pools, fences, submits), `draw`,
//! `debug` (canary, object names), `spirv` (reflection), `validate`,
//! `surface` (presentation extensions, `VkSurfaceKHR`), `swapchain`
//! (swapchain, copy in, read back, present),
//! `conv` (enum maps), `types` (public value types), `error`.

#![warn(missing_docs, trivial_casts)]
// No panics on input: library code returns errors (the tests may unwrap).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic, clippy::unreachable)
)]

mod adapter;
mod buffer;
mod command;
mod context;
mod conv;
mod debug;
mod descriptor;
mod device;
mod draw;
mod error;
mod image;
mod instance;
mod pipeline;
mod pipeline_cache;
pub mod software_sampling;
mod spirv;
mod surface;
mod swapchain;
mod target;
mod types;
mod validate;

pub use adapter::{enumerate_devices, DeviceInfo, DeviceLimits};
pub use context::Context;
pub use debug::take_validation_messages;
pub use error::{Result, VkError};
pub use pipeline::Pipeline;
pub use pipeline_cache::PipelineCacheStatus;
pub use surface::{Presentation, WindowHandles};
pub use swapchain::{PresentFrame, Presented, WindowTarget};
pub use types::{
    AddressMode, BlendFactor, BlendOp, BlendState, BorderColor, ClearColor, ContextDesc, DrawInputs, Filter,
    MipmapMode, PipelineDesc, RenderOutput, TargetFormat, TexelFormat, TextureData, Topology, ValidationMode,
    VertexAttribute,
};

#[cfg(test)]
mod tests {
    /// `Context` and `Pipeline` may be shared across threads (the queue is
    /// behind a mutex; everything else is immutable after creation).
    #[test]
    fn context_and_pipeline_are_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<crate::Context>();
        check::<crate::Pipeline>();
        check::<crate::VkError>();
    }
}
