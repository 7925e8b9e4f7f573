//! Constant-input renders: every op in colour and alpha, with and without
//! COMPLEMENT and ALPHAREPLICATE, checked pixel by pixel against the CPU
//! reference within [`ROUNDING`] (measured: 0.50/255 at most, on every op).

use texstage_model::stage::{Arg, ArgSource, TextureOp};
use texstage_model::StageSetup;

use crate::harness::{assert_within, render_and_compare, with_renderer, with_solid_textures, ROUNDING};

/// Every combining op.
fn ops() -> impl Iterator<Item = TextureOp> {
    TextureOp::ALL.iter().copied().filter(|op| op.combines())
}

const DIFFUSE: [f32; 4] = [0.8, 0.3, 0.55, 0.7];
const TEXEL: [u8; 4] = [200, 40, 120, 90];
const TFACTOR: u32 = 0x6040_a0e0;

fn modified(source: ArgSource, complement: bool, alpha_replicate: bool) -> Arg {
    Arg {
        source,
        complement,
        alpha_replicate,
    }
}

/// Stage 0 runs `op` on colour and alpha with the given modifiers; the
/// arguments are TEXTURE, DIFFUSE/CURRENT and TFACTOR so every slice source
/// is read somewhere.
fn setup(op: TextureOp, complement: bool, alpha_replicate: bool) -> StageSetup {
    let mut s = StageSetup::default();
    s.render.texture_factor = TFACTOR;
    let st = &mut s.stages[0];
    st.color.op = op;
    st.color.args = [
        modified(ArgSource::TFactor, false, false),
        modified(ArgSource::Texture, complement, false),
        modified(ArgSource::Current, false, alpha_replicate),
    ];
    st.alpha.op = op;
    st.alpha.args = [
        modified(ArgSource::Diffuse, complement, false),
        modified(ArgSource::TFactor, false, alpha_replicate),
        modified(ArgSource::Texture, complement, false),
    ];
    s
}

#[test]
fn gpu_every_op_matches_the_reference_with_constant_inputs() {
    with_renderer(|r| {
        for op in ops() {
            for (complement, alpha_replicate) in [(false, false), (true, false), (false, true), (true, true)]
            {
                let prepared = with_solid_textures(setup(op, complement, alpha_replicate), &[TEXEL]);
                let cmp = render_and_compare(r, &prepared, DIFFUSE, [0.0; 4], [8, 8]);
                let what = format!(
                    "{} complement={complement} alphareplicate={alpha_replicate}",
                    op.d3d_name()
                );
                assert_within(&cmp, ROUNDING, &what);
            }
        }
    });
}

#[test]
fn gpu_four_stage_cascade_with_temp_matches_the_reference() {
    with_renderer(|r| {
        let mut s = StageSetup::default();
        s.render.texture_factor = 0x80ff_8040;
        let plain = Arg::plain;
        // 0: DOT3(texture, tfactor) -> current; 1: MODULATE2X(texture, diffuse) -> temp;
        // 2: ADDSIGNED(temp, current); 3: SUBTRACT(1-current, tfactor.a).
        let ops = [
            (
                TextureOp::DotProduct3,
                plain(ArgSource::Texture),
                plain(ArgSource::TFactor),
            ),
            (
                TextureOp::Modulate2x,
                plain(ArgSource::Texture),
                plain(ArgSource::Diffuse),
            ),
            (
                TextureOp::AddSigned,
                plain(ArgSource::Temp),
                plain(ArgSource::Current),
            ),
            (
                TextureOp::Subtract,
                modified(ArgSource::Current, true, false),
                modified(ArgSource::TFactor, false, true),
            ),
        ];
        for (n, (op, a1, a2)) in ops.into_iter().enumerate() {
            let st = &mut s.stages[n];
            st.color.op = op;
            st.color.args[1] = a1;
            st.color.args[2] = a2;
            st.alpha.op = TextureOp::Modulate;
            st.alpha.args[1] = a1;
            st.alpha.args[2] = a2;
        }
        s.stages[1].result = texstage_model::ResultTarget::Temp;
        let prepared = with_solid_textures(s, &[[30, 220, 180, 255], [250, 128, 10, 200]]);
        let cmp = render_and_compare(r, &prepared, DIFFUSE, [0.0; 4], [8, 8]);
        assert_within(&cmp, ROUNDING, "four-stage cascade");
    });
}

#[test]
fn gpu_stage_zero_disable_outputs_diffuse() {
    with_renderer(|r| {
        let mut s = StageSetup::default();
        s.stages[0].color.op = TextureOp::Disable;
        let prepared = with_solid_textures(s, &[]);
        let cmp = render_and_compare(r, &prepared, DIFFUSE, [0.0; 4], [4, 4]);
        assert_within(&cmp, ROUNDING, "stage 0 DISABLE");
    });
}

