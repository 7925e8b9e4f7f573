//! Property tests of the shader key: changing state a shader cannot observe
//! never changes the key, and changing state it does observe always does.
//!
//! Random setups have 1–8 written stages with any op but PREMODULATE
//! (DISABLE included, so the active count varies), random arguments and
//! modifiers, result targets, coordinate sets and bound masks. A case then
//! mutates only dead state, decided by the oracles in `common` (Direct3D's
//! rules, not `key.rs`):
//!
//! - (a) anything in the stages from the first COLOROP=DISABLE on (that
//!   stage keeps DISABLE), and their bound bits;
//! - (b) an argument slot its op does not read, in colour or alpha;
//! - (c) the alpha op and arguments of a DOTPRODUCT3 (or bump) colour stage;
//! - (d) TEXTUREFACTOR when no active stage reads it or BLENDFACTORALPHA;
//! - (e) the bump matrix and luminance values of a stage that is not an
//!   active bump stage;
//! - (f) the constant of a stage that does not read CONSTANT;
//! - (g) the bound bit and coordinate set of an active stage that does not
//!   sample, and the coordinate set of a sampling stage with nothing bound.
//!
//! The setups are generated in the form Direct3D runs them ([`as_run`]:
//! an op reading TEXTURE with nothing bound is SELECTARG1(CURRENT)), so
//! the oracles above describe what the pixel observes; a live change must
//! keep that form. `unbound_reads_run_as_select_current` checks the key
//! makes the same rewrite itself.
//!
//! TFACTOR, constants and bump values are uniforms and never in the key, so
//! for (d)–(f) the test also checks the generated interface: a dead value
//! has no uniform slot and a non-sampling stage no sampler.

#[allow(dead_code)]
mod common;

use common::*;
use proptest::prelude::*;
use texstage_model::binding::flat_kinds;
use texstage_model::stage::{Arg, ArgSource, ResultTarget, Stage, TextureOp};
use texstage_model::{StageSetup, MAX_STAGES};
use texstage_shadergen::key::StageTexture;
use texstage_shadergen::{compile, glsl, Options, ShaderKey, Tier, UniformSlot};

#[derive(Debug, Clone, Copy)]
enum Dead {
    AfterDisable,
    UnreadArg,
    Dot3Alpha,
    TFactor,
    BumpValues,
    Constant,
    NotSampled,
}

#[derive(Debug, Clone)]
struct Mutation {
    kind: Dead,
    stage: usize,
    slot: usize,
    alpha: bool,
    junk: Stage,
    arg: Arg,
    bit: bool,
    word: u32,
}

fn mutation() -> impl Strategy<Value = Mutation> {
    (
        proptest::sample::select(vec![
            Dead::AfterDisable,
            Dead::UnreadArg,
            Dead::Dot3Alpha,
            Dead::TFactor,
            Dead::BumpValues,
            Dead::Constant,
            Dead::NotSampled,
        ]),
        0..MAX_STAGES,
        0usize..3,
        any::<bool>(),
        any_stage(),
        arg(),
        any::<bool>(),
        any::<u32>(),
    )
        .prop_map(|(kind, stage, slot, alpha, junk, arg, bit, word)| Mutation {
            kind,
            stage,
            slot,
            alpha,
            junk,
            arg,
            bit,
            word,
        })
}

/// The first stage at or after `start` (wrapping) among `range` that satisfies `ok`.
fn pick(start: usize, range: std::ops::Range<usize>, ok: impl Fn(usize) -> bool) -> Option<usize> {
    let len = range.len();
    (0..len).map(|k| range.start + (start + k) % len).find(|&s| ok(s))
}

