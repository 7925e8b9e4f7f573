//! Plain public value types: what callers pass in and get back.
//!
//! None of these mention `ash::vk`; `conv.rs` maps them to Vulkan enums.

/// Whether to enable `VK_LAYER_KHRONOS_validation`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ValidationMode {
    /// Never enable it.
    Off,
    /// Enable it when it is installed.
    #[default]
    IfPresent,
    /// Enable it, or fail with [`crate::VkError::ValidationLayerMissing`].
    Required,
}

/// How to create a [`crate::Context`].
///
/// Not `Copy` (it may own cache data); build it with
/// `..Default::default()` so new fields do not break callers.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct ContextDesc {
    /// Index into [`crate::enumerate_devices`]; `None` picks the first
    /// discrete GPU, else integrated, else virtual, else CPU (lavapipe).
    pub device_index: Option<usize>,
    /// Validation-layer policy.
    pub validation: ValidationMode,
    /// Initial `VkPipelineCache` contents, as an earlier
    /// [`crate::Context::pipeline_cache_data`] returned them. Used only when
    /// its header matches the device; see
    /// [`crate::Context::pipeline_cache_status`].
    pub pipeline_cache: Option<Vec<u8>>,
    /// The most device memory (bytes) the context may hold at once; an
    /// allocation past it fails with [`crate::VkError::OutOfMemory`]
    /// before reaching the driver. `None`: only the driver's limits.
    pub memory_budget: Option<u64>,
    /// Present to windows of this window system (`texstage view`): the
    /// instance enables its surface extensions and the device
    /// `VK_KHR_swapchain`. `None` (the default) is headless.
    pub presentation: Option<crate::surface::Presentation>,
}

impl std::fmt::Debug for ContextDesc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // The cache data can be megabytes: show its length only.
        f.debug_struct("ContextDesc")
            .field("device_index", &self.device_index)
            .field("validation", &self.validation)
            .field("memory_budget", &self.memory_budget)
            .field(
                "pipeline_cache",
                &self.pipeline_cache.as_ref().map(|d| format!("{} bytes", d.len())),
            )
            .field("presentation", &self.presentation)
            .finish()
    }
}

/// Primitive topology of a pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Topology {
    /// Every three vertices form a triangle.
    #[default]
    TriangleList,
    /// Each vertex after the second forms a triangle with the previous two.
    TriangleStrip,
}

/// One vertex attribute: `components` consecutive `f32`s at `offset` bytes
/// into each vertex, read by the vertex shader at `location`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct VertexAttribute {
    /// Shader input location.
    pub location: u32,
    /// Byte offset inside one vertex; a multiple of 4.
    pub offset: u32,
    /// Number of `f32` components, 1..=4.
    pub components: u32,
}

/// A blend factor (`D3DBLEND_*` / `VkBlendFactor`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)] // The names are the Vulkan/D3D names.
pub enum BlendFactor {
    Zero,
    One,
    SrcColor,
    OneMinusSrcColor,
    DstColor,
    OneMinusDstColor,
    SrcAlpha,
    OneMinusSrcAlpha,
    DstAlpha,
    OneMinusDstAlpha,
    ConstantColor,
    OneMinusConstantColor,
    SrcAlphaSaturate,
}

/// A blend equation (`D3DBLENDOP_*` / `VkBlendOp`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[allow(missing_docs)]
pub enum BlendOp {
    #[default]
    Add,
    Subtract,
    ReverseSubtract,
    Min,
    Max,
}

