//! Criterion benchmark of the CPU reference per pixel: `evaluate_pixel`
//! (float tier) on the three-stage emboss of `scenes/bench/emboss3.tss`
//! (height, ADDSIGNED(1 − shifted height, current), × base), its three
//! stages bound to bilinear-filtered 64×64 gradients, over a row of 256
//! pixels with distinct coordinates. Throughput is pixels.
//! `cargo bench -p texstage-reference`; under `cargo test` each runs once.

use std::path::Path;

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use texstage_model::tss::parse_tss;
use texstage_model::{Bindings, TextureImage, MAX_STAGES};
use texstage_reference::{evaluate_pixel, FloatArith, PixelInputs};

const PIXELS: usize = 256;

/// A `size`² RGBA8 gradient, different per `seed`.
fn gradient(size: u32, seed: u32) -> TextureImage {
    let rgba8 = (0..size * size)
        .flat_map(|i| {
            let (x, y) = (i % size, i / size);
            [(x * 4 + seed) as u8, (y * 4) as u8, ((x + y) * 2) as u8, 255]
        })
        .collect();
    TextureImage {
        width: size,
        height: size,
        rgba8,
        rgba16f: Vec::new(),
    }
}

fn evaluate(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/bench/emboss3.tss");
    let source = std::fs::read_to_string(&path).expect("read scenes/bench/emboss3.tss");
    let setup = parse_tss(&source, &path).expect("emboss3.tss parses");
    let textures: [Option<TextureImage>; MAX_STAGES] =
        std::array::from_fn(|n| (n < 3).then(|| gradient(64, n as u32 * 17)));
    let bindings = Bindings::flat(&setup, textures);
    let inputs: Vec<PixelInputs> = (0..PIXELS)
        .map(|i| {
            let u = (i as f32 + 0.5) / PIXELS as f32;
            let mut texcoords = [[0.0; 4]; MAX_STAGES];
            texcoords[0] = [u, 0.5, 0.0, 1.0];
            texcoords[1] = [u + 0.004, 0.504, 0.0, 1.0];
            PixelInputs {
                diffuse: [1.0; 4],
                specular: [0.0; 4],
                texcoords,
                depth: 0.5,
            }
        })
        .collect();
    let mut group = c.benchmark_group("evaluate_pixel");
    group.throughput(Throughput::Elements(PIXELS as u64));
    group.bench_function("emboss3 (3 stages, bilinear)", |b| {
        b.iter(|| {
            for input in &inputs {
                let r = evaluate_pixel::<FloatArith>(&setup, &bindings, black_box(input), None)
                    .expect("emboss3 evaluates");
                black_box(r);
            }
        })
    });
    group.finish();
}

criterion_group!(benches, evaluate);
criterion_main!(benches);
