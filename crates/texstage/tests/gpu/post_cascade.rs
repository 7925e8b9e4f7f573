//! The render state after the cascade, GPU against the reference's
//! framebuffer value pixel by pixel ([`render_and_compare_framebuffer`]):
//! the specular add, the alpha test at its boundary, the blend pairs
//! period games use, every colour write mask, and fog (table and vertex)
//! on a quad whose depth runs from 0 at the left edge to 1 at the right.
//!
//! Every test prints its largest difference (`--nocapture`), which the
//! render-state docs quote.

use texstage::pipeline_state::PipelineState;
use texstage::render::PreparedSetup;
use texstage::{DrawDesc, Renderer};
use texstage_model::post_cascade::{Blend, BlendOp, CompareFunc, FogMode};
use texstage_model::stage::{Arg, ArgSource, TextureOp};
use texstage_model::{HostVertex, RenderState, StageSetup};

use crate::harness::{
    assert_within, render_and_compare_framebuffer, with_renderer, with_solid_textures, ROUNDING,
};

const SIZE: [u32; 2] = [16, 8];
const CLEAR: [f32; 4] = [0.2, 0.4, 0.6, 0.5];

/// One host vertex: clip position (w = 1), diffuse, specular, texture
/// coordinates (u, v) in every set.
fn vertex(x: f32, y: f32, z: f32, diffuse: [f32; 4], specular: [f32; 4]) -> HostVertex {
    let uv = [(x + 1.0) / 2.0, (1.0 - y) / 2.0, 0.0, 1.0];
    crate::harness::quad_vertex(x, y, z, diffuse, specular, uv)
}

/// A quad from clip x0 to x1 (full height) whose attributes run linearly
/// from `left` to `right`: (z, diffuse, specular).
type Edge = (f32, [f32; 4], [f32; 4]);

fn quad_between(x0: f32, x1: f32, left: Edge, right: Edge, out: &mut Vec<HostVertex>) {
    let at = |x: f32, y: f32, e: Edge| vertex(x, y, e.0, e.1, e.2);
    let corners = [
        at(x0, 1.0, left),
        at(x1, 1.0, right),
        at(x0, -1.0, left),
        at(x1, -1.0, right),
    ];
    out.extend(crate::harness::quad_triangles(corners));
}

/// A full-screen quad.
fn quad(left: Edge, right: Edge) -> Vec<HostVertex> {
    let mut v = Vec::new();
    quad_between(-1.0, 1.0, left, right, &mut v);
    assert_eq!(v.len(), 6);
    v
}

/// Stage 0: colour and alpha SELECTARG1(DIFFUSE).
fn diffuse_setup(render: RenderState) -> PreparedSetup {
    let mut s = StageSetup {
        render,
        ..StageSetup::default()
    };
    s.stages[0].color.op = TextureOp::SelectArg1;
    s.stages[0].color.args[1] = Arg::plain(ArgSource::Diffuse);
    s.stages[0].alpha = s.stages[0].color;
    with_solid_textures(s, &[])
}

fn check(r: &mut Renderer, p: &PreparedSetup, v: &[HostVertex], what: &str, tol: f32) -> (f32, usize) {
    let fb = render_and_compare_framebuffer(r, p, v, SIZE, CLEAR);
    assert_eq!(
        fb.covered,
        (SIZE[0] * SIZE[1]) as usize,
        "{what}: the quads cover the target"
    );
    assert_within(&fb.cmp, tol, what);
    (fb.cmp.max_error, fb.discarded)
}

const DIFFUSE_L: [f32; 4] = [0.9, 0.1, 0.5, 0.2];
const DIFFUSE_R: [f32; 4] = [0.3, 0.8, 0.05, 0.9];
const SPEC_L: [f32; 4] = [0.5, 0.0, 0.3, 0.0];
const SPEC_R: [f32; 4] = [0.05, 0.6, 0.2, 1.0];

fn gradient() -> Vec<HostVertex> {
    quad((0.0, DIFFUSE_L, SPEC_L), (1.0, DIFFUSE_R, SPEC_R))
}

#[test]
fn gpu_specular_add_on_and_off() {
    with_renderer(|r| {
        let mut worst: f32 = 0.0;
        for on in [false, true] {
            let p = diffuse_setup(RenderState {
                specular_enable: on,
                ..RenderState::default()
            });
            worst = worst.max(check(r, &p, &gradient(), &format!("SPECULARENABLE {on}"), ROUNDING).0);
        }
        // With SPECULARENABLE off the SPECULAR argument still reads vertex colour 1.
        let mut p = diffuse_setup(RenderState::default());
        let st = &mut p.setup.stages[0];
        st.color.op = TextureOp::Add;
        st.color.args[2] = Arg::plain(ArgSource::Specular);
        worst = worst.max(
            check(
                r,
                &p,
                &gradient(),
                "ADD(diffuse, specular), SPECULARENABLE off",
                ROUNDING,
            )
            .0,
        );
        eprintln!("specular add: max error {worst:.3}/255");
    });
}

