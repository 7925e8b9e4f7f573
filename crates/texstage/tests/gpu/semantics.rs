//! One GPU test per point of "Fifteen points a new implementation usually
//! gets wrong" (`docs/sources.md`, section d). Each
//! renders through the real GPU path and checks every pixel within [`ROUNDING`]
//! (measured: 0.50/255 at most against either)
//! against the CPU reference and against the Direct3D value worked out by hand.
//!
//! | Point | Test |
//! |---|---|
//! | 1 DISABLE ends the cascade | `semantics_01_disable_ends_the_cascade` |
//! | 2 null texture, colour argument | `semantics_02_null_texture_through_active_colour_argument` |
//! | 3 unbound sampler value | `semantics_03_unbound_sampler_reads_opaque_black` |
//! | 4 DOT3 writes alpha | `semantics_04_dot3_colour_op_writes_alpha_and_ignores_alphaop` |
//! | 5 DOT3 signed, ×4, clamped | `semantics_05_dot3_expands_signed_scales_by_four_and_clamps` |
//! | 6 per-op clamps | `semantics_06_ops_clamp_before_the_next_stage` |
//! | 7 ADDSIGNED(2X) bias | `semantics_07_addsigned_biases_once_addsigned2x_doubles_after` |
//! | 8 LERP interpolant | `semantics_08_lerp_interpolant_is_arg0` |
//! | 9 TEMP / CURRENT start | `semantics_09_temp_starts_at_zero_current_at_diffuse` |
//! | 10 ALPHAOP=DISABLE | `semantics_10_alphaop_disable_keeps_previous_alpha` |
//! | 11 bump n perturbs n+1 | `semantics_11_bump_of_stage_n_perturbs_stage_n_plus_1` |
//! | 12 luminance | `semantics_12_luminance_uses_third_channel_clamped_defaults_black` |
//! | 13 signed bump texels | `semantics_13_bump_texels_are_signed` |
//! | 14 coordinates | `semantics_14_coordinates_pass_through_unprojected` |
//! | 14 COUNT3\|PROJECTED | `semantics_14_count3_projected_divides_by_z` |
//! | 14 SetFVF, XYZRHW: w = 0, no texture matrix | `semantics_14_missing_components_and_texture_matrices` |
//! | 15 arg modifier bits | `semantics_15_argument_modifier_bits_are_masked` |
//!
//! Textured tests sample at texel centres only (bump tests: a 1×1 bump
//! texture and a 4×4 environment texture on a 4×4 target, coordinates moved
//! by whole texels), so POINT (set explicitly) and bilinear filtering agree.

use std::path::Path;

use texstage::{DrawDesc, PreparedSetup, Rendered, Renderer};
use texstage_model::color::d3dcolor_to_unit;
use texstage_model::sampler::TextureFilter;
use texstage_model::stage::Combiner;
use texstage_model::tss::parse_tss;
use texstage_model::{Arg, ArgSource, ResultTarget, StageSetup, TextureImage, TextureOp, MAX_STAGES};
use texstage_reference::{evaluate_pixel, FloatArith, PixelInputs, UNBOUND_TEXTURE};
use texstage_shadergen::key::{StageTexture, UNBOUND_TEXTURE_RGBA};

use crate::harness::{
    assert_within, fullscreen_quad, render_and_compare, scene_in_dir, with_renderer, ROUNDING,
};

use ArgSource::{Current, Diffuse, Specular, TFactor, Temp, Texture};
use TextureOp as Op;

const SIZE: [u32; 2] = [4, 4];
const DIFFUSE: [f32; 4] = [0.8, 0.3, 0.55, 0.7];
const SPECULAR: [f32; 4] = [0.5; 4];
const TF: u32 = 0x9040_c020;
const K: [u8; 4] = [200, 40, 120, 90];

fn comb(op: TextureOp, a0: ArgSource, a1: ArgSource, a2: ArgSource) -> Combiner {
    let args = [a0, a1, a2].map(Arg::plain);
    Combiner { op, args }
}
fn sel(a1: ArgSource) -> Combiner {
    comb(Op::SelectArg1, Current, a1, Current)
}
fn op2(op: TextureOp, a1: ArgSource, a2: ArgSource) -> Combiner {
    comb(op, Current, a1, a2)
}

fn setup(stages: &[(Combiner, Combiner)]) -> StageSetup {
    let mut s = StageSetup::default();
    s.render.texture_factor = TF;
    for (st, &(c, a)) in s.stages.iter_mut().zip(stages) {
        (st.color, st.alpha) = (c, a);
    }
    for sampler in &mut s.samplers {
        (sampler.mag_filter, sampler.min_filter) = (TextureFilter::Point, TextureFilter::Point);
    }
    s
}

