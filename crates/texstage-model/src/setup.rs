//! A whole stage setup: eight stages, the render state the stages read, the
//! textures bound to each stage, and where each value came from.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::diag::{Diagnostic, SourceLocation};
use crate::stage::{Stage, MAX_STAGES};

/// The render state the texture stages read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderState {
    /// `D3DRS_TEXTUREFACTOR` (`D3DRENDERSTATE_TEXTUREFACTOR` in DX7), a
    /// `D3DCOLOR`. Direct3D's default is opaque white, 0xFFFFFFFF.
    pub texture_factor: u32,
}

impl Default for RenderState {
    fn default() -> Self {
        Self {
            texture_factor: 0xffff_ffff,
        }
    }
}

/// Names one piece of state, for locating it in the user's file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct StateRef {
    /// The stage, or `None` for render state.
    pub stage: Option<u8>,
    /// The Direct3D name without prefix, e.g. `"COLOROP"`, `"TEXTUREFACTOR"`, `"TEXTURE"`.
    pub name: &'static str,
}

impl StateRef {
    /// A stage state.
    pub fn stage(stage: usize, name: &'static str) -> Self {
        Self {
            stage: Some(stage as u8),
            name,
        }
    }

    /// A render state.
    pub fn render(name: &'static str) -> Self {
        Self { stage: None, name }
    }
}

impl std::fmt::Display for StateRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.stage {
            Some(s) => write!(f, "stage {s} {}", self.name),
            None => write!(f, "{}", self.name),
        }
    }
}

/// A texture bound to a stage by `SetTexture` or the scene.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TextureBinding {
    /// The file, resolved against the directory of the file that named it.
    pub path: PathBuf,
}

/// Everything a `.tss` file sets.
#[derive(Debug, Clone, PartialEq)]
pub struct StageSetup {
    /// The eight stages.
    pub stages: [Stage; MAX_STAGES],
    /// Render state read by the stages.
    pub render: RenderState,
    /// Texture bound to each stage.
    pub textures: [Option<TextureBinding>; MAX_STAGES],
    /// Where each explicitly written value came from.
    pub origins: BTreeMap<StateRef, SourceLocation>,
    /// Warnings: lines and states the file contains that texstage does not model.
    pub warnings: Vec<Diagnostic>,
}

impl Default for StageSetup {
    fn default() -> Self {
        Self {
            stages: std::array::from_fn(Stage::default_for),
            render: RenderState::default(),
            textures: Default::default(),
            origins: BTreeMap::new(),
            warnings: Vec::new(),
        }
    }
}

impl StageSetup {
    /// The number of stages before the first whose COLOROP is DISABLE
    /// (Direct3D ends the cascade there, whatever later stages say).
    pub fn active_stage_count(&self) -> usize {
        self.stages
            .iter()
            .position(|s| s.color.op == crate::TextureOp::Disable)
            .unwrap_or(MAX_STAGES)
    }

    /// Where `state` was written, if the file wrote it.
    pub fn origin(&self, state: StateRef) -> Option<&SourceLocation> {
        self.origins.get(&state)
    }

    /// True when the state (stages, render state, textures) is the same,
    /// ignoring where it was written and the warnings.
    pub fn same_state(&self, other: &StageSetup) -> bool {
        self.stages == other.stages && self.render == other.render && self.textures == other.textures
    }
}
