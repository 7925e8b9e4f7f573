//! The semantics points of docs/sources.md section d, one test each, named after the point.

use texstage_model::{Arg, ArgSource as Src, ResultTarget, TextureImage, TextureOp as Op};

use super::{a, assert_close, comp, op12, rep, select, Fixture, D, F, K, S, T};
use crate::texture::Filter;
use crate::{CombinerOutcome, ReferenceError, SamplerState, UNBOUND_TEXTURE};

const CUR: Src = Src::Current;
const DIF: Src = Src::Diffuse;
const TEX: Src = Src::Texture;
const TMP: Src = Src::Temp;

#[test]
fn color_op_disable_ends_the_cascade() {
    let mut f = Fixture::new();
    f.stage(0, select(Src::TFactor), select(Src::TFactor));
    f.stage(1, select(TEX), select(TEX));
    f.setup.stages[1].color.op = Op::Disable;
    // Stage 2 is enabled but comes after the DISABLE: ignored.
    f.stage(2, select(Src::Specular), select(Src::Specular));
    let r = f.run();
    assert_close(r.color, F, "output");
    assert_eq!(r.trace.stages.len(), 1);
}

#[test]
fn current_starts_as_diffuse() {
    let mut f = Fixture::new();
    f.stage(0, select(CUR), select(CUR));
    assert_close(f.run().color, D, "CURRENT at stage 0");
}

#[test]
fn temp_starts_at_zero() {
    let mut f = Fixture::new();
    f.stage(0, select(TMP), select(TMP));
    assert_close(f.run().color, [0.0; 4], "TEMP at stage 0");
}

#[test]
fn result_temp_writes_temp_instead_of_current() {
    let mut f = Fixture::new();
    f.stage(0, select(Src::Specular), select(Src::Specular));
    f.setup.stages[0].result = ResultTarget::Temp;
    f.stage(
        1,
        op12(Op::Modulate, a(TMP), a(CUR)),
        op12(Op::Modulate, a(TMP), a(CUR)),
    );
    let r = f.run();
    let s0 = &r.trace.stages[0];
    assert_close(s0.temp_after, S, "TEMP after stage 0");
    assert_close(s0.current_after, D, "CURRENT after stage 0 (untouched)");
    // S·D
    assert_close(r.color, [0.02, 0.12, 0.3, 0.56], "stage 1");
}

#[test]
fn final_pixel_is_current_even_when_the_last_stage_writes_temp() {
    // No DXVK fix-up forcing the last stage to CURRENT (lib docs, choice 3).
    let mut f = Fixture::new();
    f.stage(0, select(TEX), select(TEX));
    f.setup.stages[0].result = ResultTarget::Temp;
    let r = f.run();
    assert_close(r.color, D, "output is the untouched CURRENT");
    assert_close(r.trace.stages[0].temp_after, T, "TEMP got the result");
}

#[test]
fn dotproduct3_color_op_writes_alpha_and_ignores_alphaop() {
    let mut f = Fixture::new();
    f.stage(0, op12(Op::DotProduct3, a(TEX), a(Src::Constant)), select(DIF));
    let r = f.run();
    assert_close(r.color, [0.04; 4], "DOT3 broadcast");
    let alpha = &r.trace.stages[0].alpha;
    assert_eq!(alpha.outcome, CombinerOutcome::OverriddenByDotProduct3);
    assert_eq!(alpha.op, Op::SelectArg1);
    assert!(alpha.args.is_empty());
}

#[test]
fn alphaop_disable_keeps_the_previous_alpha_of_the_destination() {
    let mut f = Fixture::new();
    f.stage(0, select(TEX), select(Src::TFactor));
    f.stage(1, select(DIF), select(DIF));
    f.setup.stages[1].alpha.op = Op::Disable;
    let r = f.run();
    assert_close(r.color, [D[0], D[1], D[2], F[3]], "CURRENT keeps stage 0 alpha");
    assert_eq!(r.trace.stages[1].alpha.outcome, CombinerOutcome::KeptPrevious);

    // The destination is TEMP: TEMP's alpha (still 0) is kept.
    f.setup.stages[1].result = ResultTarget::Temp;
    let r = f.run();
    assert_close(
        r.trace.stages[1].temp_after,
        [D[0], D[1], D[2], 0.0],
        "TEMP keeps its alpha",
    );
}