/// Applies `m` if the setup has state of its kind; returns whether it did.
fn apply_dead(setup: &mut StageSetup, bound: &mut [bool; MAX_STAGES], m: &Mutation) -> bool {
    let active = setup.active_stage_count();
    match m.kind {
        Dead::AfterDisable => {
            let Some(s) = pick(m.stage, active..MAX_STAGES, |_| true) else {
                return false;
            };
            let op = setup.stages[s].color.op;
            setup.stages[s] = m.junk;
            if s == active {
                setup.stages[s].color.op = op; // still DISABLE: the cascade still ends here
            }
            bound[s] = m.bit;
        }
        Dead::UnreadArg => {
            let Some(s) = pick(m.stage, 0..active, |_| true) else {
                return false;
            };
            let st = &mut setup.stages[s];
            let c = if m.alpha { &mut st.alpha } else { &mut st.color };
            let unread: Vec<usize> = (0..3).filter(|&j| !c.op.reads_args()[j]).collect();
            let Some(&j) = unread.get(m.slot % unread.len().max(1)) else {
                return false;
            };
            c.args[j] = m.arg;
        }
        Dead::Dot3Alpha => {
            let Some(s) = pick(m.stage, 0..active, |s| !alpha_runs(&setup.stages[s])) else {
                return false;
            };
            setup.stages[s].alpha = m.junk.alpha;
        }
        Dead::TFactor => {
            if tfactor_live(setup) {
                return false;
            }
            setup.render.texture_factor = m.word;
        }
        Dead::BumpValues => {
            let Some(s) = pick(m.stage, 0..MAX_STAGES, |s| {
                s >= active || !setup.stages[s].color.op.is_bump()
            }) else {
                return false;
            };
            let st = &mut setup.stages[s];
            st.bump_env_mat = m.junk.bump_env_mat;
            st.bump_env_lscale = m.junk.bump_env_lscale;
            st.bump_env_loffset = m.junk.bump_env_loffset;
        }
        Dead::Constant => {
            let Some(s) = pick(m.stage, 0..MAX_STAGES, |s| {
                s >= active || !stage_reads(&setup.stages[s], ArgSource::Constant)
            }) else {
                return false;
            };
            setup.stages[s].constant = m.word;
        }
        Dead::NotSampled => {
            let Some(s) = pick(m.stage, 0..active, |s| !samples_at(&setup.stages, s) || !bound[s]) else {
                return false;
            };
            if !samples_at(&setup.stages, s) {
                bound[s] = m.bit;
            }
            setup.stages[s].texcoord_index = m.junk.texcoord_index;
        }
    }
    true
}

/// The generated interface declares nothing for dead state.
fn check_interface(setup: &StageSetup, bound: &[bool; MAX_STAGES], key: &ShaderKey) {
    let active = active(setup);
    if active.iter().any(|st| alpha_runs(st) && st.alpha.op.is_bump()) {
        return; // ALPHAOP=BUMPENVMAP* is colour-only; see shader_properties.rs
    }
    let i = glsl::generate(key).expect("generates").interface;
    if !tfactor_live(setup) {
        assert!(!i.uniforms.contains(&UniformSlot::TFactor), "{key}");
    }
    for u in &i.uniforms {
        match *u {
            UniformSlot::TFactor => {}
            UniformSlot::Constant(s) => {
                assert!(stage_reads(&active[usize::from(s)], ArgSource::Constant), "{key}")
            }
            UniformSlot::BumpEnvMat(s) | UniformSlot::BumpEnvLuminance(s) => {
                assert!(active[usize::from(s)].color.op.is_bump(), "{key}")
            }
            UniformSlot::AlphaRef | UniformSlot::FogColor | UniformSlot::FogParams => {
                assert!(!key.post.is_empty(), "{key}")
            }
            UniformSlot::TexMatrix(s, _) => {
                let st = key.stages.iter().find(|k| k.index == s);
                assert!(st.and_then(|k| k.transform).is_some_and(|t| t.matrix), "{key}")
            }
            UniformSlot::ColorKeyLow | UniformSlot::ColorKeyHigh => {
                assert!(key.color_key && setup.color_key_test.is_some(), "{key}")
            }
            // Only the exact tier's shader blends (BLENDFACTOR) itself.
            UniformSlot::BlendFactor => {
                assert!(key.framebuffer.is_some_and(|f| f.blend.is_some()), "{key}")
            }
        }
    }
    for sampler in &i.samplers {
        let s = usize::from(sampler.stage);
        assert!(samples_at(active, s) && bound[s], "{key}");
    }
}

