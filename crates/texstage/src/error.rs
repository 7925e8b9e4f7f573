//! Why a render failed: one error for every step from the scene file to
//! the pixels, each located in the file that caused it where it can be.

use texstage_model::tss::TssError;
use texstage_shadergen::GenError;
use texstage_vk as vk;

use crate::textures::TextureError;

/// Why a render failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The scene file.
    #[error(transparent)]
    Scene(#[from] texstage_model::scene::SceneError),
    /// The stage-setup file.
    #[error(transparent)]
    Setup(#[from] TssError),
    /// A texture.
    #[error(transparent)]
    Texture(#[from] TextureError),
    /// Shader generation; `file` is `path:line:col` where the setup wrote the state.
    #[error("{file}: error: {error}")]
    Shader {
        /// The setup file, with the location of the offending state when known.
        file: String,
        /// The generator's error.
        error: GenError,
    },
    /// A stage's sampler state the device cannot honour; `file` is
    /// `path:line:col` where the setup wrote the state, when it did.
    #[error("{file}: error: {error}\n  help: {}", error.help)]
    Sampler {
        /// The setup file, with the location of the offending state when known.
        file: String,
        /// What the device lacks.
        error: crate::samplers::SamplerError,
    },
    /// The scene's vertices and the setup's `SetFVF` disagree; `file` is
    /// `path:line:col` of the `SetFVF` call when the setup made one.
    #[error("{file}: error: {error}\n  help: {}", error.help)]
    Geometry {
        /// The setup (or scene) file, located where it can be.
        file: String,
        /// What disagrees.
        error: crate::vertices::FormatMismatch,
    },
    /// `render_passes` was given no pass to draw.
    #[error("nothing to draw: no pass was given (prepare the scene with texstage::render::prepare_passes)")]
    NoPasses,
    /// A texture's source colour key cannot be read in its format; `file`
    /// is `path:line:col` of the `SetColorKey` that set it, when known.
    #[error("{file}: error: stage {stage}'s colour key: {error}\n  help: write the key as a texel of the texture's format (0x00ff00ff in X8R8G8B8, 0xf81f in R5G6B5), each channel's low value at most its high value; colour keys apply to A8R8G8B8, X8R8G8B8, R5G6B5, X1R5G5B5, A1R5G5B5, A4R4G4B4, R3G3B2, A8, L8, A8L8 and A4L4 textures")]
    ColorKey {
        /// The setup file, located where it can be.
        file: String,
        /// The stage whose texture is keyed.
        stage: usize,
        /// What is wrong.
        error: texstage_model::legacy::ColorKeyError,
    },
    /// The Vulkan layer.
    #[error(transparent)]
    Vulkan(#[from] vk::VkError),
    /// The CPU reference could not evaluate a pixel.
    #[error(transparent)]
    Reference(#[from] texstage_reference::ReferenceError),
}