#[test]
fn complement_applies_before_alpha_replicate() {
    let mut f = Fixture::new();
    let both = Arg {
        complement: true,
        alpha_replicate: true,
        ..a(TEX)
    };
    f.stage(
        0,
        op12(Op::SelectArg1, both, a(CUR)),
        op12(Op::SelectArg1, both, a(CUR)),
    );
    let r = f.run();
    assert_close(r.color, [0.6; 4], "(1 − T).aaaa");
    let arg = r.trace.stages[0].color.args[0];
    assert_close(arg.source, T, "traced source");
    assert_close(arg.modified, [0.6; 4], "traced modified");
}

#[test]
fn alpha_args_read_the_alpha_of_the_modified_argument() {
    let mut f = Fixture::new();
    // ALPHAOP MODULATE((1 − T), K.aaaa): alpha lanes (1 − 0.4)·0.2.
    f.stage(0, select(DIF), op12(Op::Modulate, comp(TEX), rep(Src::Constant)));
    let r = f.run();
    assert!((r.color[3] - 0.12).abs() < 1e-6, "{:?}", r.color);
    assert_close(r.trace.stages[0].alpha.args[1].modified, [K[3]; 4], "K.aaaa");
}

#[test]
fn clamping_happens_only_inside_ops() {
    // Out-of-range diffuse: neither the argument nor SELECTARG1 clamps it.
    let mut f = Fixture::new();
    f.inputs.diffuse = [1.5, -0.25, 0.5, 2.0];
    f.stage(0, select(DIF), select(DIF));
    assert_close(f.run().color, [1.5, -0.25, 0.5, 2.0], "SELECTARG1 passes through");
    // ADD(1 − D, S) clamps once, after the sum: sat(−0.5 + 0.1) = 0, where a
    // clamped argument would have given 0 + 0.1.
    f.stage(0, op12(Op::Add, comp(DIF), a(Src::Specular)), select(DIF));
    let r = f.run();
    assert_close(r.color, [0.0, 1.0, 1.0, 2.0], "ADD");
    assert_close(
        r.trace.stages[0].color.args[0].modified,
        [-0.5, 1.25, 0.5, -1.0],
        "unclamped argument",
    );
}

#[test]
fn an_op_reading_an_unbound_texture_passes_current_through() {
    // SELECTARG1(TEXTURE) in colour and alpha, nothing bound: CURRENT (diffuse).
    let mut f = Fixture::new();
    f.textures[0] = None;
    f.stage(0, select(TEX), select(TEX));
    let r = f.run();
    assert_close(r.color, D, "SELECTARG1(unbound TEXTURE)");
    assert!(!r.trace.stages[0].texture_bound);
    assert_eq!(r.trace.stages[0].color.op, Op::SelectArg1);
    assert_eq!(r.trace.stages[0].color.args[0].arg.source, Src::Current);
    // The default MODULATE(TEXTURE, CURRENT) at stage 0: the Gouraud diffuse,
    // not black and not diffuse².
    let mut f = Fixture::new();
    f.textures[0] = None;
    f.stage(
        0,
        op12(Op::Modulate, a(TEX), a(Src::Current)),
        op12(Op::Modulate, a(TEX), a(Src::Current)),
    );
    assert_close(f.run().color, D, "MODULATE(unbound TEXTURE, CURRENT)");
    // ARG0 counts only for the ops that read it: LERP(TEXTURE, TFACTOR, DIFFUSE)
    // is rewritten, SELECTARG2 of TEXTURE in ARG1 is not.
    let mut f = Fixture::new();
    f.textures[0] = None;
    f.stage(0, op12(Op::SelectArg2, a(TEX), a(Src::TFactor)), select(DIF));
    assert_close(f.run().color, [F[0], F[1], F[2], D[3]], "SELECTARG2 ignores ARG1");
}

