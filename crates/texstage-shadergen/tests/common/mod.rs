//! Shared by the property tests (`key_properties.rs`, `shader_properties.rs`):
//! proptest strategies for random stage setups, and liveness oracles written
//! from the Direct3D rules directly (not from `key.rs`), so the tests check
//! the key against an independent statement of what a shader can observe.

use proptest::prelude::*;
use texstage_model::stage::{
    Arg, ArgSource, Combiner, ResultTarget, Stage, TextureOp, TextureTransform, IDENTITY,
};
use texstage_model::{StageSetup, MAX_STAGES};

/// Every op.
pub fn ops() -> Vec<TextureOp> {
    TextureOp::ALL.to_vec()
}

/// Ops a stage may use as ALPHAOP in setups that are generated to GLSL:
/// the BUMPENVMAP ops are colour-only in Direct3D.
pub fn alpha_ops() -> Vec<TextureOp> {
    ops().into_iter().filter(|&op| !op.is_bump()).collect()
}

pub fn arg() -> impl Strategy<Value = Arg> + Clone {
    (
        proptest::sample::select(ArgSource::ALL),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(source, complement, alpha_replicate)| Arg {
            source,
            complement,
            alpha_replicate,
        })
}

pub fn combiner(ops: Vec<TextureOp>) -> impl Strategy<Value = Combiner> + Clone {
    (proptest::sample::select(ops), [arg(), arg(), arg()]).prop_map(|(op, args)| Combiner { op, args })
}

fn unit() -> impl Strategy<Value = f32> + Clone {
    -2.0f32..2.0
}

/// One stage with every field random (`TEXCOORDINDEX` in 0..8).
pub fn stage_with(
    color_ops: Vec<TextureOp>,
    alpha_ops: Vec<TextureOp>,
) -> impl Strategy<Value = Stage> + Clone {
    (
        combiner(color_ops),
        combiner(alpha_ops),
        any::<bool>(),
        0u32..8,
        [unit(), unit(), unit(), unit()],
        (unit(), unit()),
        any::<u32>(),
        transform(),
    )
        .prop_map(
            |(color, alpha, temp, tc, mat, (lscale, loffset), constant, transform)| Stage {
                color,
                alpha,
                result: if temp {
                    ResultTarget::Temp
                } else {
                    ResultTarget::Current
                },
                texcoord_index: tc,
                bump_env_mat: mat,
                texgen: Default::default(),
                bump_env_lscale: lscale,
                bump_env_loffset: loffset,
                constant,
                transform,
            },
        )
}

/// `D3DTSS_TEXTURETRANSFORMFLAGS` (every count, with and without
/// PROJECTED) and either the identity or a random texture matrix.
pub fn transform() -> impl Strategy<Value = TextureTransform> + Clone {
    let flags = proptest::sample::select(vec![0u32, 1, 2, 3, 4, 256, 257, 258, 259, 260]);
    let matrix = proptest::option::of(proptest::array::uniform16(unit()));
    (flags, matrix).prop_map(|(flags, m)| TextureTransform {
        flags,
        matrix: m.unwrap_or(IDENTITY),
    })
}

/// A stage any `.tss` file could write (bump ops allowed as ALPHAOP).
pub fn any_stage() -> impl Strategy<Value = Stage> + Clone {
    stage_with(ops(), ops())
}

/// A random setup and bound mask: the first 1..=8 stages written with
/// `stage`, the rest left at Direct3D's defaults; a random TFACTOR.
pub fn setup_with(
    stage: impl Strategy<Value = Stage> + Clone,
) -> impl Strategy<Value = (StageSetup, [bool; 8])> {
    (
        1..=MAX_STAGES,
        [
            stage.clone(),
            stage.clone(),
            stage.clone(),
            stage.clone(),
            stage.clone(),
            stage.clone(),
            stage.clone(),
            stage,
        ],
        any::<u32>(),
        any::<[bool; MAX_STAGES]>(),
    )
        .prop_map(|(written, stages, tfactor, bound)| {
            let mut setup = StageSetup::default();
            setup.stages[..written].copy_from_slice(&stages[..written]);
            setup.render.texture_factor = tfactor;
            (setup, bound)
        })
}

