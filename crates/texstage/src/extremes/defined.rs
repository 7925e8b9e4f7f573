//! What texstage defines at each extreme, and where the definition comes
//! from: the text docs/extremes.md prints for every case of
//! [`super::cases`]. The rules themselves live twice, independently: in
//! the GPU's helper library (`shaders/texstage_fast.glsl`: `ts_project`,
//! `ts_coord`, `ts_cube_dir`; `shaders/texstage_exact.glsl`) and in the
//! CPU reference (`texstage_reference`: `texture.rs`, `evaluate.rs`,
//! `cube.rs`, `frame/walk.rs`, `exact/`).

pub(super) const BEHAVIOUR_W: &str = "A projective divisor that is zero or not a normal float \
(|w| < 2⁻¹²⁶, NaN) gives the coordinate (0, 0); a finite quotient beyond the repeat range \
is clamped as under *Large texture coordinates*, and a NaN or infinite one reads 0. So w = 0, \
a denormal w (flushed by lavapipe, kept by the CPU before this rule) and the column where w \
crosses 0 sample the same texel on the GPU and the reference. The exact tier refuses \
D3DTTFF_PROJECTED (a division is not integer arithmetic).";
pub(super) const SOURCE_W: &str = "texstage's choice: a period card's fixed-point divide gave \
some texel, which texel is not published. Vulkan lets a driver flush denormals (SPIR-V \
`DenormFlushToZero`; VK_KHR_shader_float_controls) and leaves a division by zero \
unspecified, so both sides test the divisor before dividing (`ts_project`, the reference's \
`transformed`)";

pub(super) const BEHAVIOUR_COORDS: &str = "NaN, ±Inf and denormal coordinates read 0. Each \
component is clamped to [−2048, 2048], the repeat range, before the sampler scales it, so the \
fast and quantized tiers read the texel at ±2048 beyond it on the GPU and the reference alike \
(the *ref − ideal* column grows from 10⁴ on: the clamp, not an error of either side); the level \
of detail reads the unclamped coordinate's derivatives (`textureGrad`). Within the range, what \
remains is the f32 interpolant itself. The exact tier keeps its own fixed-point rule \
(docs/tiers.md, \"Coordinates\": clamped to ±2³⁰ of 1/256 texel) and reads the wrapped texel \
of the f32 coordinate: its step is 1/16 of the texture at 10⁶, a whole repeat at 10⁷.";
pub(super) const SOURCE_COORDS: &str = "texstage's choice, in place of the cards' \
`D3DCAPS9.MaxTextureRepeat` (MSDN D3DCAPS9: the range of the integer bits of post-normalised \
coordinates; beyond it a card's result is undefined) and fixed-point coordinates, whose \
widths the profiles do not hold; 2048 keeps a 2048-texel texture's position in 1/256 texel \
within 2³⁰. Before it lavapipe's sampler left the reference at 10⁷ (90 steps: its fixed-point \
texel position overflows)";

pub(super) const BEHAVIOUR_BUMP: &str = "The perturbed coordinate is guarded as *Large texture \
coordinates*: an infinite or NaN offset reads 0, one beyond the repeat range the texel at \
±2048. Inside the range the fast and quantized tiers filter du, dv in float (lavapipe and the \
reference agree to a few ulps) and the matrix multiplies that difference: measured 0 differing \
bytes up to 10³ here; before the clamp, 10⁶ magnified it to 6 steps on 86 bytes. The exact \
tier holds BUMPENVMAT to [−2, 2] and computes du, dv and the offset in fixed point at the \
card's `bump_env_bits`: bit for bit.";
pub(super) const SOURCE_BUMP: &str = "the exact tier's rules (docs/tiers.md, \"Bump \
offset\"); the float tiers' guard is texstage's choice";

pub(super) const BEHAVIOUR_CUBE: &str = "A direction with a NaN or infinite component, or whose \
major axis is zero or not a normal float, reads +X at the face's centre; denormal components \
read 0; a major axis beyond 2⁶⁴ or below 2⁻⁶⁴ is scaled by 2∓⁶⁴ on the GPU (exact: the \
face and (s, t) unchanged), which the reference's f32 ratios need \
not do. The exact tier's fixed-point face position holds the exponent to [−112, 127] (was \
[−100, 100], where the GPU and the reference parted above 2¹⁰⁰).";
pub(super) const SOURCE_CUBE: &str = "texstage's choice for the degenerate direction (Vulkan \
\"Cube Map Face Selection\" leaves a zero direction undefined; lavapipe picked +Z, the \
reference +X; +X is the first row of the face table); the scaling is exact, so the face \
selection of the Vulkan table is kept";

pub(super) const BEHAVIOUR_SEAM: &str = "Ties between axes pick x before y before z \
(the +X face on the edge (1, 1, 0) and the corner (1, 1, 1)). The fast and quantized tiers \
filter seamlessly across the edge (Vulkan), the exact tier clamps inside the chosen face, as \
Direct3D 9 cards did.";
pub(super) const SOURCE_SEAM: &str = "Vulkan \"Cube Map Face Selection\" (ties are \
implementation-dependent; the reference's order), \"Cube Map Edge Handling\" (seamless); the \
exact tier's clamp, docs/tiers.md \"Cube maps\"";