#[test]
fn gpu_alpha_test_every_func_at_the_boundary() {
    with_renderer(|r| {
        // Five bands of 3, 3, 3, 3 and 4 columns with alpha 127, 127.6,
        // 128, 128.4 and 129 (/255) against ALPHAREF 128: the middle three
        // compare equal to 128 after the 8-bit rounding.
        let bands: [(f32, u32, usize); 5] = [
            (127.0, 127, 3),
            (127.6, 128, 3),
            (128.0, 128, 3),
            (128.4, 128, 3),
            (129.0, 129, 4),
        ];
        let mut v = Vec::new();
        let mut column = 0;
        for &(a, _, width) in &bands {
            let d = [0.7, 0.35, 0.1, a / 255.0];
            let clip = |c: usize| c as f32 / 8.0 - 1.0;
            quad_between(
                clip(column),
                clip(column + width),
                (0.5, d, [0.0; 4]),
                (0.5, d, [0.0; 4]),
                &mut v,
            );
            column += width;
        }
        assert_eq!(v.len(), 30, "five bands of two triangles");
        let geometry = v;
        let mut worst: f32 = 0.0;
        for &func in CompareFunc::ALL {
            let p = diffuse_setup(RenderState {
                alpha_test_enable: true,
                alpha_func: func,
                alpha_ref: 128,
                ..RenderState::default()
            });
            let what = format!("ALPHAFUNC {}", func.d3d_name());
            let (err, discarded) = check(r, &p, &geometry, &what, ROUNDING);
            worst = worst.max(err);
            // Which bands pass, by the D3DCMPFUNC definitions.
            let passes = |a: u32| match func {
                CompareFunc::Never => false,
                CompareFunc::Less => a < 128,
                CompareFunc::Equal => a == 128,
                CompareFunc::LessEqual => a <= 128,
                CompareFunc::Greater => a > 128,
                CompareFunc::NotEqual => a != 128,
                CompareFunc::GreaterEqual => a >= 128,
                CompareFunc::Always => true,
            };
            let failing = bands.iter().filter(|b| !passes(b.1)).count();
            let want: usize = bands
                .iter()
                .filter(|b| !passes(b.1))
                .map(|b| b.2 * SIZE[1] as usize)
                .sum();
            assert_eq!(discarded, want, "{what}: {failing} failing band(s)");
        }
        eprintln!("alpha test: max error {worst:.3}/255");
    });
}

/// Blending on an RGBA8 target may run at the target's precision (Vulkan
/// allows it; llvmpipe blends in 8-bit fixed point, rounding the source
/// and the factors), while the reference blends in float. For a pair like
/// SRCALPHA / INVSRCALPHA, rounding the source (½ step, weighted by its factor), the factor (½ step, weighted
/// by |source − destination|) and the result (½ step) bounds the error at
/// 1.5/255; measured 1.037/255 at most on these quads (SRCALPHA /
/// INVSRCALPHA, alone and under every colour write mask; 0.89 with fog
/// and the alpha test). The margin, a fifth of a step, is for a blend
/// unit that rounds one of those terms the other way; a blend that lost a
/// whole factor step would still fail.
const BLEND_TOLERANCE: f32 = 1.25;

/// The blend pairs of period games, and the remaining factors and ops.
const BLENDS: &[(Blend, Blend, BlendOp)] = &[
    (Blend::SrcAlpha, Blend::InvSrcAlpha, BlendOp::Add),
    (Blend::One, Blend::One, BlendOp::Add),
    (Blend::DestColor, Blend::Zero, BlendOp::Add),
    (Blend::Zero, Blend::SrcColor, BlendOp::Add),
    (Blend::BothSrcAlpha, Blend::Zero, BlendOp::Add),
    (Blend::BothInvSrcAlpha, Blend::One, BlendOp::Add),
    (Blend::SrcAlpha, Blend::One, BlendOp::Add),
    (Blend::One, Blend::InvSrcAlpha, BlendOp::Add),
    (Blend::One, Blend::One, BlendOp::Subtract),
    (Blend::One, Blend::One, BlendOp::RevSubtract),
    (Blend::One, Blend::One, BlendOp::Min),
    (Blend::One, Blend::One, BlendOp::Max),
    (Blend::SrcAlphaSat, Blend::One, BlendOp::Add),
    (Blend::InvDestColor, Blend::DestAlpha, BlendOp::Add),
    (Blend::InvDestAlpha, Blend::InvSrcColor, BlendOp::Add),
    (Blend::BlendFactor, Blend::InvBlendFactor, BlendOp::Add),
];

