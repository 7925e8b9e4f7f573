//! `IDirect3DDevice7/9::ValidateDevice` against a hardware profile: OK
//! with the number of passes, or the Direct3D error a driver for that card
//! returned, naming the stage, the state (with where the file wrote it),
//! the cap that is missing and what would work instead.
//!
//! The return codes and their meaning are MSDN's ("IDirect3DDevice9::
//! ValidateDevice": D3DERR_UNSUPPORTEDCOLOROPERATION, _UNSUPPORTEDCOLORARG,
//! _UNSUPPORTEDALPHAOPERATION, _UNSUPPORTEDALPHAARG, _TOOMANYOPERATIONS,
//! _CONFLICTINGTEXTUREFILTER, _WRONGTEXTUREFORMAT, _UNSUPPORTEDFACTORVALUE,
//! _CONFLICTINGRENDERSTATE, _UNSUPPORTEDTEXTUREFILTER); the HRESULT values
//! are `MAKE_D3DHRESULT(code)` of d3d9.h. The checks run stage by stage in
//! cascade order, colour before alpha, so the first failing state is the
//! one reported. The caps come from [`crate::profile`]. What a card lacks
//! but texstage can adapt (texture size, an unsigned texture format, the
//! framebuffer) is not an error here: [`crate::adapt`] handles it.

use crate::binding::TextureKind;
use crate::diag::SourceLocation;
use crate::format::TextureFormat;
use crate::profile::Profile;
use crate::sampler::{MipFilter, TextureFilter};
use crate::setup::StateRef;
use crate::stage::{Arg, ArgSource, Combiner, ResultTarget, TextureOp, MAX_STAGES};
use crate::StageSetup;

/// A Direct3D error ValidateDevice returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum D3dError {
    /// `D3DERR_WRONGTEXTUREFORMAT` (2072).
    WrongTextureFormat,
    /// `D3DERR_UNSUPPORTEDCOLOROPERATION` (2073).
    UnsupportedColorOperation,
    /// `D3DERR_UNSUPPORTEDCOLORARG` (2074).
    UnsupportedColorArg,
    /// `D3DERR_UNSUPPORTEDALPHAOPERATION` (2075).
    UnsupportedAlphaOperation,
    /// `D3DERR_UNSUPPORTEDALPHAARG` (2076).
    UnsupportedAlphaArg,
    /// `D3DERR_TOOMANYOPERATIONS` (2077).
    TooManyOperations,
    /// `D3DERR_CONFLICTINGTEXTUREFILTER` (2078).
    ConflictingTextureFilter,
    /// `D3DERR_UNSUPPORTEDFACTORVALUE` (2079).
    UnsupportedFactorValue,
    /// `D3DERR_UNSUPPORTEDTEXTUREFILTER` (2082).
    UnsupportedTextureFilter,
    /// `D3DERR_NOTAVAILABLE` (2154): the texture itself could not be
    /// created (a cube map on a card without them).
    NotAvailable,
}

impl D3dError {
    /// The `D3DERR_*` name.
    pub fn name(self) -> &'static str {
        match self {
            D3dError::WrongTextureFormat => "D3DERR_WRONGTEXTUREFORMAT",
            D3dError::UnsupportedColorOperation => "D3DERR_UNSUPPORTEDCOLOROPERATION",
            D3dError::UnsupportedColorArg => "D3DERR_UNSUPPORTEDCOLORARG",
            D3dError::UnsupportedAlphaOperation => "D3DERR_UNSUPPORTEDALPHAOPERATION",
            D3dError::UnsupportedAlphaArg => "D3DERR_UNSUPPORTEDALPHAARG",
            D3dError::TooManyOperations => "D3DERR_TOOMANYOPERATIONS",
            D3dError::ConflictingTextureFilter => "D3DERR_CONFLICTINGTEXTUREFILTER",
            D3dError::UnsupportedFactorValue => "D3DERR_UNSUPPORTEDFACTORVALUE",
            D3dError::UnsupportedTextureFilter => "D3DERR_UNSUPPORTEDTEXTUREFILTER",
            D3dError::NotAvailable => "D3DERR_NOTAVAILABLE",
        }
    }

    /// The HRESULT, `MAKE_D3DHRESULT(code)` = 0x88760000 | code.
    pub fn hresult(self) -> u32 {
        let code = match self {
            D3dError::WrongTextureFormat => 2072,
            D3dError::UnsupportedColorOperation => 2073,
            D3dError::UnsupportedColorArg => 2074,
            D3dError::UnsupportedAlphaOperation => 2075,
            D3dError::UnsupportedAlphaArg => 2076,
            D3dError::TooManyOperations => 2077,
            D3dError::ConflictingTextureFilter => 2078,
            D3dError::UnsupportedFactorValue => 2079,
            D3dError::UnsupportedTextureFilter => 2082,
            D3dError::NotAvailable => 2154,
        };
        0x8876_0000 | code
    }
}

