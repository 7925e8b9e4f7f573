//! Every op, as colour op and as alpha op, against values computed by hand
//! from the formulas of docs/sources.md section b. Registers: see the parent module
//! (D, S, T, F, K). Colour cases run with ALPHAOP = SELECTARG1(DIFFUSE),
//! alpha cases with COLOROP = SELECTARG1(DIFFUSE).

use texstage_model::stage::Combiner;
use texstage_model::{ArgSource as Src, TextureOp as Op};

use super::{a, assert_close, comp, op, op12, rep, select, Fixture, D};

const CUR: Src = Src::Current;
const DIF: Src = Src::Diffuse;
const TEX: Src = Src::Texture;
const SPE: Src = Src::Specular;
const TFA: Src = Src::TFactor;
const CON: Src = Src::Constant;

/// (combiner, expected rgb). T = (0.8, 0.2, 1.0, 0.4), D = (0.2, 0.4, 0.6, 0.8),
/// S = (0.1, 0.3, 0.5, 0.7), F = (0.2, 0.4, 0.0, 0.6), K = (0.8, 0.6, 0.4, 0.2).
fn color_cases() -> Vec<(Combiner, [f32; 3])> {
    vec![
        // 1 − T
        (op12(Op::SelectArg1, comp(TEX), a(DIF)), [0.2, 0.8, 0.0]),
        // D.aaa
        (op12(Op::SelectArg2, a(TEX), rep(DIF)), [0.8, 0.8, 0.8]),
        // T·D
        (op12(Op::Modulate, a(TEX), a(DIF)), [0.16, 0.08, 0.6]),
        // sat(2·T·D): b = 1.2 → 1
        (op12(Op::Modulate2x, a(TEX), a(DIF)), [0.32, 0.16, 1.0]),
        // sat(4·T·D)
        (op12(Op::Modulate4x, a(TEX), a(DIF)), [0.64, 0.32, 1.0]),
        // sat(T + S): b = 1.5 → 1
        (op12(Op::Add, a(TEX), a(SPE)), [0.9, 0.5, 1.0]),
        // sat((1 − T) + S − 0.5): (0.2+0.1−0.5, 0.8+0.3−0.5, 0+0.5−0.5)
        (op12(Op::AddSigned, comp(TEX), a(SPE)), [0.0, 0.6, 0.0]),
        // sat(2·(T + S − 0.5)): (2·0.4, 2·0.0, 2·1.0 → 1)
        (op12(Op::AddSigned2x, a(TEX), a(SPE)), [0.8, 0.0, 1.0]),
        // sat(T − D)
        (op12(Op::Subtract, a(TEX), a(DIF)), [0.6, 0.0, 0.4]),
        // sat(T + D·(1 − T))
        (op12(Op::AddSmooth, a(TEX), a(DIF)), [0.84, 0.52, 1.0]),
        // T·D.a + F·(1 − D.a), D.a = 0.8
        (op12(Op::BlendDiffuseAlpha, a(TEX), a(TFA)), [0.68, 0.24, 0.8]),
        // D·T.a + S·(1 − T.a), T.a = 0.4; no argument reads TEXTURE
        (op12(Op::BlendTextureAlpha, a(DIF), a(SPE)), [0.14, 0.34, 0.54]),
        // T·F.a + D·(1 − F.a), F.a = 0.6
        (op12(Op::BlendFactorAlpha, a(TEX), a(DIF)), [0.56, 0.28, 0.84]),
        // T·C.a + S·(1 − C.a), C = D at stage 0
        (op12(Op::BlendCurrentAlpha, a(TEX), a(SPE)), [0.66, 0.22, 0.9]),
        // α comes from the raw TEXTURE, not from the complemented argument:
        // (1 − T)·0.4 + S·0.6
        (op12(Op::BlendTextureAlpha, comp(TEX), a(SPE)), [0.14, 0.5, 0.3]),
        // sat(D + S·(1 − T.a))
        (op12(Op::BlendTextureAlphaPm, a(DIF), a(SPE)), [0.26, 0.58, 0.9]),
        // outputs ARG1
        (op12(Op::PreModulate, a(TEX), a(DIF)), [0.8, 0.2, 1.0]),
        // sat(T + T.a·D)
        (op12(Op::ModulateAlphaAddColor, a(TEX), a(DIF)), [0.88, 0.36, 1.0]),
        // sat(T·D + T.a)
        (op12(Op::ModulateColorAddAlpha, a(TEX), a(DIF)), [0.56, 0.48, 1.0]),
        // sat(T + (1 − T.a)·D)
        (
            op12(Op::ModulateInvAlphaAddColor, a(TEX), a(DIF)),
            [0.92, 0.44, 1.0],
        ),
        // sat((1 − T)·D + T.a)
        (
            op12(Op::ModulateInvColorAddAlpha, a(TEX), a(DIF)),
            [0.44, 0.72, 0.4],
        ),
        // ARG1 = T.aaaa = 0.4: sat(0.4 + 0.4·D)
        (
            op12(Op::ModulateAlphaAddColor, rep(TEX), a(DIF)),
            [0.48, 0.56, 0.64],
        ),
        // 4·((0.3)(0.3) + (−0.3)(0.1) + (0.5)(−0.1)) = 0.04
        (op12(Op::DotProduct3, a(TEX), a(CON)), [0.04, 0.04, 0.04]),
        // 4·(0.09 + 0.09 + 0.25) = 1.72 → 1
        (op12(Op::DotProduct3, a(TEX), a(TEX)), [1.0, 1.0, 1.0]),
        // sat(T·D + S)
        (op(Op::MultiplyAdd, [a(SPE), a(TEX), a(DIF)]), [0.26, 0.38, 1.0]),
        // D·T + (1 − D)·S
        (op(Op::Lerp, [a(DIF), a(TEX), a(SPE)]), [0.24, 0.26, 0.8]),
        // D.a·T + (1 − D.a)·S
        (op(Op::Lerp, [rep(DIF), a(TEX), a(SPE)]), [0.66, 0.22, 0.9]),
        // BUMPENVMAP passes CURRENT (= D) through
        (op12(Op::BumpEnvMap, a(TEX), a(DIF)), [0.2, 0.4, 0.6]),
        (op12(Op::BumpEnvMapLuminance, a(TEX), a(DIF)), [0.2, 0.4, 0.6]),
    ]
}