fn key(setup: &StageSetup, bound: &[bool; MAX_STAGES]) -> ShaderKey {
    ShaderKey::new(setup, &flat_kinds(bound), Tier::Fast)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn dead_state_never_changes_the_key(
        (setup, bound) in setup_with(any_stage()),
        mutations in proptest::collection::vec(mutation(), 1..8),
    ) {
        let setup = as_run(&setup, &bound);
        let before = key(&setup, &bound);
        let (mut after_setup, mut after_bound) = (setup.clone(), bound);
        for m in &mutations {
            if apply_dead(&mut after_setup, &mut after_bound, m) {
                // Unbinding a stage whose op takes TEXTURE in a slot the op
                // never reads (PREMODULATE's ARG2) is not dead: the op then
                // runs as SELECTARG1(CURRENT) (`as_run`), as in the live test.
                prop_assume!(as_run(&after_setup, &after_bound) == after_setup);
                let after = key(&after_setup, &after_bound);
                prop_assert_eq!(&before, &after, "{:?} changed the key\n{}\n{}", m, before, after);
            }
        }
        check_interface(&after_setup, &after_bound, &before);
    }

    #[test]
    fn live_state_always_changes_the_key(
        (setup, bound) in setup_with(any_stage()),
        pick_stage in 0..MAX_STAGES,
        change in 0usize..4,
        op in proptest::sample::select(ops()),
        new_arg in arg(),
        slot in 0usize..3,
    ) {
        let setup = as_run(&setup, &bound);
        let before = key(&setup, &bound);
        prop_assume!(!before.stages.is_empty());
        let ks = before.stages[pick_stage % before.stages.len()];
        let s = usize::from(ks.index);
        let (mut setup2, mut bound2) = (setup.clone(), bound);
        let st = &mut setup2.stages[s];
        match change {
            // A different colour op (DISABLE would also change it, by ending the cascade).
            0 => {
                prop_assume!(op != st.color.op);
                st.color.op = op;
            }
            // A different value in an argument slot the colour op reads.
            1 => {
                let read: Vec<usize> = (0..3).filter(|&j| st.color.op.reads_args()[j]).collect();
                prop_assume!(!read.is_empty());
                let j = read[slot % read.len()];
                prop_assume!(new_arg != st.color.args[j]);
                st.color.args[j] = new_arg;
            }
            // A texture bound to, or taken from, a sampling stage.
            2 => {
                prop_assume!(ks.texture != StageTexture::None);
                bound2[s] = !bound2[s];
            }
            // Another coordinate set for a bound sampling stage.
            _ => {
                prop_assume!(matches!(ks.texture, StageTexture::Bound { .. }));
                st.texcoord_index = (st.texcoord_index + 1 + slot as u32) % 8;
            }
        }
        // A new op or argument reading an unbound TEXTURE is rewritten away.
        prop_assume!(change == 2 || as_run(&setup2, &bound2) == setup2);
        let after = key(&setup2, &bound2);
        prop_assert_ne!(&before, &after, "change {} to stage {} kept the key {}", change, s, before);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The key of a setup equals the key of the setup as Direct3D runs it.
    #[test]
    fn unbound_reads_run_as_select_current((setup, bound) in setup_with(any_stage())) {
        let run = as_run(&setup, &bound);
        prop_assert_eq!(key(&setup, &bound), key(&run, &bound));
        let rewritten = (0..setup.active_stage_count()).any(|n| setup.stages[n] != run.stages[n]);
        let recorded = (0..setup.active_stage_count())
            .any(|n| texstage_shadergen::key::as_run(&setup.stages[n], bound[n]).1.any());
        prop_assert_eq!(recorded, rewritten);
    }
}

#[test]
fn disable_then_anything_equals_disable_alone() {
    // A fixed instance of (a): stage 1 DISABLE, stages 2.. fully written.
    let mut a = StageSetup::default();
    a.stages[0].color.op = TextureOp::DotProduct3;
    let mut b = a.clone();
    for s in 2..MAX_STAGES {
        b.stages[s].color.op = TextureOp::Lerp;
        b.stages[s].alpha.op = TextureOp::AddSmooth;
        b.stages[s].color.args[0] = Arg::plain(ArgSource::Temp);
    }
    let bound = [true; MAX_STAGES];
    assert_eq!(key(&a, &bound), key(&b, &bound));
}

/// A BUMPENVMAP stage passes CURRENT through and writes nothing, so its
/// RESULTARG is dead; the key still records it (a needless cache split).
#[test]
fn bump_stage_result_target_does_not_change_the_key() {
    let mut a = StageSetup::default();
    a.stages[0].color.op = TextureOp::BumpEnvMap;
    a.stages[1].color.op = TextureOp::Modulate;
    a.stages[1].alpha.op = TextureOp::SelectArg1;
    let mut b = a.clone();
    b.stages[0].result = ResultTarget::Temp;
    let bound = [true; MAX_STAGES];
    let [sa, sb] = [&a, &b].map(|s| compile(s, &flat_kinds(&bound), &Options::default()).expect("compiles"));
    assert_eq!(sa.fragment_spirv, sb.fragment_spirv, "the shaders are the same");
    assert_eq!(sa.key, sb.key);
}