/// The texture a stage has bound, as validation sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StageTexture {
    /// Its `D3DFORMAT` (a PNG is `A8R8G8B8`; a bump stage's PNG is read as `V8U8`).
    pub format: TextureFormat,
    /// 2D or cube.
    pub kind: TextureKind,
    /// Width and height (a cube: one face).
    pub size: [u32; 2],
}

/// Why a card refuses a setup.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refusal {
    /// The Direct3D error.
    pub error: D3dError,
    /// The stage, when the error is about one.
    pub stage: Option<usize>,
    /// The state that fails (`COLOROP`, `ALPHAARG2`, `MINFILTER`, `TEXTURE`).
    pub state: Option<StateRef>,
    /// Where the file wrote that state, when it did (boxed: a refusal is
    /// returned through every check and should stay small).
    pub at: Option<Box<SourceLocation>>,
    /// The cap that is missing, e.g. `D3DTEXOPCAPS_DOTPRODUCT3`.
    pub missing: String,
    /// What would work instead.
    pub instead: String,
}

impl std::fmt::Display for Refusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(at) = &self.at {
            write!(f, "{at}: ")?;
        }
        write!(f, "{}", self.error.name())?;
        if let Some(state) = &self.state {
            write!(f, " at {state}")?;
        }
        write!(
            f,
            ": the card lacks {}\n  instead: {}",
            self.missing, self.instead
        )
    }
}

/// What ValidateDevice answers when the setup runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Validated {
    /// `pNumPasses`: 1 for every fixed-function setup a card accepts.
    pub passes: u32,
}

/// The stages whose bound texture the cascade reads: a texture is bound
/// (`textures`), the stage is before the first DISABLE, and its colour or
/// alpha op reads TEXTURE or it is a bump stage.
pub fn stages_reading_textures(setup: &StageSetup, bound: &[bool; MAX_STAGES]) -> [bool; MAX_STAGES] {
    let active = setup.active_stage_count();
    std::array::from_fn(|i| i < active && bound[i] && setup_reads_texture(setup, i))
}

fn reads_source(c: &Combiner, source: ArgSource) -> bool {
    c.op.reads_args()
        .iter()
        .zip(c.args)
        .any(|(&read, arg)| read && arg.source == source)
}

fn setup_reads_texture(setup: &StageSetup, i: usize) -> bool {
    let s = &setup.stages[i];
    s.color.op.is_bump()
        || reads_source(&s.color, ArgSource::Texture)
        || s.alpha.op != TextureOp::Disable && reads_source(&s.alpha, ArgSource::Texture)
}

struct Validator<'a> {
    setup: &'a StageSetup,
    profile: &'a Profile,
}

