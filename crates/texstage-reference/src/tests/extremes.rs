//! The reference's side of the extremes' rules (docs/extremes.md): huge
//! coordinates moved by whole periods, NaN/Inf/denormal coordinates read
//! 0, degenerate cube directions read +X, and sub-8-bit stores keep the
//! 8-bit value's high bits.

use texstage_model::scene::TargetFormat;
use texstage_model::texture::TextureImage;

use crate::cube::{defined_direction, face_coords};
use crate::frame::walk::stored;
use crate::texture::{sample, Address, Filter, SamplerState};

/// A 4×1 texture of distinct reds: texel i is (60·i + 10, 0, 0, 255).
fn row() -> TextureImage {
    let rgba8 = (0..4u8).flat_map(|i| [60 * i + 10, 0, 0, 255]).collect();
    TextureImage {
        width: 4,
        height: 1,
        rgba8,
        rgba16f: Vec::new(),
    }
}

fn sampler(address: Address, filter: Filter) -> SamplerState {
    SamplerState {
        mag_filter: filter,
        min_filter: filter,
        address_u: address,
        address_v: address,
        ..SamplerState::default()
    }
}

#[test]
fn a_huge_coordinate_reads_what_exact_arithmetic_reads() {
    let image = row();
    for filter in [Filter::Point, Filter::Linear] {
        let s = sampler(Address::Wrap, filter);
        // 1e7 + 0.375 is not an f32: the f32 is 1e7 exactly (its step is 1),
        // which reads as 0 under WRAP.
        for (huge, small) in [
            (1.0e7f32 + 0.375, 0.0f32),
            (4096.375, 0.375),
            (-3000.25, 0.75),
            (3.0e38, 0.0),
        ] {
            assert_eq!(
                sample(&image, &s, huge, 0.5),
                sample(&image, &s, small, 0.5),
                "{huge} {filter:?}"
            );
        }
        let m = sampler(Address::Mirror, filter);
        // MIRROR's period is 2: 2049.375 reads as 1.375, mirrored.
        assert_eq!(sample(&image, &m, 2049.375, 0.5), sample(&image, &m, 1.375, 0.5));
        let c = sampler(Address::Clamp, filter);
        assert_eq!(sample(&image, &c, 5000.5, 0.5), sample(&image, &c, 1.5, 0.5));
        assert_eq!(sample(&image, &c, -5000.5, 0.5), sample(&image, &c, -1.5, 0.5));
    }
}

#[test]
fn nan_infinite_and_denormal_coordinates_read_zero() {
    let image = row();
    let s = sampler(Address::Wrap, Filter::Linear);
    let zero = sample(&image, &s, 0.0, 0.5);
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1.0e-40, -1.0e-40] {
        assert_eq!(sample(&image, &s, bad, 0.5), zero, "{bad}");
    }
}

#[test]
fn degenerate_cube_directions_read_plus_x_at_its_centre() {
    for d in [
        [0.0; 3],
        [1.0e-40, -1.0e-39, 1.0e-40],
        [f32::NAN, 0.0, 1.0],
        [0.0, f32::INFINITY, 0.0],
    ] {
        assert_eq!(defined_direction(d), [1.0, 0.0, 0.0], "{d:?}");
        assert_eq!(face_coords(defined_direction(d)), (0, 0.5, 0.5), "{d:?}");
    }
    // A denormal beside a normal major axis reads 0; the face is the axis's.
    assert_eq!(defined_direction([1.0e-40, 0.0, -2.0]), [0.0, 0.0, -2.0]);
    // A huge direction keeps its face and (s, t): the ratios need no scaling.
    assert_eq!(face_coords([3.0e38, 1.5e38, 0.0]), face_coords([2.0, 1.0, 0.0]));
}

#[test]
fn a_sub_8_bit_store_keeps_the_8_bit_values_high_bits() {
    // 7/255 → byte 7 → red level 7 >> 3 = 0; 8/255 → level 1 (measured on
    // lavapipe; the card's non-dithered write).
    let s = |v: f32| stored(TargetFormat::R5G6B5, [v, v, v, 0.5]);
    assert_eq!(s(7.0 / 255.0), [0.0, 1.0 / 63.0, 0.0, 1.0]);
    assert_eq!(s(8.0 / 255.0), [1.0 / 31.0, 2.0 / 63.0, 1.0 / 31.0, 1.0]);
    // A level written back stores as itself (so a dithered pass is kept).
    for level in 0..32u32 {
        let v = level as f32 / 31.0;
        assert_eq!(s(v)[0], v, "level {level}");
    }
    // An 8-bit target rounds to nearest.
    assert_eq!(stored(TargetFormat::A8R8G8B8, [0.5; 4]), [128.0 / 255.0; 4]);
}