/// Fixed-function colour blending of the single colour attachment, and its
/// colour write mask.
///
/// `result = src * src_factor (op) dst * dst_factor`, separately for colour
/// and alpha. `None` in [`PipelineDesc::blend`] means blending off and all
/// four channels written. [`BlendState::REPLACE`] (ONE, ZERO, ADD) writes
/// the source unchanged: the pipeline then leaves blending disabled, so
/// `REPLACE` with a `write_mask` is a write mask without blending.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendState {
    /// Factor on the shader output's colour.
    pub src_color: BlendFactor,
    /// Factor on the attachment's colour.
    pub dst_color: BlendFactor,
    /// Colour equation.
    pub color_op: BlendOp,
    /// Factor on the shader output's alpha.
    pub src_alpha: BlendFactor,
    /// Factor on the attachment's alpha.
    pub dst_alpha: BlendFactor,
    /// Alpha equation.
    pub alpha_op: BlendOp,
    /// `D3DRS_BLENDFACTOR`, read by the `Constant*` factors.
    pub constant: [f32; 4],
    /// The channels written: R = 1, G = 2, B = 4, A = 8 (the bits of
    /// `VkColorComponentFlags` and of `D3DRS_COLORWRITEENABLE`); higher bits
    /// are ignored. Unwritten channels keep the attachment's value.
    pub write_mask: u8,
}

impl BlendState {
    /// Classic "over": `src * a + dst * (1 - a)` for colour and alpha.
    pub const ALPHA: BlendState = BlendState {
        src_color: BlendFactor::SrcAlpha,
        dst_color: BlendFactor::OneMinusSrcAlpha,
        color_op: BlendOp::Add,
        src_alpha: BlendFactor::SrcAlpha,
        dst_alpha: BlendFactor::OneMinusSrcAlpha,
        alpha_op: BlendOp::Add,
        constant: [0.0; 4],
        write_mask: 0xf,
    };

    /// No blending: `src * 1 + dst * 0`, all channels written.
    pub const REPLACE: BlendState = BlendState {
        src_color: BlendFactor::One,
        dst_color: BlendFactor::Zero,
        color_op: BlendOp::Add,
        src_alpha: BlendFactor::One,
        dst_alpha: BlendFactor::Zero,
        alpha_op: BlendOp::Add,
        constant: [0.0; 4],
        write_mask: 0xf,
    };

    /// True when the equation writes the source unchanged (ONE, ZERO, ADD
    /// for colour and alpha), so blending can stay disabled.
    pub fn is_replace(&self) -> bool {
        let replace = |s, d, op| s == BlendFactor::One && d == BlendFactor::Zero && op == BlendOp::Add;
        replace(self.src_color, self.dst_color, self.color_op)
            && replace(self.src_alpha, self.dst_alpha, self.alpha_op)
    }
}

/// Everything [`crate::Context::create_pipeline`] needs.
///
/// The render target is one colour attachment of [`PipelineDesc::target_format`]; clip-space
/// y = -1 is the top row (Vulkan convention, no flip is applied here).
#[derive(Debug, Clone, Copy)]
pub struct PipelineDesc<'a> {
    /// Debug name, forwarded to `vkSetDebugUtilsObjectNameEXT`.
    pub name: &'a str,
    /// Vertex shader SPIR-V words, entry point `main`.
    pub vertex_spirv: &'a [u32],
    /// Fragment shader SPIR-V words, entry point `main`.
    pub fragment_spirv: &'a [u32],
    /// Bytes per vertex; a multiple of 4. Ignored when `attributes` is empty.
    pub vertex_stride: u32,
    /// Vertex attributes; may be empty (shader uses `gl_VertexIndex`).
    pub attributes: &'a [VertexAttribute],
    /// Primitive topology.
    pub topology: Topology,
    /// A uniform buffer at set 0 with this binding, visible to both
    /// stages: a uniform block, or a read-only storage buffer where the
    /// shaders declare a `buffer` block there (its contents are
    /// [`DrawInputs::uniform_data`] either way).
    pub uniform_binding: Option<u32>,
    /// Combined image samplers at set 0, fragment stage.
    pub sampler_bindings: &'a [u32],
    /// A combined image sampler at set 0 (fragment stage, a `usampler2D`
    /// read with `texelFetch`) holding the target as it was before the
    /// draw: each draw copies the cleared or loaded target into it before
    /// the render pass. Only with a [`TargetFormat::Rgba8Uint`] target (a
    /// shader that blends itself).
    pub previous_target_binding: Option<u32>,
    /// Colour blending; `None` writes the fragment colour unchanged. An
    /// integer target ([`TargetFormat::Rgba8Uint`]) takes no blending, only
    /// a write mask ([`BlendState::REPLACE`] with a `write_mask`).
    pub blend: Option<BlendState>,
    /// The colour attachment's format.
    pub target_format: TargetFormat,
}

