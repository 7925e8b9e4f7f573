//! The reference's side of the extremes' rules (docs/extremes.md): huge
//! coordinates clamped to the repeat range, NaN/Inf/denormal coordinates
//! read 0, degenerate cube directions read +X, and sub-8-bit stores keep the
//! 8-bit value's high bits.

use texstage_model::scene::TargetFormat;
use texstage_model::texture::TextureImage;

use super::sampler;
use crate::cube::{defined_direction, face_coords};
use crate::frame::walk::stored;
use crate::texture::{sample, Address, Filter};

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

#[test]
fn a_huge_coordinate_is_clamped_to_the_repeat_range() {
    let image = row();
    for filter in [Filter::Point, Filter::Linear] {
        for address in [Address::Wrap, Address::Mirror, Address::Clamp] {
            let s = sampler(filter, address);
            for (huge, edge) in [
                (1.0e7f32 + 0.375, 2048.0f32),
                (4096.375, 2048.0),
                (-3000.25, -2048.0),
                (3.0e38, 2048.0),
            ] {
                assert_eq!(
                    sample(&image, &s, huge, 0.5),
                    sample(&image, &s, edge, 0.5),
                    "{huge} {filter:?}"
                );
            }
            // Inside the range nothing changes (CLAMP reads the edge at both).
            if address != Address::Clamp {
                assert_ne!(
                    sample(&image, &s, 2047.375, 0.5),
                    sample(&image, &s, 2048.0, 0.5),
                    "{address:?} {filter:?}"
                );
            }
        }
    }
}

#[test]
fn nan_infinite_and_denormal_coordinates_read_zero() {
    let image = row();
    let s = sampler(Filter::Linear, Address::Wrap);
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
