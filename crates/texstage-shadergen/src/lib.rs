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
// No panics on input: library code returns errors (the tests may unwrap).
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic, clippy::unreachable)
)]

mod assembly;
pub mod capture;
pub mod dither;
pub mod exact;
mod exact_gen;
mod exact_sample;
pub mod glsl;
pub mod interface;
pub mod key;
pub mod post;
pub mod quantized;
pub mod report;
pub mod spirv;
pub mod uber;

use std::time::Instant;

pub use dither::KeyDither;
pub use glsl::GeneratedGlsl;
pub use interface::{
    OutputKind, SamplerSlot, SamplerView, ShaderInput, ShaderInterface, UniformSlot, VertexInput,
};
pub use key::{ShaderKey, Tier, TierKind};
pub use post::PostKey;
pub use report::{dropped_state, modelled_stages, spirv_instruction_count, Dropped};
use texstage_model::{StageKinds, StageSetup, MAX_STAGES};
pub use uber::{ShaderKind, UberKey};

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
    /// The exact tier refuses what the setup asks for (docs/tiers.md,
    /// "exact": texgen in the shader, PROJECTED, mipmaps, MIN ≠ MAG,
    /// table fog): it has no exact integer model of it.
    #[error("{at}: the exact tier refuses {what}")]
    ExactRefused {
        /// The state that asks for it.
        at: texstage_model::setup::StateRef,
        /// What is refused, and why.
        what: &'static str,
    },
    /// glslang could not be initialised.
    #[error("the glslang compiler could not be initialised")]
    CompilerUnavailable,
    /// The ubershader cannot draw the setup ([`uber::UberKey::of`]).
    #[error("the ubershader cannot draw this setup: {what}")]
    Uber {
        /// What it cannot do.
        what: String,
    },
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
            GenError::ExactRefused { at, .. } => Some(at),
            _ => None,
        }
    }
}

/// Options for [`compile`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// The precision tier.
    pub tier: Tier,
    /// Specialised shaders or the ubershader ([`uber`]).
    pub kind: ShaderKind,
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

/// What a shader pair is generated from: what shader caches key it by.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum ShaderSource {
    /// The stage cascade of a canonical key ([`glsl::generate`]).
    Stages(ShaderKey),
    /// The interpolant-capture pair ([`capture::generate`]).
    Capture(capture::CaptureLayout),
    /// A tier's ubershader ([`uber::generate`]).
    Uber(UberKey),
}

impl From<ShaderKey> for ShaderSource {
    fn from(key: ShaderKey) -> Self {
        ShaderSource::Stages(key)
    }
}

impl std::fmt::Display for ShaderSource {
    /// The canonical text: the key's, or the capture layout's.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ShaderSource::Stages(key) => key.fmt(f),
            ShaderSource::Capture(layout) => layout.fmt(f),
            ShaderSource::Uber(key) => key.fmt(f),
        }
    }
}

impl ShaderSource {
    /// The GLSL pair and its interface.
    pub fn generate(&self) -> Result<GeneratedGlsl, GenError> {
        match self {
            ShaderSource::Stages(key) => glsl::generate(key),
            ShaderSource::Capture(layout) => Ok(capture::generate(layout)),
            ShaderSource::Uber(key) => uber::generate(key),
        }
    }

    /// The binding of the uniform block the pair reads, if any: the stage
    /// uniforms when the interface lists some, the capture selector and the
    /// ubershader's block always.
    pub fn uniform_binding(&self, glsl: &GeneratedGlsl) -> Option<u32> {
        match self {
            ShaderSource::Stages(_) => {
                (!glsl.interface.uniforms.is_empty()).then_some(interface::UNIFORM_BINDING)
            }
            ShaderSource::Capture(_) | ShaderSource::Uber(_) => Some(interface::UNIFORM_BINDING),
        }
    }
}

/// Both stages of `glsl` compiled by glslang, with the milliseconds it took.
pub fn compile_glsl_pair(glsl: &GeneratedGlsl) -> Result<(Vec<u32>, Vec<u32>, f64), GenError> {
    let start = Instant::now();
    let vertex_spirv = spirv::compile_glsl(spirv::Stage::Vertex, &glsl.vertex)?;
    let fragment_spirv = spirv::compile_glsl(spirv::Stage::Fragment, &glsl.fragment)?;
    Ok((vertex_spirv, fragment_spirv, start.elapsed().as_secs_f64() * 1e3))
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

/// Checks the setup, derives its key with `kinds[n]` bound to stage n
/// ([`ShaderKey::new`]): what every caller that keys a setup does.
pub fn key_of(setup: &StageSetup, kinds: &StageKinds, options: &Options) -> Result<ShaderKey, GenError> {
    validate(setup)?;
    Ok(ShaderKey::new(setup, kinds, options.tier))
}

/// Derives the key ([`key_of`]), generates GLSL and compiles it.
pub fn compile(
    setup: &StageSetup,
    kinds: &StageKinds,
    options: &Options,
) -> Result<CompiledShader, GenError> {
    compile_key(key_of(setup, kinds, options)?)
}

/// Generates and compiles the shader for an already derived key.
pub fn compile_key(key: ShaderKey) -> Result<CompiledShader, GenError> {
    let glsl = glsl::generate(&key)?;
    let (vertex_spirv, fragment_spirv, compile_ms) = compile_glsl_pair(&glsl)?;
    Ok(CompiledShader {
        key,
        glsl,
        vertex_spirv,
        fragment_spirv,
        compile_ms,
    })
}
