//! GPU tests on the real device (lavapipe in CI) with the Vulkan validation
//! layer required. Every test goes through [`harness::with_renderer`] (or,
//! to open its own renderers, [`harness::with_gpu`]), which serialises GPU
//! work and fails the test on any validation message (wgpu's validation
//! canary).

mod batches;
mod bump_filter;
mod cards;
mod constant_inputs;
mod cube;
mod cube_mips;
mod disk_cache;
mod dither;
mod error_paths;
mod exact;
mod extremes;
mod formats;
mod harness;
mod meshes;
mod passes;
mod period;
mod post_cascade;
mod random_setups;
mod readme_images;
mod render_target;
mod samplers;
mod scene_reference;
mod scenes;
mod semantics;
mod shader_cache;
mod sweep;
mod texcoords;
mod texgen;
mod textured;
mod tiers;
mod uber;
mod uber_random;
mod unbound;
mod vertices;