#[test]
fn unbound_op_follows_wines_argument_rule() {
    use texstage_model::stage::Combiner;
    let comb = |op, a0, a1, a2| Combiner {
        op,
        args: [a0, a1, a2].map(Arg::plain),
    };
    let rewritten =
        |c: Combiner| crate::evaluate::unbound_op(&c).op == Op::SelectArg1 && c.op != Op::SelectArg1;
    assert!(rewritten(comb(Op::Lerp, TEX, Src::Diffuse, Src::TFactor)));
    assert!(rewritten(comb(Op::MultiplyAdd, TEX, Src::Diffuse, Src::TFactor)));
    assert!(
        !rewritten(comb(Op::Modulate, TEX, Src::Diffuse, Src::TFactor)),
        "MODULATE ignores ARG0"
    );
    assert!(rewritten(comb(Op::Modulate, Src::Current, Src::Diffuse, TEX)));
    assert!(!rewritten(comb(Op::SelectArg2, Src::Current, TEX, Src::Diffuse)));
    assert!(
        !rewritten(comb(Op::BumpEnvMap, Src::Current, TEX, Src::Current)),
        "bump ops pass through already"
    );
    assert!(!rewritten(comb(Op::Disable, Src::Current, TEX, Src::Current)));
    let sel = crate::evaluate::unbound_op(&comb(Op::SelectArg1, Src::Current, TEX, Src::Current));
    assert_eq!((sel.op, sel.args[1]), (Op::SelectArg1, Arg::plain(Src::Current)));
}

#[test]
fn implicit_sampling_of_an_unbound_texture_reads_opaque_black() {
    // BLENDTEXTUREALPHA(TFACTOR, DIFFUSE) reads no TEXTURE argument, so it is
    // not rewritten; its α is the unbound texture's alpha, 1: TFACTOR.
    let mut f = Fixture::new();
    f.textures[0] = None;
    f.stage(
        0,
        op12(Op::BlendTextureAlpha, a(Src::TFactor), a(Src::Diffuse)),
        select(DIF),
    );
    assert_eq!(UNBOUND_TEXTURE, [0.0, 0.0, 0.0, 1.0]);
    assert_close(
        f.run().color,
        [F[0], F[1], F[2], D[3]],
        "BLENDTEXTUREALPHA, unbound",
    );
}

#[test]
fn tfactor_constant_and_specular_sources() {
    for (source, want) in [
        (Src::TFactor, F),
        (Src::Constant, K),
        (Src::Specular, S),
        (DIF, D),
    ] {
        let mut f = Fixture::new();
        f.stage(0, select(source), select(source));
        assert_close(f.run().color, want, source.d3d_name());
    }
    // The constant is per stage.
    let mut f = Fixture::new();
    f.stage(0, select(TEX), select(TEX));
    f.stage(1, select(Src::Constant), select(Src::Constant));
    f.setup.stages[1].constant = 0xff00_00ff;
    assert_close(f.run().color, [0.0, 0.0, 1.0, 1.0], "stage 1 CONSTANT");
}

fn black_white() -> TextureImage {
    TextureImage {
        width: 2,
        height: 1,
        rgba8: [[0, 0, 0, 255], [255, 255, 255, 255]].concat(),
        rgba16f: Vec::new(),
    }
}

#[test]
fn texture_coordinates_come_from_texcoord_index() {
    let mut f = Fixture::new();
    f.textures[0] = Some(black_white());
    f.samplers[0] = SamplerState {
        mag_filter: Filter::Point,
        ..SamplerState::default()
    };
    f.inputs.texcoords[0] = [0.25, 0.5, 0.0, 1.0];
    f.inputs.texcoords[3] = [0.75, 0.5, 0.0, 1.0];
    f.stage(0, select(TEX), select(TEX));
    assert_close(f.run().color, [0.0, 0.0, 0.0, 1.0], "set 0");
    f.setup.stages[0].texcoord_index = 3;
    let r = f.run();
    assert_close(r.color, [1.0; 4], "set 3");
    assert_eq!(r.trace.stages[0].texcoord, [0.75, 0.5]);
}

