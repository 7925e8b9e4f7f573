//! Splitting a setup a card cannot run in one pass into passes combined by
//! framebuffer blending, where that gives the same result (docs/sources.md
//! h.6: the lecture's emboss ADD path on a one-texture card, NeHe lesson
//! 22's multipass emboss, DOT3 × base on a two-stage card).
//!
//! The first pass runs the longest prefix of the cascade the card takes
//! (stages and textures); its result lands in the framebuffer, which is
//! CURRENT for what follows. Every later stage becomes a pass of its own
//! when it combines one value X (its other argument, not CURRENT) with
//! CURRENT in a way a blend expresses, with X the pass's one stage
//! (SELECTARG1 X) and the blend doing the combining:
//!
//! | op (X, CURRENT) | SRCBLEND, DESTBLEND, BLENDOP | result |
//! |---|---|---|
//! | MODULATE | DESTCOLOR, ZERO | X·C |
//! | MODULATE2X | DESTCOLOR, SRCCOLOR | 2·X·C (NeHe 22's last pass) |
//! | ADD | ONE, ONE | X + C |
//! | SUBTRACT X − C / C − X | ONE, ONE, REVSUBTRACT / SUBTRACT | the difference |
//! | SELECTARG X | ONE, ZERO | X |
//! | BLENDTEXTUREALPHA, BLENDDIFFUSEALPHA, BLENDFACTORALPHA (X, C) | SRCALPHA, INVSRCALPHA | X·a + C·(1 − a) |
//!
//! (D3DBLEND and D3DBLENDOP, MSDN.) Each op saturates, as the framebuffer
//! does; what differs is that CURRENT is rounded to the framebuffer's bits
//! between passes. The split is refused, naming why, where it would not
//! give the same result: the setup blends, tests alpha, fogs or adds
//! specular itself (those apply once, after the whole cascade); a later
//! stage reads CURRENT twice, reads TEMP, is (or follows) a bump stage,
//! or uses an op no blend expresses (ADDSIGNED, MODULATE4X, DOTPRODUCT3,
//! ...); or its alpha op does anything but pass CURRENT's alpha through
//! (later passes write RGB only, so the first pass's alpha stays).

use crate::post_cascade::{Blend, BlendOp, CompareFunc, FogMode};
use crate::profile::Profile;
use crate::setup::StateRef;
use crate::stage::{Arg, ArgSource, Combiner, Stage, TextureOp, MAX_STAGES};
use crate::validate_device::{stages_reading_textures, validate_device, D3dError, Refusal, StageTexture};
use crate::StageSetup;

/// One pass of a split setup.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedPass {
    /// The pass's own setup: its stages moved to stage 0 onwards, the
    /// blend that combines it with the framebuffer in its render state.
    pub setup: StageSetup,
    /// For each of the pass's stages, the original stage it runs (whose
    /// texture binding and sampler it takes).
    pub stage_of: Vec<usize>,
    /// How the pass combines with what is drawn, for `explain` and `compare`.
    pub how: String,
}

/// How a setup runs on a card.
#[derive(Debug, Clone, PartialEq)]
pub struct PassPlan {
    /// One pass for a setup the card validates; several for a split.
    pub passes: Vec<PlannedPass>,
    /// What ValidateDevice answered for the setup in one pass: `None` when
    /// it validated, the D3DERR_TOOMANYOPERATIONS refusal for a split.
    pub single_pass_refusal: Option<Refusal>,
}

impl PassPlan {
    /// The setup as it is, in one pass.
    pub fn single(setup: &StageSetup) -> Self {
        let active = setup.active_stage_count();
        PassPlan {
            passes: vec![PlannedPass {
                setup: setup.clone(),
                stage_of: (0..active.max(1)).collect(),
                how: "one pass".to_string(),
            }],
            single_pass_refusal: None,
        }
    }

    /// True when the setup was split.
    pub fn is_split(&self) -> bool {
        self.passes.len() > 1
    }
}

/// ValidateDevice, and where it answers D3DERR_TOOMANYOPERATIONS a split
/// into passes when that gives the same result. A refusal names why.
pub fn plan_passes(
    setup: &StageSetup,
    textures: &[Option<StageTexture>; MAX_STAGES],
    profile: &Profile,
) -> Result<PassPlan, Refusal> {
    let refusal = match validate_device(setup, textures, profile) {
        Ok(_) => return Ok(PassPlan::single(setup)),
        Err(r) if r.error == D3dError::TooManyOperations => r,
        Err(r) => return Err(r),
    };
    match split(setup, textures, profile) {
        Ok(passes) => Ok(PassPlan {
            passes,
            single_pass_refusal: Some(refusal),
        }),
        Err(why) => Err(Refusal {
            instead: format!("{}; texstage cannot split it into passes: {why}", refusal.instead),
            ..refusal
        }),
    }
}

