//! Criterion benchmark of key derivation: `key_of` (validation and the
//! canonical `ShaderKey`) for the DirectX SDK's DOT3 setup and the
//! three-stage emboss, every setup texture bound flat. No GLSL, no glslang.
//! `cargo bench -p texstage-shadergen`; under `cargo test` each runs once.

use std::path::Path;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use texstage_model::binding::flat_kinds;
use texstage_model::tss::parse_tss;
use texstage_shadergen::{key_of, Options};

fn key(c: &mut Criterion) {
    let mut group = c.benchmark_group("key_of");
    for file in ["dot3_sdk.tss", "bench/emboss3.tss"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../scenes")
            .join(file);
        let source = std::fs::read_to_string(&path).expect("read the scene's setup");
        let setup = parse_tss(&source, &path).expect("the setup parses");
        let kinds = flat_kinds(&setup.textures.each_ref().map(Option::is_some));
        let options = Options::default();
        group.bench_function(file, |b| {
            b.iter(|| key_of(black_box(&setup), &kinds, &options).expect("the setup has a key"))
        });
    }
    group.finish();
}

criterion_group!(benches, key);
criterion_main!(benches);