impl Validator<'_> {
    fn refuse(
        &self,
        error: D3dError,
        stage: Option<usize>,
        state: Option<StateRef>,
        missing: String,
        instead: String,
    ) -> Refusal {
        let at = state.and_then(|s| self.setup.origin(s).cloned()).map(Box::new);
        Refusal {
            error,
            stage,
            state,
            at,
            missing,
            instead,
        }
    }

    fn ops_list(&self, alpha: bool) -> String {
        let set = if alpha {
            &self.profile.alpha_ops.value
        } else {
            &self.profile.color_ops.value
        };
        set.ops()
            .iter()
            .filter(|&&op| op != TextureOp::Disable)
            .map(|op| op.d3d_name())
            .collect::<Vec<_>>()
            .join(", ")
    }

    fn instead_of_op(&self, op: TextureOp, alpha: bool) -> String {
        let card_ops = self.ops_list(alpha);
        let hint = match op {
            TextureOp::DotProduct3 => {
                "emboss (ADDSIGNED of a height map and its shifted complement) or a plain texture; list them as [[fallback]] techniques in the scene and render picks the first that validates. "
            }
            TextureOp::BumpEnvMap | TextureOp::BumpEnvMapLuminance => {
                "a static environment map (SELECTARG1 TEXTURE) without the bump stage, as a [[fallback]] technique. "
            }
            TextureOp::Modulate2x | TextureOp::Modulate4x => "MODULATE, which is darker. ",
            TextureOp::AddSigned | TextureOp::AddSigned2x => "ADD with a darker texture, or a second pass. ",
            TextureOp::Lerp | TextureOp::MultiplyAdd => "BLENDTEXTUREALPHA / BLENDCURRENTALPHA, or two stages. ",
            _ => "",
        };
        format!(
            "{hint}This card's {} ops: {card_ops}",
            if alpha { "alpha" } else { "colour" }
        )
    }

    /// The checks of one channel's op and arguments.
    fn combiner(&self, stage: usize, c: &Combiner, alpha: bool) -> Result<(), Refusal> {
        let (op_state, prefix, op_error, arg_error) = if alpha {
            (
                "ALPHAOP",
                "ALPHA",
                D3dError::UnsupportedAlphaOperation,
                D3dError::UnsupportedAlphaArg,
            )
        } else {
            (
                "COLOROP",
                "COLOR",
                D3dError::UnsupportedColorOperation,
                D3dError::UnsupportedColorArg,
            )
        };
        let ops = if alpha {
            &self.profile.alpha_ops.value
        } else {
            &self.profile.color_ops.value
        };
        if !ops.contains(c.op) {
            return Err(self.refuse(
                op_error,
                Some(stage),
                Some(StateRef::stage(stage, op_state)),
                format!(
                    "D3DTEXOPCAPS_{} ({} op)",
                    c.op.d3d_name(),
                    if alpha { "alpha" } else { "colour" }
                ),
                self.instead_of_op(c.op, alpha),
            ));
        }
        for rule in &self.profile.op_placement {
            if rule.value.op == c.op && !rule.value.stages.contains(&(stage as u8)) {
                let stages = rule
                    .value
                    .stages
                    .iter()
                    .map(u8::to_string)
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(self.refuse(
                    op_error,
                    Some(stage),
                    Some(StateRef::stage(stage, op_state)),
                    format!(
                        "{} in stage {stage} (this card does it in stage {stages} only)",
                        c.op.d3d_name()
                    ),
                    format!("move {} to stage {stages}", c.op.d3d_name()),
                ));
            }
        }
        for (i, (&read, arg)) in c.op.reads_args().iter().zip(c.args).enumerate() {
            if !read {
                continue;
            }
            let state = StateRef::stage(stage, arg_state_name(prefix, i));
            if !self.profile.args.value.contains(&arg.source) {
                return Err(self.refuse(
                    arg_error,
                    Some(stage),
                    Some(state),
                    arg_cap(arg),
                    format!(
                        "read one of {} instead",
                        self.profile
                            .args
                            .value
                            .iter()
                            .map(|a| a.d3d_name())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
            for rule in &self.profile.arg_rules {
                let r = &rule.value;
                if r.op == c.op && r.arg as usize == i && r.forbidden.contains(&arg.source) {
                    return Err(self.refuse(
                        arg_error,
                        Some(stage),
                        Some(state),
                        format!("D3DTA_{} as ARG{i} of {}", arg.source.d3d_name(), c.op.d3d_name()),
                        format!(
                            "swap the arguments or compute it in two stages{}",
                            rule.note.as_ref().map_or(String::new(), |n| format!(" ({n})"))
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    fn run(&self, textures: &[Option<StageTexture>; MAX_STAGES]) -> Result<Validated, Refusal> {
        let setup = self.setup;
        let profile = self.profile;
        let active = setup.active_stage_count();
        let reads = stages_reading_textures(setup, &textures.map(|t| t.is_some()));
        let max_stages = profile.max_blend_stages.value as usize;
        let max_textures = profile.max_simultaneous_textures.value as usize;
        let mut textures_so_far = 0;
        let any_trilinear_conflict =
            profile.filters.value.trilinear_single_texture_only && reads.iter().filter(|&&r| r).count() > 1;
        for stage in 0..active {
            let s = &setup.stages[stage];
            if stage >= max_stages {
                return Err(self.refuse(
                    D3dError::TooManyOperations,
                    Some(stage),
                    Some(StateRef::stage(stage, "COLOROP")),
                    format!("a stage {stage} (MaxTextureBlendStages = {max_stages})"),
                    format!("use at most {max_stages} stages; texstage's render splits a longer setup into passes where framebuffer blending gives the same result"),
                ));
            }
            self.combiner(stage, &s.color, false)?;
            if s.result == ResultTarget::Temp && !profile.args.value.contains(&ArgSource::Temp) {
                return Err(self.refuse(
                    D3dError::UnsupportedColorArg,
                    Some(stage),
                    Some(StateRef::stage(stage, "RESULTARG")),
                    "D3DPMISCCAPS_TSSARGTEMP (RESULTARG = D3DTA_TEMP)".to_string(),
                    "keep every result in CURRENT".to_string(),
                ));
            }
            if !s.color.op.is_bump() && s.alpha.op != TextureOp::Disable {
                self.combiner(stage, &s.alpha, true)?;
            }
            if !reads[stage] {
                continue;
            }
            textures_so_far += 1;
            if textures_so_far > max_textures {
                return Err(self.refuse(
                    D3dError::TooManyOperations,
                    Some(stage),
                    Some(StateRef::stage(stage, "TEXTURE")),
                    format!("a texture in stage {stage} (MaxSimultaneousTextures = {max_textures})"),
                    format!("bind at most {max_textures} textures; texstage's render splits the setup into passes where framebuffer blending gives the same result"),
                ));
            }
            let sampler = &setup.samplers[stage];
            let linear = [
                ("MAGFILTER", sampler.mag_filter),
                ("MINFILTER", sampler.min_filter),
            ];
            for (name, filter) in linear {
                if filter == TextureFilter::Linear && !profile.filters.value.linear {
                    return Err(self.refuse(
                        D3dError::UnsupportedTextureFilter,
                        Some(stage),
                        Some(StateRef::stage(stage, name)),
                        "D3DPTFILTERCAPS_MAGFLINEAR / MINFLINEAR".to_string(),
                        "use D3DTEXF_POINT".to_string(),
                    ));
                }
            }
            if !profile.filters.value.mip.contains(&sampler.mip_filter) {
                return Err(self.refuse(
                    D3dError::UnsupportedTextureFilter,
                    Some(stage),
                    Some(StateRef::stage(stage, "MIPFILTER")),
                    format!("D3DPTFILTERCAPS_MIPF{:?}", sampler.mip_filter).to_uppercase(),
                    "use D3DTEXF_POINT or NONE".to_string(),
                ));
            }
            if sampler.mip_filter == MipFilter::Linear && any_trilinear_conflict {
                return Err(self.refuse(
                    D3dError::ConflictingTextureFilter,
                    Some(stage),
                    Some(StateRef::stage(stage, "MIPFILTER")),
                    "trilinear filtering with more than one texture".to_string(),
                    "use MIPFILTER POINT with two textures, or one texture per pass".to_string(),
                ));
            }
            if let Some(t) = &textures[stage] {
                self.texture(stage, t)?;
            }
        }
        Ok(Validated { passes: 1 })
    }

    fn texture(&self, stage: usize, t: &StageTexture) -> Result<(), Refusal> {
        let profile = self.profile;
        let state = Some(StateRef::stage(stage, "TEXTURE"));
        if t.kind == TextureKind::Cube && profile.cube_maps.value.is_none() {
            return Err(self.refuse(
                D3dError::NotAvailable,
                Some(stage),
                state,
                "cube textures (D3DPTEXTURECAPS_CUBEMAP): CreateCubeTexture fails".to_string(),
                "a 2D texture: a sphere map, or per-vertex vectors instead of a normalisation cube"
                    .to_string(),
            ));
        }
        if t.format.is_signed() && !profile.bump_formats.value.contains(&t.format) {
            let have = &profile.bump_formats.value;
            return Err(self.refuse(
                D3dError::WrongTextureFormat,
                Some(stage),
                state,
                format!("the signed texture format D3DFMT_{}", t.format.name()),
                if have.is_empty() {
                    "the card has no signed formats: leave the bump stage out".to_string()
                } else {
                    format!(
                        "store the bump map as {}",
                        have.iter()
                            .map(|f| format!("D3DFMT_{}", f.name()))
                            .collect::<Vec<_>>()
                            .join(" or ")
                    )
                },
            ));
        }
        Ok(())
    }
}

fn arg_state_name(prefix: &str, i: usize) -> &'static str {
    match (prefix, i) {
        ("COLOR", 0) => "COLORARG0",
        ("COLOR", 1) => "COLORARG1",
        ("COLOR", _) => "COLORARG2",
        (_, 0) => "ALPHAARG0",
        (_, 1) => "ALPHAARG1",
        _ => "ALPHAARG2",
    }
}

fn arg_cap(arg: Arg) -> String {
    match arg.source {
        ArgSource::Temp => "D3DPMISCCAPS_TSSARGTEMP (D3DTA_TEMP)".to_string(),
        ArgSource::Constant => "D3DPMISCCAPS_PERSTAGECONSTANT (D3DTA_CONSTANT)".to_string(),
        other => format!("D3DTA_{} as an argument", other.d3d_name()),
    }
}

/// ValidateDevice for `setup` with `textures` bound, on `profile`.
pub fn validate_device(
    setup: &StageSetup,
    textures: &[Option<StageTexture>; MAX_STAGES],
    profile: &Profile,
) -> Result<Validated, Refusal> {
    Validator { setup, profile }.run(textures)
}