/// The stage as a blended pass (X, SRCBLEND, DESTBLEND, BLENDOP, the
/// alpha the blend weighs with), or why it cannot be one.
fn stage_as_blend(stage: &Stage) -> Result<(Arg, Blend, Blend, BlendOp, Option<Arg>), String> {
    let c = &stage.color;
    let [_, a1, a2] = c.args;
    let is_current = |a: Arg| a.source == ArgSource::Current;
    let plain_current = |a: Arg| a == Arg::plain(ArgSource::Current);
    // X and whether CURRENT is ARG2 (X = ARG1) or ARG1 (X = ARG2).
    let (x, current_second) = match (c.op, is_current(a1), is_current(a2)) {
        (TextureOp::SelectArg1, false, _) => (a1, true),
        (TextureOp::SelectArg2, _, false) => (a2, true),
        (_, false, true) if plain_current(a2) => (a1, true),
        (_, true, false) if plain_current(a1) => (a2, false),
        (_, true, true) => return Err("it reads CURRENT twice".to_string()),
        _ => return Err("it does not combine one value with CURRENT".to_string()),
    };
    if x.source == ArgSource::Temp {
        return Err("it reads TEMP, which does not survive a pass".to_string());
    }
    use Blend as B;
    let alpha_of = |source| Some(Arg::plain(source));
    Ok(match c.op {
        TextureOp::SelectArg1 | TextureOp::SelectArg2 => (x, B::One, B::Zero, BlendOp::Add, None),
        TextureOp::Modulate => (x, B::DestColor, B::Zero, BlendOp::Add, None),
        TextureOp::Modulate2x => (x, B::DestColor, B::SrcColor, BlendOp::Add, None),
        TextureOp::Add => (x, B::One, B::One, BlendOp::Add, None),
        TextureOp::Subtract if current_second => (x, B::One, B::One, BlendOp::Subtract, None),
        TextureOp::Subtract => (x, B::One, B::One, BlendOp::RevSubtract, None),
        TextureOp::BlendTextureAlpha if current_second => (
            x,
            B::SrcAlpha,
            B::InvSrcAlpha,
            BlendOp::Add,
            alpha_of(ArgSource::Texture),
        ),
        TextureOp::BlendDiffuseAlpha if current_second => (
            x,
            B::SrcAlpha,
            B::InvSrcAlpha,
            BlendOp::Add,
            alpha_of(ArgSource::Diffuse),
        ),
        TextureOp::BlendFactorAlpha if current_second => (
            x,
            B::SrcAlpha,
            B::InvSrcAlpha,
            BlendOp::Add,
            alpha_of(ArgSource::TFactor),
        ),
        op => {
            return Err(format!(
                "no framebuffer blend computes {} of X and CURRENT",
                op.d3d_name()
            ))
        }
    })
}

/// Whether a stage's alpha op leaves CURRENT's alpha as it is.
fn passes_alpha_through(alpha: &Combiner) -> bool {
    let current = Arg::plain(ArgSource::Current);
    match alpha.op {
        TextureOp::Disable => true,
        TextureOp::SelectArg1 => alpha.args[1] == current,
        TextureOp::SelectArg2 => alpha.args[2] == current,
        _ => false,
    }
}

