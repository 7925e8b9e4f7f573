//! Generator tests: every generated shader compiles with glslang and passes
//! `spirv-val` (where installed); keys drop what the setup does not use.

use std::io::Write as _;
use std::process::{Command, Stdio};

use texstage_model::stage::{Arg, ArgSource, ResultTarget, TextureOp};
use texstage_model::{StageKinds, StageSetup, TextureKind, MAX_STAGES};
use texstage_shadergen::key::StageTexture;
use texstage_shadergen::{compile, Options, ShaderKey, Tier, UniformSlot, VertexInput};

const ALL_BOUND: StageKinds = [Some(TextureKind::Flat); MAX_STAGES];

fn arg(s: ArgSource) -> Arg {
    Arg::plain(s)
}

fn set(setup: &mut StageSetup, n: usize, op: TextureOp, a1: Arg, a2: Arg) {
    setup.stages[n].color.op = op;
    setup.stages[n].color.args[1] = a1;
    setup.stages[n].color.args[2] = a2;
    setup.stages[n].alpha.op = TextureOp::SelectArg1;
    setup.stages[n].alpha.args[1] = a1;
}

fn dot3_setup() -> StageSetup {
    let mut s = StageSetup::default();
    set(
        &mut s,
        0,
        TextureOp::DotProduct3,
        arg(ArgSource::Texture),
        arg(ArgSource::TFactor),
    );
    set(
        &mut s,
        1,
        TextureOp::Modulate,
        arg(ArgSource::Texture),
        arg(ArgSource::Current),
    );
    s
}

/// Runs `spirv-val` on the words; `None` when the tool is not installed.
fn spirv_val(words: &[u32]) -> Option<Result<(), String>> {
    let mut child = Command::new("spirv-val")
        .args(["--target-env", "vulkan1.1", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .ok()?;
    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    child.stdin.take()?.write_all(&bytes).ok()?;
    let out = child.wait_with_output().ok()?;
    Some(if out.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout))
    })
}

fn assert_valid(setup: &StageSetup) -> texstage_shadergen::CompiledShader {
    let shader = compile(setup, &ALL_BOUND, &Options::default()).expect("compiles");
    assert_eq!(shader.fragment_spirv.first(), Some(&0x0723_0203), "SPIR-V magic");
    for words in [&shader.vertex_spirv, &shader.fragment_spirv] {
        if let Some(result) = spirv_val(words) {
            result.unwrap_or_else(|e| panic!("spirv-val failed: {e}\n{}", shader.glsl.fragment));
        }
    }
    shader
}

#[test]
fn every_slice_op_compiles_and_validates_in_colour_and_alpha() {
    let ops = TextureOp::ALL.iter().copied().filter(|op| op.combines());
    for op in ops {
        let mut s = StageSetup::default();
        let t = Arg {
            source: ArgSource::Texture,
            complement: true,
            alpha_replicate: false,
        };
        let d = Arg {
            source: ArgSource::Diffuse,
            complement: false,
            alpha_replicate: true,
        };
        set(&mut s, 0, op, t, d);
        s.stages[0].color.args[0] = arg(ArgSource::TFactor);
        s.stages[0].alpha.op = op;
        s.stages[0].alpha.args = s.stages[0].color.args;
        assert_valid(&s);
    }
}

#[test]
fn dot3_then_modulate_declares_two_samplers_and_only_used_inputs() {
    let shader = assert_valid(&dot3_setup());
    let i = &shader.glsl.interface;
    assert_eq!(i.samplers.len(), 2);
    assert_eq!(i.uniforms, vec![UniformSlot::TFactor]);
    // DOT3 writes all four lanes, so CURRENT never starts as diffuse.
    assert!(
        !i.vertex_inputs.contains(&VertexInput::Diffuse),
        "{}",
        shader.glsl.fragment
    );
    assert!(!shader.glsl.fragment.contains("tmp"));
}

#[test]
fn one_stage_setup_has_one_sampler_and_no_uniform_block() {
    let mut s = StageSetup::default();
    set(
        &mut s,
        0,
        TextureOp::Modulate,
        arg(ArgSource::Texture),
        arg(ArgSource::Diffuse),
    );
    let shader = assert_valid(&s);
    assert_eq!(shader.glsl.interface.samplers.len(), 1);
    assert!(shader.glsl.interface.uniforms.is_empty());
    assert!(!shader.glsl.fragment.contains("uniform TsUniforms"));
    assert_eq!(shader.key.stages.len(), 1);
}

