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
half a step a stage). ADDSIGNED2X(·, 0x40) from 0x80 doubles the distance from its fixed \
point 2·(½ − 64/255) = 0.498 each stage: the float tiers and the f64 ideal run away to 255 by \
the eighth stage, the exact tier's 2·(128 + 64 − 128) holds 128. A SUBTRACT below 0 is clamped per stage on a [0, 1] card (RIVA TNT2), \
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

pub(super) const BEHAVIOUR_EMBOSS: &str = "The emboss offset is the per-vertex tangent-space light \
direction's (x, y) times the scale, added to set 0's coordinates on the host (lecture §1; \
docs/scene-format.md `emboss`), and ADDSIGNED(1 − h(shifted), h) = h − h(shifted) + ½. At scale \
0 the two reads cancel to the bias: the ideal 127.5, 128 on the float tiers (the half rounded \
up), 127 on the exact tier (h + (255 − h) − 0x80); the result falls with the scale along the height \
ramp's slope until the shifted read leaves the ramp and CLAMP holds it at the last texel (from \
1 on the image is the ramp against its last texel, 10 reads as 1). Nothing saturates: a \
height difference of at most 0xC0 stays inside ½ ± ¾.";
pub(super) const SOURCE_EMBOSS: &str = "the lecture, §1 (the offset, the two reads, the \
subtraction as an ADDSIGNED of the complement); MSDN D3DTEXTUREOP (D3DTOP_ADDSIGNED: \
Arg1 + Arg2 − 0.5), D3DTA_COMPLEMENT (1 − x)";

pub(super) const BEHAVIOUR_ELEVATION: &str = "The light direction is normalised per vertex on the \
host and encoded 0.5·l + 0.5 in the diffuse colour (`light_in_diffuse`); DOT3 with the flat \
normal texel 0x8080FF gives 4·Σ (n − ½)(l′ − ½) = N·L: 255·sin θ, from 255 at the zenith to \
4.5 steps at 1°, and 0 at and below the horizon: DOT3 saturates at 0, so a light below the surface is black, \
never lit from behind. The normal texel's 0x80 is 128/255, not ½: the light's horizontal \
component adds 4·(0.5/255)·½·cos θ, one step at the horizon, which the ideal includes.";
pub(super) const SOURCE_ELEVATION: &str = "MSDN D3DTEXTUREOP (D3DTOP_DOTPRODUCT3: \
4·Σ (Arg1 − 0.5)(Arg2 − 0.5), saturated, replicated to alpha); the lecture, §3 (the light \
vector in the vertex colour)";

pub(super) const BEHAVIOUR_AT_VERTEX: &str = "A point light exactly on a vertex gives that vertex \
a zero light vector; texstage encodes it as +Z (the light overhead, `geometry::tangent_light_in`), \
so the pixels beside the vertex are lit where the true N·L is 0 (the light lies in the \
surface's plane for every other point). A light just above the vertex gives the vertex +Z \
honestly and its neighbours a grazing vector; the interpolated diffuse colour blends the two \
across the whole triangle, the lecture's per-vertex shortcoming at its largest.";
pub(super) const SOURCE_AT_VERTEX: &str = "texstage's choice for the zero vector (an \
application normalised L − V itself, and a zero vector has no direction; +Z keeps the encoded \
colour inside [0, 1]); the interpolation is the lecture's, §3";

pub(super) const BEHAVIOUR_DOT3: &str = "DOTPRODUCT3 is 4·Σ (a − ½)(b − ½) over red, green and \
blue, saturated to [0, 1] and replicated to all four channels: 0x00 with 0xFF gives −3, read as \
0; 0x00 with itself +3, read as 255 (both ends of the byte range saturate, a negative times a \
negative). Every tier takes the bias as ½ exactly (the exact tier as 2·c − 255 in integers, \
the cards' signed expansion 2·c − 1 of a byte), so the tiers agree on every byte: 0x80 with 0xFF \
is 3 (6 × half a step), with itself 0 (the ideal 0.012).";
pub(super) const SOURCE_DOT3: &str = "MSDN D3DTEXTUREOP (D3DTOP_DOTPRODUCT3); docs/tiers.md \
(the exact tier's `rdiv(Σ (2·c(a) − 255)(2·c(b) − 255), 255)`); NV_register_combiners.txt \
(EXPAND_NORMAL: 2·x − 1)";