/// (combiner, expected alpha). Alpha lanes: T 0.4, D 0.8, S 0.7, F 0.6,
/// K 0.2, C = D.
fn alpha_cases() -> Vec<(Combiner, f32)> {
    vec![
        (select(TEX), 0.4),
        (op12(Op::SelectArg1, comp(TEX), a(DIF)), 0.6),
        (op12(Op::SelectArg2, a(TEX), a(SPE)), 0.7),
        (op12(Op::Modulate, a(TEX), a(DIF)), 0.32),
        (op12(Op::Modulate2x, a(TEX), a(DIF)), 0.64),
        (op12(Op::Modulate4x, a(TEX), a(DIF)), 1.0),
        (op12(Op::Add, a(TEX), a(SPE)), 1.0),
        (op12(Op::Add, a(TEX), a(CON)), 0.6),
        // 0.4 + 0.7 − 0.5
        (op12(Op::AddSigned, a(TEX), a(SPE)), 0.6),
        // 2·(0.4 + 0.2 − 0.5)
        (op12(Op::AddSigned2x, a(TEX), a(CON)), 0.2),
        (op12(Op::Subtract, a(DIF), a(TEX)), 0.4),
        (op12(Op::Subtract, a(TEX), a(DIF)), 0.0),
        // 0.4 + 0.8·0.6
        (op12(Op::AddSmooth, a(TEX), a(DIF)), 0.88),
        // 0.4·0.8 + 0.7·0.2
        (op12(Op::BlendDiffuseAlpha, a(TEX), a(SPE)), 0.46),
        // 0.8·0.4 + 0.7·0.6
        (op12(Op::BlendTextureAlpha, a(DIF), a(SPE)), 0.74),
        // 0.4·0.6 + 0.8·0.4
        (op12(Op::BlendFactorAlpha, a(TEX), a(DIF)), 0.56),
        (op12(Op::BlendCurrentAlpha, a(TEX), a(SPE)), 0.46),
        // 0.2 + 0.8·0.6
        (op12(Op::BlendTextureAlphaPm, a(CON), a(DIF)), 0.68),
        (op12(Op::PreModulate, a(TEX), a(DIF)), 0.4),
        // 0.4 + 0.4·0.8
        (op12(Op::ModulateAlphaAddColor, a(TEX), a(DIF)), 0.72),
        (op12(Op::ModulateColorAddAlpha, a(TEX), a(DIF)), 0.72),
        // 0.4 + 0.6·0.8
        (op12(Op::ModulateInvAlphaAddColor, a(TEX), a(DIF)), 0.88),
        (op12(Op::ModulateInvColorAddAlpha, a(TEX), a(DIF)), 0.88),
        // ARG1 = 1 − T, alpha 0.6: 0.6 + 0.6·0.8
        (op12(Op::ModulateAlphaAddColor, comp(TEX), a(DIF)), 1.0),
        // Alpha-only DOT3 dots the arguments' rgb (choice 5): as colour case.
        (op12(Op::DotProduct3, a(TEX), a(CON)), 0.04),
        // With ALPHAREPLICATE: 4·3·(0.4 − 0.5)(0.2 − 0.5) = 0.36
        (op12(Op::DotProduct3, rep(TEX), rep(CON)), 0.36),
        // 0.4·0.8 + 0.2
        (op(Op::MultiplyAdd, [a(CON), a(TEX), a(DIF)]), 0.52),
        // 0.4·0.8 + 0.6·0.7
        (op(Op::Lerp, [a(TEX), a(DIF), a(SPE)]), 0.74),
        // ARG0 = 1 − T: 0.6·0.8 + 0.4·0.7
        (op(Op::Lerp, [comp(TEX), a(DIF), a(SPE)]), 0.76),
        // Bump ops as ALPHAOP change nothing: CURRENT alpha = D.a.
        (op12(Op::BumpEnvMap, a(TEX), a(SPE)), 0.8),
    ]
}