#[test]
fn texcoord_index_out_of_range_is_an_error() {
    let mut f = Fixture::new();
    f.setup.stages[0].texcoord_index = 8;
    assert_eq!(
        f.try_run(),
        Err(ReferenceError::TexcoordIndexOutOfRange { stage: 0, index: 8 })
    );
    // On a stage after the cascade's end it is never read.
    f.setup.stages[0].texcoord_index = 0;
    f.setup.stages[5].texcoord_index = u32::MAX;
    assert!(f.try_run().is_ok());
}

#[test]
fn malformed_texture_is_an_error() {
    let mut f = Fixture::new();
    f.textures[0] = Some(TextureImage {
        width: 2,
        height: 2,
        rgba8: vec![0; 4],
        rgba16f: Vec::new(),
    });
    assert!(matches!(
        f.try_run(),
        Err(ReferenceError::MalformedTexture {
            stage: 0,
            bytes: 4,
            ..
        })
    ));
}

/// A stage-0 bump texel: du = 127 → 1, dv = 0x81 → −1, L = 153 → 0.6.
const BUMP: [u8; 4] = [127, 0x81, 153, 255];

#[test]
fn bump_env_map_perturbs_the_next_stage_coordinates() {
    let mut f = Fixture::new();
    f.textures[0] = Some(TextureImage::solid(1, 1, BUMP).bump_decoded());
    f.stage(0, op12(Op::BumpEnvMap, a(TEX), a(CUR)), select(TEX));
    f.setup.stages[0].bump_env_mat = [0.25, 0.125, 0.5, -0.25]; // M00, M01, M10, M11
    f.stage(1, select(TEX), select(CUR));
    f.inputs.texcoords[1] = [0.5, 0.25, 0.0, 1.0];
    let r = f.run();
    let (s0, s1) = (&r.trace.stages[0], &r.trace.stages[1]);
    // The bump stage writes nothing: CURRENT's colour and alpha pass through
    // and its alpha op (SELECTARG1 TEXTURE) is skipped, as in Wine (choice 6).
    assert_eq!(s0.color.outcome, CombinerOutcome::BumpPassThrough);
    assert_eq!(s0.alpha.outcome, CombinerOutcome::BumpPassThrough);
    assert_close(s0.current_after, D, "bump stage output");
    // u' = 0.5 + 0.25·1 + 0.5·(−1), v' = 0.25 + 0.125·1 + (−0.25)·(−1)
    assert_eq!(s1.bump_offset, Some([-0.25, 0.375]));
    assert_close(
        [s1.texcoord[0], s1.texcoord[1], 0.0, 0.0],
        [0.25, 0.625, 0.0, 0.0],
        "stage 1 coordinates",
    );
    // Stage 1 selects its texture's colour and CURRENT's alpha, which the bump stage left alone.
    assert_close(r.color, [T[0], T[1], T[2], D[3]], "stage 1 output");
    // Stage 2 is not perturbed.
    f.stage(2, select(TEX), select(TEX));
    assert_eq!(f.run().trace.stages[2].bump_offset, None);
}

