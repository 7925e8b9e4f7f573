//! `texstage numbers`: the numbers behind the lecture's claims, computed
//! by [`texstage::lecture::numbers`] from the CPU reference and the
//! geometry, printed as Markdown tables (the README shows this output).

use std::path::Path;

use anyhow::{Context, Result};
use texstage::lecture::numbers::{cube_face_error, image_difference, light_vector_error};
use texstage_model::scene::Scene;
use texstage_model::scene_cube::CubeSource;

/// The scenes whose light vector is measured: the flat quad of the
/// lecture's own DOT3 pictures, then each shipped mesh.
pub(crate) const LIGHT_VECTOR_SCENES: [&str; 6] = [
    "dot3_diffuse",
    "dot3_sphere",
    "dot3_cube",
    "dot3_obj",
    "emboss_torus",
    "emboss_sphere_coarse",
];

/// The normalisation cube's face size for `scene`: its own generated cube's, else 32 (dot3_normcube's).
fn cube_size_of(scene: &Scene) -> u32 {
    scene
        .cube_sources()
        .iter()
        .find_map(|(_, c)| match c {
            CubeSource::Normalization(n) => Some(*n),
            CubeSource::Files(_) => None,
        })
        .unwrap_or(32)
}

fn load(dir: &Path, name: &str, size: Option<[u32; 2]>) -> Result<Scene> {
    let mut scene = Scene::load(&dir.join(format!("{name}.toml")))
        .with_context(|| format!("texstage numbers reads the shipped scenes from {}", dir.display()))?;
    if let Some(size) = size {
        scene.size = size;
    }
    Ok(scene)
}

pub(crate) fn numbers(dir: &Path, size: Option<[u32; 2]>) -> Result<()> {
    say!("### Light vector per pixel: in the diffuse colour against a normalisation cube map\n");
    say!("Per covered pixel of each scene's geometry as the CPU rasteriser interpolates it, against the");
    say!(
        "direction of the interpolated unnormalised vector L − P. Length error 1 − |L|, angle in degrees.\n"
    );
    say!("| scene | pixels | diffuse: length err max / mean | diffuse: angle max / mean | cube | cube: length err max / mean | cube: angle max / mean |");
    say!("|---|---:|---:|---:|---:|---:|---:|");
    for name in LIGHT_VECTOR_SCENES {
        let scene = load(dir, name, size)?;
        let cube = cube_size_of(&scene);
        let e = light_vector_error(&scene, cube);
        say!(
            "| {name} | {} | {:.3} / {:.4} | {:.2}° / {:.3}° | {cube}² | {:.3} / {:.4} | {:.2}° / {:.3}° |",
            e.pixels,
            e.diffuse_length.max,
            e.diffuse_length.mean,
            e.diffuse_angle.max,
            e.diffuse_angle.mean,
            e.cube_length.max,
            e.cube_length.mean,
            e.cube_angle.max,
            e.cube_angle.mean,
        );
    }
    say!("\n### Normalisation cube map: worst angle error by face size\n");
    say!("Directions on a grid over all six faces (texel centres and edges, at most 257 per side), looked");
    say!("up by the CPU reference in the 8-bit cube and read as DOTPRODUCT3 reads it. atan(√2/N) is the");
    say!("geometric worst case of the nearest texel centre (the corner of the face's middle texel).\n");
    say!("| face | directions | POINT max | atan(√2/N) | LINEAR max | LINEAR mean | LINEAR shortest |");
    say!("|---:|---:|---:|---:|---:|---:|---:|");
    for k in 0..10 {
        let n = 1u32 << k;
        let e = cube_face_error(n);
        say!(
            "| {n}² | {} | {:.2}° | {:.2}° | {:.2}° | {:.3}° | {:.4} |",
            e.directions,
            e.point_max_deg,
            (2f64.sqrt() / f64::from(n)).atan().to_degrees(),
            e.linear_max_deg,
            e.linear_mean_deg,
            e.linear_min_length,
        );
    }
    say!("\n### Emboss: ADD in two passes against ADDSIGNED in one\n");
    say!("The CPU reference's frames against each other, per pixel the largest RGB difference in 1/255 steps.\n");
    say!("| A | B | pixels | max | mean | pixels differing (8-bit) |");
    say!("|---|---|---:|---:|---:|---:|");
    for (a, b) in [
        ("emboss_bump_add", "emboss_bump_addsigned"),
        ("emboss", "emboss_scale_0002"),
    ] {
        let d = image_difference(&load(dir, a, size)?, &load(dir, b, size)?)?;
        say!(
            "| {a} | {b} | {} | {:.2} | {:.3} | {} ({:.1} %) |",
            d.pixels,
            d.max,
            d.mean,
            d.differing,
            100.0 * d.differing as f64 / d.pixels.max(1) as f64
        );
    }
    Ok(())
}
