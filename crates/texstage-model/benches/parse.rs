//! Criterion benchmark of `.tss` parsing: `scenes/dot3_sdk.tss` (the
//! DirectX SDK's DOT3 setup) through `tss::parse_tss`, per file.
//! `cargo bench -p texstage-model`; under `cargo test` each runs once.

use std::path::Path;

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use texstage_model::tss::parse_tss;

fn parse(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/dot3_sdk.tss");
    let source = std::fs::read_to_string(&path).expect("read scenes/dot3_sdk.tss");
    let mut group = c.benchmark_group("parse_tss");
    group.throughput(Throughput::Bytes(source.len() as u64));
    group.bench_function("dot3_sdk.tss", |b| {
        b.iter(|| parse_tss(black_box(&source), &path).expect("dot3_sdk.tss parses"))
    });
    group.finish();
}

criterion_group!(benches, parse);
criterion_main!(benches);
