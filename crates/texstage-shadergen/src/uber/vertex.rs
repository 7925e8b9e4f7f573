//! The ubershader's vertex stage: every attribute in, the diffuse and
//! specular colours out both smooth and `flat` (the fragment stage picks
//! by the key's shade mode), and per stage slot its coordinate: the set
//! or the camera-space texgen the slot names, times its texture matrix
//! where the key says so, written as the specialised generator writes it
//! (`glsl.rs`'s `assemble`).

use std::fmt::Write as _;

use super::layout::{self, SLOTS};
use super::UberKey;

/// The location of stage slot k's coordinate varying.
pub(super) fn coord_location(slot: usize) -> usize {
    4 + slot
}

/// The colour varyings: (name, location, flat).
pub(super) const COLOUR_VARYINGS: [(&str, usize, bool); 4] = [
    ("v_diffuse", 0, false),
    ("v_specular", 1, false),
    ("v_diffuse_flat", 2, true),
    ("v_specular_flat", 3, true),
];

pub(super) fn generate(key: &UberKey) -> String {
    use crate::interface::ShaderInput as _;
    let mut vs = String::new();
    let _ = writeln!(
        vs,
        "#version 450\n// texstage ubershader, vertex stage\n// key: {key}"
    );
    vs.push_str(&layout::glsl_block());
    for input in super::vertex_inputs() {
        let attr = match input {
            crate::interface::VertexInput::Position => "a_position".to_string(),
            other => other.varying().replacen("v_", "a_", 1),
        };
        let _ = writeln!(vs, "layout(location = {}) in vec4 {attr};", input.location());
    }
    for (name, loc, flat) in COLOUR_VARYINGS {
        let flat = if flat { "flat " } else { "" };
        let _ = writeln!(vs, "layout(location = {loc}) {flat}out vec4 {name};");
    }
    for k in 0..SLOTS {
        let _ = writeln!(vs, "layout(location = {}) out vec4 v_stc{k};", coord_location(k));
    }
    let _ = write!(
        vs,
        r#"
// Stage slot k's coordinate before the fragment stage's COUNT and
// projective divide: a set, or generated per vertex in camera space
// (LOCALVIEWER reflection: R = 2(E·N)N - E, E = -normalize(P)), times the
// texture matrix as Direct3D's row vector: out = in · M.
vec4 tsu_coord(int k) {{
    int source = u.stage_tex[k].y;
    int set = source & 15;
    vec4 c;
    if (set == {normal}) {{
        c = vec4(a_cnorm.xyz, 1.0);
    }} else if (set == {position}) {{
        c = vec4(a_cpos.xyz, 1.0);
    }} else if (set == {reflection}) {{
        vec3 eye = -normalize(a_cpos.xyz);
        c = vec4(2.0 * dot(eye, a_cnorm.xyz) * a_cnorm.xyz - eye, 1.0);
    }} else {{
        vec4 sets[8] = vec4[](a_tc0, a_tc1, a_tc2, a_tc3, a_tc4, a_tc5, a_tc6, a_tc7);
        c = sets[set & 7];
    }}
    if ((source & {matrix}) != 0) {{
        c = c.x * u.texmatrix[4 * k] + c.y * u.texmatrix[4 * k + 1] + c.z * u.texmatrix[4 * k + 2] + c.w * u.texmatrix[4 * k + 3];
    }}
    return c;
}}

void main() {{
    gl_Position = vec4(a_position.x, -a_position.y, a_position.z, a_position.w);
    v_diffuse = a_diffuse;
    v_specular = a_specular;
    v_diffuse_flat = a_diffuse;
    v_specular_flat = a_specular;
"#,
        normal = layout::COORD_CAMERA_NORMAL,
        position = layout::COORD_CAMERA_POSITION,
        reflection = layout::COORD_REFLECTION,
        matrix = layout::COORD_MATRIX,
    );
    for k in 0..SLOTS {
        let _ = writeln!(vs, "    v_stc{k} = tsu_coord({k});");
    }
    vs.push_str("}\n");
    vs
}