fn split(
    setup: &StageSetup,
    textures: &[Option<StageTexture>; MAX_STAGES],
    profile: &Profile,
) -> Result<Vec<PlannedPass>, String> {
    let r = &setup.render;
    if r.alpha_blend_enable {
        return Err("it blends with the framebuffer itself (ALPHABLENDENABLE)".to_string());
    }
    if r.alpha_test_enable && r.alpha_func != CompareFunc::Always {
        return Err("it alpha-tests (ALPHATESTENABLE), which would cut the first pass only".to_string());
    }
    if r.fog_enable && (r.fog_table_mode != FogMode::None || r.fog_vertex_mode != FogMode::None) {
        return Err("it fogs (FOGENABLE), which applies once after the whole cascade".to_string());
    }
    if setup.color_key_test.is_some() {
        return Err(
            "it colour-keys stage 0's texture (COLORKEYENABLE), which would cut the first pass only"
                .to_string(),
        );
    }
    if r.specular_enable {
        return Err("it adds specular (SPECULARENABLE) after the whole cascade".to_string());
    }
    let active = setup.active_stage_count();
    let reads = stages_reading_textures(setup, &textures.map(|t| t.is_some()));
    let max_stages = profile.max_blend_stages.value as usize;
    let max_textures = profile.max_simultaneous_textures.value as usize;
    // The longest prefix the card takes.
    let mut first = 0;
    let mut used = 0;
    while first < active && first < max_stages {
        let t = usize::from(reads[first]);
        if used + t > max_textures {
            break;
        }
        used += t;
        first += 1;
    }
    // A bump stage perturbs the next stage's lookup: keep the pair together.
    while first > 0 && setup.stages[first - 1].color.op.is_bump() {
        first -= 1;
    }
    if first == 0 {
        return Err("not even its first stage fits the card".to_string());
    }
    let mut passes = vec![prefix_pass(setup, first)];
    for stage in first..active {
        let s = &setup.stages[stage];
        let why = |w: String| format!("stage {stage} ({}): {w}", s.color.op.d3d_name());
        if s.color.op.is_bump() {
            return Err(why(
                "a bump stage must share a pass with the stage it perturbs".to_string()
            ));
        }
        if s.result != crate::stage::ResultTarget::Current {
            return Err(why("it writes TEMP (RESULTARG)".to_string()));
        }
        if !passes_alpha_through(&s.alpha) {
            return Err(why(format!(
                "its alpha op ({}) does more than pass CURRENT's alpha on",
                s.alpha.op.d3d_name()
            )));
        }
        let (x, src, dest, op, alpha) = stage_as_blend(s).map_err(why)?;
        passes.push(blended_pass(setup, stage, x, src, dest, op, alpha));
    }
    for (n, pass) in passes.iter().enumerate() {
        let moved: [Option<StageTexture>; MAX_STAGES] =
            std::array::from_fn(|i| pass.stage_of.get(i).and_then(|&orig| textures[orig]));
        if let Err(r) = validate_device(&pass.setup, &moved, profile) {
            return Err(format!(
                "its pass {} would fail too: {} ({})",
                n + 1,
                r.error.name(),
                r.missing
            ));
        }
    }
    Ok(passes)
}

/// The first pass: stages 0..n as written, the rest disabled.
fn prefix_pass(setup: &StageSetup, n: usize) -> PlannedPass {
    let mut s = setup.clone();
    for i in n..MAX_STAGES {
        s.stages[i].color.op = TextureOp::Disable;
        s.stages[i].alpha.op = TextureOp::Disable;
        s.textures[i] = None;
    }
    // The later stages are other passes' now: their states are not this pass's.
    s.origins
        .retain(|state, _| state.stage.is_none_or(|st| usize::from(st) < n));
    PlannedPass {
        setup: s,
        stage_of: (0..n).collect(),
        how: if n == 1 {
            "stage 0 drawn".to_string()
        } else {
            format!("stages 0-{} drawn", n - 1)
        },
    }
}

/// A later pass: original stage `stage` as stage 0 selecting X, blended.
fn blended_pass(
    setup: &StageSetup,
    stage: usize,
    x: Arg,
    src: Blend,
    dest: Blend,
    op: BlendOp,
    alpha: Option<Arg>,
) -> PlannedPass {
    let mut s = StageSetup {
        render: setup.render,
        vertex_format: setup.vertex_format,
        ..StageSetup::default()
    };
    let mut moved = setup.stages[stage];
    moved.color.op = TextureOp::SelectArg1;
    moved.color.args[1] = x;
    moved.alpha.op = TextureOp::SelectArg1;
    moved.alpha.args[1] = alpha.unwrap_or(Arg::plain(ArgSource::Diffuse));
    s.stages[0] = moved;
    s.stages[1].color.op = TextureOp::Disable;
    s.stages[1].alpha.op = TextureOp::Disable;
    s.textures[0] = setup.textures[stage].clone();
    s.samplers[0] = setup.samplers[stage];
    s.render.alpha_blend_enable = true;
    s.render.src_blend = src;
    s.render.dest_blend = dest;
    s.render.blend_op = op;
    // RGB only: the first pass's alpha stays what the cascade made it.
    s.render.color_write_enable = setup.render.color_write_enable & 0x7;
    for (state, at) in &setup.origins {
        if state.stage == Some(stage as u8) {
            s.origins.insert(
                StateRef {
                    stage: Some(0),
                    name: state.name,
                },
                at.clone(),
            );
        }
    }
    PlannedPass {
        setup: s,
        stage_of: vec![stage],
        how: format!(
            "stage {stage} ({}) as a pass blended {} / {}{}",
            setup.stages[stage].color.op.d3d_name(),
            src.d3d_name(),
            dest.d3d_name(),
            if op == BlendOp::Add {
                String::new()
            } else {
                format!(" / {}", op.d3d_name())
            }
        ),
    }
}
