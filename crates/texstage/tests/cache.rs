//! The on-disk cache: hits, misses, and every kind of damaged or stale
//! entry rejected (reported, deleted, never used), without panics.

use std::fs;
use std::path::{Path, PathBuf};

use tempfile::TempDir;
use texstage::cache::{CacheError, CacheEvent, CachedSpirv, DiskCache};
use texstage_model::{StageSetup, TextureKind, MAX_STAGES};
use texstage_shadergen::{glsl::generate, GeneratedGlsl, ShaderKey, ShaderSource, Tier};

/// A fresh directory under the system temp dir, removed on drop.
fn temp_dir() -> TempDir {
    tempfile::tempdir().expect("a temporary directory")
}

fn key(bound0: bool) -> (ShaderSource, GeneratedGlsl) {
    let mut kinds = [None; MAX_STAGES];
    kinds[0] = bound0.then_some(TextureKind::Flat);
    let key = ShaderKey::new(&StageSetup::default(), &kinds, Tier::Fast);
    let glsl = generate(&key).expect("the default setup generates");
    (key.into(), glsl)
}

/// A SPIR-V-shaped word stream: magic, version, generator, bound, schema, body.
fn spirv(tag: u32, len: usize) -> Vec<u32> {
    let mut w = vec![0x0723_0203, 0x0001_0300, 0, 16, 0];
    w.extend((0..len as u32).map(|i| i ^ tag));
    w
}

/// The only shader entry file in `dir`.
fn entry_file(dir: &Path) -> PathBuf {
    let files: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "tsspv"))
        .collect();
    assert_eq!(files.len(), 1, "{files:?}");
    files[0].clone()
}

fn rejected(event: &CacheEvent) -> &str {
    match event {
        CacheEvent::Rejected { path, reason } => {
            assert!(!path.exists(), "a rejected entry is deleted: {}", path.display());
            reason
        }
        other => panic!("expected Rejected, got {other:?}"),
    }
}

/// One valid entry in a fresh cache; returns its bytes and path.
fn one_entry(tmp: &TempDir) -> (DiskCache, ShaderSource, GeneratedGlsl, Vec<u8>, PathBuf) {
    let cache = DiskCache::open(tmp.path()).unwrap();
    let (k, g) = key(false);
    cache.store_shader(&k, &g, &spirv(1, 40), &spirv(2, 60)).unwrap();
    let path = entry_file(tmp.path());
    (cache, k, g, fs::read(&path).unwrap(), path)
}

#[test]
fn miss_then_store_then_hit() {
    let tmp = temp_dir();
    let cache = DiskCache::open(&tmp.path().join("nested/dir")).expect("creates the directory");
    let (k, g) = key(true);
    let text = k.to_string();
    assert_eq!(
        cache.load_shader(&k, &g),
        (None, CacheEvent::Miss { key: text.clone() })
    );
    let stored = cache.store_shader(&k, &g, &spirv(1, 30), &spirv(2, 50)).unwrap();
    assert_eq!(stored, CacheEvent::Stored { key: text.clone() });
    let (hit, event) = cache.load_shader(&k, &g);
    assert_eq!(event, CacheEvent::Hit { key: text });
    assert_eq!(
        hit,
        Some(CachedSpirv {
            vertex: spirv(1, 30),
            fragment: spirv(2, 50)
        })
    );
    // Writes leave no temporary files behind.
    let names: Vec<_> = fs::read_dir(cache.dir())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
    // Another key is a miss, not that entry.
    let (k2, g2) = key(false);
    assert_ne!(k2.to_string(), k.to_string());
    assert!(matches!(
        cache.load_shader(&k2, &g2),
        (None, CacheEvent::Miss { .. })
    ));
}

#[test]
fn flipped_payload_byte_is_rejected_then_rebuilt() {
    let tmp = temp_dir();
    let (cache, k, g, mut bytes, path) = one_entry(&tmp);
    let last = bytes.len() - 7;
    bytes[last] ^= 0x10;
    fs::write(&path, &bytes).unwrap();
    let (spirv_out, event) = cache.load_shader(&k, &g);
    assert_eq!(spirv_out, None);
    assert!(rejected(&event).contains("checksum"), "{event:?}");
    assert!(matches!(cache.load_shader(&k, &g).1, CacheEvent::Miss { .. }));
    cache.store_shader(&k, &g, &spirv(1, 40), &spirv(2, 60)).unwrap();
    assert!(matches!(
        cache.load_shader(&k, &g),
        (Some(_), CacheEvent::Hit { .. })
    ));
}

