//! The shader generator: a stage setup in, minimal GLSL and SPIR-V out.
//!
//! [`compile`] is a pure function (naga-style): it derives the canonical
//! [`ShaderKey`] (only what the setup really uses), writes GLSL that calls
//! the tier's helper library from `shaders/`, and compiles both stages with
//! glslang. Nothing a setup does not use is declared: a one-stage setup gets
//! a one-stage shader with at most one sampler.
//!
//! The generated code is tier-agnostic: it names registers and calls
//! `ts_<op>()`; the tier picks the helper library that implements them, so
//! an integer tier can supply integer versions of the same functions.
#![forbid(unsafe_code)]

pub mod capture;
pub mod glsl;
pub mod interface;
pub mod key;
pub mod post;
pub mod report;
pub mod spirv;

use std::time::Instant;

pub use glsl::GeneratedGlsl;
pub use interface::{SamplerSlot, ShaderInterface, UniformSlot, VertexInput};
pub use key::{ShaderKey, Tier};
pub use post::PostKey;
pub use report::{dropped_state, modelled_stages, spirv_instruction_count, Dropped};
use texstage_model::{StageSetup, MAX_STAGES};

/// The generator's version, part of any persisted cache key.
pub const GENERATOR_VERSION: &str = concat!("texstage-shadergen ", env!("CARGO_PKG_VERSION"));

/// Why a shader could not be generated or compiled.
#[derive(Debug, thiserror::Error)]
pub enum GenError {
    /// The setup uses something this generator does not emit yet.
    #[error("stage {stage} {state}: {what} is not supported by the shader generator yet")]
    Unsupported {
        /// The stage.
        stage: u8,
        /// The state that selects it (`COLOROP` or `ALPHAOP`).
        state: &'static str,
        /// What is unsupported.
        what: &'static str,
    },
    /// A stage's TEXCOORDINDEX names a coordinate set that does not exist.
    #[error("stage {stage}: TEXCOORDINDEX {index} is out of range (0..=7)")]
    TexCoordIndex {
        /// The stage.
        stage: u8,
        /// The index written.
        index: u32,
    },
    /// glslang could not be initialised.
    #[error("the glslang compiler could not be initialised")]
    CompilerUnavailable,
    /// glslang rejected generated code: a generator bug.
    #[error("glslang rejected the generated {stage:?} shader (a texstage bug, please report): {log}")]
    Glslang {
        /// Which stage.
        stage: spirv::Stage,
        /// glslang's log.
        log: String,
    },
}

impl GenError {
    /// The stage state the error is about, to locate it in the user's file.
    pub fn state(&self) -> Option<texstage_model::setup::StateRef> {
        use texstage_model::setup::StateRef;
        match *self {
            GenError::Unsupported { stage, state, .. } => Some(StateRef::stage(stage.into(), state)),
            GenError::TexCoordIndex { stage, .. } => Some(StateRef::stage(stage.into(), "TEXCOORDINDEX")),
            _ => None,
        }
    }
}

/// Options for [`compile`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// The precision tier.
    pub tier: Tier,
}

/// A compiled shader pair.
#[derive(Debug, Clone)]
pub struct CompiledShader {
    /// The canonical key it was generated from.
    pub key: ShaderKey,
    /// The GLSL sources and interface.
    pub glsl: GeneratedGlsl,
    /// Vertex SPIR-V.
    pub vertex_spirv: Vec<u32>,
    /// Fragment SPIR-V.
    pub fragment_spirv: Vec<u32>,
    /// Milliseconds spent in glslang for both stages.
    pub compile_ms: f64,
}

/// Checks the setup for values no shader can express.
pub fn validate(setup: &StageSetup) -> Result<(), GenError> {
    for (n, s) in setup.stages.iter().enumerate().take(setup.active_stage_count()) {
        if s.texcoord_index as usize >= MAX_STAGES {
            return Err(GenError::TexCoordIndex {
                stage: n as u8,
                index: s.texcoord_index,
            });
        }
    }
    Ok(())
}

/// Derives the key, generates GLSL and compiles it. `bound[n]` says whether
/// stage n has a texture.
pub fn compile(
    setup: &StageSetup,
    bound: &[bool; MAX_STAGES],
    options: &Options,
) -> Result<CompiledShader, GenError> {
    validate(setup)?;
    let key = ShaderKey::new(setup, bound, options.tier);
    compile_key(key)
}

/// Generates and compiles the shader for an already derived key.
pub fn compile_key(key: ShaderKey) -> Result<CompiledShader, GenError> {
    let glsl = glsl::generate(&key)?;
    let start = Instant::now();
    let vertex_spirv = spirv::compile_glsl(spirv::Stage::Vertex, &glsl.vertex)?;
    let fragment_spirv = spirv::compile_glsl(spirv::Stage::Fragment, &glsl.fragment)?;
    let compile_ms = start.elapsed().as_secs_f64() * 1e3;
    Ok(CompiledShader {
        key,
        glsl,
        vertex_spirv,
        fragment_spirv,
        compile_ms,
    })
}