fn prepared(setup: StageSetup, textures: Vec<(usize, TextureImage)>) -> PreparedSetup {
    let mut t: [Option<TextureImage>; MAX_STAGES] = Default::default();
    for (n, img) in textures {
        t[n] = Some(img);
    }
    PreparedSetup::flat(setup, t)
}

/// `t` (RGBA8) as a PNG file's bytes.
fn png(t: &TextureImage) -> Vec<u8> {
    let image = image::RgbaImage::from_raw(t.width, t.height, t.rgba8.clone()).expect("RGBA8 texels");
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Png)
        .expect("the PNG encodes");
    bytes.into_inner()
}

fn solid(c: [u8; 4]) -> TextureImage {
    TextureImage::solid(1, 1, c)
}
fn unit(c: [u8; 4]) -> [f32; 4] {
    c.map(|b| f32::from(b) / 255.0)
}
fn mul(a: [f32; 4], b: [f32; 4]) -> [f32; 4] {
    std::array::from_fn(|i| a[i] * b[i])
}
fn sat(x: f32) -> f32 {
    x.clamp(0.0, 1.0)
}
fn tf() -> [f32; 4] {
    d3dcolor_to_unit(TF)
}

/// The 4×4 environment texture: R encodes the column, G the row, A both.
fn env() -> TextureImage {
    let mut t = TextureImage::solid(4, 4, [0; 4]);
    let texel = |n: u8| [n % 4 * 64 + 32, n / 4 * 64 + 32, n % 5 * 50, 255 - n * 16];
    t.rgba8 = (0..16).flat_map(texel).collect();
    t
}

/// Texel (x, y) of [`env`], wrapped (the renderer and reference address with Wrap/Repeat).
fn env_at(x: i32, y: i32) -> [f32; 4] {
    unit(env().texel(x.rem_euclid(4) as u32, y.rem_euclid(4) as u32))
}

/// A pixel's expected value at (x, y); [`Coords`]: every coordinate set at (u, v).
type Want<'a> = &'a dyn Fn(i32, i32) -> [f32; 4];
type Coords<'a> = &'a dyn Fn(f32, f32) -> [f32; 4];

/// Asserts every pixel of `out` is within [`ROUNDING`] of `want(x, y)`, the value `who` gives.
fn assert_pixels(out: &Rendered, what: &str, who: &str, want: Want) {
    for (n, got) in out.rgba8.chunks(4).enumerate() {
        let (x, y) = ((n as u32 % out.width) as i32, (n as u32 / out.width) as i32);
        let w = want(x, y);
        let ok = (0..4).all(|c| (f32::from(got[c]) - sat(w[c]) * 255.0).abs() <= ROUNDING);
        let w = w.map(|v| v * 255.0);
        assert!(ok, "{what}: ({x}, {y}) is {got:?}, {who} says {w:?}");
    }
}

/// Draws `p` on a full-screen quad whose every coordinate set is `tc(u, v)`
/// (affine in u and v, so interpolation is exact).
fn draw(r: &mut Renderer, p: &PreparedSetup, what: &str, tc: Coords) -> Rendered {
    let mut vertices = fullscreen_quad(DIFFUSE, SPECULAR);
    for v in &mut vertices {
        let c = tc((v.position[0] + 1.0) / 2.0, (1.0 - v.position[1]) / 2.0);
        v.texcoords = [c; 8];
    }
    let out = r.draw(&DrawDesc::new(p, what, &vertices, SIZE));
    out.unwrap_or_else(|e| panic!("{what}: render failed: {e}"))
}

/// Renders `p` (coordinates (u, v, 0, 1)), checks every pixel against the
/// reference with [`render_and_compare`] and against the hand value.
fn check(r: &mut Renderer, p: &PreparedSetup, what: &str, want: Want) -> Rendered {
    assert_within(&render_and_compare(r, p, DIFFUSE, SPECULAR, SIZE), ROUNDING, what);
    let out = draw(r, p, what, &|u, v| [u, v, 0.0, 1.0]);
    assert_pixels(&out, what, "Direct3D", want);
    out
}

/// [`check`] with coordinates `tc(u, v)`, the reference evaluated here.
fn check_tc(r: &mut Renderer, p: &PreparedSetup, what: &str, tc: Coords, want: Want) -> Rendered {
    let out = draw(r, p, what, tc);
    let reference = |x: i32, y: i32| {
        let at = |i: i32, n: u32| (i as f32 + 0.5) / n as f32;
        let texcoords = [tc(at(x, SIZE[0]), at(y, SIZE[1])); MAX_STAGES];
        let inputs = PixelInputs {
            diffuse: DIFFUSE,
            specular: SPECULAR,
            texcoords,
            ..PixelInputs::default()
        };
        let px = evaluate_pixel::<FloatArith>(&p.setup, &p.bindings, &inputs, None);
        px.expect("reference evaluates").color
    };
    assert_pixels(&out, what, "the reference", &reference);
    assert_pixels(&out, what, "Direct3D", want);
    out
}

