//! Interpolant capture: a shader pair that writes, instead of a colour, one
//! of the values the rasteriser interpolated for each pixel, so the CPU
//! reference can evaluate exactly the inputs of the pixels the GPU shaded
//! (coverage, fill rule, interpolation and derivatives all the device's).
//!
//! The vertex shader positions vertices exactly as every generated vertex
//! shader does (same attribute, same arithmetic, so the same pixels are
//! covered) and passes the host's diffuse, specular and the requested
//! texture-coordinate sets through untouched.
//!
//! The fragment shader computes a list of scalars ([`CaptureLayout::scalars`])
//! and writes the one a uniform selects, as its IEEE-754 bits spread over
//! the four UNORM8 channels of the ordinary render target: byte k of the
//! 32-bit pattern is written as k/255, which UNORM8 conversion stores back
//! as exactly k. The host reassembles the bits, so every captured float is
//! exact and no float attachment format or extra device feature is needed;
//! the price is one draw per scalar (a debugging and test path, not a
//! rendering one).

use crate::interface::ShaderInput as _;
use std::fmt::Write as _;

use crate::glsl::GeneratedGlsl;
use crate::interface::{ShaderInterface, VertexInput, UNIFORM_BINDING};

/// The value a pixel's coverage scalar holds when a triangle covered it
/// (the cleared target reads 0.0).
pub const COVERED: f32 = 1.0;

/// What one capture scalar is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CaptureScalar {
    /// [`COVERED`] where a triangle covered the pixel.
    Coverage,
    /// `gl_FragCoord.z`, the window depth table fog reads.
    Depth,
    /// Component `.1` of the diffuse colour.
    Diffuse(u8),
    /// Component `.1` of the specular colour.
    Specular(u8),
    /// Component `.1` of coordinate set `.0`.
    TexCoord(u8, u8),
    /// `dFdxCoarse` of component `.1` (0 = u … 3 = q) of set `.0` (cube
    /// maps need w, and a texture transform may mix in q).
    TexCoordDx(u8, u8),
    /// `dFdyCoarse` of component `.1` of set `.0`.
    TexCoordDy(u8, u8),
}

/// Which coordinate sets a capture records (diffuse, specular, depth and
/// coverage always are).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct CaptureLayout {
    /// Coordinate sets 0..=7, ascending, without repeats.
    pub sets: Vec<u8>,
    /// Diffuse and specular are `flat` varyings (SHADEMODE FLAT), as the
    /// stage shader declares them then.
    pub flat_colors: bool,
}

impl std::fmt::Display for CaptureLayout {
    /// `capture sets=0,3` (and ` flat` with flat colours): the canonical
    /// text persistent caches key the capture pair by.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let sets: Vec<String> = self.sets.iter().map(u8::to_string).collect();
        write!(f, "capture sets={}", sets.join(","))?;
        if self.flat_colors {
            write!(f, " flat")?;
        }
        Ok(())
    }
}

impl CaptureLayout {
    /// A layout for `sets` (sorted and deduplicated; sets above 7 dropped).
    pub fn new(sets: impl IntoIterator<Item = u8>) -> Self {
        let mut sets: Vec<u8> = sets.into_iter().filter(|&s| s < 8).collect();
        sets.sort_unstable();
        sets.dedup();
        Self {
            sets,
            flat_colors: false,
        }
    }

    /// The same layout with flat (provoking-vertex) colours when `flat`.
    pub fn with_flat_colors(mut self, flat: bool) -> Self {
        self.flat_colors = flat;
        self
    }

    /// Every scalar, in the order of the selector values 0, 1, ….
    pub fn scalars(&self) -> Vec<CaptureScalar> {
        use CaptureScalar as S;
        let mut out = vec![S::Coverage, S::Depth];
        out.extend((0..4).map(S::Diffuse));
        out.extend((0..4).map(S::Specular));
        for &set in &self.sets {
            out.extend((0..4).map(|c| S::TexCoord(set, c)));
            out.extend((0..4).map(|c| S::TexCoordDx(set, c)));
            out.extend((0..4).map(|c| S::TexCoordDy(set, c)));
        }
        out
    }

    /// The vertex inputs the capture reads: position, diffuse, specular and the sets.
    pub fn vertex_inputs(&self) -> Vec<VertexInput> {
        let mut v = vec![VertexInput::Position, VertexInput::Diffuse, VertexInput::Specular];
        v.extend(self.sets.iter().map(|&s| VertexInput::TexCoord(s)));
        v
    }
}

fn component(c: u8) -> char {
    ['x', 'y', 'z', 'w'][usize::from(c) & 3]
}