#[test]
fn every_single_byte_flip_and_every_truncation_is_rejected() {
    let tmp = temp_dir();
    let (cache, k, g, bytes, path) = one_entry(&tmp);
    for i in 0..bytes.len() {
        let mut bad = bytes.clone();
        bad[i] ^= 0x01;
        fs::write(&path, &bad).unwrap();
        let event = cache.load_shader(&k, &g).1;
        assert!(!rejected(&event).is_empty(), "flip at {i}");
    }
    for len in 0..bytes.len() {
        fs::write(&path, &bytes[..len]).unwrap();
        let event = cache.load_shader(&k, &g).1;
        let reason = rejected(&event);
        if len >= 8 {
            assert!(
                reason.contains("truncated") || reason.contains("payload"),
                "{len}: {reason}"
            );
        }
    }
    let mut longer = bytes.clone();
    longer.extend_from_slice(&[0; 4]);
    fs::write(&path, &longer).unwrap();
    assert!(rejected(&cache.load_shader(&k, &g).1).contains("payload"));
}

#[test]
fn other_versions_miss_and_are_stale_under_a_shared_name() {
    let tmp = temp_dir();
    let (k, g) = key(false);
    let (v, f) = (spirv(1, 10), spirv(2, 10));
    let old = DiskCache::with_versions(tmp.path(), "texstage-shadergen 0.0.9", "glslang-rs 0.9.1").unwrap();
    old.store_shader(&k, &g, &v, &f).unwrap();
    let old_path = entry_file(tmp.path());
    let old_bytes = fs::read(&old_path).unwrap();
    for (generator, glslang, expected) in [
        (
            "texstage-shadergen 0.1.0",
            "glslang-rs 0.9.1",
            "generator version",
        ),
        ("texstage-shadergen 0.0.9", "glslang-rs 0.9.2", "glslang version"),
    ] {
        let new = DiskCache::with_versions(tmp.path(), generator, glslang).unwrap();
        assert!(matches!(new.load_shader(&k, &g), (None, CacheEvent::Miss { .. })));
        // Force the old entry under the new name (a hash collision).
        fs::remove_file(&old_path).unwrap();
        new.store_shader(&k, &g, &v, &f).unwrap();
        let new_path = entry_file(tmp.path());
        assert_ne!(new_path, old_path);
        fs::write(&new_path, &old_bytes).unwrap();
        let reason = rejected(&new.load_shader(&k, &g).1).to_owned();
        assert!(reason.contains("stale") && reason.contains(expected), "{reason}");
        fs::write(&old_path, &old_bytes).unwrap();
    }
    // The generated GLSL changed without a version bump.
    let mut changed = g.clone();
    changed.fragment.push_str("// changed\n");
    assert!(matches!(old.load_shader(&k, &changed).1, CacheEvent::Miss { .. }));
    fs::remove_file(&old_path).unwrap();
    old.store_shader(&k, &changed, &v, &f).unwrap();
    fs::write(entry_file(tmp.path()), &old_bytes).unwrap();
    let reason = rejected(&old.load_shader(&k, &changed).1).to_owned();
    assert!(reason.contains("GLSL"), "{reason}");
}

#[test]
fn another_keys_entry_under_this_name_is_rejected() {
    let tmp = temp_dir();
    let (cache, _, _, a_bytes, a_path) = one_entry(&tmp);
    let (kb, gb) = key(true);
    fs::remove_file(&a_path).unwrap();
    cache.store_shader(&kb, &gb, &spirv(3, 5), &spirv(4, 5)).unwrap();
    fs::write(entry_file(tmp.path()), &a_bytes).unwrap();
    let event = cache.load_shader(&kb, &gb).1;
    assert!(rejected(&event).contains("key text differs"), "{event:?}");
}