/// Point 1: COLOROP=DISABLE at stage 1 ends the cascade (DXVK's loop stop,
/// Wine's `break`): stage 2's SELECTARG1(TEXTURE) never runs, even with its
/// texture bound; the pixel is stage 0's TFACTOR.
#[test]
fn semantics_01_disable_ends_the_cascade() {
    let mut s = setup(&[TFactor, Diffuse, Texture].map(|a| (sel(a), sel(a))));
    s.stages[1].color.op = Op::Disable;
    let p = prepared(s, (0..3).map(|n| (n, solid(K))).collect());
    with_renderer(|r| {
        let out = check(r, &p, "DISABLE at stage 1", &|_, _| tf());
        assert_eq!(out.key.stages.len(), 1, "key {}", out.key);
    });
}

/// Point 2: texstage follows **Wine** (`dlls/wined3d/utils.c`,
/// `is_invalid_op`), which its conformance tests hold to native drivers
/// (d3d9 `test_shademode`, ddraw7 `test_texture_wrong_caps`, d3d8
/// `test_fixed_function_fvf`): an op that reads TEXTURE through an argument
/// with no texture bound runs as SELECTARG1(CURRENT), and the cascade goes
/// on (DXVK v3 kills the stage and the later ones, commit 41939db8, #5730;
/// DXVK v2 reads (0,0,0,1), commit 35a9934c). Stage 0 ADD(TEXTURE, TFACTOR)
/// and SELECTARG1(TEXTURE) give the diffuse; stage 1 MODULATE(TEXTURE,
/// CURRENT) runs on it.
#[test]
fn semantics_02_null_texture_through_active_colour_argument() {
    let m = op2(Op::Modulate, Texture, Current);
    let s = setup(&[(op2(Op::Add, Texture, TFactor), sel(Texture)), (m, m)]);
    let p = prepared(s, vec![(1, solid(K))]);
    let want = mul(unit(K), DIFFUSE);
    with_renderer(|r| {
        let out = check(r, &p, "unbound TEXTURE in ADD", &|_, _| want);
        assert_eq!(out.key.stages.len(), 2, "key {}", out.key);
        assert_eq!(out.key.stages[0].texture, StageTexture::None, "key {}", out.key);
        let current = Some(Arg::plain(Current));
        let alpha = out.key.stages[0].alpha.map(|a| (a.op, a.args[1]));
        assert_eq!(
            (out.key.stages[0].color.op, out.key.stages[0].color.args[1]),
            (Op::SelectArg1, current)
        );
        assert_eq!(alpha, Some((Op::SelectArg1, current)), "key {}", out.key);
    });
}

/// Point 3: an unbound sampler that is still sampled implicitly
/// (BLENDTEXTUREALPHA's α, no TEXTURE argument, so no rewrite) reads
/// (0,0,0,1), DXVK v2's value (commit 35a9934c, d9vk #306) that the oracle
/// and the generator document, where DXVK v3 (commit 0b49a398) and Mesa
/// return 0. A TEXTURE argument in colour or alpha alone rewrites just
/// that combiner to SELECTARG1(CURRENT) (point 2).
#[test]
fn semantics_03_unbound_sampler_reads_opaque_black() {
    assert_eq!([UNBOUND_TEXTURE, UNBOUND_TEXTURE_RGBA], [[0.0, 0.0, 0.0, 1.0]; 2]);
    let (d, t) = (DIFFUSE, tf());
    let blend = op2(Op::BlendTextureAlpha, TFactor, Diffuse);
    let cases = [
        ("colour and alpha", sel(Texture), sel(Texture), d),
        ("alpha only", sel(TFactor), sel(Texture), [t[0], t[1], t[2], d[3]]),
        ("BLENDTEXTUREALPHA", blend, sel(Diffuse), [t[0], t[1], t[2], d[3]]),
    ];
    with_renderer(|r| {
        for (what, c, a, want) in cases {
            check(r, &prepared(setup(&[(c, a)]), vec![]), what, &|_, _| want);
        }
    });
}

/// sat(4·dot(a.rgb − 0.5, b.rgb − 0.5)), the documented DOTPRODUCT3.
fn dot3(a: [f32; 4], b: [f32; 4]) -> f32 {
    sat(4.0 * (0..3).map(|i| (a[i] - 0.5) * (b[i] - 0.5)).sum::<f32>())
}

