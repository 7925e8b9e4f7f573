//! The exact tier in the key and the generated shader (docs/tiers.md,
//! "exact"): the key carries the card's exact precision, the framebuffer
//! and each sampled stage's sampler state (and only the exact key does);
//! what the tier refuses is a located error, never a panic; the interface
//! asks the host for layered cube views, a levels attachment and the
//! previous target only where the blend reads it; and the SPIR-V keeps
//! to the doc's rule for staying driver-independent: every f32 multiply
//! and add is NoContraction, and there is no float division, no implicit
//! sampling, no `exp` or `log2`.

#[allow(dead_code)]
mod common;

use proptest::prelude::*;
use texstage_model::post_cascade::{Blend, BlendOp, CompareFunc, FogMode};
use texstage_model::profile::{self, ClampPoint, CombinerPrecision};
use texstage_model::sampler::{MipFilter, TextureAddress, TextureFilter};
use texstage_model::setup::StateRef;
use texstage_model::stage::{Arg, ArgSource, TextureOp};
use texstage_model::texgen::TexGen;
use texstage_model::{StageKinds, StageSetup, TextureKind, MAX_STAGES};
use texstage_shadergen::exact::{ExactPrecision, KeyFramebuffer};
use texstage_shadergen::{
    compile_key, glsl, GenError, OutputKind, SamplerView, ShaderKey, Tier, TierKind, UniformSlot,
};

const FLAT: StageKinds = [Some(TextureKind::Flat); MAX_STAGES];

fn exact(card: &str) -> Tier {
    TierKind::Exact.on(&profile::find(card).expect("shipped profile"))
}

fn geforce() -> Tier {
    exact("geforce256")
}

/// Stage 0 DOTPRODUCT3(TEXTURE, TFACTOR), stage 1 MODULATE(TEXTURE, CURRENT).
fn dot3() -> StageSetup {
    let mut s = StageSetup::default();
    s.stages[0].color.op = TextureOp::DotProduct3;
    s.stages[0].color.args[1] = Arg::plain(ArgSource::Texture);
    s.stages[0].color.args[2] = Arg::plain(ArgSource::TFactor);
    s.stages[1].color.op = TextureOp::Modulate;
    s.stages[1].color.args[1] = Arg::plain(ArgSource::Texture);
    s.stages[1].color.args[2] = Arg::plain(ArgSource::Current);
    s
}

/// Stage 0 BUMPENVMAPLUMINANCE, stage 1 a cube map through a matrix,
/// stage 2 BLENDFACTORALPHA of a bordered texture and CURRENT, with the
/// specular add, vertex fog, an alpha test, a colour key, a blend reading
/// BLENDFACTOR and the card's dither: most of what the tier models.
fn everything() -> (StageSetup, StageKinds) {
    let mut s = StageSetup::default();
    s.stages[0].color.op = TextureOp::BumpEnvMapLuminance;
    s.stages[1].color.op = TextureOp::MultiplyAdd;
    s.stages[1].color.args = [
        Arg::plain(ArgSource::Specular),
        Arg::plain(ArgSource::Texture),
        Arg {
            source: ArgSource::Diffuse,
            complement: true,
            alpha_replicate: true,
        },
    ];
    s.stages[1].transform.flags = 3;
    s.stages[1].transform.matrix[1] = 0.5;
    s.stages[2].color.op = TextureOp::BlendFactorAlpha;
    s.stages[2].color.args[1] = Arg::plain(ArgSource::Texture);
    s.stages[2].color.args[2] = Arg::plain(ArgSource::Current);
    s.stages[2].alpha.op = TextureOp::Lerp;
    s.stages[2].alpha.args = [
        Arg::plain(ArgSource::TFactor),
        Arg::plain(ArgSource::Texture),
        Arg::plain(ArgSource::Current),
    ];
    s.samplers[2].address_u = TextureAddress::Border;
    s.samplers[2].border_color = 0x80ff_0040;
    s.samplers[2].mag_filter = TextureFilter::Linear;
    s.samplers[2].min_filter = TextureFilter::Linear;
    let r = &mut s.render;
    r.specular_enable = true;
    r.fog_enable = true;
    r.alpha_test_enable = true;
    r.alpha_func = CompareFunc::GreaterEqual;
    r.alpha_blend_enable = true;
    r.src_blend = Blend::BlendFactor;
    r.dest_blend = Blend::InvSrcAlpha;
    r.blend_op = BlendOp::RevSubtract;
    let mut kinds = FLAT;
    kinds[1] = Some(TextureKind::Cube);
    (s, kinds)
}

