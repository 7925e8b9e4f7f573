//! What a generated shader pair expects from the host: vertex inputs,
//! uniform slots and sampler bindings. Only what the shader reads is listed.

/// The fixed vertex layout the host fills: one `vec4` per attribute.
///
/// `Position` is clip space with Direct3D's y-up convention (the vertex
/// shader flips y for Vulkan); `TexCoord(n)` is coordinate set n;
/// `CameraPosition` and `CameraNormal` are the vertex in Direct3D's camera
/// space (x right, y up, z away from the eye), read only by texgen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VertexInput {
    /// Clip-space position.
    Position,
    /// Vertex colour 0.
    Diffuse,
    /// Vertex colour 1.
    Specular,
    /// Texture-coordinate set 0..=7.
    TexCoord(u8),
    /// Camera-space position (x, y, z, 1), for texgen.
    CameraPosition,
    /// Camera-space normal (x, y, z, 0), for texgen.
    CameraNormal,
}

/// Number of `vec4`s in one host vertex (position, diffuse, specular, 8
/// sets, camera-space position and normal).
pub const VERTEX_VEC4S: usize = 13;

impl VertexInput {
    /// The attribute location, equal to its `vec4` slot in the host vertex.
    pub fn location(self) -> u32 {
        match self {
            VertexInput::Position => 0,
            VertexInput::Diffuse => 1,
            VertexInput::Specular => 2,
            VertexInput::TexCoord(n) => 3 + u32::from(n),
            VertexInput::CameraPosition => 11,
            VertexInput::CameraNormal => 12,
        }
    }

    /// The GLSL name of the varying carrying it.
    pub fn varying(self) -> String {
        match self {
            VertexInput::Position => "gl_Position".into(),
            VertexInput::Diffuse => "v_diffuse".into(),
            VertexInput::Specular => "v_specular".into(),
            VertexInput::TexCoord(n) => format!("v_tc{n}"),
            VertexInput::CameraPosition => "v_cpos".into(),
            VertexInput::CameraNormal => "v_cnorm".into(),
        }
    }
}

/// One `vec4` in the uniform block (binding 0), at `16 * slot index` bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum UniformSlot {
    /// `D3DRS_TEXTUREFACTOR` as unit RGBA.
    TFactor,
    /// `D3DTSS_CONSTANT` of a stage, as unit RGBA.
    Constant(u8),
    /// `D3DTSS_BUMPENVMAT00, 01, 10, 11` of a stage.
    BumpEnvMat(u8),
    /// `(BUMPENVLSCALE, BUMPENVLOFFSET, 0, 0)` of a stage.
    BumpEnvLuminance(u8),
    /// `(ALPHAREF & 0xFF, 0, 0, 0)`: the alpha test's reference in 1/255 steps.
    AlphaRef,
    /// `D3DRS_FOGCOLOR` as unit RGBA.
    FogColor,
    /// `(FOGSTART, FOGEND, 1/(FOGEND − FOGSTART), FOGDENSITY)`.
    FogParams,
    /// Row `.1` (0..=3) of stage `.0`'s texture matrix (`_r1 _r2 _r3 _r4`),
    /// read by the vertex shader.
    TexMatrix(u8, u8),
}

impl UniformSlot {
    /// The GLSL member name.
    pub fn member(self) -> String {
        match self {
            UniformSlot::TFactor => "tfactor".into(),
            UniformSlot::Constant(n) => format!("constant{n}"),
            UniformSlot::BumpEnvMat(n) => format!("bumpenvmat{n}"),
            UniformSlot::BumpEnvLuminance(n) => format!("bumpenvlum{n}"),
            UniformSlot::AlphaRef => "alpharef".into(),
            UniformSlot::FogColor => "fogcolor".into(),
            UniformSlot::FogParams => "fogparams".into(),
            UniformSlot::TexMatrix(n, r) => format!("texmatrix{n}_{r}"),
        }
    }
}

/// The uniform block's binding.
pub const UNIFORM_BINDING: u32 = 0;

/// A combined image sampler the fragment shader reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SamplerSlot {
    /// Descriptor binding in set 0.
    pub binding: u32,
    /// The texture stage whose texture it is.
    pub stage: u8,
}

/// Everything the host must provide for one generated shader pair.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ShaderInterface {
    /// Vertex attributes read (always includes `Position`).
    pub vertex_inputs: Vec<VertexInput>,
    /// Uniform `vec4` slots, in block order; empty means no uniform block.
    pub uniforms: Vec<UniformSlot>,
    /// Samplers, one per sampled stage with a bound texture.
    pub samplers: Vec<SamplerSlot>,
}