/// Point 4: DOTPRODUCT3 as COLOROP writes the dot product to all four
/// lanes; the stage's ALPHAOP (SELECTARG1(DIFFUSE), 0.7) is ignored.
#[test]
fn semantics_04_dot3_colour_op_writes_alpha_and_ignores_alphaop() {
    let texel = [90, 180, 110, 255];
    let s = setup(&[(op2(Op::DotProduct3, Texture, TFactor), sel(Diffuse))]);
    let p = prepared(s, vec![(0, solid(texel))]);
    let d = dot3(unit(texel), tf());
    assert!((d - 0.458).abs() < 0.01, "{d}");
    with_renderer(|r| {
        let out = check(r, &p, "DOT3 alpha", &|_, _| [d; 4]);
        assert_eq!(out.key.stages[0].alpha, None);
    });
}

/// Point 5: DOT3 expands both inputs as signed (x − 0.5), scales by 4 and
/// clamps, with no further scale: a mid value (0.386; unsigned inputs would
/// give 1), a negative dot (0) and one above 1 (1).
#[test]
fn semantics_05_dot3_expands_signed_scales_by_four_and_clamps() {
    let (mid, one) = ([200, 100, 150, 255], [255; 4]);
    let cases = [(mid, 0xc060a0, 0.386), (one, 0, 0.0), (one, 0xffffff, 1.0)];
    with_renderer(|r| {
        for (texel, f, approx) in cases {
            let mut s = setup(&[(op2(Op::DotProduct3, Texture, TFactor), sel(Texture))]);
            s.render.texture_factor = f;
            let d = dot3(unit(texel), d3dcolor_to_unit(f));
            assert!((d - approx).abs() < 0.01, "{d}");
            let what = format!("DOT3 {texel:?}·{f:#x}");
            check(r, &prepared(s, vec![(0, solid(texel))]), &what, &|_, _| [d; 4]);
        }
    });
}

/// Point 6: every op that can leave [0, 1] with in-range inputs clamps its
/// result before the next stage reads it (#5642). Stage 0 computes a value
/// above 1 (below 0 for SUBTRACT) from TEXTURE and TFACTOR = 0.902 grey;
/// stage 1 MULTIPLYADD(CONSTANT 64/255, CURRENT, SPECULAR 0.5) =
/// sat(C·0.5 + 64/255) shows whether C was clamped (0.751 or 0.251, else
/// above 0.8 or 0). SELECT, BLEND* and LERP of in-range inputs cannot
/// leave [0, 1], so their missing clamp is not observable.
#[test]
fn semantics_06_ops_clamp_before_the_next_stage() {
    let (hi, inv) = ([204; 4], [204, 204, 204, 51]);
    let cases: [(TextureOp, [u8; 4], f32); 13] = [
        (Op::Modulate2x, hi, 1.0),
        (Op::Modulate4x, hi, 1.0),
        (Op::Add, hi, 1.0),
        (Op::AddSigned, hi, 1.0),
        (Op::AddSigned2x, hi, 1.0),
        (Op::Subtract, [51, 51, 51, 255], 0.0),
        (Op::MultiplyAdd, hi, 1.0),
        (Op::ModulateAlphaAddColor, hi, 1.0),
        (Op::ModulateColorAddAlpha, hi, 1.0),
        (Op::ModulateInvAlphaAddColor, inv, 1.0),
        (Op::ModulateInvColorAddAlpha, [51, 51, 51, 204], 1.0),
        (Op::BlendTextureAlphaPm, inv, 1.0),
        (Op::DotProduct3, [255; 4], 1.0),
    ];
    let madd = comb(Op::MultiplyAdd, ArgSource::Constant, Current, Specular);
    with_renderer(|r| {
        for (op, texel, clamped) in cases {
            let mut s = setup(&[
                (comb(op, TFactor, Texture, TFactor), sel(TFactor)),
                (madd, sel(Current)),
            ]);
            s.render.texture_factor = 0xe6e6_e6e6;
            s.stages[1].constant = 0x4040_4040;
            let alpha = if op == Op::DotProduct3 { 1.0 } else { 230.0 / 255.0 };
            let rgb = sat(clamped * 0.5 + 64.0 / 255.0);
            let p = prepared(s, vec![(0, solid(texel))]);
            check(r, &p, op.d3d_name(), &|_, _| [rgb, rgb, rgb, alpha]);
        }
    });
}

/// Point 7: ADDSIGNED = sat(a1 + a2 − 0.5), the bias applied once to the
/// sum; ADDSIGNED2X = sat(2·(a1 + a2 − 0.5)), doubled after the bias. With
/// 0.6 and 0.3: 0.4 and 0.8 (a bias per argument gives 0, doubling before
/// the bias 1).
#[test]
fn semantics_07_addsigned_biases_once_addsigned2x_doubles_after() {
    let sum = 153.0 / 255.0 + 77.0 / 255.0;
    let (once, twice) = (sat(sum - 0.5), sat(2.0 * (sum - 0.5)));
    assert!((once - 0.4).abs() < 0.01 && (twice - 0.8).abs() < 0.01);
    let v = |op| if op == Op::AddSigned { once } else { twice };
    with_renderer(|r| {
        for (c, a) in [(Op::AddSigned, Op::AddSigned2x), (Op::AddSigned2x, Op::AddSigned)] {
            let mut s = setup(&[(op2(c, Texture, TFactor), op2(a, Texture, TFactor))]);
            s.render.texture_factor = 0x4d4d_4d4d;
            let what = format!("colour {} alpha {}", c.d3d_name(), a.d3d_name());
            let want = [v(c), v(c), v(c), v(a)];
            check(r, &prepared(s, vec![(0, solid([153; 4]))]), &what, &|_, _| want);
        }
    });
}

