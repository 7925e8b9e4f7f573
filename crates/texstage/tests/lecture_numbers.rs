//! The numbers `texstage numbers` prints, held to computations made here
//! independently of `texstage::lecture::numbers` (closed forms, the
//! texture files' own bytes) or to bounds that follow from the lecture's
//! argument.

use std::path::{Path, PathBuf};

use texstage::lecture::numbers::{cube_face_error, image_difference, light_vector_error};
use texstage_model::scene::Scene;

mod common;
use common::*;

fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

fn scene(name: &str, size: [u32; 2]) -> Scene {
    let mut s = Scene::load(&scenes().join(format!("{name}.toml"))).unwrap();
    s.size = size;
    s
}

/// The largest angle 8-bit storage and DOTPRODUCT3's read-back add to a
/// unit vector: a component c is stored round(128 + 127c) (error ≤ 0.5)
/// and read as 2x/255 − 1 = 254c/255 + (1 + 2δ)/255, at most 3/255 off;
/// over three components |e| ≤ √3·3/255 = 0.0204, an angle of 1.17°.
const ENCODING_DEG: f64 = 1.17;

#[test]
fn a_one_texel_cube_returns_the_axis_so_its_worst_error_is_the_corner_angle() {
    // One texel a face holds the face's axis; the farthest direction it
    // answers for is the face's corner, acos(1/√3) = 54.7356° away.
    let corner = (1.0f64 / 3f64.sqrt()).acos().to_degrees();
    assert!((corner - 54.7356).abs() < 1e-4);
    let e = cube_face_error(1);
    // Measured 55.06°: the stored axis (255, 128, 128) reads back as
    // (1, 1/255, 1/255), tilted atan(√2/255) = 0.32° towards one corner.
    let tilt = (2f64.sqrt() / 255.0).atan().to_degrees();
    assert!(
        (e.point_max_deg - corner).abs() <= tilt + 0.01,
        "{} against {corner}",
        e.point_max_deg
    );
}

#[test]
fn the_point_sampled_error_follows_the_middle_texel_and_falls_with_face_size() {
    let mut last = f64::INFINITY;
    for k in 0..7 {
        let n = 1u32 << k;
        let e = cube_face_error(n);
        // The nearest texel centre is at most half a texel diagonal away
        // in face coordinates; the middle texel's corner, (1, 1/N, 1/N)
        // against the axis, is the widest angle: atan(√2/N). Storage adds
        // at most ENCODING_DEG (measured ≤ 0.54° over these sizes).
        let geometric = (2f64.sqrt() / f64::from(n)).atan().to_degrees();
        assert!(
            e.point_max_deg >= geometric - 0.05 && e.point_max_deg <= geometric + ENCODING_DEG,
            "{n}²: {} against {geometric}",
            e.point_max_deg
        );
        assert!(
            e.point_max_deg < last,
            "{n}²: {} not below {last}",
            e.point_max_deg
        );
        last = e.point_max_deg;
        // Bilinear filtering never bends it further than the nearest texel.
        assert!(e.linear_max_deg <= e.point_max_deg, "{n}²");
        // A blend of unit vectors is never longer than one (up to storage).
        assert!(e.linear_min_length <= 1.0 + 0.0204, "{n}²");
    }
}

#[test]
fn a_directional_light_on_a_flat_quad_interpolates_without_error() {
    // The same unit vector at every vertex: its interpolation is itself.
    let mut s = scene("dot3", [64, 64]);
    s.light.position = None;
    s.light.direction = Some([0.3, 0.4, 0.866]);
    s.light.tfactor = false;
    let e = light_vector_error(&s, 32);
    assert!(e.pixels > 1000);
    assert!(e.diffuse_length.max < 1e-5 && e.diffuse_angle.max < 0.05, "{e:?}");
}

#[test]
fn the_diffuse_vector_shortens_between_vertices_and_the_cube_keeps_it_unit() {
    // The lecture's claim on dot3_diffuse's coarse grid and close light.
    let e = light_vector_error(&scene("dot3_diffuse", [128, 128]), 32);
    // Interpolated unit vectors are never longer than one: 1 − |L| ≥ 0.
    assert!(e.diffuse_lengths.iter().flatten().all(|&l| l <= 1.0 + 1e-5));
    // Measured 0.29 at 512²: the pools dim by more than a quarter.
    assert!(e.diffuse_length.max > 0.2, "{e:?}");
    // The cube's answer is unit up to storage (measured 0.012) and bent no
    // more than its own worst case.
    assert!(e.cube_length.max <= 0.0204 + 1e-3, "{e:?}");
    let cube = cube_face_error(32);
    assert!(
        e.cube_angle.max <= cube.linear_max_deg + 0.05,
        "{e:?} against {cube:?}"
    );
}

/// The red channel of a PNG in scenes/textures.
fn red(name: &str) -> Vec<u8> {
    let image = image::open(scenes().join("textures").join(name))
        .unwrap()
        .to_rgb8();
    image.pixels().map(|p| p[0]).collect()
}

#[test]
fn emboss_add_in_two_passes_matches_addsigned_in_one_to_the_half_textures_rounding() {
    // ADD: a(x) + b(x') with a = height_half, b = height_inv_half.
    // ADDSIGNED with the complement: a(x) + (255 − a(x')) − 127.5. They
    // differ by b + a − 127.5 at the shifted texel (bilinear filtering is
    // a weighted mean, so no more than the largest texel's), plus half a
    // step where pass 1's H0/2 is stored in the 8-bit framebuffer.
    let (a, b) = (red("height_half.png"), red("height_inv_half.png"));
    let texel = a
        .iter()
        .zip(&b)
        .map(|(&a, &b)| (f64::from(a) + f64::from(b) - 127.5).abs())
        .fold(0.0, f64::max);
    assert!(texel <= 1.0, "the half textures differ by {texel} steps");
    let d = image_difference(
        &scene("emboss_bump_add", [128, 128]),
        &scene("emboss_bump_addsigned", [128, 128]),
    )
    .unwrap();
    assert!(d.pixels > 1000);
    assert!(
        d.max <= texel + 0.5 + 1e-3,
        "{d:?} against the texel bound {texel}"
    );
    // Within one step: the lecture's two ways are one picture.
    assert!(d.max <= 1.0 + 1e-3, "{d:?}");
}

#[test]
fn the_command_prints_the_three_tables() {
    let o = texstage(&[
        "numbers",
        "--scenes",
        scenes().to_str().unwrap(),
        "--size",
        "48x48",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "| dot3_sphere |",
        "| emboss_torus |",
        "| 1² | 54 | 55.06° | 54.74° |",
        "| 512² |",
        "| emboss_bump_add | emboss_bump_addsigned |",
    ] {
        assert!(out.contains(needle), "no {needle:?} in\n{out}");
    }
}