fn framebuffer_of(s: &StageSetup, bits: [u8; 4]) -> KeyFramebuffer {
    KeyFramebuffer {
        bits,
        blend: s.render.blend(),
    }
}

#[test]
fn the_exact_key_prints_its_precision_sampler_state_and_framebuffer() {
    let mut s = dot3();
    s.samplers[0].mag_filter = TextureFilter::Linear;
    s.samplers[0].min_filter = TextureFilter::Linear;
    s.samplers[1].address_v = TextureAddress::Border;
    s.samplers[1].border_color = 0xff00_ff00;
    s.render.alpha_blend_enable = true;
    s.render.src_blend = Blend::BothSrcAlpha;
    let key = ShaderKey::new(&s, &FLAT, geforce()).with_framebuffer(Some(framebuffer_of(&s, [5, 6, 5, 0])));
    assert_eq!(
        key.to_string(),
        "tier=exact(9 bits [-1, 1] per_stage, weights 8, bumpenv 8) \
         | s0: DOTPRODUCT3(texture,tfactor) a=(colour op) tex@tc0 linear wrap,wrap \
         | s1: MODULATE(texture,current) a=DISABLE() tex@tc1 point wrap,border border=0xff00ff00 \
         | target r5g6b5a0 blend SRCALPHA INVSRCALPHA ADD"
    );
    // The float tiers' keys say nothing of the sampler state.
    for tier in [
        Tier::Fast,
        TierKind::Quantized.on(&profile::find("geforce256").unwrap()),
    ] {
        let k = ShaderKey::new(&s, &FLAT, tier);
        assert!(k.stages.iter().all(|st| st.exact_sampler.is_none()), "{k}");
        assert!(!k.to_string().contains("wrap"), "{k}");
    }
}

#[test]
fn sampler_state_changes_the_exact_key_only_where_the_shader_reads_it() {
    let s = dot3();
    let plain = ShaderKey::new(&s, &FLAT, geforce());
    let with = |f: &dyn Fn(&mut StageSetup)| {
        let mut t = s.clone();
        f(&mut t);
        ShaderKey::new(&t, &FLAT, geforce())
    };
    // Read by the filtering: the filter and the address modes.
    assert_ne!(with(&|t| t.samplers[0].mag_filter = TextureFilter::Linear), plain);
    assert_ne!(with(&|t| t.samplers[1].address_u = TextureAddress::Mirror), plain);
    // Not read: the border colour without BORDER, ADDRESSW, the LOD bias,
    // a stage that samples nothing.
    assert_eq!(with(&|t| t.samplers[0].border_color = 0x1234_5678), plain);
    assert_eq!(with(&|t| t.samplers[0].address_w = TextureAddress::Clamp), plain);
    assert_eq!(with(&|t| t.samplers[0].mip_lod_bias = 2.0), plain);
    assert_eq!(with(&|t| t.samplers[4].mag_filter = TextureFilter::Linear), plain);
    // A cube face is clamped inside itself whatever ADDRESSU/V say.
    let mut kinds = FLAT;
    kinds[0] = Some(TextureKind::Cube);
    let cube = ShaderKey::new(&s, &kinds, geforce());
    let mut t = s.clone();
    t.samplers[0].address_u = TextureAddress::Border;
    assert_eq!(ShaderKey::new(&t, &kinds, geforce()), cube);
    assert!(
        cube.to_string().contains("tex@tc0 cube point clamp,clamp |"),
        "{cube}"
    );
}

#[test]
fn two_cards_of_one_exact_precision_share_a_key_and_two_precisions_do_not() {
    let s = dot3();
    let at = |card: &str| ShaderKey::new(&s, &FLAT, exact(card));
    assert_eq!(at("geforce256"), at("geforce2_gts"));
    assert_eq!(at("riva_tnt2"), at("voodoo3"));
    assert_ne!(at("geforce256"), at("riva_tnt2"));
    assert_ne!(at("geforce256"), at("radeon8500"));
}