#[test]
fn every_color_op_matches_its_formula() {
    for (i, (color, want)) in color_cases().into_iter().enumerate() {
        let mut f = Fixture::new();
        f.stage(0, color, select(DIF));
        let got = f.run().color;
        let what = format!("colour case {i} ({})", color.op.d3d_name());
        assert_close(
            [got[0], got[1], got[2], 0.0],
            [want[0], want[1], want[2], 0.0],
            &what,
        );
        // DOTPRODUCT3 writes alpha too; every other op leaves ALPHAOP's D.a.
        let want_a = if color.op == Op::DotProduct3 {
            want[0]
        } else {
            D[3]
        };
        assert!((got[3] - want_a).abs() < 1e-5, "{what}: alpha {}", got[3]);
    }
}

#[test]
fn every_alpha_op_matches_its_formula() {
    for (i, (alpha, want)) in alpha_cases().into_iter().enumerate() {
        let mut f = Fixture::new();
        f.stage(0, select(DIF), alpha);
        let got = f.run().color;
        let what = format!("alpha case {i} ({})", alpha.op.d3d_name());
        assert_close(got, [D[0], D[1], D[2], want], &what);
    }
}

#[test]
fn the_cases_cover_every_op_and_both_modifiers() {
    for &o in Op::ALL.iter().filter(|&&o| o != Op::Disable) {
        assert!(
            color_cases().iter().any(|(c, _)| c.op == o),
            "no colour case for {}",
            o.d3d_name()
        );
        assert!(alpha_cases().iter().any(|(c, _)| c.op == o) || o == Op::BumpEnvMapLuminance);
    }
    for cases in [
        color_cases().into_iter().map(|c| c.0).collect::<Vec<_>>(),
        alpha_cases().into_iter().map(|c| c.0).collect(),
    ] {
        assert!(cases.iter().any(|c| c.args.iter().any(|x| x.complement)));
        assert!(cases.iter().any(|c| c.args.iter().any(|x| x.alpha_replicate)));
    }
}

#[test]
fn current_reads_the_previous_stage_result() {
    // Stage 0: T·D → CURRENT; stage 1: CURRENT + S.
    let mut f = Fixture::new();
    f.stage(0, op12(Op::Modulate, a(TEX), a(DIF)), select(TEX));
    f.stage(
        1,
        op12(Op::Add, a(CUR), a(SPE)),
        op12(Op::Modulate, a(CUR), a(SPE)),
    );
    // (0.16 + 0.1, 0.08 + 0.3, 0.6 + 0.5 → 1), alpha 0.4·0.7
    assert_close(f.run().color, [0.26, 0.38, 1.0, 0.28], "two stages");
}
