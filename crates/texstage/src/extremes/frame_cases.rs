//! The sweep's tangent-frame case (issue 13, "Also in the suite"): one
//! OBJ quad drawn with DOT3 and the light in the diffuse colour, its
//! texture coordinates or normals made degenerate in turn (mirrored in u
//! or v, zero area, collinear, a tangent along the normal). Its ideal
//! states each frame by hand from the rules of docs/scene-format.md
//! ("Meshes", tangent frames), independently of `crate::mesh`, so a
//! changed rule fails the sweep's test.

use super::cases::{dot3_ideal, num, unit, SIZE};
use super::defined::{BEHAVIOUR_FRAME, SOURCE_FRAME};
use super::{Case, Ideal};

/// The distant light's direction (world space, not normalised).
const LIGHT: [f64; 3] = [0.5, 0.3, 0.8];

/// The 1×1 normal map: (0xC0, 0x60, 0xE0), a normal tilted in both x and
/// y so a wrong tangent or bitangent shows.
const NORMAL_TEXEL: [f64; 3] = [192.0, 96.0, 224.0];

/// The OBJ texture coordinates (`vt`, v up: the loader flips them to
/// Direct3D's v′ = 1 − v) of the quad's corners top-left, top-right,
/// bottom-left, bottom-right, and the normal (`vn`) of every vertex.
fn frame_mesh(which: f64) -> ([[f64; 2]; 4], [f64; 3]) {
    let z = [0.0, 0.0, 1.0];
    match which as i32 {
        // Ordinary: u along +x, v (Direct3D's) down the screen.
        0 => ([[0.0, 1.0], [1.0, 1.0], [0.0, 0.0], [1.0, 0.0]], z),
        // Mirrored in u.
        1 => ([[1.0, 1.0], [0.0, 1.0], [1.0, 0.0], [0.0, 0.0]], z),
        // Mirrored in v.
        2 => ([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]], z),
        // Zero area: every corner at one texel.
        3 => ([[0.5, 0.5]; 4], z),
        // Collinear: the corners on one diagonal line of the texture.
        4 => ([[0.0, 1.0], [0.5, 0.5], [0.5, 0.5], [1.0, 0.0]], z),
        // The tangent (+x, from ordinary coordinates) along the normal +x.
        _ => ([[0.0, 1.0], [1.0, 1.0], [0.0, 0.0], [1.0, 0.0]], [1.0, 0.0, 0.0]),
    }
}

fn tangent_frame(which: f64) -> Vec<(&'static str, String)> {
    let (uv, n) = frame_mesh(which);
    let corners = [(-1.0, 1.0), (1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];
    let mut obj = String::from("# a quad over the target, clip space\n");
    for (x, y) in corners {
        obj.push_str(&format!("v {x:?} {y:?} 0.0\n"));
    }
    for [u, v] in uv {
        obj.push_str(&format!("vt {u:?} {v:?}\n"));
    }
    obj.push_str(&format!("vn {:?} {:?} {:?}\n", n[0], n[1], n[2]));
    // Counter-clockwise seen from +z (the eye without a camera).
    obj.push_str("f 1/1/1 3/3/1 2/2/1\nf 2/2/1 3/3/1 4/4/1\n");
    let scene = format!(
        "setup = \"setup.tss\"\nsize = [{SIZE}, {SIZE}]\napi = \"vulkan\"\n\n[geometry]\nobj = \"mesh.obj\"\n\
         light_in_diffuse = true\n\n[light]\ndirection = [{}, {}, {}]\n\n[textures.0]\nformat = \"A8R8G8B8\"\n\
         texels = [[0xFFC060E0]]\n",
        num(LIGHT[0]),
        num(LIGHT[1]),
        num(LIGHT[2])
    );
    let setup = "stage 0 {\n    color = dotproduct3(texture, diffuse)\n    alpha = selectarg1(diffuse)\n    filter = point\n}\n";
    vec![
        ("scene.toml", scene),
        ("mesh.obj", obj),
        ("setup.tss", setup.to_string()),
    ]
}

/// Each configuration's frame (T, B, N) as the rules give it.
fn expected_frame(which: f64) -> [[f64; 3]; 3] {
    let (x, y, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    let neg = |v: [f64; 3]| v.map(|c| -c);
    match which as i32 {
        // T along increasing u (+x), B along increasing v (down: −y), h = −1.
        0 => [x, neg(y), z],
        // u mirrored: T = −x; B still along increasing v; h = +1.
        1 => [neg(x), neg(y), z],
        // v mirrored: B along increasing v, now up; h = +1.
        2 => [x, y, z],
        // No area (3, 4): T from the world axis least aligned with N = +z
        // (x, then y, then z on ties) = +x, h = −1, B = −(N × T) = −y.
        3 | 4 => [x, neg(y), z],
        // T along N = +x: the least aligned axis is y (x is N), T = +y,
        // B = −(N × T) = −(x × y) = −z.
        _ => [y, neg(z), x],
    }
}

fn frame_ideal(which: f64) -> [f64; 4] {
    let l = unit(LIGHT);
    let [t, b, n] = expected_frame(which);
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    dot3_ideal(NORMAL_TEXEL, [dot(l, t), dot(l, b), dot(l, n)])
}

/// The case of this module.
pub fn all() -> Vec<Case> {
    vec![Case {
        name: "tangent_frame",
        title: "Tangent frames of a mesh with degenerate texture coordinates (DOT3)",
        parameter: "mesh: 0 ordinary, 1 u mirrored, 2 v mirrored, 3 zero-area UVs, 4 collinear UVs, 5 tangent along the normal",
        values: vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
        log_x: false,
        profiles: &["reference", "geforce256"],
        behaviour: BEHAVIOUR_FRAME,
        source: SOURCE_FRAME,
        choice: true,
        files: tangent_frame,
        ideal: Ideal::Uniform(frame_ideal),
    }]
}