#[test]
fn bad_spirv_magic_or_length_is_rejected() {
    let tmp = temp_dir();
    let cache = DiskCache::open(tmp.path()).unwrap();
    let (k, g) = key(false);
    let mut bad = spirv(1, 8);
    bad[0] = 0x0302_2307;
    for (v, f, expected) in [
        (bad.clone(), spirv(2, 8), "vertex SPIR-V magic"),
        (spirv(1, 8), bad, "fragment SPIR-V magic"),
        (spirv(1, 8), vec![0x0723_0203, 1], "fragment SPIR-V: 2 words"),
        (Vec::new(), spirv(2, 8), "vertex SPIR-V: 0 words"),
    ] {
        cache.store_shader(&k, &g, &v, &f).unwrap();
        let reason = rejected(&cache.load_shader(&k, &g).1).to_owned();
        assert!(reason.contains(expected), "{reason}");
    }
}

#[test]
fn random_file_contents_never_panic_and_never_hit() {
    let tmp = temp_dir();
    let (cache, k, g, valid, path) = one_entry(&tmp);
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    for round in 0..400 {
        let len = (next() % 600) as usize;
        let mut bytes: Vec<u8> = (0..len).map(|_| next() as u8).collect();
        if round % 2 == 0 {
            // Keep a plausible header so the parser gets further in.
            let keep = (next() as usize % valid.len()).min(bytes.len());
            bytes[..keep].copy_from_slice(&valid[..keep]);
        }
        fs::write(&path, &bytes).unwrap();
        let (spirv_out, event) = cache.load_shader(&k, &g);
        assert!(spirv_out.is_none(), "round {round}");
        rejected(&event);
    }
}

#[test]
fn pipeline_cache_round_trip_and_damage() {
    let tmp = temp_dir();
    let cache = DiskCache::open(tmp.path()).unwrap();
    assert!(matches!(
        cache.load_pipeline_cache(),
        (None, CacheEvent::Miss { .. })
    ));
    let data: Vec<u8> = (0..300u32).map(|i| (i * 7) as u8).collect();
    assert!(matches!(
        cache.store_pipeline_cache(&data),
        Ok(CacheEvent::Stored { .. })
    ));
    assert_eq!(cache.load_pipeline_cache().0.as_deref(), Some(&data[..]));
    let path = tmp.path().join("pipeline-cache.bin");
    let good = fs::read(&path).unwrap();
    for i in 0..good.len() {
        let mut bad = good.clone();
        bad[i] ^= 0x80;
        fs::write(&path, &bad).unwrap();
        assert!(
            !rejected(&cache.load_pipeline_cache().1).is_empty(),
            "flip at {i}"
        );
    }
    for len in [0, 7, 8, 23, 24, good.len() - 1] {
        fs::write(&path, &good[..len]).unwrap();
        assert!(
            !rejected(&cache.load_pipeline_cache().1).is_empty(),
            "{len} bytes"
        );
    }
    cache.store_pipeline_cache(&[]).unwrap();
    assert_eq!(cache.load_pipeline_cache().0, Some(Vec::new()));
}

#[test]
fn concurrent_writers_and_readers_never_see_half_entries() {
    let tmp = temp_dir();
    let cache = DiskCache::open(tmp.path()).unwrap();
    let (k, g) = key(false);
    std::thread::scope(|s| {
        for t in 0..4 {
            let (cache, k, g) = (&cache, &k, &g);
            s.spawn(move || {
                for _ in 0..50 {
                    if t % 2 == 0 {
                        cache
                            .store_shader(k, g, &spirv(1, 2000), &spirv(2, 2000))
                            .unwrap();
                    } else if let CacheEvent::Rejected { reason, .. } = cache.load_shader(k, g).1 {
                        panic!("a reader saw a damaged entry: {reason}");
                    }
                }
            });
        }
    });
    assert!(matches!(
        cache.load_shader(&k, &g),
        (Some(_), CacheEvent::Hit { .. })
    ));
    assert_eq!(
        fs::read_dir(tmp.path()).unwrap().count(),
        1,
        "no temporary files left"
    );
}

#[test]
fn opening_a_file_as_the_cache_dir_is_an_error() {
    let tmp = temp_dir();
    let file = tmp.path().join("plain-file");
    fs::write(&file, b"x").unwrap();
    let err = DiskCache::open(&file).expect_err("a file is not a directory");
    assert!(matches!(err, CacheError::Io { .. }));
    assert!(err.to_string().contains("plain-file"), "{err}");
}