#[test]
fn gpu_unbound_texture_passes_current_through_like_the_reference() {
    with_renderer(|r| {
        // Stage 0 MODULATE(TEXTURE, CURRENT) with nothing bound runs as
        // SELECTARG1(CURRENT) on both (wined3d is_invalid_op).
        let prepared = with_solid_textures(StageSetup::default(), &[]);
        let cmp = render_and_compare(r, &prepared, DIFFUSE, [0.0; 4], [4, 4]);
        assert_within(&cmp, ROUNDING, "unbound texture");
    });
}

#[test]
fn gpu_bump_op_as_alpha_op_keeps_alpha_like_the_reference() {
    with_renderer(|r| {
        for op in [TextureOp::BumpEnvMap, TextureOp::BumpEnvMapLuminance] {
            let mut s = setup(TextureOp::Modulate, false, false);
            s.stages[0].alpha.op = op;
            let prepared = with_solid_textures(s, &[TEXEL]);
            let cmp = render_and_compare(r, &prepared, DIFFUSE, [0.0; 4], [4, 4]);
            assert_within(&cmp, ROUNDING, &format!("ALPHAOP {}", op.d3d_name()));
        }
    });
}

/// A BUMPENVMAP stage whose ALPHAOP would change alpha: texstage skips it,
/// as Wine does (DXVK evaluates it; docs/sources.md b.8), on both the
/// GPU and the reference, and with RESULTARG = TEMP the stage writes nothing.
#[test]
fn gpu_bump_stage_alpha_op_is_skipped_on_gpu_and_reference() {
    with_renderer(|r| {
        for result in [
            texstage_model::ResultTarget::Current,
            texstage_model::ResultTarget::Temp,
        ] {
            let mut s = StageSetup::default();
            s.render.texture_factor = TFACTOR;
            s.stages[0].color.op = TextureOp::BumpEnvMap;
            s.stages[0].alpha.op = TextureOp::SelectArg1;
            s.stages[0].alpha.args[1] = Arg::plain(ArgSource::TFactor);
            s.stages[0].result = result;
            s.stages[1].color.op = TextureOp::SelectArg1;
            s.stages[1].color.args[1] = Arg::plain(ArgSource::Current);
            s.stages[1].alpha.op = TextureOp::Add;
            s.stages[1].alpha.args[1] = Arg::plain(ArgSource::Current);
            s.stages[1].alpha.args[2] = Arg::plain(ArgSource::Temp);
            let prepared = with_solid_textures(s, &[[0, 0, 255, 255], TEXEL]);
            let cmp = render_and_compare(r, &prepared, DIFFUSE, [0.0; 4], [4, 4]);
            assert_within(
                &cmp,
                ROUNDING,
                &format!("bump stage ALPHAOP with RESULTARG {result:?}"),
            );
            // The hand value: CURRENT = diffuse and TEMP = 0 after the bump stage,
            // so stage 1's alpha is diffuse.a (0.7), not TFACTOR.a (0x60/255).
            let inputs = texstage_reference::PixelInputs {
                diffuse: DIFFUSE,
                ..Default::default()
            };
            let want = texstage_reference::evaluate_pixel::<texstage_reference::FloatArith>(
                &prepared.setup,
                &prepared.bindings,
                &inputs,
                None,
            )
            .expect("reference evaluates")
            .color;
            assert!(
                (want[3] - DIFFUSE[3]).abs() < 1e-6,
                "alpha {} with RESULTARG {result:?}",
                want[3]
            );
        }
    });
}

/// PREMODULATE (DXVK v3's reading, docs/sources.md b.6): the stage outputs ARG1 and the
/// next stage's CURRENT reads see C·T; two in a row chain the products.
#[test]
fn gpu_premodulate_chain_matches_the_reference() {
    with_renderer(|r| {
        let mut s = StageSetup::default();
        s.render.texture_factor = TFACTOR;
        for n in 0..2 {
            s.stages[n].color.op = TextureOp::PreModulate;
            s.stages[n].color.args[1] = Arg::plain(ArgSource::Current);
            s.stages[n].alpha.op = TextureOp::PreModulate;
            s.stages[n].alpha.args[1] = Arg::plain(ArgSource::Current);
        }
        s.stages[2].color.op = TextureOp::Add;
        s.stages[2].color.args[1] = Arg::plain(ArgSource::Current);
        s.stages[2].color.args[2] = Arg::plain(ArgSource::TFactor);
        s.stages[2].alpha.op = TextureOp::SelectArg1;
        s.stages[2].alpha.args[1] = Arg::plain(ArgSource::Current);
        let prepared = with_solid_textures(s, &[TEXEL, [128, 255, 64, 200], [10, 20, 30, 40]]);
        let cmp = render_and_compare(r, &prepared, DIFFUSE, [0.0; 4], [4, 4]);
        assert_within(&cmp, ROUNDING, "PREMODULATE chain");
    });
}
