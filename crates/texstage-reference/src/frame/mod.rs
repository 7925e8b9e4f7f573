//! The whole CPU side of a frame, as the reference draws it, so the
//! accuracy comparison, `texstage trace` and any later arithmetic tier
//! share one walk:
//!
//! 1. [`draw`]: a pass's vertices with texgen done per vertex on the CPU
//!    ([`reference_vertices`]), and the setup that reads them
//!    ([`ReferenceDraw`]).
//! 2. [`raster`]: the CPU rasteriser: each pixel's interpolated inputs
//!    and coordinate derivatives ([`Sample`]). A GPU capture of the same
//!    interpolants produces the same type.
//! 3. [`walk`]: every pass at one pixel ([`Frame::walk_pixel`]): the
//!    cascade, the post-cascade, blending into what the earlier passes
//!    stored and the store into the target format's bits.

pub mod draw;
pub mod raster;
pub mod walk;

pub use draw::{reference_vertices, ReferenceDraw};
pub use raster::{
    rasterize, rasterize_rows_with, rasterize_with, sample_at, sample_at_with, RasterOptions, Sample,
};
pub use walk::{Frame, PassInput, PassStep, PixelWalk};