/// The arguments a combiner's op reads.
pub fn read_args(c: &Combiner) -> impl Iterator<Item = Arg> + '_ {
    c.op.reads_args()
        .into_iter()
        .zip(c.args)
        .filter_map(|(read, a)| read.then_some(a))
}

/// The alpha combiner runs: DOTPRODUCT3 writes alpha itself and a bump
/// stage passes CURRENT through.
pub fn alpha_runs(st: &Stage) -> bool {
    st.color.op != TextureOp::DotProduct3 && !st.color.op.is_bump()
}

/// The combiners that run in an active stage.
pub fn running(st: &Stage) -> impl Iterator<Item = &Combiner> {
    std::iter::once(&st.color).chain(alpha_runs(st).then_some(&st.alpha))
}

/// Some running combiner of the stage reads `source` as an argument.
pub fn stage_reads(st: &Stage, source: ArgSource) -> bool {
    running(st).any(|c| read_args(c).any(|a| a.source == source))
}

/// Some running combiner of the stage uses `op`.
pub fn stage_uses_op(st: &Stage, op: TextureOp) -> bool {
    running(st).any(|c| c.op == op)
}

/// The stage samples its texture (an argument, an implicit texture-alpha
/// blend, or a bump op).
pub fn stage_samples(st: &Stage) -> bool {
    st.color.op.is_bump()
        || stage_reads(st, ArgSource::Texture)
        || stage_uses_op(st, TextureOp::BlendTextureAlpha)
        || stage_uses_op(st, TextureOp::BlendTextureAlphaPm)
}

/// Whether stage `s` of `stages` samples its texture: what it reads itself,
/// or, right after a PREMODULATE stage, any read of CURRENT (which then sees
/// C·T, docs/sources.md b.6).
pub fn samples_at(stages: &[Stage], s: usize) -> bool {
    let st = &stages[s];
    let after_premodulate = s.checked_sub(1).is_some_and(|p| {
        let prev = &stages[p];
        prev.color.op == TextureOp::PreModulate
            || (prev.alpha.op == TextureOp::PreModulate
                && prev.color.op != TextureOp::DotProduct3
                && !prev.color.op.is_bump())
    });
    let reads_current =
        stage_reads(st, ArgSource::Current) || stage_uses_op(st, TextureOp::BlendCurrentAlpha);
    stage_samples(st) || (after_premodulate && reads_current && !st.color.op.is_bump())
}

/// The active stages (before the first COLOROP=DISABLE).
pub fn active(setup: &StageSetup) -> &[Stage] {
    &setup.stages[..setup.active_stage_count()]
}

/// TEXTUREFACTOR may be observed: an active stage reads it or blends by its alpha.
pub fn tfactor_live(setup: &StageSetup) -> bool {
    active(setup)
        .iter()
        .any(|st| stage_reads(st, ArgSource::TFactor) || stage_uses_op(st, TextureOp::BlendFactorAlpha))
}

/// `setup` as Direct3D drivers run it with the textures of `bound`: in a
/// stage with nothing bound, an op that reads TEXTURE as ARG1 (but is not
/// SELECTARG2), as ARG2 (but is not SELECTARG1) or as ARG0 (MULTIPLYADD,
/// LERP) becomes SELECTARG1(CURRENT) — Wine's `is_invalid_op` in
/// `dlls/wined3d/utils.c`, written out here from its conditions, not from
/// `key.rs`. DISABLE and the bump ops are left alone.
pub fn as_run(setup: &StageSetup, bound: &[bool; MAX_STAGES]) -> StageSetup {
    let mut out = setup.clone();
    for (n, st) in out.stages.iter_mut().enumerate() {
        if bound[n] {
            continue;
        }
        for c in [&mut st.color, &mut st.alpha] {
            let op = c.op;
            if op == TextureOp::Disable || op.is_bump() {
                continue;
            }
            let tex = |slot: usize| c.args[slot].source == ArgSource::Texture;
            let invalid = (tex(1) && op != TextureOp::SelectArg2)
                || (tex(2) && op != TextureOp::SelectArg1)
                || (tex(0) && matches!(op, TextureOp::MultiplyAdd | TextureOp::Lerp));
            if invalid {
                c.op = TextureOp::SelectArg1;
                c.args[1] = Arg::plain(ArgSource::Current);
            }
        }
    }
    out
}
