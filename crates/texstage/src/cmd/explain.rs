//! `texstage explain`: the canonical key, what was modelled and dropped and why, and the generated code.

use std::path::Path;

use anyhow::{bail, Context as _, Result};
use texstage_model::scene::Scene;

pub(crate) fn explain(
    file: &Path,
    spirv: bool,
    profile: Option<&texstage_model::profile::Profile>,
    tier: texstage_shadergen::TierKind,
) -> Result<()> {
    if let Some(p) = profile {
        if file.extension().is_none_or(|e| e != "toml") {
            bail!(
                "{}: --profile explains a scene (.toml): a setup file alone names no textures to validate",
                file.display()
            );
        }
        let (scene, passes, card_lines) = crate::cmd::prepare_at(Scene::load(file)?, Some(p), tier)?;
        for line in &card_lines {
            say!("{line}");
        }
        for (n, prepared) in passes.iter().enumerate() {
            say!("\n=== pass {} of {} ===", n + 1, passes.len());
            explain_setup(
                file,
                &prepared.setup,
                prepared.bindings.kinds(),
                prepared.tier,
                scene.format,
                spirv,
            )?;
        }
        return Ok(());
    }
    let (setup, kinds, format) = if file.extension().is_some_and(|e| e == "toml") {
        let scene = Scene::load(file)?;
        let prepared = texstage::prepare(&scene)?;
        let kinds = prepared.bindings.kinds();
        (prepared.setup, kinds, scene.format)
    } else {
        let mut setup = texstage_model::tss::load_tss(file)?;
        texstage::render::resolve_setup_alone(&mut setup)?;
        // A setup file alone binds 2D textures (cubes come from a scene).
        let kinds = texstage_model::binding::declared_kinds(&setup, &[]);
        (setup, kinds, Default::default())
    };
    // Without a card, the `reference` profile's precision (docs/tiers.md).
    let reference = texstage_model::profile::find("reference")?;
    explain_setup(file, &setup, kinds, tier.on(&reference), format, spirv)
}

fn explain_setup(
    file: &Path,
    setup: &texstage_model::StageSetup,
    kinds: texstage_model::StageKinds,
    tier: texstage_shadergen::Tier,
    format: texstage_model::scene::TargetFormat,
    spirv: bool,
) -> Result<()> {
    for w in &setup.warnings {
        eprintln!("{w}");
    }
    let cannot = || format!("{}: cannot generate a shader", file.display());
    let options = texstage_shadergen::Options {
        tier,
        ..Default::default()
    };
    // The exact tier draws with texgen done on the host into the target's
    // levels (texstage::exact): explain the shader it draws with.
    let exact = matches!(tier, texstage_shadergen::Tier::Exact(_));
    let drawn;
    let setup = if exact {
        drawn = texstage::exact::shader_setup(setup);
        &drawn
    } else {
        setup
    };
    let mut key = texstage_shadergen::key_of(setup, &kinds, &options).with_context(cannot)?;
    if exact {
        key = key.with_framebuffer(Some(texstage::exact::key_framebuffer(setup, format)));
    }
    let fetched = texstage::shader_cache::ShaderCache::new(None)
        .get(&key.clone().into())
        .with_context(cannot)?;
    let shader = &fetched.shader;
    let i = &shader.glsl.interface;
    say!("key: {key}");
    say!(
        "\nmodelled ({} of {} written stages active):",
        key.stages.len(),
        setup.active_stage_count()
    );
    for line in texstage_shadergen::modelled_stages(&key) {
        say!("  {line}");
    }
    say!("  vertex inputs: {:?}", i.vertex_inputs);
    say!("  uniforms: {:?}", i.uniforms);
    say!(
        "  samplers: {}",
        i.samplers
            .iter()
            .map(|s| format!("binding {} = stage {}", s.binding, s.stage))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let dropped = texstage_shadergen::dropped_state(setup, &key);
    say!("\ndropped ({}):", dropped.len());
    for d in &dropped {
        say!("  {d}");
    }
    let count =
        |w: &[u32]| texstage_shadergen::spirv_instruction_count(w).map_or("?".to_string(), |n| n.to_string());
    say!(
        "\nSPIR-V: vertex {} words / {} instructions, fragment {} words / {} instructions; glslang {:.1} ms",
        shader.vertex_spirv.len(),
        count(&shader.vertex_spirv),
        shader.fragment_spirv.len(),
        count(&shader.fragment_spirv),
        fetched.compile_ms()
    );
    say!("\n--- fragment shader ---\n{}", shader.glsl.fragment);
    say!("--- vertex shader ---\n{}", shader.glsl.vertex);
    if spirv {
        say!(
            "--- fragment SPIR-V ---\n{}",
            disassemble(&shader.fragment_spirv)?
        );
    }
    Ok(())
}

pub(crate) fn disassemble(words: &[u32]) -> Result<String> {
    use std::io::Write as _;
    let mut child = std::process::Command::new("spirv-dis")
        .arg("-")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .context("--spirv needs spirv-dis: apt-get install spirv-tools")?;
    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    child.stdin.take().context("spirv-dis stdin")?.write_all(&bytes)?;
    let out = child.wait_with_output()?;
    if !out.status.success() {
        bail!("spirv-dis failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}
