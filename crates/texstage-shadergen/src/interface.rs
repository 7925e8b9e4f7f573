//! What a generated shader pair expects from the host: vertex inputs,
//! uniform slots and sampler bindings. Only what the shader reads is listed.

/// A vertex attribute the shader reads: one slot of the host vertex
/// ([`HostVertex`](texstage_model::HostVertex)), the same type, so the
/// attribute list and the host layout cannot disagree. `Position` is clip
/// space with Direct3D's y-up convention (the vertex shader flips y for
/// Vulkan); `TexCoord(n)` is coordinate set n; `CameraPosition` and
/// `CameraNormal` are the vertex in Direct3D's camera space (x right, y up,
/// z away from the eye), read only by texgen.
pub use texstage_model::host_vertex::VertexSlot as VertexInput;

/// What the shader side says of a [`VertexInput`].
pub trait ShaderInput: Copy {
    /// The slot of the host vertex the attribute reads.
    fn slot(self) -> VertexInput;

    /// The attribute location: the index of its slot in the host vertex.
    fn location(self) -> u32 {
        self.slot().index() as u32
    }

    /// The GLSL name of the varying carrying it.
    fn varying(self) -> String {
        match self.slot() {
            VertexInput::Position => "gl_Position".into(),
            VertexInput::Diffuse => "v_diffuse".into(),
            VertexInput::Specular => "v_specular".into(),
            VertexInput::TexCoord(n) => format!("v_tc{n}"),
            VertexInput::CameraPosition => "v_cpos".into(),
            VertexInput::CameraNormal => "v_cnorm".into(),
        }
    }
}

impl ShaderInput for VertexInput {
    fn slot(self) -> VertexInput {
        self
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
    /// The source colour key's lower bounds (inclusive), unit RGBA
    /// (`texstage_model::legacy::ColorKeyRange::low`).
    ColorKeyLow,
    /// The source colour key's upper bounds (exclusive), unit RGBA.
    ColorKeyHigh,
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
            UniformSlot::ColorKeyLow => "colorkey_low".into(),
            UniformSlot::ColorKeyHigh => "colorkey_high".into(),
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