#[test]
fn stages_after_disable_and_unread_args_do_not_change_the_key() {
    let a = dot3_setup();
    let mut b = dot3_setup();
    // Dead state: stage 3 enabled after the stage-2 DISABLE; ARG0 of a
    // two-argument op; an alpha op on a DOT3 stage.
    set(
        &mut b,
        3,
        TextureOp::Add,
        arg(ArgSource::Specular),
        arg(ArgSource::Temp),
    );
    b.stages[1].color.args[0] = arg(ArgSource::Specular);
    b.stages[0].alpha.op = TextureOp::Add;
    let ka = ShaderKey::new(&a, &ALL_BOUND, Tier::Fast);
    let kb = ShaderKey::new(&b, &ALL_BOUND, Tier::Fast);
    assert_eq!(ka, kb);
}

#[test]
fn temp_is_modelled_only_when_read() {
    let mut s = dot3_setup();
    s.stages[1].result = ResultTarget::Temp;
    let unread = ShaderKey::new(&s, &ALL_BOUND, Tier::Fast);
    assert_eq!(unread.stages.len(), 1, "a TEMP write nobody reads is dead");
    set(
        &mut s,
        2,
        TextureOp::Add,
        arg(ArgSource::Temp),
        arg(ArgSource::Current),
    );
    let shader = assert_valid(&s);
    assert!(shader.glsl.fragment.contains("vec4 tmp = vec4(0.0);"));
}

#[test]
fn an_op_reading_an_unbound_texture_selects_current_and_binds_nothing() {
    let mut bound = ALL_BOUND;
    bound[0] = None;
    let shader = compile(&dot3_setup(), &bound, &Options::default()).unwrap();
    assert_eq!(shader.glsl.interface.samplers.len(), 1);
    let st = &shader.key.stages[0];
    assert_eq!(
        (st.color.op, st.texture),
        (TextureOp::SelectArg1, StageTexture::None)
    );
    assert_eq!(st.color.args[1].map(|a| a.source), Some(ArgSource::Current));
    assert!(!shader.glsl.fragment.contains("t0"), "{}", shader.glsl.fragment);
    // DOTPRODUCT3 no longer runs, so the alpha op is the stage's own again.
    assert!(st.alpha.is_some(), "{}", shader.key);
}

#[test]
fn implicit_sampling_of_an_unbound_texture_reads_a_constant() {
    let mut s = StageSetup::default();
    set(
        &mut s,
        0,
        TextureOp::BlendTextureAlpha,
        arg(ArgSource::TFactor),
        arg(ArgSource::Diffuse),
    );
    let shader = compile(&s, &[None; MAX_STAGES], &Options::default()).unwrap();
    assert!(shader.glsl.interface.samplers.is_empty());
    assert_eq!(shader.key.stages[0].texture, StageTexture::Unbound);
    assert_eq!(shader.key.stages[0].color.op, TextureOp::BlendTextureAlpha);
    assert!(shader.glsl.fragment.contains("unbound texture"));
}

#[test]
fn bump_stage_keeps_its_texture_and_perturbs_the_next() {
    let mut s = StageSetup::default();
    s.stages[0].color.op = TextureOp::BumpEnvMapLuminance;
    s.stages[0].bump_env_mat = [1.0, 0.0, 0.0, 1.0];
    set(
        &mut s,
        1,
        TextureOp::SelectArg1,
        arg(ArgSource::Texture),
        arg(ArgSource::Current),
    );
    let shader = assert_valid(&s);
    assert_eq!(shader.glsl.interface.samplers.len(), 2);
    assert!(shader
        .glsl
        .interface
        .uniforms
        .contains(&UniformSlot::BumpEnvMat(0)));
    assert!(shader
        .glsl
        .interface
        .uniforms
        .contains(&UniformSlot::BumpEnvLuminance(0)));
}

#[test]
fn premodulate_outputs_arg1_and_modulates_the_next_current_by_its_texture() {
    let mut s = StageSetup::default();
    set(
        &mut s,
        0,
        TextureOp::PreModulate,
        arg(ArgSource::Diffuse),
        arg(ArgSource::Current),
    );
    set(
        &mut s,
        1,
        TextureOp::Add,
        arg(ArgSource::Current),
        arg(ArgSource::TFactor),
    );
    let shader = assert_valid(&s);
    assert_eq!(shader.key.stages[1].premodulated, (true, false));
    assert!(
        shader.glsl.fragment.contains("cur_pm"),
        "{}",
        shader.glsl.fragment
    );
    // Stage 1 must sample its texture for C·T even though no argument names TEXTURE.
    assert!(shader.glsl.interface.samplers.iter().any(|s| s.stage == 1));
}

#[test]
fn spirv_val_is_installed_where_ci_runs() {
    // CI installs spirv-tools; a missing tool must not silently skip validation there.
    if std::env::var_os("TEXSTAGE_REQUIRE_SPIRV_VAL").is_some() {
        assert!(
            spirv_val(&[]).is_some(),
            "spirv-val not found but TEXSTAGE_REQUIRE_SPIRV_VAL is set"
        );
    }
}