pub(super) const BEHAVIOUR_MIN: &str = "The level of detail is Vulkan's λ = log2 of the \
largest scaled derivative, clamped to the last level: at 65536 repeats over 16 pixels the \
lookup reads the 1×1 level, the pattern's mean (the ideal, reached from 16 repeats on; at 1 \
repeat the lookup is magnified and the column measures the pattern, not an error). The exact \
tier refuses mipmapping.";
pub(super) const SOURCE_MIN: &str = "Vulkan \"Scale Factor Operation, Level-of-Detail \
Operation\"; docs/tiers.md (exact: level 0 only)";

pub(super) const BEHAVIOUR_NORM_CUBE: &str = "The normalisation cube returns the filtered \
texel, not a unit vector: the fast and quantized tiers filter seamlessly (Vulkan), so a 1² \
cube blends the six axis vectors into short ones; the exact tier clamps inside each face, as \
a Direct3D 9 card did, and a 1² cube returns the face's axis vector (unit length, up to \
54.7° off). The error shrinks with the face size (ideal: 128 + 127·d̂ of the interpolated \
direction).";
pub(super) const SOURCE_NORM_CUBE: &str = "Kilgard's normalisation cube (docs/sources.md h.1); \
Vulkan \"Cube Map Edge Handling\" for the float tiers; the exact tier's clamp inside the face \
(docs/tiers.md \"Cube maps\", Direct3D 9's behaviour). Seamless filtering on the float tiers \
is texstage's choice (docs/scene-format.md, \"Cube textures\")";

pub(super) const BEHAVIOUR_FB16: &str = "Each pass is stored in the target's bits before the \
next reads it. Without dither, a channel of b < 8 bits keeps the high b bits of the value \
rounded to 8 bits (`byte >> (8 − b)`): 0x05 stores as red level 0, so eight additive passes \
leave red and blue at 0 and green (6 bits) at level 8. With the card's dither \
(`D3DRS_DITHERENABLE`, the profile's 4×4 pattern) the fast and quantized tiers dither the \
pass's colour before the blend, the exact tier the blended value (docs/tiers.md). The exact \
tier stores without dither the same high bits (`v >> (8 − b)`, docs/tiers.md).";
pub(super) const SOURCE_FB16: &str = "the card's: MAME's Voodoo renderer writes the 8-bit \
colour's high bits when dithering is off (its `APPLY_DITHER` macro, src/devices/video/voodoo: \
`r >>= 3; g >>= 2; b >>= 3`, kept in 86Box's vid_voodoo_render.h), \
the profiles' dither patterns (`dither` in each profile). Vulkan's float-to-UNORM \
conversion lets the driver return either nearest level (\"Conversion from Floating-Point to \
Normalized Fixed-Point\"); lavapipe truncates the 8-bit value as the card did (measured: \
7/255 → 0, 8/255 → 1 on a 5-bit channel), and the reference's float walk now does the same \
(`frame::walk::stored`; it rounded to nearest, 66/255 off after eight passes). Lavapipe \
blends a 16-bit target in 8-bit integers, the reference in f32: one level apart at most \
(the dithered DESTCOLOR rows)";

pub(super) const BEHAVIOUR_CHAIN: &str = "Each tier gives its card's answer: the fast tier \
saturates each op in float (MODULATE4X's 256/255 gain compounds to 132 after eight stages), \
the quantized tier rounds every stage to the card's grid (136: each stage rounds 128.5 up), \
the exact tier multiplies in 1/255 integers (`m(a, b) = rdiv(a·b, 255)`: 4·m(128, 64) = 128, \
held) and biases ADDSIGNED by 0x80 (held at 128 where the float bias of exactly 0.5 adds \
half a step a stage). A SUBTRACT below 0 is clamped per stage on a [0, 1] card (RIVA TNT2), \
kept on the GeForce 256's signed 9 bits and the Radeon 8500's [−8, 8] at the quantized and \
exact tiers; the fast tier saturates as the TNT2 does.";
pub(super) const SOURCE_CHAIN: &str = "docs/tiers.md (the grid, the range and the integer ops \
of each card); NV_register_combiners.txt (signed [−1, 1]), ATI_fragment_shader.txt ([−8, 8])";

pub(super) const BEHAVIOUR_LIGHT: &str = "The light vector is computed per vertex in each \
vertex's tangent frame and interpolated: in the vertex colour (`light_in_diffuse`, unit \
vectors encoded 0.5·v + 0.5) it is not renormalised, so between vertices that see the light \
nearly opposite it shortens towards 0 and N·L darkens where the light is overhead (the \
lecture's shortcoming); through the normalisation cube (`light_in_texcoord`, the vector \
unnormalised) each pixel reads a unit vector again, up to the cube's resolution. Both are \
what the setup asks for on every tier; the ideal is N·L̂ of the true per-pixel vector.";
pub(super) const SOURCE_LIGHT: &str = "the lecture, §3 (\"Fix: texture coordinates and a cube \
texture\"); Kilgard's normalisation cube (docs/sources.md h.1); docs/scene-format.md \
(`light_in_diffuse`, `light_in_texcoord`)";