/// The GLSL expression of `s` inside the capture fragment shader.
fn expression(s: CaptureScalar) -> String {
    use CaptureScalar as S;
    match s {
        S::Coverage => format!("{COVERED:?}"),
        S::Depth => "gl_FragCoord.z".into(),
        S::Diffuse(c) => format!("v_diffuse.{}", component(c)),
        S::Specular(c) => format!("v_specular.{}", component(c)),
        S::TexCoord(set, c) => format!("v_tc{set}.{}", component(c)),
        S::TexCoordDx(set, c) => format!("dFdxCoarse(v_tc{set}.{})", component(c)),
        S::TexCoordDy(set, c) => format!("dFdyCoarse(v_tc{set}.{})", component(c)),
    }
}

/// Writes the capture shaders for `layout`. The fragment shader's uniform
/// block at [`UNIFORM_BINDING`] holds one `ivec4` whose `x` selects the
/// scalar ([`select_bytes`]); the interface lists the vertex inputs only
/// (no samplers, no stage uniforms).
pub fn generate(layout: &CaptureLayout) -> GeneratedGlsl {
    let inputs = layout.vertex_inputs();
    let mut vs = String::from("#version 450\n// texstage interpolant capture: vertex shader\n");
    let mut fs = String::from("#version 450\n// texstage interpolant capture: fragment shader\n");
    // The position arithmetic of every generated vertex shader (glsl.rs).
    let mut vs_body =
        String::from("    gl_Position = vec4(a_position.x, -a_position.y, a_position.z, a_position.w);\n");
    let _ = writeln!(vs, "layout(location = 0) in vec4 a_position;");
    for (loc, v) in inputs.iter().skip(1).enumerate() {
        let name = v.varying();
        let attr = name.replacen("v_", "a_", 1);
        let colour = matches!(v, VertexInput::Diffuse | VertexInput::Specular);
        let q = if colour && layout.flat_colors { "flat " } else { "" };
        let _ = writeln!(vs, "layout(location = {}) in vec4 {attr};", v.location());
        let _ = writeln!(vs, "layout(location = {loc}) {q}out vec4 {name};");
        let _ = writeln!(fs, "layout(location = {loc}) {q}in vec4 {name};");
        let _ = writeln!(vs_body, "    {name} = {attr};");
    }
    let _ = write!(vs, "\nvoid main() {{\n{vs_body}}}\n");
    let _ = writeln!(
        fs,
        "layout(set = 0, binding = {UNIFORM_BINDING}, std140) uniform TsCapture {{ ivec4 select; }} u;"
    );
    let _ = writeln!(fs, "layout(location = 0) out vec4 o_color;\n\nvoid main() {{");
    let _ = writeln!(fs, "    float value = 0.0;");
    let _ = writeln!(fs, "    switch (u.select.x) {{");
    for (i, s) in layout.scalars().into_iter().enumerate() {
        let _ = writeln!(fs, "    case {i}: value = {}; break;", expression(s));
    }
    let _ = writeln!(fs, "    default: break;\n    }}");
    // Byte k of the bit pattern as k/255 in channel k (R = lowest byte).
    let _ = writeln!(fs, "    o_color = unpackUnorm4x8(floatBitsToUint(value));\n}}");
    GeneratedGlsl {
        vertex: vs,
        fragment: fs,
        interface: ShaderInterface {
            vertex_inputs: inputs,
            uniforms: Vec::new(),
            samplers: Vec::new(),
            ..ShaderInterface::default()
        },
    }
}

/// The uniform block selecting scalar `index` (std140 `ivec4`).
pub fn select_bytes(index: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(16);
    out.extend_from_slice(&(index as i32).to_le_bytes());
    out.extend_from_slice(&[0; 12]);
    out
}

/// The float a pixel's RGBA8 bytes carry (inverse of the fragment shader's packing).
pub fn unpack(rgba: [u8; 4]) -> f32 {
    f32::from_bits(u32::from_le_bytes(rgba))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalars_cover_every_requested_set() {
        let l = CaptureLayout::new([3, 0, 3, 9]);
        assert_eq!(l.sets, vec![0, 3]);
        assert_eq!(l.scalars().len(), 2 + 8 + 2 * 12);
        assert!(l.scalars().contains(&CaptureScalar::TexCoordDy(3, 2)));
    }

    #[test]
    fn packing_round_trips_through_unorm8() {
        // What the device does: unpackUnorm4x8 gives k/255, UNORM8 stores round(x·255).
        for v in [
            0.0f32,
            -0.0,
            1.0,
            -1.5e-39,
            0.1,
            123456.78,
            f32::MIN_POSITIVE,
            -7.25,
        ] {
            let bytes = v.to_bits().to_le_bytes();
            let stored = bytes.map(|k| ((f32::from(k) / 255.0) * 255.0).round() as u8);
            assert_eq!(unpack(stored).to_bits(), v.to_bits());
        }
    }

    #[test]
    fn capture_shaders_compile() {
        let g = generate(&CaptureLayout::new([0, 1]));
        crate::spirv::compile_glsl(crate::spirv::Stage::Vertex, &g.vertex).unwrap();
        crate::spirv::compile_glsl(crate::spirv::Stage::Fragment, &g.fragment).unwrap();
        assert!(g.fragment.contains("dFdxCoarse(v_tc1.y)"));
    }
}
