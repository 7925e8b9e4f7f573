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
    /// `D3DRS_BLENDFACTOR` as unit RGBA (the exact tier's BLENDFACTOR and
    /// INVBLENDFACTOR blends, done in the shader).
    BlendFactor,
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
            UniformSlot::BlendFactor => "blendfactor".into(),
        }
    }
}

/// The uniform block's binding.
pub const UNIFORM_BINDING: u32 = 0;

/// The binding of the previous pass's target (an `R8G8B8A8_UINT` image of
/// the framebuffer's levels, read with `texelFetch` as a `usampler2D`) in
/// an exact-tier shader that blends ([`ShaderInterface::reads_target`]).
pub const PREVIOUS_TARGET_BINDING: u32 = 9;

/// How the host must view a stage's texture for its sampler binding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SamplerView {
    /// A 2D image (`sampler2D`).
    #[default]
    Flat,
    /// A cube image through a cube view (`samplerCube`).
    Cube,
    /// A cube image through a 2D-array view of its six layers
    /// (`sampler2DArray`, Direct3D's face order as layers 0..5), which
    /// `texelFetch` can read: the exact tier filters cube faces by hand.
    CubeLayers,
}

/// A combined image sampler the fragment shader reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SamplerSlot {
    /// Descriptor binding in set 0.
    pub binding: u32,
    /// The texture stage whose texture it is.
    pub stage: u8,
    /// How the texture is viewed.
    pub view: SamplerView,
}

/// What the fragment shader writes to colour attachment 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum OutputKind {
    /// A unit `vec4` colour into the target's (UNORM) format, blended by
    /// the pipeline (the fast and quantized tiers).
    #[default]
    UnitColor,
    /// The framebuffer's levels as a `uvec4` into an `R8G8B8A8_UINT`
    /// attachment, pipeline blending off (the exact tier,
    /// [`crate::exact::KeyFramebuffer`]).
    Levels,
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
    /// What the fragment shader writes.
    pub output: OutputKind,
    /// The shader reads the previous pass's levels at
    /// [`PREVIOUS_TARGET_BINDING`] (an exact-tier pass that blends).
    pub reads_target: bool,
}
