//! The parts of a generated shader pair every tier's writer shares: the
//! headers (version, the key as a comment, the tier's `#define`s and helper
//! library), the vertex shader's position and the varyings it passes
//! through untouched, and the uniform block.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use crate::interface::{ShaderInput as _, UniformSlot, VertexInput, UNIFORM_BINDING};
use crate::key::ShaderKey;

/// A shader pair being written: the fragment shader's text so far, the
/// vertex shader's declarations and the body of its `main`.
pub(crate) struct Sources {
    pub fs: String,
    pub vs: String,
    pub vs_body: String,
}

/// Both headers for `key` (the fragment shader's with `defines` ahead of
/// the tier's helper library), the vertex position, and each of
/// `varyings` declared on both sides (location = its index in the set,
/// `flat` for the colours under FLAT shading) and copied from its
/// attribute.
pub(crate) fn begin(key: &ShaderKey, defines: &str, varyings: &BTreeSet<VertexInput>) -> Sources {
    let mut fs = String::new();
    let _ = writeln!(
        fs,
        "#version 450\n#extension GL_GOOGLE_include_directive : require"
    );
    let _ = writeln!(fs, "// texstage generated fragment shader\n// key: {key}");
    fs.push_str(defines);
    let _ = writeln!(fs, "#include \"{}\"\n", key.tier.helper_library());
    let mut vs = String::new();
    let _ = writeln!(
        vs,
        "#version 450\n// texstage generated vertex shader\n// key: {key}"
    );
    let _ = writeln!(vs, "layout(location = 0) in vec4 a_position;");
    let mut vs_body =
        String::from("    gl_Position = vec4(a_position.x, -a_position.y, a_position.z, a_position.w);\n");
    for (loc, v) in varyings.iter().enumerate() {
        let name = v.varying();
        let attr = name.replacen("v_", "a_", 1);
        // FLAT shading: colours from the provoking (first) vertex.
        let flat = match v {
            VertexInput::Diffuse | VertexInput::Specular if key.flat_colours => "flat ",
            _ => "",
        };
        let _ = writeln!(fs, "layout(location = {loc}) {flat}in vec4 {name};");
        let _ = writeln!(vs, "layout(location = {}) in vec4 {attr};", v.location());
        let _ = writeln!(vs, "layout(location = {loc}) {flat}out vec4 {name};");
        let _ = writeln!(vs_body, "    {name} = {attr};");
    }
    Sources { fs, vs, vs_body }
}

/// The std140 block of `uniforms` (one `vec4` each) at [`UNIFORM_BINDING`].
pub(crate) fn uniform_block(uniforms: &[UniformSlot]) -> String {
    let mut block = format!("layout(set = 0, binding = {UNIFORM_BINDING}, std140) uniform TsUniforms {{\n");
    for u in uniforms {
        let _ = writeln!(block, "    vec4 {};", u.member());
    }
    block.push_str("} u;\n");
    block
}
