//! `texstage keys`: the canonical key measured over a scene set (pipelines, glslang and disk-cache time).

use std::path::PathBuf;

use anyhow::{bail, Result};
use texstage::cache::DiskCache;
use texstage::shader_cache::{ShaderCache, ShaderOrigin};
use texstage_model::scene::Scene;
use texstage_shadergen::ShaderSource;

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
            prepared.bindings.bound_mask(),
        ));
        let key =
            texstage_shadergen::key_of(&prepared.setup, &prepared.bindings.kinds(), &Default::default())?;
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
    let empty = texstage_shadergen::key_of(&Default::default(), &[None; 8], &Default::default())?;
    let init_ms = ShaderCache::new(None).get(&empty.into())?.compile_ms();
    let sources: Vec<ShaderSource> = order.iter().cloned().map(ShaderSource::from).collect();
    let mut keyed = ShaderCache::new(None);
    let mut keyed_ms = 0.0;
    for (key, source) in order.iter().zip(&sources) {
        let fetched = keyed.get(source)?;
        keyed_ms += fetched.compile_ms();
        let shader = &fetched.shader;
        let count = texstage_shadergen::spirv_instruction_count(&shader.fragment_spirv).unwrap_or(0);
        say!(
            "  tier {}: fragment {count} instructions ({} words), glslang {:.1} ms: {}",
            key.tier.name(),
            shader.fragment_spirv.len(),
            fetched.compile_ms(),
            by_key[key].join(", ")
        );
    }
    // Without canonical keys every setup as written is its own shader: a
    // cache of its own each, so nothing is shared.
    let mut as_written_ms = 0.0;
    for (key, source) in order.iter().zip(&sources) {
        for _ in &by_key[key] {
            as_written_ms += ShaderCache::new(None).get(source)?.compile_ms();
        }
    }
    say!("first glslang compile in the process (start-up included): {init_ms:.1} ms");
    // A fresh directory, removed when `dir` drops.
    let dir = tempfile::tempdir()?;
    let disk = DiskCache::open(dir.path())?;
    let (mut cold_ms, mut warm_ms) = (0.0, 0.0);
    // Cold: an empty directory, so every shader is generated, compiled and stored.
    let mut cold = ShaderCache::new(Some(disk.clone()));
    for source in &sources {
        let start = std::time::Instant::now();
        cold.get(source)?;
        cold_ms += start.elapsed().as_secs_f64() * 1e3;
    }
    // Warm: a fresh process's cache (empty memory) over the same directory.
    let mut warm = ShaderCache::new(Some(disk));
    for source in &sources {
        let start = std::time::Instant::now();
        let fetched = warm.get(source)?;
        if fetched.origin != ShaderOrigin::Disk {
            let events: Vec<String> = warm.take_events().iter().map(ToString::to_string).collect();
            bail!("warm disk cache missed: {}", events.join("; "));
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
