// texstage helper library, "fast" tier: float combiner maths.
//
// The generator includes this file and calls one function per Direct3D
// texture op. Formulas are those documented for Direct3D 9 and restated in
// docs/sources.md section b; clamping happens
// inside each op, never on arguments (docs/sources.md d.6).
//
// Every function works on four lanes; the colour combiner keeps .rgb of the
// result and the alpha combiner keeps .a, which is the per-lane formula in
// both cases (the ops that read arg1.a read the alpha lane itself there).

vec4 ts_sat(vec4 x) { return clamp(x, 0.0, 1.0); }

vec4 ts_selectarg1(vec4 a1) { return a1; }
vec4 ts_selectarg2(vec4 a2) { return a2; }
vec4 ts_modulate(vec4 a1, vec4 a2) { return ts_sat(a1 * a2); }
vec4 ts_modulate2x(vec4 a1, vec4 a2) { return ts_sat(2.0 * a1 * a2); }
vec4 ts_modulate4x(vec4 a1, vec4 a2) { return ts_sat(4.0 * a1 * a2); }
vec4 ts_add(vec4 a1, vec4 a2) { return ts_sat(a1 + a2); }
// ADDSIGNED biases the sum once.
vec4 ts_addsigned(vec4 a1, vec4 a2) { return ts_sat(a1 + a2 - 0.5); }
// ADDSIGNED2X doubles after the bias.
vec4 ts_addsigned2x(vec4 a1, vec4 a2) { return ts_sat(2.0 * (a1 + a2 - 0.5)); }
vec4 ts_subtract(vec4 a1, vec4 a2) { return ts_sat(a1 - a2); }
vec4 ts_addsmooth(vec4 a1, vec4 a2) { return ts_sat(a1 + a2 * (1.0 - a1)); }
// BLEND*ALPHA: not clamped.
vec4 ts_blend(vec4 a1, vec4 a2, float alpha) { return a1 * alpha + a2 * (1.0 - alpha); }
vec4 ts_blendpm(vec4 a1, vec4 a2, float alpha) { return ts_sat(a1 + a2 * (1.0 - alpha)); }
vec4 ts_modulatealpha_addcolor(vec4 a1, vec4 a2) { return ts_sat(a1 + a1.a * a2); }
vec4 ts_modulatecolor_addalpha(vec4 a1, vec4 a2) { return ts_sat(a1 * a2 + a1.a); }
vec4 ts_modulateinvalpha_addcolor(vec4 a1, vec4 a2) { return ts_sat(a1 + (1.0 - a1.a) * a2); }
vec4 ts_modulateinvcolor_addalpha(vec4 a1, vec4 a2) { return ts_sat((1.0 - a1) * a2 + a1.a); }
// DOTPRODUCT3: both inputs expanded as signed, scaled by 4, clamped, broadcast.
vec4 ts_dotproduct3(vec4 a1, vec4 a2) {
    return vec4(clamp(4.0 * dot(a1.rgb - 0.5, a2.rgb - 0.5), 0.0, 1.0));
}
vec4 ts_multiplyadd(vec4 a0, vec4 a1, vec4 a2) { return ts_sat(a1 * a2 + a0); }
// LERP: arg0 is the interpolant; not clamped.
vec4 ts_lerp(vec4 a0, vec4 a1, vec4 a2) { return a0 * a1 + (1.0 - a0) * a2; }

// ---- Coordinates at the extremes (docs/extremes.md). The reference
// (texstage-reference's texture.rs, cube.rs, evaluate.rs) states the same
// rules on its side.
const float TS_FLT_MIN = 1.17549435e-38;

// The projective divide: a divisor that is zero or not a normal float
// (Vulkan lets a driver flush denormals, SPIR-V "DenormFlushToZero")
// gives the coordinate (0, 0), as does a NaN or infinite quotient below.
vec2 ts_project(vec2 c, float w) {
    return abs(w) < TS_FLT_MIN ? vec2(0.0) : c / w;
}

// A 2D coordinate after the divide and the bump offset: NaN, +-Inf and
// denormals read 0, and each component is clamped to [-2048, 2048], the
// repeat range texstage defines (a card's D3DCAPS9.MaxTextureRepeat: past
// it a card's result was undefined), so the driver's sampler never scales
// a coordinate its fixed-point texel position cannot hold (lavapipe's
// left the reference at 1e7). The generator samples with textureGrad and
// the derivatives of the unclamped coordinate, so the level of detail
// does not see the clamp.
vec2 ts_coord(vec2 c) {
    bvec2 zero = bvec2(isnan(c.x) || isinf(c.x) || abs(c.x) < TS_FLT_MIN,
                       isnan(c.y) || isinf(c.y) || abs(c.y) < TS_FLT_MIN);
    return clamp(mix(c, vec2(0.0), zero), vec2(-2048.0), vec2(2048.0));
}