#[test]
fn the_defines_hold_the_card_parameters_as_the_doc_says() {
    let p = |bits, range_min, range_max, clamp| ExactPrecision {
        combiner: CombinerPrecision {
            bits,
            range_min,
            range_max,
            clamp,
        },
        bilinear_weight_bits: 8,
        bump_env_bits: 8,
    };
    assert_eq!(p(8, 0, 1, ClampPoint::PerStage).op_range(), (0, 255));
    assert_eq!(p(9, -1, 1, ClampPoint::PerStage).op_range(), (-255, 255));
    assert_eq!(p(12, -8, 8, ClampPoint::PerStage).op_range(), (-2040, 2040));
    assert_eq!(p(9, -1, 1, ClampPoint::Final).op_range(), (-4080, 4080));
    // A float combiner runs as an 8-bit unsigned [0, 1] per-stage card.
    assert_eq!(p(32, -1, 1, ClampPoint::Final).op_range(), (0, 255));
    let reference = ExactPrecision::of(&profile::find("reference").unwrap());
    assert_eq!((reference.weight_bits(), reference.bump_bits()), (8, 8));
    let coarse = ExactPrecision {
        bilinear_weight_bits: 0,
        bump_env_bits: 4,
        ..reference
    };
    assert_eq!(
        coarse.defines(),
        "#define TSX_LO (0)\n#define TSX_HI (255)\n#define TSX_WB 1\n#define TSX_EB 4\n"
    );
}

