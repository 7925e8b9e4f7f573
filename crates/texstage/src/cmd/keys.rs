//! `texstage keys`: the canonical key measured over a scene set (pipelines, glslang and disk-cache time).

use std::path::PathBuf;

use anyhow::{bail, Result};
use texstage_model::scene::Scene;

pub(crate) fn keys(scenes: &[PathBuf]) -> Result<()> {
    use std::collections::{HashMap, HashSet};
    let mut written = HashSet::new();
    let mut by_key: HashMap<texstage_shadergen::ShaderKey, Vec<String>> = HashMap::new();
    let mut order = Vec::new();
    for path in scenes {
        let scene = Scene::load(path)?;
        let prepared = texstage::prepare(&scene)?;
        // "As written": the whole stage state the file produced, as a
        // generator without canonicalisation would key it.
        written.insert(format!(
            "{:?}|{:?}|{:?}",
            prepared.setup.stages,
            prepared.setup.render,
            prepared.bound(),
        ));
        let key = texstage_shadergen::ShaderKey::with_cubes(
            &prepared.setup,
            &prepared.bound(),
            &prepared.cubes,
            Default::default(),
        );
        if !by_key.contains_key(&key) {
            order.push(key.clone());
        }
        by_key.entry(key).or_default().push(path.display().to_string());
    }
    say!(
        "{} scenes: {} distinct setups as written, {} distinct canonical keys (= pipelines)",
        scenes.len(),
        written.len(),
        order.len()
    );
    // glslang's one-time process start-up, measured apart from the shaders.
    let init_ms =
        texstage_shadergen::compile(&Default::default(), &[false; 8], &Default::default())?.compile_ms;
    let mut keyed_ms = 0.0;
    for key in &order {
        let shader = texstage_shadergen::compile_key(key.clone())?;
        keyed_ms += shader.compile_ms;
        let count = texstage_shadergen::spirv_instruction_count(&shader.fragment_spirv).unwrap_or(0);
        say!(
            "  tier {}: fragment {count} instructions ({} words), glslang {:.1} ms: {}",
            key.tier.name(),
            shader.fragment_spirv.len(),
            shader.compile_ms,
            by_key[key].join(", ")
        );
    }
    let mut as_written_ms = 0.0;
    for key in &order {
        for _ in &by_key[key] {
            as_written_ms += texstage_shadergen::compile_key(key.clone())?.compile_ms;
        }
    }
    say!("first glslang compile in the process (start-up included): {init_ms:.1} ms");
    // A fresh directory, removed when `dir` drops.
    let dir = tempfile::tempdir()?;
    let disk = texstage::cache::DiskCache::open(dir.path())?;
    let (mut cold_ms, mut warm_ms) = (0.0, 0.0);
    for key in &order {
        let start = std::time::Instant::now();
        let glsl = texstage_shadergen::glsl::generate(key)?;
        let (_, _event) = disk.load_shader(key, &glsl);
        let shader = texstage_shadergen::compile_key(key.clone())?;
        disk.store_shader(key, &glsl, &shader.vertex_spirv, &shader.fragment_spirv)?;
        cold_ms += start.elapsed().as_secs_f64() * 1e3;
    }
    for key in &order {
        let start = std::time::Instant::now();
        let glsl = texstage_shadergen::glsl::generate(key)?;
        let (hit, event) = disk.load_shader(key, &glsl);
        if hit.is_none() {
            bail!("warm disk cache missed: {event}");
        }
        warm_ms += start.elapsed().as_secs_f64() * 1e3;
    }
    say!("disk cache, {} shaders: cold (generate + glslang + store) {cold_ms:.1} ms, warm (generate + load) {warm_ms:.2} ms", order.len());
    say!(
        "glslang, keyed: {keyed_ms:.1} ms for {} shaders; one shader per setup as written: {as_written_ms:.1} ms for {}",
        order.len(),
        written.len()
    );
    Ok(())
}
