//! Tests of the evaluator: hand-computed ops, the named semantics points,
//! and property tests. Shared fixture here.
//!
//! The fixture's registers are chosen as multiples of 0.1 / 0.2 so every
//! expected value can be computed by hand from docs/sources.md section b:
//! - DIFFUSE  D = (0.2, 0.4, 0.6, 0.8) (also CURRENT at stage 0)
//! - SPECULAR S = (0.1, 0.3, 0.5, 0.7)
//! - TEXTURE  T = bytes (204, 51, 255, 102) = (0.8, 0.2, 1.0, 0.4) on every stage
//! - TFACTOR  F = 0x99336600 = (0.2, 0.4, 0.0, 0.6)
//! - CONSTANT K = 0x33CC9966 = (0.8, 0.6, 0.4, 0.2) on every stage

mod exact_frame;
mod exact_ops;
mod exact_props;
mod exact_sample;
mod extremes;
mod legacy;
mod ops;
mod props;
mod quantized;
mod semantics;

use texstage_model::stage::Combiner;
use texstage_model::{Arg, ArgSource, StageSetup, TextureImage, TextureOp, MAX_STAGES};

use crate::evaluate::{evaluate_stages, StageTexture};
use crate::{FloatArith, PixelInputs, PixelResult, ReferenceError, SamplerState};

pub(crate) const D: [f32; 4] = [0.2, 0.4, 0.6, 0.8];
pub(crate) const S: [f32; 4] = [0.1, 0.3, 0.5, 0.7];
pub(crate) const T: [f32; 4] = [0.8, 0.2, 1.0, 0.4];
pub(crate) const T_BYTES: [u8; 4] = [204, 51, 255, 102];
pub(crate) const F: [f32; 4] = [0.2, 0.4, 0.0, 0.6];
pub(crate) const F_WORD: u32 = 0x9933_6600;
pub(crate) const K: [f32; 4] = [0.8, 0.6, 0.4, 0.2];
pub(crate) const K_WORD: u32 = 0x33CC_9966;

/// Sampler state with `filter` for MAG and MIN and `address` on both axes.
pub(crate) fn sampler(filter: crate::texture::Filter, address: crate::texture::Address) -> SamplerState {
    SamplerState {
        mag_filter: filter,
        min_filter: filter,
        address_u: address,
        address_v: address,
        ..SamplerState::default()
    }
}

/// A plain argument.
pub(crate) fn a(source: ArgSource) -> Arg {
    Arg::plain(source)
}

/// An argument with COMPLEMENT.
pub(crate) fn comp(source: ArgSource) -> Arg {
    Arg {
        complement: true,
        ..Arg::plain(source)
    }
}

/// An argument with ALPHAREPLICATE.
pub(crate) fn rep(source: ArgSource) -> Arg {
    Arg {
        alpha_replicate: true,
        ..Arg::plain(source)
    }
}

/// A combiner; `args` are ARG0, ARG1, ARG2.
pub(crate) fn op(op: TextureOp, args: [Arg; 3]) -> Combiner {
    Combiner { op, args }
}

/// A combiner reading only ARG1 and ARG2 (ARG0 left at CURRENT).
pub(crate) fn op12(o: TextureOp, a1: Arg, a2: Arg) -> Combiner {
    op(o, [a(ArgSource::Current), a1, a2])
}

/// SELECTARG1 of `source`.
pub(crate) fn select(source: ArgSource) -> Combiner {
    op12(TextureOp::SelectArg1, a(source), a(ArgSource::Current))
}

/// A setup, textures, samplers and inputs that tests adjust before `run`.
pub(crate) struct Fixture {
    pub setup: StageSetup,
    pub textures: [Option<TextureImage>; MAX_STAGES],
    pub samplers: [SamplerState; MAX_STAGES],
    pub inputs: PixelInputs,
}

impl Fixture {
    /// The registers above, every stage bound to a 1×1 texture T, Direct3D's
    /// default stage states otherwise.
    pub fn new() -> Self {
        let mut setup = StageSetup::default();
        setup.render.texture_factor = F_WORD;
        for s in &mut setup.stages {
            s.constant = K_WORD;
        }
        let inputs = PixelInputs {
            diffuse: D,
            specular: S,
            texcoords: [[0.5, 0.5, 0.0, 1.0]; MAX_STAGES],
            depth: 0.5,
        };
        Self {
            setup,
            textures: std::array::from_fn(|_| Some(TextureImage::solid(1, 1, T_BYTES))),
            samplers: [SamplerState::default(); MAX_STAGES],
            inputs,
        }
    }

    /// Sets stage `n`'s colour and alpha combiners.
    pub fn stage(&mut self, n: usize, color: Combiner, alpha: Combiner) -> &mut Self {
        self.setup.stages[n].color = color;
        self.setup.stages[n].alpha = alpha;
        self
    }

    pub fn try_run(&self) -> Result<PixelResult, ReferenceError> {
        evaluate_2d(&self.setup, &self.textures, &self.samplers, &self.inputs)
    }

    pub fn run(&self) -> PixelResult {
        match self.try_run() {
            Ok(r) => r,
            Err(e) => panic!("evaluation failed: {e}"),
        }
    }
}

/// Evaluates `setup` with one-level 2D `textures` sampled with `samplers`,
/// without derivatives.
pub(crate) fn evaluate_2d(
    setup: &StageSetup,
    textures: &[Option<TextureImage>; MAX_STAGES],
    samplers: &[SamplerState; MAX_STAGES],
    inputs: &PixelInputs,
) -> Result<PixelResult, ReferenceError> {
    let stages = std::array::from_fn(|n| {
        textures[n].as_ref().map(|image| StageTexture {
            levels: std::slice::from_ref(image),
            cube: false,
            sampler: samplers[n],
        })
    });
    evaluate_stages::<FloatArith>(setup, &stages, inputs, None, &crate::Precision::FLOAT)
}

/// Asserts `got` is within 1e-5 of `want`, lane by lane.
#[track_caller]
pub(crate) fn assert_close(got: [f32; 4], want: [f32; 4], what: &str) {
    let ok = got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-5);
    assert!(ok, "{what}: got {got:?}, want {want:?}");
}