fn refusal(s: &StageSetup, kinds: &StageKinds) -> (StateRef, String) {
    match glsl::generate(&ShaderKey::new(s, kinds, geforce())) {
        Err(e @ GenError::ExactRefused { at, .. }) => (at, e.to_string()),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn what_the_tier_refuses_is_a_located_error() {
    let base = dot3();
    let mut texgen = base.clone();
    texgen.stages[1].texgen = TexGen::CameraSpaceNormal;
    let mut projected = base.clone();
    projected.stages[0].transform.flags = 2 | texstage_model::stage::D3DTTFF_PROJECTED;
    let mut mips = base.clone();
    mips.samplers[1].mip_filter = MipFilter::Point;
    let mut min = base.clone();
    min.samplers[0].min_filter = TextureFilter::Linear;
    let mut table_fog = base.clone();
    table_fog.render.fog_enable = true;
    table_fog.render.fog_table_mode = FogMode::Exp;
    let mut vertex_mode_fog = base.clone();
    vertex_mode_fog.render.fog_enable = true;
    vertex_mode_fog.render.fog_vertex_mode = FogMode::Linear;
    for (s, at, words) in [
        (
            texgen,
            StateRef::stage(1, "TEXCOORDINDEX"),
            "texture coordinate generation",
        ),
        (
            projected,
            StateRef::stage(0, "TEXTURETRANSFORMFLAGS"),
            "D3DTTFF_PROJECTED",
        ),
        (mips, StateRef::stage(1, "MIPFILTER"), "mipmapping"),
        (
            min,
            StateRef::stage(0, "MINFILTER"),
            "MINFILTER other than MAGFILTER",
        ),
        (
            table_fog,
            StateRef::render("FOGENABLE"),
            "fog of the pixel's depth",
        ),
        (
            vertex_mode_fog,
            StateRef::render("FOGENABLE"),
            "fog of the pixel's depth",
        ),
    ] {
        let (got, text) = refusal(&s, &FLAT);
        assert_eq!(got, at, "{text}");
        assert!(
            text.contains(words) && text.contains("the exact tier refuses"),
            "{text}"
        );
    }
    // The same setups are the fast tier's to draw: only the exact tier refuses.
    let mut mips = base.clone();
    mips.samplers[1].mip_filter = MipFilter::Point;
    assert!(compile_key(ShaderKey::new(&mips, &FLAT, Tier::Fast)).is_ok());
    // Vertex fog (the specular alpha) is modelled.
    let mut vertex_fog = base;
    vertex_fog.render.fog_enable = true;
    assert!(compile_key(ShaderKey::new(&vertex_fog, &FLAT, geforce())).is_ok());
}

#[test]
fn the_interface_asks_for_layers_levels_and_the_target_only_where_needed() {
    let (s, kinds) = everything();
    let key = ShaderKey::new(&s, &kinds, geforce()).with_framebuffer(Some(framebuffer_of(&s, [5, 6, 5, 0])));
    let shader = compile_key(key).unwrap_or_else(|e| panic!("{e}"));
    let i = &shader.glsl.interface;
    assert_eq!(i.output, OutputKind::Levels);
    assert!(i.reads_target);
    let views: Vec<(u32, SamplerView)> = i.samplers.iter().map(|s| (s.binding, s.view)).collect();
    assert_eq!(
        views,
        [
            (1, SamplerView::Flat),
            (2, SamplerView::CubeLayers),
            (3, SamplerView::Flat)
        ]
    );
    for slot in [
        UniformSlot::BlendFactor,
        UniformSlot::TexMatrix(1, 3),
        UniformSlot::BumpEnvLuminance(0),
        UniformSlot::FogColor,
        UniformSlot::AlphaRef,
        UniformSlot::TFactor,
    ] {
        assert!(i.uniforms.contains(&slot), "{slot:?}: {:?}", i.uniforms);
    }
    // The bumped stage is a cube: it keeps its direction (no offset) and
    // takes the luminance.
    assert!(
        !i.uniforms.contains(&UniformSlot::BumpEnvMat(0)),
        "{:?}",
        i.uniforms
    );
    let fs = &shader.glsl.fragment;
    assert!(fs.contains("uniform sampler2DArray ts_tex1;"), "{fs}");
    assert!(fs.contains("binding = 9) uniform usampler2D ts_target;"), "{fs}");
    assert!(fs.contains("out uvec4 o_levels;"), "{fs}");
    assert!(fs.contains("ivec4(255, 0, 64, 128)"), "the border's bytes: {fs}");
    // The texture matrix is applied per pixel: the vertex shader has no uniforms.
    assert!(!shader.glsl.vertex.contains("uniform"), "{}", shader.glsl.vertex);
    assert!(fs.contains("tsx_transform(v_tc1, u.texmatrix1_0"), "{fs}");
    // Without a blend, or with a blend that reads no BLENDFACTOR, less is asked.
    let mut plain = s.clone();
    plain.render.alpha_blend_enable = false;
    let key =
        ShaderKey::new(&plain, &kinds, geforce()).with_framebuffer(Some(framebuffer_of(&plain, [8; 4])));
    let i = compile_key(key).unwrap().glsl.interface;
    assert!(!i.reads_target && !i.uniforms.contains(&UniformSlot::BlendFactor));
    let mut src_alpha = s;
    src_alpha.render.src_blend = Blend::SrcAlpha;
    let key = ShaderKey::new(&src_alpha, &kinds, geforce())
        .with_framebuffer(Some(framebuffer_of(&src_alpha, [8; 4])));
    let i = compile_key(key).unwrap().glsl.interface;
    assert!(i.reads_target && !i.uniforms.contains(&UniformSlot::BlendFactor));
}

#[test]
fn a_key_without_a_framebuffer_draws_an_unblended_a8r8g8b8_target() {
    let s = dot3();
    let bare = glsl::generate(&ShaderKey::new(&s, &FLAT, geforce())).unwrap();
    let explicit =
        glsl::generate(&ShaderKey::new(&s, &FLAT, geforce()).with_framebuffer(Some(KeyFramebuffer::DEFAULT)))
            .unwrap();
    assert_eq!(bare.interface, explicit.interface);
    assert_eq!(bare.interface.output, OutputKind::Levels);
    assert!(bare.fragment.contains("ivec4(8, 8, 8, 8)"), "{}", bare.fragment);
}

/// SPIR-V opcodes and GLSL.std.450 instructions the exact tier must not use.
mod spirv_scan {
    pub const OP_EXT_INST_IMPORT: u32 = 11;
    pub const OP_EXT_INST: u32 = 12;
    pub const OP_DECORATE: u32 = 71;
    pub const NO_CONTRACTION: u32 = 42;
    /// OpImageSampleImplicitLod .. OpImageSampleProjDrefExplicitLod.
    pub const IMAGE_SAMPLE: std::ops::RangeInclusive<u32> = 87..=94;
    pub const OP_IMAGE_FETCH: u32 = 95;
    /// OpFAdd, OpFSub, OpFMul, OpVectorTimesScalar, OpMatrixTimes*, OpDot.
    pub const FLOAT_ARITHMETIC: &[u32] = &[129, 131, 133, 142, 143, 144, 145, 146, 148];
    /// OpFDiv, OpFRem, OpFMod.
    pub const FLOAT_DIVISION: &[u32] = &[136, 140, 141];
    /// GLSL.std.450 Exp, Log, Exp2, Log2, Pow, Sqrt, InverseSqrt, Fma.
    pub const TRANSCENDENTAL: &[u32] = &[27, 28, 29, 30, 26, 31, 32, 50];

    /// (results of float arithmetic, NoContraction results, forbidden uses).
    pub fn scan(words: &[u32]) -> (Vec<u32>, Vec<u32>, Vec<String>, bool) {
        let mut arithmetic = Vec::new();
        let mut exact = Vec::new();
        let mut forbidden = Vec::new();
        let mut fetches = false;
        let mut glsl_std = None;
        let mut i = 5;
        while i < words.len() {
            let count = (words[i] >> 16) as usize;
            let op = words[i] & 0xffff;
            let w = |k: usize| words.get(i + k).copied().unwrap_or(0);
            match op {
                OP_EXT_INST_IMPORT => glsl_std = Some(w(1)),
                OP_DECORATE if w(2) == NO_CONTRACTION => exact.push(w(1)),
                OP_EXT_INST if Some(w(3)) == glsl_std && TRANSCENDENTAL.contains(&w(4)) => {
                    forbidden.push(format!("GLSL.std.450 instruction {}", w(4)))
                }
                OP_IMAGE_FETCH => fetches = true,
                op if IMAGE_SAMPLE.contains(&op) => forbidden.push(format!("image sampling opcode {op}")),
                op if FLOAT_DIVISION.contains(&op) => forbidden.push(format!("float division opcode {op}")),
                op if FLOAT_ARITHMETIC.contains(&op) => arithmetic.push(w(2)),
                _ => {}
            }
            i += count.max(1);
        }
        (arithmetic, exact, forbidden, fetches)
    }
}

#[test]
fn every_f32_step_is_no_contraction_and_nothing_divides_or_samples_floats() {
    let (s, kinds) = everything();
    let profile = profile::find("voodoo3").unwrap();
    let key = ShaderKey::new(&s, &kinds, geforce())
        .with_dither(texstage_shadergen::KeyDither::new(
            true,
            profile.dither.value.as_ref(),
            texstage_model::scene::TargetFormat::R5G6B5,
        ))
        .with_framebuffer(Some(framebuffer_of(&s, [5, 6, 5, 0])));
    let mut colour_keyed = s.clone();
    colour_keyed.stages[0].color.op = TextureOp::SelectArg1;
    colour_keyed.color_key_test = Some(texstage_model::legacy::ColorKeyRange {
        low: [0.1; 4],
        high: [0.9; 4],
    });
    let keyed = ShaderKey::new(&colour_keyed, &FLAT, geforce());
    assert!(keyed.color_key);
    for key in [key, keyed] {
        let shader = compile_key(key).unwrap_or_else(|e| panic!("{e}"));
        let (arithmetic, exact, forbidden, fetches) = spirv_scan::scan(&shader.fragment_spirv);
        assert!(forbidden.is_empty(), "{forbidden:?}");
        assert!(fetches, "texels are read with texelFetch");
        assert!(!arithmetic.is_empty());
        let plain: Vec<u32> = arithmetic.into_iter().filter(|r| !exact.contains(r)).collect();
        assert!(plain.is_empty(), "float ops without NoContraction: ids {plain:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Whatever the setup, sampler state, cube bindings and framebuffer,
    /// the exact generator answers a shader that compiles or a refusal
    /// located at a state, never a panic and never a glslang error.
    #[test]
    fn random_setups_compile_or_are_refused(
        (mut setup, bound) in common::setup_with(common::stage_with(common::ops(), common::alpha_ops())),
        cube in any::<[bool; MAX_STAGES]>(),
        filters in any::<[(bool, bool, bool); MAX_STAGES]>(),
        address in proptest::array::uniform8((0usize..5, 0usize..5)),
        bits in proptest::sample::select(vec![[8u8, 8, 8, 8], [8, 8, 8, 0], [5, 6, 5, 0], [5, 5, 5, 1]]),
        blend in proptest::option::of((0usize..15, 0usize..15, 0usize..5)),
        card in proptest::sample::select(vec!["riva_tnt2", "geforce256", "radeon8500", "reference"]),
        post in any::<(bool, bool, bool, u8)>(),
    ) {
        for n in 0..MAX_STAGES {
            let (mag, min, mip) = filters[n];
            let f = |l| if l { TextureFilter::Linear } else { TextureFilter::Point };
            setup.samplers[n].mag_filter = f(mag);
            setup.samplers[n].min_filter = if min { f(!mag) } else { f(mag) };
            setup.samplers[n].mip_filter = if mip && n % 3 == 0 { MipFilter::Linear } else { MipFilter::None };
            setup.samplers[n].address_u = TextureAddress::ALL[address[n].0];
            setup.samplers[n].address_v = TextureAddress::ALL[address[n].1];
            setup.samplers[n].border_color = 0x8040_20ff;
        }
        let r = &mut setup.render;
        (r.specular_enable, r.fog_enable, r.alpha_test_enable) = (post.0, post.1, post.2);
        r.alpha_func = CompareFunc::ALL[usize::from(post.3) % CompareFunc::ALL.len()];
        if let Some((src, dst, op)) = blend {
            r.alpha_blend_enable = true;
            r.src_blend = Blend::ALL[src];
            r.dest_blend = Blend::ALL[dst];
            r.blend_op = BlendOp::ALL[op];
        }
        let kinds: StageKinds = std::array::from_fn(|n| {
            bound[n].then_some(if cube[n] { TextureKind::Cube } else { TextureKind::Flat })
        });
        let Ok(key) = texstage_shadergen::key_of(&setup, &kinds, &texstage_shadergen::Options {
            tier: exact(card),
            ..Default::default()
        })
        else {
            return Ok(());
        };
        let key = key.with_framebuffer(Some(KeyFramebuffer { bits, blend: setup.render.blend() }));
        match compile_key(key.clone()) {
            Ok(shader) => prop_assert_eq!(shader.glsl.interface.output, OutputKind::Levels),
            Err(e @ GenError::ExactRefused { .. }) => prop_assert!(e.state().is_some()),
            Err(e) => prop_assert!(false, "{key}: {e}"),
        }
    }
}

#[test]
fn explain_describes_the_exact_tier_in_its_own_terms() {
    let (s, kinds) = everything();
    let key = ShaderKey::new(&s, &kinds, geforce()).with_framebuffer(Some(framebuffer_of(&s, [5, 6, 5, 0])));
    let lines = texstage_shadergen::modelled_stages(&key);
    let text = lines.join("\n");
    for want in [
        "filtered by hand (point clamp,clamp, level 0)",
        "texture matrix (fragment shader, f32 per pixel)",
        "every op's result clamped to [-255, 255]",
        "specular rgb added (SPECULARENABLE), clamped to [0, 255]",
        "the framebuffer, in the shader: target r5g6b5a0 blend BLENDFACTOR INVSRCALPHA REVSUBTRACT",
    ] {
        assert!(text.contains(want), "{want}\n{text}");
    }
    assert!(
        !text.contains("vertex shader") && !text.contains("unclamped"),
        "{text}"
    );
    // The float tiers' description is theirs.
    let fast = texstage_shadergen::modelled_stages(&ShaderKey::new(&s, &kinds, Tier::Fast)).join("\n");
    assert!(
        fast.contains("texture matrix (vertex shader)") && !fast.contains("by hand"),
        "{fast}"
    );
}