#[test]
fn bump_luminance_scales_all_four_channels_of_the_next_sample() {
    let mut f = Fixture::new();
    f.textures[0] = Some(TextureImage::solid(1, 1, BUMP).bump_decoded());
    f.stage(0, op12(Op::BumpEnvMapLuminance, a(TEX), a(CUR)), select(CUR));
    f.setup.stages[0].bump_env_lscale = 0.5;
    f.setup.stages[0].bump_env_loffset = 0.1;
    f.stage(1, select(TEX), select(TEX));
    // sat(L·0.5 + 0.1) ≈ 0.4, times T; L = 0.6 stored as f16 (0.60009766).
    let k = texstage_model::half::round(0.6) * 0.5 + 0.1;
    assert_close(f.run().color, T.map(|t| t * k), "scaled sample");
    // LSCALE and LOFFSET default to 0: black (docs/sources.md d.12).
    f.setup.stages[0].bump_env_lscale = 0.0;
    f.setup.stages[0].bump_env_loffset = 0.0;
    assert_close(f.run().color, [0.0; 4], "default luminance");
    // The factor is clamped: 0.6·4 + 0 → 1.
    f.setup.stages[0].bump_env_lscale = 4.0;
    assert_close(f.run().color, T, "clamped factor");
}

/// A bump stage right after a BUMPENVMAPLUMINANCE stage reads its texel
/// scaled by that stage's luminance factor, offset included (Wine scales
/// the texel in place, `shader_glsl_generate_ffp_fragment_shader`).
#[test]
fn bump_after_luminance_reads_its_scaled_texel() {
    let mut f = Fixture::new();
    f.textures[0] = Some(TextureImage::solid(1, 1, BUMP).bump_decoded());
    f.textures[1] = Some(TextureImage::solid(1, 1, BUMP).bump_decoded());
    f.stage(0, op12(Op::BumpEnvMapLuminance, a(TEX), a(CUR)), select(CUR));
    f.stage(1, op12(Op::BumpEnvMap, a(TEX), a(CUR)), select(CUR));
    f.setup.stages[1].bump_env_mat = [0.25, 0.0, 0.0, 0.25];
    f.stage(2, select(TEX), select(TEX));
    // LSCALE 0, LOFFSET 0.5: stage 1's (du, dv) = (1, −1) become (0.5, −0.5).
    f.setup.stages[0].bump_env_loffset = 0.5;
    assert_eq!(f.run().trace.stages[2].bump_offset, Some([0.125, -0.125]));
    // Factor 0: no offset at all.
    f.setup.stages[0].bump_env_loffset = 0.0;
    assert_eq!(f.run().trace.stages[2].bump_offset, Some([0.0, 0.0]));
}

#[test]
fn premodulate_multiplies_the_next_stage_current_reads() {
    let mut f = Fixture::new();
    f.stage(0, op12(Op::PreModulate, a(Src::TFactor), a(CUR)), select(DIF));
    f.stage(1, select(CUR), select(CUR));
    let r = f.run();
    // rgb: F·T (colour op was PREMODULATE); alpha: D.a, not premodulated.
    assert_close(r.color, [0.16, 0.08, 0.0, 0.8], "stage 1 CURRENT");
    assert_close(
        r.trace.stages[1].current_in,
        [0.16, 0.08, 0.0, 0.8],
        "traced CURRENT in",
    );
    // Alpha PREMODULATE as well.
    f.stage(
        0,
        op12(Op::PreModulate, a(Src::TFactor), a(CUR)),
        op12(Op::PreModulate, a(Src::TFactor), a(CUR)),
    );
    assert_close(f.run().color, [0.16, 0.08, 0.0, 0.24], "both lanes");
    // Only the next stage sees the product.
    f.stage(2, select(CUR), select(CUR));
    assert_close(
        f.run().color,
        [0.16, 0.08, 0.0, 0.24],
        "stage 2 sees stage 1's output",
    );
}

#[test]
fn combiners_read_registers_from_before_the_stage() {
    // Colour writes CURRENT = F; the alpha op's DOT3 of CURRENT still sees D:
    // 4·((−0.3)² + (−0.1)² + 0.1²) = 0.44 (with F it would be 1.4 → 1).
    let mut f = Fixture::new();
    f.stage(0, select(Src::TFactor), op12(Op::DotProduct3, a(CUR), a(CUR)));
    assert_close(f.run().color, [F[0], F[1], F[2], 0.44], "parallel combiners");
}