/// Point 8: LERP's interpolant is ARG0: a0·a1 + (1 − a0)·a2 per lane
/// (Wine's comment on MSDN), here a0 = TFACTOR, a1 = TEXTURE, a2 = DIFFUSE.
#[test]
fn semantics_08_lerp_interpolant_is_arg0() {
    let lerp = comb(Op::Lerp, TFactor, Texture, Diffuse);
    let p = prepared(setup(&[(lerp, lerp)]), vec![(0, solid(K))]);
    let (a0, a1, a2) = (tf(), unit(K), DIFFUSE);
    let want: [f32; 4] = std::array::from_fn(|i| a0[i] * a1[i] + (1.0 - a0[i]) * a2[i]);
    with_renderer(|r| {
        check(r, &p, "LERP", &|_, _| want);
    });
}

/// Point 9: TEMP starts at (0,0,0,0), CURRENT at diffuse. texstage follows
/// **Wine** (and the Direct3D docs) in applying neither DXVK fix-up
/// (texstage-reference "Choices" 3): a last stage writing TEMP is not forced
/// to CURRENT (the pixel stays diffuse; DXVK gives TFACTOR), and stage 0
/// writing TEMP with ALPHAOP=DISABLE keeps TEMP's alpha 0 (DXVK: diffuse alpha).
#[test]
fn semantics_09_temp_starts_at_zero_current_at_diffuse() {
    let (d, t) = (DIFFUSE, tf());
    let mut last_temp = setup(&[(sel(TFactor), sel(TFactor))]);
    last_temp.stages[0].result = ResultTarget::Temp;
    let mut temp_alpha = setup(&[(sel(TFactor), sel(TFactor)), (sel(Temp), sel(Temp))]);
    temp_alpha.stages[0].result = ResultTarget::Temp;
    temp_alpha.stages[0].alpha.op = Op::Disable;
    let add = op2(Op::Add, Temp, Current);
    let cases = [
        ("SELECTARG1(TEMP)", setup(&[(sel(Temp), sel(Temp))]), [0.0; 4]),
        ("ADD(TEMP, CURRENT)", setup(&[(add, sel(Current))]), d),
        ("last stage writes TEMP", last_temp, d),
        ("stage 0 TEMP, no alpha", temp_alpha, [t[0], t[1], t[2], 0.0]),
    ];
    with_renderer(|r| {
        for (what, s, want) in cases {
            check(r, &prepared(s, vec![]), what, &|_, _| want);
        }
    });
}

/// Point 10: ALPHAOP=DISABLE with colour enabled keeps the destination's
/// previous alpha (DXVK's `prev`, Wine's `.xyz`-only write; undefined in the
/// docs): stage 1 keeps stage 0's TFACTOR alpha, stage 0 keeps diffuse alpha.
#[test]
fn semantics_10_alphaop_disable_keeps_previous_alpha() {
    let mut later = setup(&[(sel(Diffuse), sel(TFactor)), (sel(Texture), sel(Texture))]);
    later.stages[1].alpha.op = Op::Disable;
    let mut first = setup(&[(sel(Texture), sel(Texture))]);
    first.stages[0].alpha.op = Op::Disable;
    let k = unit(K);
    let cases = [("stage 1", later, tf()[3]), ("stage 0", first, DIFFUSE[3])];
    with_renderer(|r| {
        for (what, s, alpha) in cases {
            let p = prepared(s, vec![(0, solid(K)), (1, solid(K))]);
            check(r, &p, what, &|_, _| [k[0], k[1], k[2], alpha]);
        }
    });
}

/// Bump textures are 1×1 `[du, dv, L, A]`, du and dv two's complement.
/// 127/256 turns du = ±64/127 (0x40, 0xc0) into ±0.25, one texel of [`env`].
const M_HALF: f32 = 127.0 / 256.0;