/// The render target's format (see `target.rs` for the conversions).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TargetFormat {
    /// `R8G8B8A8_UNORM` (Direct3D's A8R8G8B8 and X8R8G8B8).
    #[default]
    Rgba8Unorm,
    /// `R5G6B5_UNORM_PACK16` (Direct3D's R5G6B5).
    R5G6B5Unorm,
    /// `A1R5G5B5_UNORM_PACK16` (Direct3D's A1R5G5B5 and X1R5G5B5).
    A1R5G5B5Unorm,
    /// `R8G8B8A8_UINT`: a framebuffer's levels, one integer a channel,
    /// written by a shader that quantises and blends itself (texstage's
    /// exact tier). Cleared with [`ClearColor::Levels`]; blending off;
    /// read back as the stored bytes.
    Rgba8Uint,
}

/// What the target is cleared to before a draw that does not load it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ClearColor {
    /// Unit RGBA, for a UNORM target.
    Unit([f32; 4]),
    /// Integer values, for a [`TargetFormat::Rgba8Uint`] target
    /// (`VkClearColorValue::uint32`), each at most 255.
    Levels([u32; 4]),
}

impl Default for ClearColor {
    /// Transparent black.
    fn default() -> Self {
        ClearColor::Unit([0.0; 4])
    }
}

/// Texture filtering within one mip level (`VkFilter`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Filter {
    /// Point sampling.
    #[default]
    Nearest,
    /// Bilinear.
    Linear,
}

/// Texture addressing (`D3DTADDRESS_*`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum AddressMode {
    /// `WRAP`.
    #[default]
    Repeat,
    /// `MIRROR`.
    MirroredRepeat,
    /// `CLAMP`.
    ClampToEdge,
    /// `BORDER`, using [`TextureData::border`].
    ClampToBorder,
    /// `MIRRORONCE`; needs [`crate::Context::supports_mirror_clamp_to_edge`].
    MirrorClampToEdge,
}

/// How a sampler chooses mip levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MipmapMode {
    /// Level 0 only: `NEAREST` with `minLod = 0`, `maxLod = 0.25`, so the
    /// level of detail still picks the MAG or the MIN filter (the Vulkan
    /// spec's emulation of non-mipmapped minification).
    #[default]
    None,
    /// `VK_SAMPLER_MIPMAP_MODE_NEAREST` over all levels.
    Nearest,
    /// `VK_SAMPLER_MIPMAP_MODE_LINEAR` over all levels.
    Linear,
}

/// Border colour for [`AddressMode::ClampToBorder`]: the three core Vulkan
/// colours, or any other through `VK_EXT_custom_border_color`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum BorderColor {
    /// (0, 0, 0, 0).
    #[default]
    TransparentBlack,
    /// (0, 0, 0, 1).
    OpaqueBlack,
    /// (1, 1, 1, 1).
    OpaqueWhite,
    /// Any RGBA8 colour (each byte / 255, as the texture format reads);
    /// needs [`crate::Context::supports_custom_border_color`].
    Custom([u8; 4]),
}

/// How a texture's texel bytes are laid out and read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TexelFormat {
    /// `R8G8B8A8_UNORM`: 4 bytes a texel.
    #[default]
    Rgba8Unorm,
    /// `R16G16B16A16_SFLOAT`: 8 bytes a texel, f16 little-endian (signed
    /// bump formats, as DXVK converts them). Vulkan requires sampling and
    /// linear filtering of it on every device (spec "Required Format
    /// Support", mandatory for `SAMPLED_IMAGE_FILTER_LINEAR`).
    Rgba16Float,
}

impl TexelFormat {
    /// Bytes per texel.
    pub fn texel_bytes(self) -> u64 {
        match self {
            TexelFormat::Rgba8Unorm => 4,
            TexelFormat::Rgba16Float => 8,
        }
    }
}