#[test]
fn gpu_blend_pairs_match_the_reference() {
    with_renderer(|r| {
        let mut worst: f32 = 0.0;
        let mut key = None;
        let mut states = std::collections::HashSet::new();
        for (n, &(src, dst, op)) in BLENDS.iter().enumerate() {
            let p = diffuse_setup(RenderState {
                alpha_blend_enable: true,
                src_blend: src,
                dest_blend: dst,
                blend_op: op,
                blend_factor: 0x40c0_8020,
                ..RenderState::default()
            });
            let what = format!("blend {}({}, {})", op.d3d_name(), src.d3d_name(), dst.d3d_name());
            // Blending is pipeline state: one shader, one pipeline per blend.
            let out = r
                .draw(&DrawDesc {
                    clear: CLEAR,
                    ..DrawDesc::new(&p, "blend", &gradient(), SIZE)
                })
                .expect("draws");
            assert_eq!(
                *key.get_or_insert(out.key.clone()),
                out.key,
                "{what}: the shader key ignores blending"
            );
            assert!(
                n == 0 || out.compile_ms == 0.0,
                "{what}: the shader was compiled again"
            );
            states.insert(PipelineState::new(&p.setup.render));
            assert_eq!(r.pipeline_count(), states.len(), "{what}");
            worst = worst.max(check(r, &p, &gradient(), &what, BLEND_TOLERANCE).0);
        }
        // BOTHSRCALPHA is SRCALPHA / INVSRCALPHA: the same pipeline as the first.
        assert_eq!(r.pipeline_count(), BLENDS.len() - 1);
        eprintln!("blending: max error {worst:.3}/255");
    });
}

#[test]
fn gpu_color_write_masks() {
    with_renderer(|r| {
        let mut worst: f32 = 0.0;
        for mask in 0..16 {
            for blend in [false, true] {
                let p = diffuse_setup(RenderState {
                    color_write_enable: mask,
                    alpha_blend_enable: blend,
                    src_blend: Blend::SrcAlpha,
                    dest_blend: Blend::InvSrcAlpha,
                    ..RenderState::default()
                });
                let what = format!("COLORWRITEENABLE {mask:#x} blend {blend}");
                let tol = if blend { BLEND_TOLERANCE } else { ROUNDING };
                worst = worst.max(check(r, &p, &gradient(), &what, tol).0);
            }
        }
        eprintln!("colour write masks: max error {worst:.3}/255");
    });
}

#[test]
fn gpu_fog_table_and_vertex() {
    with_renderer(|r| {
        let fogged = |table: FogMode, vertex: FogMode| RenderState {
            fog_enable: true,
            fog_table_mode: table,
            fog_vertex_mode: vertex,
            fog_color: 0xff33_66cc,
            fog_start: 0.2,
            fog_end: 0.8,
            fog_density: 1.5,
            ..RenderState::default()
        };
        let cases = [
            ("table LINEAR", fogged(FogMode::Linear, FogMode::None)),
            ("table EXP", fogged(FogMode::Exp, FogMode::None)),
            ("table EXP2", fogged(FogMode::Exp2, FogMode::None)),
            ("vertex (specular alpha)", fogged(FogMode::None, FogMode::None)),
            (
                "vertex LINEAR (per pixel)",
                fogged(FogMode::None, FogMode::Linear),
            ),
            ("vertex EXP (per pixel)", fogged(FogMode::None, FogMode::Exp)),
            ("vertex EXP2 (per pixel)", fogged(FogMode::None, FogMode::Exp2)),
            (
                "table EXP2 over vertex LINEAR",
                fogged(FogMode::Exp2, FogMode::Linear),
            ),
            (
                "specular, fog, alpha test, blend",
                RenderState {
                    specular_enable: true,
                    alpha_test_enable: true,
                    alpha_func: CompareFunc::GreaterEqual,
                    alpha_ref: 100,
                    alpha_blend_enable: true,
                    src_blend: Blend::SrcAlpha,
                    dest_blend: Blend::InvSrcAlpha,
                    ..fogged(FogMode::Linear, FogMode::None)
                },
            ),
        ];
        let mut worst: f32 = 0.0;
        for (what, render) in cases {
            let tol = if render.alpha_blend_enable {
                BLEND_TOLERANCE
            } else {
                ROUNDING
            };
            let p = diffuse_setup(render);
            worst = worst.max(check(r, &p, &gradient(), what, tol).0);
        }
        // FOGENABLE FALSE: nothing, whatever the modes say.
        let off = RenderState {
            fog_enable: false,
            ..fogged(FogMode::Exp, FogMode::Linear)
        };
        worst = worst.max(check(r, &diffuse_setup(off), &gradient(), "fog off", ROUNDING).0);
        eprintln!("fog: max error {worst:.3}/255");
    });
}