/// Point 11: the bump data of stage 1 perturbs stage 2: u′ = u + M00·du +
/// M10·dv, v′ = v + M01·du + M11·dv (the transposed layout). The bump stage
/// outputs CURRENT unchanged (stage 0's texture K reaches stage 2 through
/// it, #5763) and keeps its own texture bound although no argument reads
/// it (PR #5776).
#[test]
fn semantics_11_bump_of_stage_n_perturbs_stage_n_plus_1() {
    // (du, dv, [M00, M01, M10, M11], texel shift)
    let cases = [
        (0x7f, 0, [0.25, 0.0, 0.0, 0.0], (1, 0)),
        (0x7f, 0, [0.0, 0.25, 0.0, 0.0], (0, 1)),
        (0, 0x7f, [0.0, 0.0, 0.25, 0.0], (1, 0)),
        (0, 0x7f, [0.0, 0.0, 0.0, 0.5], (0, 2)),
        (0x7f, 0x7f, [0.25, 0.5, 0.25, 0.25], (2, 3)),
    ];
    let m = op2(Op::Modulate, Texture, Current);
    with_renderer(|r| {
        for (du, dv, mat, (sx, sy)) in cases {
            let mut s = setup(&[(sel(Texture), sel(Texture)), (sel(Current), sel(Current)), (m, m)]);
            s.stages[1].color.op = Op::BumpEnvMap;
            s.stages[1].bump_env_mat = mat;
            let p = prepared(s, vec![(0, solid(K)), (1, solid([du, dv, 0, 255])), (2, env())]);
            let what = format!("du {du:#x} dv {dv:#x} M {mat:?}");
            let out = check(r, &p, &what, &|x, y| mul(env_at(x + sx, y + sy), unit(K)));
            let (st, key) = (&out.key.stages, &out.key);
            assert!(matches!(st[1].texture, StageTexture::Bound { .. }), "{key}");
            assert_eq!(st[2].bumped_by_previous, Some(false));
        }
    });
}

/// Point 12: BUMPENVMAPLUMINANCE scales all four channels of the next
/// sample by sat(L·LSCALE + LOFFSET), L = the bump texel's third channel
/// (B, not A); LSCALE and LOFFSET default to 0, which gives black.
#[test]
fn semantics_12_luminance_uses_third_channel_clamped_defaults_black() {
    let st0 = StageSetup::default().stages[0];
    assert_eq!((st0.bump_env_lscale, st0.bump_env_loffset), (0.0, 0.0));
    // (bump texel, (LSCALE, LOFFSET), M00, u shift, factor)
    let cases = [
        ([0, 0, 200, 40], None, 0.0, 0, 0.0),
        ([0, 0, 128, 40], Some((1.0, 0.25)), 0.0, 0, 128.0 / 255.0 + 0.25),
        ([0x7f, 0, 255, 40], Some((2.0, 0.0)), 0.25, 1, 1.0),
        ([0, 0, 200, 255], Some((1.0, -2.0)), 0.0, 0, 0.0),
        (
            [0, 0, 64, 255],
            Some((2.0, 0.1)),
            0.0,
            0,
            2.0 * 64.0 / 255.0 + 0.1,
        ),
    ];
    with_renderer(|r| {
        for (texel, ls, m00, sx, k) in cases {
            let mut s = setup(&[(sel(Current), sel(Current)), (sel(Texture), sel(Texture))]);
            s.stages[0].color.op = Op::BumpEnvMapLuminance;
            s.stages[0].bump_env_mat[0] = m00;
            if let Some((scale, offset)) = ls {
                (s.stages[0].bump_env_lscale, s.stages[0].bump_env_loffset) = (scale, offset);
            }
            let p = prepared(s, vec![(0, solid(texel)), (1, env())]);
            let what = format!("luminance texel {texel:?} {ls:?}");
            check(r, &p, &what, &|x, y| env_at(x + sx, y).map(|c| c * k));
        }
    });
}