/// One texture for one sampler binding of a draw.
#[derive(Debug, Clone, Copy, Default)]
pub struct TextureData<'a> {
    /// The pipeline's sampler binding it fills.
    pub binding: u32,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Layout of `rgba8` and the mip levels (default RGBA8 UNORM).
    pub format: TexelFormat,
    /// `width * height * format.texel_bytes()` bytes (RGBA8 UNORM, not
    /// sRGB, or RGBA16F), row 0 first: mip level 0.
    pub rgba8: &'a [u8],
    /// Mip levels 1, 2, ...: level i is `max(1, width >> i)` ×
    /// `max(1, height >> i)` texels of `format`; at most down to 1×1. Empty: one level.
    pub mip_levels: &'a [&'a [u8]],
    /// Filter when magnifying (level of detail ≤ 0).
    pub mag_filter: Filter,
    /// Filter when minifying (level of detail > 0).
    pub min_filter: Filter,
    /// Mip-level selection.
    pub mipmap_mode: MipmapMode,
    /// `mipLodBias`; |bias| at most `maxSamplerLodBias`.
    pub mip_lod_bias: f32,
    /// `minLod` for [`MipmapMode::Nearest`]/[`MipmapMode::Linear`]: the
    /// most detailed level used (0 to the last level).
    pub min_lod: f32,
    /// Addressing along u.
    pub address_u: AddressMode,
    /// Addressing along v.
    pub address_v: AddressMode,
    /// Border colour for `ClampToBorder`.
    pub border: BorderColor,
    /// A cube map: six square `width`×`height` faces (+X −X +Y −Y +Z −Z,
    /// Vulkan's layer order, which is `D3DCUBEMAP_FACES`); `rgba8` and every
    /// mip level hold the six faces of that level one after another.
    pub cube: bool,
    /// With `cube`: bound through a `2D_ARRAY` view of the six faces
    /// (layers 0..=5 in the order above, a `sampler2DArray` that
    /// `texelFetch` can read) instead of a `CUBE` view. The image is
    /// `CUBE_COMPATIBLE` either way.
    pub cube_as_layers: bool,
}

/// Everything [`crate::Context::draw`] needs besides the pipeline.
#[derive(Debug, Clone, Copy)]
pub struct DrawInputs<'a> {
    /// Target width in pixels.
    pub width: u32,
    /// Target height in pixels.
    pub height: u32,
    /// Vertices, `vertex_stride / 4` floats each.
    pub vertex_data: &'a [f32],
    /// Number of vertices to draw.
    pub vertex_count: u32,
    /// Uniform block contents; required exactly when the pipeline has one.
    pub uniform_data: Option<&'a [u8]>,
    /// One entry per pipeline sampler binding.
    pub textures: &'a [TextureData<'a>],
    /// What the target is cleared to: [`ClearColor::Unit`] for a UNORM
    /// target, [`ClearColor::Levels`] for [`TargetFormat::Rgba8Uint`].
    pub clear_color: ClearColor,
    /// How many times to submit the recorded frame (>= 1); the output is
    /// the last one.
    pub frames: u32,
    /// Added to the viewport's x and y, in pixels: `[0.0, 0.0]` samples
    /// Vulkan's pixel centres (x + 0.5, y + 0.5); `[0.5, 0.5]` moves the
    /// image so each pixel is shaded at the integer screen position the
    /// geometry names, Direct3D 9's convention (DXVK's viewport correction,
    /// doitsujin/dxvk#1864).
    pub viewport_offset: [f32; 2],
    /// The target's contents before the draw (`width * height * 4` RGBA8
    /// bytes, rows top first; for [`TargetFormat::Rgba8Uint`] the levels),
    /// loaded instead of clearing: a later pass of a multipass scene
    /// blending over the earlier ones. `None` clears to `clear_color`.
    pub initial_rgba8: Option<&'a [u8]>,
}

/// The rendered image and timings.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderOutput {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 4` bytes, tightly packed rows, top row first
    /// (for [`TargetFormat::Rgba8Uint`], the stored levels).
    pub rgba8: Vec<u8>,
    /// Per submitted frame: submit to fence signalled, milliseconds.
    pub frame_ms: Vec<f64>,
    /// Creating and filling the vertex, uniform and texture resources,
    /// including the staging copy and its fence wait, milliseconds.
    pub upload_ms: f64,
}