// A cube direction: a NaN or infinite component, or a major axis that is
// zero or not a normal float, reads as +X (the face's centre); denormal
// components read 0; a major axis beyond 2^64 or below 2^-64 is scaled by
// 2^-64 or 2^64 (exact: the direction, its face and (s, t) unchanged) so
// the driver's face arithmetic neither overflows nor flushes.
// Whether a cube direction samples as it is: finite, no denormal
// component, its major axis within 2^-64..2^64 (ts_cube_dir leaves such a
// d unchanged).
bool ts_cube_ok(vec3 d) {
    if (any(isnan(d)) || any(isinf(d))) return false;
    vec3 a = abs(d);
    for (int i = 0; i < 3; i++) {
        if (a[i] < TS_FLT_MIN && a[i] != 0.0) return false;
    }
    float ma = max(max(a.x, a.y), a.z);
    return ma >= 5.421011e-20 && ma <= 1.8446744e19;
}

vec3 ts_cube_dir(vec3 d) {
    if (any(isnan(d)) || any(isinf(d))) return vec3(1.0, 0.0, 0.0);
    d = mix(d, vec3(0.0), lessThan(abs(d), vec3(TS_FLT_MIN)));
    float ma = max(max(abs(d.x), abs(d.y)), abs(d.z));
    if (ma < TS_FLT_MIN) return vec3(1.0, 0.0, 0.0);
    if (ma > 1.8446744e19) d *= 5.421011e-20;
    if (ma < 5.421011e-20) d *= 1.8446744e19;
    return d;
}

// A bump texel's du, dv: R and G as sampled. Bump textures are decoded to
// signed values at load (RGBA16F, V8U8-style SNORM: -128 and -127 both -1),
// so the sampler has already filtered the signed values.
vec2 ts_bump_dudv(vec4 t) { return t.rg; }
// u' = u + M00 du + M10 dv, v' = v + M01 du + M11 dv; m = (M00, M01, M10, M11).
vec2 ts_bump_offset(vec4 bump_texel, vec4 m) {
    vec2 d = ts_bump_dudv(bump_texel);
    return vec2(m.x * d.x + m.z * d.y, m.y * d.x + m.w * d.y);
}
// Luminance factor: sat(L * LSCALE + LOFFSET), L = the bump texel's third channel.
float ts_bump_luminance(vec4 bump_texel, vec4 lum) {
    return clamp(bump_texel.b * lum.x + lum.y, 0.0, 1.0);
}

// ---- After the cascade (docs/sources.md d.15): specular add, fog,
// alpha test, in that order. Blending and the colour write mask are
// pipeline state, not shader code.

// NaN-safe saturate: NaN -> 0, like the NaN-safe nmin/nmax DXVK uses for
// the fog factor (docs/sources.md b.10, "Where clamping happens").
float ts_nsat(float x) {
    float y = x > 0.0 ? x : 0.0;
    return y < 1.0 ? y : 1.0;
}

// D3DRS_SPECULARENABLE: rgb += specular.rgb, alpha untouched; unclamped
// (the UNORM render target clamps).
vec3 ts_specular_add(vec3 c, vec4 specular) { return c + specular.rgb; }

// Fog factors; p = (FOGSTART, FOGEND, 1 / (FOGEND - FOGSTART), FOGDENSITY),
// z = the pixel's depth in 0..1. Each factor is clamped to [0, 1].
float ts_fog_linear(float z, vec4 p) { return ts_nsat((p.y - z) * p.z); }
float ts_fog_exp(float z, vec4 p) { return ts_nsat(exp(-p.w * z)); }
float ts_fog_exp2(float z, vec4 p) {
    float d = p.w * z;
    return ts_nsat(exp(-(d * d)));
}
// Vertex fog with FOGVERTEXMODE NONE: the factor is the specular alpha.
float ts_fog_vertex(vec4 specular) { return ts_nsat(specular.a); }
// rgb = f * rgb + (1 - f) * FOGCOLOR.rgb; the caller keeps alpha.
vec3 ts_fog(vec3 c, vec3 fog_color, float f) { return f * c + (1.0 - f) * fog_color; }

// Alpha test with 8-bit precision emulation (as DXVK does): the alpha,
// saturated, in 1/255 steps rounded to nearest, compared with ALPHAREF.
float ts_alpha8(float a) { return floor(ts_nsat(a) * 255.0 + 0.5); }
bool ts_alpha_never(float a, float r) { return false; }
bool ts_alpha_less(float a, float r) { return a < r; }
bool ts_alpha_equal(float a, float r) { return a == r; }
bool ts_alpha_lessequal(float a, float r) { return a <= r; }
bool ts_alpha_greater(float a, float r) { return a > r; }
bool ts_alpha_notequal(float a, float r) { return a != r; }
bool ts_alpha_greaterequal(float a, float r) { return a >= r; }

// ---- The card's ordered dither (docs/render-state.md, "Dither"), last,
// before Vulkan's fixed-function blend: each channel of c, clamped to
// [0, 1], becomes the level floor(c * levels + (m + 0.5) / cells) of its
// 2^n - 1 `levels`, where m is the pattern's entry at this pixel and
// cells = side * side; returned as level / levels, which the target
// stores exactly.
vec3 ts_dither(vec3 c, vec3 levels, int m, int cells) {
    float t = (float(m) + 0.5) / float(cells);
    return clamp(floor(clamp(c, 0.0, 1.0) * levels + t), vec3(0.0), levels) / levels;
}