/// Point 13: bump texels are signed (V8U8 = SNORM: byte as i8 / 127, −128
/// clamped to −1) while L stays unsigned (X8L8V8U8). 0x80 and 0x81 are −1,
/// 0xc0 is −64/127, 0x40 +64/127, 0x7f +1; an unsigned read would move by
/// fractions of a texel and blend. The last case is BUMPENVMAPLUMINANCE with
/// du = L = 0xc0: u moves back one texel and the factor is 192/255, not 0.
/// (L6V5U5 and other packed bump formats: texstage loads RGBA8 only.)
#[test]
fn semantics_13_bump_texels_are_signed() {
    let cases = [
        (0x80, 0, [0.25, 0.0, 0.0, 0.0], (-1, 0)),
        (0x81, 0, [0.25, 0.0, 0.0, 0.0], (-1, 0)),
        (0xc0, 0, [M_HALF, 0.0, 0.0, 0.0], (-1, 0)),
        (0x40, 0, [M_HALF, 0.0, 0.0, 0.0], (1, 0)),
        (0x7f, 0, [0.5, 0.0, 0.0, 0.0], (2, 0)),
        (0, 0xc0, [0.0, 0.0, 0.0, M_HALF], (0, -1)),
        (0xc0, 0x80, [M_HALF, 0.0, 0.0, 0.5], (-1, -2)),
    ];
    let bumped = |op: TextureOp, mat: [f32; 4]| {
        let mut s = setup(&[(sel(Current), sel(Current)), (sel(Texture), sel(Texture))]);
        (s.stages[0].color.op, s.stages[0].bump_env_mat) = (op, mat);
        s
    };
    with_renderer(|r| {
        for (du, dv, mat, (sx, sy)) in cases {
            let textures = vec![(0, solid([du, dv, 0, 255])), (1, env())];
            let p = prepared(bumped(Op::BumpEnvMap, mat), textures);
            let what = format!("du {du:#x} dv {dv:#x}");
            check(r, &p, &what, &|x, y| env_at(x + sx, y + sy));
        }
        let mut s = bumped(Op::BumpEnvMapLuminance, [M_HALF, 0.0, 0.0, 0.0]);
        s.stages[0].bump_env_lscale = 1.0;
        let p = prepared(s, vec![(0, solid([0xc0, 0, 0xc0, 0])), (1, env())]);
        let want = |x, y| env_at(x - 1, y).map(|c| c * 192.0 / 255.0);
        check(r, &p, "unsigned L 0xc0", &want);
    });
}

fn unmodelled_warnings(text: &str) -> Vec<String> {
    let s = parse_tss(text, Path::new("semantics.tss")).expect("the setup parses");
    let messages = s.warnings.into_iter().map(|w| w.message);
    messages.filter(|m| m.contains("not modelled")).collect()
}

const TTFF_PROJECTED: &str = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT3 | D3DTTFF_PROJECTED);";

/// Point 14, the part modelled today: with D3DTSS_TEXTURETRANSFORMFLAGS at
/// its default (DISABLE) coordinates reach the sampler untransformed and
/// unprojected, so z and w of the set change nothing; TEXTURETRANSFORMFLAGS
/// itself is modelled (no "not modelled" warning; see `texcoords.rs`).
#[test]
fn semantics_14_coordinates_pass_through_unprojected() {
    let p = prepared(setup(&[(sel(Texture), sel(Texture))]), vec![(0, env())]);
    with_renderer(|r| {
        let tc = |u: f32, v: f32| [u, v, 0.5 + u, 2.0 + v];
        check_tc(r, &p, "z, w without projection", &tc, &env_at);
    });
    let warned = unmodelled_warnings(TTFF_PROJECTED);
    assert!(warned.is_empty(), "{warned:?}");
}

/// Point 14: COUNT3|PROJECTED divides by the third component (z), not by w:
/// coordinates (2u, 2v, 2, 4) must sample (u, v).
#[test]
fn semantics_14_count3_projected_divides_by_z() {
    let warned = unmodelled_warnings(TTFF_PROJECTED);
    assert!(warned.is_empty(), "{warned:?}");
    let s = parse_tss(TTFF_PROJECTED, Path::new("semantics.tss")).expect("parses");
    let p = prepared(s, vec![(0, env())]);
    with_renderer(|r| {
        let tc = |u: f32, v: f32| [2.0 * u, 2.0 * v, 2.0, 4.0];
        check_tc(r, &p, "COUNT3|PROJECTED", &tc, &env_at);
    });
}