pub(super) const BEHAVIOUR_DUDV: &str = "A V8U8 bump texel reads max(d/127, −1): −128 and −127 \
both read −1.0, 127 reads 1.0, so the offset M·(du, dv) is symmetric and −128 adds nothing \
beyond −127. The float tiers filter the decoded f16 values; the exact tier takes them on the \
255 scale and forms the offset in 1/256 texel at the card's `bump_env_bits`, bit for bit on \
the GPU and the reference.";
pub(super) const SOURCE_DUDV: &str = "Vulkan \"Conversion from Normalized Fixed-Point to \
Floating-Point\" (SNORM: max(c/127, −1)); DXVK `snormalize` \
(src/d3d9/shaders/d3d9_convert_common.h); MSDN D3DTEXTUREOP (D3DTOP_BUMPENVMAP: \
u′ = u + M00·du + M10·dv, v′ = v + M01·du + M11·dv); docs/tiers.md \"Bump offset\"";

pub(super) const BEHAVIOUR_LUMINANCE: &str = "The next stage's texel is multiplied by \
sat(L·LSCALE + LOFFSET): a negative scale or offset darkens to black, a large one saturates at \
the texel itself. The float tiers take LSCALE and LOFFSET as any float; the exact tier holds \
LSCALE to [−8, 8] in steps of 2^−eb and LOFFSET to [−8, 8] in 1/255, so an LSCALE of 16 \
reads as 8 there (L = 0x10: 0.50 where the ideal is 1.0) and 64 as 8.";
pub(super) const SOURCE_LUMINANCE: &str = "MSDN D3DTEXTUREOP (D3DTOP_BUMPENVMAPLUMINANCE), \
D3DTEXTURESTAGESTATETYPE (D3DTSS_BUMPENVLSCALE, D3DTSS_BUMPENVLOFFSET: floats); \
docs/tiers.md \"Luminance\" for the exact tier's range";

pub(super) const BEHAVIOUR_TINY: &str = "A 1×1 texture reads its one texel at every coordinate \
under every address mode and filter: LINEAR's four taps are all texel (0, 0) after WRAP, \
MIRROR, CLAMP or MIRRORONCE, and its only mip level is its last, so a mipmapped lookup reads it \
too (the exact tier refuses MIPFILTER there as on any texture: its key sees the sampler state, \
not the level count). The Voodoo3 draws into its 16-bit framebuffer with its dither: one 5- or \
6-bit level (9 steps) off the 8-bit texel, what that card showed.";
pub(super) const SOURCE_TINY: &str = "Vulkan \"Wrapping Operation\" and \"Texel Filtering\" \
(the taps of an n = 1 axis all wrap, mirror or clamp to index 0); docs/tiers.md \"Addressing\"";

pub(super) const BEHAVIOUR_FRAME: &str = "Each vertex's frame is T along increasing u and B along \
increasing v, summed over its triangles weighted by area, then T′ = normalize(T − N(N·T)) and \
B′ = h·(N × T′), h = −1 unmirrored and +1 where the summed B points the other way (a mirrored \
texture), so B′ still runs along increasing v. A triangle whose texture coordinates span no \
area (all at one texel, or on one line) adds nothing; a vertex left with no T, or with T along \
N, takes T′ from the world axis least aligned with N (x, then y, then z on ties) made \
orthogonal to N, and h = −1: for N = +z that is the ordinary frame (+x, −y, +z), for N = +x \
it is (+y, −z, +x). The ideal states each frame by hand from these rules; the GPU and the \
reference draw what `mesh::tangent_frames` computes, and `texstage render` warns where a \
vertex took the fallback.";
pub(super) const SOURCE_FRAME: &str = "Lengyel, \"Computing Tangent Space Basis Vectors for \
an Arbitrary Mesh\" (2001: the area-weighted sums, Gram-Schmidt and the handedness from the \
sign of B); the fallback axis is texstage's choice (docs/scene-format.md, \"Meshes\"), as \
the per-vertex tangents of a degenerate mapping have no direction";
