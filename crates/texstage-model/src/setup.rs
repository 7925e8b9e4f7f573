//! A whole stage setup: eight stages, the render state the stages read, the
//! textures bound to each stage, and where each value came from.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::diag::{Diagnostic, SourceLocation};
use crate::sampler::SamplerState;
use crate::stage::{Stage, MAX_STAGES};

/// The render state the texture stages and the post-cascade read.
///
/// Defaults are those of the Direct3D 9 documentation of
/// `D3DRENDERSTATETYPE`; the post-cascade states' types and their
/// resolution are in [`crate::post_cascade`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderState {
    /// `D3DRS_TEXTUREFACTOR` (`D3DRENDERSTATE_TEXTUREFACTOR` in DX7), a
    /// `D3DCOLOR`. Direct3D's default is opaque white, 0xFFFFFFFF.
    pub texture_factor: u32,
    /// `D3DRS_SPECULARENABLE` (29), default FALSE: add the specular colour's
    /// rgb after the cascade.
    pub specular_enable: bool,
    /// `D3DRS_ALPHATESTENABLE` (15), default FALSE.
    pub alpha_test_enable: bool,
    /// `D3DRS_ALPHAREF` (24), default 0; 0x00 to 0xFF (the low 8 bits).
    pub alpha_ref: u32,
    /// `D3DRS_ALPHAFUNC` (25), default `D3DCMP_ALWAYS`.
    pub alpha_func: crate::post_cascade::CompareFunc,
    /// `D3DRS_ALPHABLENDENABLE` (27), default FALSE.
    pub alpha_blend_enable: bool,
    /// `D3DRS_SRCBLEND` (19), default `D3DBLEND_ONE`.
    pub src_blend: crate::post_cascade::Blend,
    /// `D3DRS_DESTBLEND` (20), default `D3DBLEND_ZERO`.
    pub dest_blend: crate::post_cascade::Blend,
    /// `D3DRS_BLENDOP` (171), default `D3DBLENDOP_ADD`.
    pub blend_op: crate::post_cascade::BlendOp,
    /// `D3DRS_BLENDFACTOR` (193), a `D3DCOLOR`, default 0xFFFFFFFF.
    pub blend_factor: u32,
    /// `D3DRS_COLORWRITEENABLE` (168), default 0xF (R=1, G=2, B=4, A=8).
    pub color_write_enable: u32,
    /// `D3DRS_FOGENABLE` (28), default FALSE.
    pub fog_enable: bool,
    /// `D3DRS_FOGCOLOR` (34), a `D3DCOLOR` (alpha ignored), default 0.
    pub fog_color: u32,
    /// `D3DRS_FOGTABLEMODE` (35), default `D3DFOG_NONE`.
    pub fog_table_mode: crate::post_cascade::FogMode,
    /// `D3DRS_FOGVERTEXMODE` (140), default `D3DFOG_NONE`.
    pub fog_vertex_mode: crate::post_cascade::FogMode,
    /// `D3DRS_FOGSTART` (36; DX7 also `FOGTABLESTART`), default 0.0.
    pub fog_start: f32,
    /// `D3DRS_FOGEND` (37; DX7 also `FOGTABLEEND`), default 1.0.
    pub fog_end: f32,
    /// `D3DRS_FOGDENSITY` (38; DX7 also `FOGTABLEDENSITY`), default 1.0.
    pub fog_density: f32,
    /// `D3DRS_SHADEMODE` (9), default `D3DSHADE_GOURAUD`.
    pub shade_mode: crate::post_cascade::ShadeMode,
    /// `D3DRS_DITHERENABLE` (26), default FALSE. Dithers only with a
    /// card's pattern (a profile's `dither`) into a target of fewer than 8
    /// bits a colour channel (docs/render-state.md, "Dither").
    pub dither_enable: bool,
    /// `D3DRENDERSTATE_COLORKEYENABLE` (41), default FALSE: texels of stage
    /// 0's texture inside its source colour key are not drawn
    /// ([`crate::legacy`]).
    pub color_key_enable: bool,
}

impl Default for RenderState {
    fn default() -> Self {
        use crate::post_cascade::{Blend, BlendOp, CompareFunc, FogMode};
        Self {
            texture_factor: 0xffff_ffff,
            specular_enable: false,
            alpha_test_enable: false,
            alpha_ref: 0,
            alpha_func: CompareFunc::Always,
            alpha_blend_enable: false,
            src_blend: Blend::One,
            dest_blend: Blend::Zero,
            blend_op: BlendOp::Add,
            blend_factor: 0xffff_ffff,
            color_write_enable: 0xf,
            fog_enable: false,
            fog_color: 0,
            fog_table_mode: FogMode::None,
            fog_vertex_mode: FogMode::None,
            fog_start: 0.0,
            fog_end: 1.0,
            fog_density: 1.0,
            shade_mode: crate::post_cascade::ShadeMode::Gouraud,
            dither_enable: false,
            color_key_enable: false,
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
    /// Sampler state of each stage (`SetSamplerState`; DX7/DX8 stage states).
    pub samplers: [SamplerState; MAX_STAGES],
    /// The vertex format `SetFVF` declared, if any ([`crate::fvf`]).
    pub vertex_format: Option<crate::fvf::VertexFormat>,
    /// The last `D3DRENDERSTATE_TEXTUREMAPBLEND` written, if any; its stage-0
    /// states are already in [`Self::stages`] ([`crate::legacy`]).
    pub texture_map_blend: Option<crate::legacy::LegacyBlend>,
    /// The source colour key (`DDCKEY_SRCBLT`) of the texture bound to each
    /// stage, as written (`SetColorKey`, or the scene's `color_key`).
    pub color_keys: [Option<crate::legacy::ColorKey>; MAX_STAGES],
    /// The colour key the draw tests, in stage 0's texture's format: set
    /// once the textures are known by [`crate::legacy::resolve_color_key`];
    /// `None` when nothing is keyed.
    pub color_key_test: Option<crate::legacy::ColorKeyRange>,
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
            samplers: [SamplerState::default(); MAX_STAGES],
            vertex_format: None,
            texture_map_blend: None,
            color_keys: [None; MAX_STAGES],
            color_key_test: None,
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

    /// True when the state (stages, render state, textures, samplers) is
    /// the same, ignoring where it was written and the warnings.
    pub fn same_state(&self, other: &StageSetup) -> bool {
        self.stages == other.stages
            && self.render == other.render
            && self.textures == other.textures
            && self.samplers == other.samplers
            && self.vertex_format == other.vertex_format
            && self.texture_map_blend == other.texture_map_blend
            && self.color_keys == other.color_keys
            && self.color_key_test == other.color_key_test
    }
}