/// Point 14: missing texcoord components read w = 0 in Direct3D (Vulkan
/// supplies 1), and texture matrices are not applied to pre-transformed
/// (XYZRHW) vertices (DXVK PR #4015). `SetFVF(D3DFVF_XYZRHW | D3DFVF_TEX1)`
/// declares set 0 with two components, so it reaches the stage as
/// (u, v, 1, 0); COUNT3|PROJECTED divides by that 1, and the ×2 texture
/// matrix is skipped: an XYZRHW quad from (−0.5, −0.5) to (7.5, 7.5) with
/// uv 0..1 shows the 8×8 texture texel for texel. Were the matrix applied,
/// pixels would read texel (2x mod 8, 2y mod 8); were the missing
/// components Vulkan's (u, v, 0, 1), the projection would divide by 0.
/// The scene goes through `texstage::render::prepare` as a user's does
/// (its files in a temporary directory, the texture a PNG).
#[test]
fn semantics_14_missing_components_and_texture_matrices() {
    let more = "D3DXMATRIX m(2,0,0,0, 0,2,0,0, 0,0,1,0, 0,0,0,1);\nSetTransform(D3DTS_TEXTURE0, &m);\nSetFVF(D3DFVF_XYZRHW | D3DFVF_TEX1);";
    let text = format!("{TTFF_PROJECTED}\n{more}");
    let warned = unmodelled_warnings(&text);
    assert!(warned.is_empty(), "{warned:?}");
    let s = parse_tss(&text, Path::new("semantics.tss")).expect("parses");
    assert_eq!(s.stages[0].transform.matrix[0], 2.0);
    let tex = crate::vertices::texels_8x8();
    let scene_text = "setup = \"semantics.tss\"\nsize = [8, 8]\n[textures]\n\"0\" = \"texels.png\"\n\
         [geometry]\nshape = \"strip\"\n\
         [[geometry.vertices]]\nxyzrhw = [-0.5, -0.5, 0.5, 1.0]\ntex = [[0.0, 0.0]]\n\
         [[geometry.vertices]]\nxyzrhw = [7.5, -0.5, 0.5, 1.0]\ntex = [[1.0, 0.0]]\n\
         [[geometry.vertices]]\nxyzrhw = [-0.5, 7.5, 0.5, 1.0]\ntex = [[0.0, 1.0]]\n\
         [[geometry.vertices]]\nxyzrhw = [7.5, 7.5, 0.5, 1.0]\ntex = [[1.0, 1.0]]\n";
    let (_dir, scene) = scene_in_dir(&[
        ("scene.toml", scene_text.as_bytes()),
        ("semantics.tss", text.as_bytes()),
        ("texels.png", &png(&tex)),
    ]);
    let drawn = texstage::render::scene_geometry(&scene, &s).expect("geometry builds");
    assert!(drawn.pretransformed);
    // `prepare` makes the matrix the identity for pre-transformed vertices;
    // the count and the projection stay.
    let p = texstage::render::prepare(&scene).expect("the scene prepares");
    let transform = p.setup.stages[0].transform;
    assert_eq!(transform.matrix, texstage_model::stage::IDENTITY);
    assert_eq!(transform.flags, s.stages[0].transform.flags);
    with_renderer(|r| {
        let out = crate::vertices::draw(r, &p, &scene, scene.api.pixel_centre());
        for y in 0..8u32 {
            for x in 0..8u32 {
                let i = ((y * 8 + x) * 4) as usize;
                assert_eq!(out.rgba8[i..i + 4], tex.texel(x, y), "pixel ({x}, {y})");
            }
        }
    });
}

/// Point 15: argument words carry COMPLEMENT and ALPHAREPLICATE above
/// D3DTA_SELECTMASK. The parser masks them into the model's modifier flags,
/// `to_d3d` packs them back bit for bit (PR #5209), the generator's
/// texture-usage test sees TEXTURE through `D3DTA_TEXTURE | D3DTA_COMPLEMENT`
/// (PR #5294: both stages sample their bound texture), and a word with bits
/// outside the three fields (0x47) is rejected rather than guessed at.
#[test]
fn semantics_15_argument_modifier_bits_are_masked() {
    let text = "SetRenderState(D3DRS_TEXTUREFACTOR, 0x80402010);
SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1);
SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE | D3DTA_COMPLEMENT);
SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_MODULATE);
SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_TEXTURE | D3DTA_COMPLEMENT | D3DTA_ALPHAREPLICATE);
SetTextureStageState(0, D3DTSS_ALPHAARG2, 0x23);
SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_MODULATE);
SetTextureStageState(1, D3DTSS_COLORARG1, D3DTA_CURRENT);
SetTextureStageState(1, D3DTSS_COLORARG2, D3DTA_COMPLEMENT | D3DTA_TEXTURE);";
    let s = parse_tss(text, Path::new("semantics.tss")).expect("the setup parses");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let flags = |a: Arg| (a.source, a.complement, a.alpha_replicate);
    let (c0, a0, c1) = (
        s.stages[0].color.args,
        s.stages[0].alpha.args,
        s.stages[1].color.args,
    );
    assert_eq!(flags(c0[1]), (Texture, true, false));
    assert_eq!(flags(a0[1]), (Texture, true, true));
    assert_eq!(flags(a0[2]), (TFactor, false, true));
    assert_eq!(flags(c1[2]), (Texture, true, false));
    assert_eq!([c0[1], a0[1], a0[2]].map(Arg::to_d3d), [0x12, 0x32, 0x23]);
    let bad = "SetTextureStageState(0, D3DTSS_COLORARG1, 0x47);";
    assert!(parse_tss(bad, Path::new("bad.tss")).is_err());
    let t1 = [30, 220, 180, 60];
    let p = prepared(s, vec![(0, solid(K)), (1, solid(t1))]);
    let (k, t1) = (unit(K), unit(t1));
    let mut want = mul(k.map(|c| 1.0 - c), t1.map(|c| 1.0 - c));
    want[3] = (1.0 - k[3]) * 128.0 / 255.0;
    with_renderer(|r| {
        let out = check(r, &p, "modifier bits", &|_, _| want);
        let bound = out
            .key
            .stages
            .iter()
            .all(|st| matches!(st.texture, StageTexture::Bound { .. }));
        assert!(bound, "key {}", out.key);
    });
}
