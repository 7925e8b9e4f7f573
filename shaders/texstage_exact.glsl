// texstage helper library, "exact" tier (docs/tiers.md, "exact"): the
// card's integer arithmetic, texture filtering and framebuffer, rule by
// rule as that section states them. The CPU reference implements the same
// rules apart (texstage-reference); the GPU test holds the two equal bit
// for bit, so nothing here may depend on how a driver evaluates floats:
//
// - the interpolants become integers once, through f32 multiplies and
//   adds that Vulkan rounds correctly ("Precision and Operation of SPIR-V
//   Instructions"), each one `precise` (SPIR-V NoContraction: no fused
//   multiply-add);
// - everything after is integer: values are ivec4 on the 1/255 scale
//   (x means x/255); divisions divide non-negative integers only;
// - texels are read with texelFetch and their integers recovered by
//   rounding; no texture(), no hardware filtering, no exp/log2.
//
// The generator defines, ahead of this file (texstage-shadergen exact.rs):
// TSX_LO and TSX_HI (every op's result is clamped to them: the card's
// range per stage, or the guard range [-4080, 4080] with clamp "final"),
// TSX_WB (bilinear weight bits, 1..8) and TSX_EB (bump matrix bits, 1..8).

// ---- Numbers

// Floor division by d > 0, dividing non-negative integers only:
// y >= 0 ? y / d : -((-y + d - 1) / d).
int tsx_fdiv(int y, int d) {
    return y >= 0 ? y / d : -((-y + d - 1) / d);
}
ivec3 tsx_fdiv(ivec3 y, int d) { return ivec3(tsx_fdiv(y.x, d), tsx_fdiv(y.y, d), tsx_fdiv(y.z, d)); }
ivec4 tsx_fdiv(ivec4 y, int d) { return ivec4(tsx_fdiv(y.xyz, d), tsx_fdiv(y.w, d)); }

// To nearest, ties up: fdiv(y + d / 2, d).
int tsx_rdiv(int y, int d) { return tsx_fdiv(y + d / 2, d); }
ivec3 tsx_rdiv(ivec3 y, int d) { return tsx_fdiv(y + d / 2, d); }
ivec4 tsx_rdiv(ivec4 y, int d) { return tsx_fdiv(y + d / 2, d); }

// The product of two values: rdiv(a·b, 255) (255 is odd: no ties).
ivec4 tsx_m(ivec4 a, ivec4 b) { return tsx_rdiv(a * b, 255); }

// NaN, from the bits (a driver may fold isnan() away).
bool tsx_isnan(float x) { return (floatBitsToUint(x) & 0x7fffffffu) > 0x7f800000u; }

// An integral f32 as an i32: NaN becomes 0, the rest is clamped to
// [lo, hi] (integers an f32 holds exactly) before the conversion.
int tsx_int(float f, int lo, int hi) {
    return tsx_isnan(f) ? 0 : int(clamp(f, float(lo), float(hi)));
}

// q(f, s, lo, hi) = clamp(floor(f·s + 0.5), lo, hi), the multiply and the
// add each rounded to f32 (no fused multiply-add); NaN becomes 0.
int tsx_q(float f, float s, int lo, int hi) {
    precise float p = f * s;
    precise float r = p + 0.5;
    return tsx_int(floor(r), lo, hi);
}
ivec4 tsx_q(vec4 f, float s, int lo, int hi) {
    return ivec4(tsx_q(f.x, s, lo, hi), tsx_q(f.y, s, lo, hi), tsx_q(f.z, s, lo, hi), tsx_q(f.w, s, lo, hi));
}

// ---- Inputs

// DIFFUSE and SPECULAR, every lane: q(c, 255, 0, 255).
ivec4 tsx_color_in(vec4 c) { return tsx_q(c, 255.0, 0, 255); }

// A D3DCOLOR's bytes from the unit floats k/255 the host writes
// (TFACTOR, CONSTANT, FOGCOLOR, BLENDFACTOR): k again (k/255·255 lies far
// closer to k than half a step).
ivec4 tsx_bytes(vec4 unit) {
    precise vec4 r = unit * 255.0 + 0.5;
    return ivec4(floor(r));
}

// A texel as fetched: an 8-bit texture's stored bytes (UNORM: k/255
// rounds back to k), a float-stored one's q(f, 255, -255, 255) per lane
// (signed and bump formats, stored as f16). One formula does both.
ivec4 tsx_texel(vec4 fetched) { return tsx_q(fetched, 255.0, -255, 255); }

// What an unbound texture reads where it is still sampled implicitly.
const ivec4 TSX_UNBOUND = ivec4(0, 0, 0, 255);

// ---- Coordinates

// The coordinate after the texture matrix, in Direct3D's row-vector order
// (the reference's `transformed`): column j is s = 0; s = s + tc[i]·M[4i+j]
// for i = 0..3 in order, each multiply and add rounded. r0..r3 are the
// matrix's rows, so column j of every row is lane j.
vec4 tsx_transform(vec4 tc, vec4 r0, vec4 r1, vec4 r2, vec4 r3) {
    precise vec4 s = vec4(0.0);
    s = s + tc.x * r0;
    s = s + tc.y * r1;
    s = s + tc.z * r2;
    s = s + tc.w * r3;
    return s;
}

// The texel-space position of a W×H level with 8 sub-texel bits:
// Xs = floor(u·(256·W)), Ys = floor(v·(256·H)), one rounded multiply
// each, the float clamped to [-2^30, 2^30] (NaN: 0) before it is an i32.
ivec2 tsx_position(vec2 uv, ivec2 size) {
    precise float x = uv.x * float(256 * size.x);
    precise float y = uv.y * float(256 * size.y);
    return ivec2(tsx_int(floor(x), -(1 << 30), 1 << 30), tsx_int(floor(y), -(1 << 30), 1 << 30));
}

// The bump offset a BUMPENVMAP(LUMINANCE) stage's filtered texel `bump`
// (du = r, dv = g, signed, on the 255 scale) adds to the next stage's
// (Xs, Ys), in 1/256 texel: m = (M00, M01, M10, M11) as floats, held as
// Mq = q(M, 2^eb, -2^(eb+1), 2^(eb+1)); `size` is the next stage's level
// 0. o = (M00q·du + M10q·dv)·W, (M01q·du + M11q·dv)·H, then
// rdiv(o·2^(8-eb), 255).
ivec2 tsx_bump_offset(ivec4 bump, vec4 m, ivec2 size) {
    int lim = 1 << (TSX_EB + 1);
    ivec4 mq = tsx_q(m, float(1 << TSX_EB), -lim, lim);
    ivec2 o = ivec2((mq.x * bump.r + mq.z * bump.g) * size.x, (mq.y * bump.r + mq.w * bump.g) * size.y);
    return ivec2(tsx_rdiv(o.x * (1 << (8 - TSX_EB)), 255), tsx_rdiv(o.y * (1 << (8 - TSX_EB)), 255));
}

// BUMPENVMAPLUMINANCE's factor k from the bump texel's L (lane b) and
// lum = (LSCALE, LOFFSET, 0, 0): LSq = q(LSCALE, 2^eb, -2^(eb+3), 2^(eb+3)),
// LOq = q(LOFFSET, 255, -2040, 2040),
// k = clamp(fdiv(L·LSq + 2^(eb-1), 2^eb) + LOq, 0, 255). Every lane of
// the next stage's texel t becomes m(t, k).
int tsx_luminance(ivec4 bump, vec4 lum) {
    int lim = 1 << (TSX_EB + 3);
    int lsq = tsx_q(lum.x, float(1 << TSX_EB), -lim, lim);
    int loq = tsx_q(lum.y, 255.0, -2040, 2040);
    return clamp(tsx_fdiv(bump.b * lsq + (1 << (TSX_EB - 1)), 1 << TSX_EB) + loq, 0, 255);
}

// ---- Addressing and filtering (level 0 only, with the MAG filter)

// D3DTADDRESS_* codes.
const int TSX_WRAP = 1;
const int TSX_MIRROR = 2;
const int TSX_CLAMP = 3;
const int TSX_BORDER = 4;
const int TSX_MIRRORONCE = 5;

// i mod n, floored (n > 0), dividing non-negative integers only.
int tsx_floor_mod(int i, int n) {
    return i >= 0 ? i % n : n - 1 - ((-i - 1) % n);
}

// The index an integer tap i reads on an axis of n texels. BORDER leaves
// i alone: a tap outside [0, n) on either axis reads the border colour.
int tsx_address(int i, int n, int mode) {
    if (mode == TSX_WRAP) {
        return tsx_floor_mod(i, n);
    }
    if (mode == TSX_MIRROR) {
        int j = tsx_floor_mod(i, 2 * n);
        return j < n ? j : 2 * n - 1 - j;
    }
    if (mode == TSX_MIRRORONCE) {
        return clamp(i < 0 ? -1 - i : i, 0, n - 1);
    }
    if (mode == TSX_BORDER) {
        return i;
    }
    return clamp(i, 0, n - 1);
}

// The addressed tap (ix, iy): the index each axis reads and whether it
// falls on the border.
ivec2 tsx_tap_index(ivec2 i, ivec2 size, ivec2 mode) {
    return ivec2(tsx_address(i.x, size.x, mode.x), tsx_address(i.y, size.y, mode.y));
}
bool tsx_on_border(ivec2 a, ivec2 size) {
    return any(lessThan(a, ivec2(0))) || any(greaterThanEqual(a, size));
}

// One tap of a 2D texture (the fetch itself stays inside the level).
ivec4 tsx_tap(sampler2D tex, ivec2 i, ivec2 size, ivec2 mode, ivec4 border) {
    ivec2 a = tsx_tap_index(i, size, mode);
    ivec4 t = tsx_texel(texelFetch(tex, clamp(a, ivec2(0), size - 1), 0));
    return tsx_on_border(a, size) ? border : t;
}
// One tap of cube face `face` (layer `face` of the six), CLAMP on both axes.
ivec4 tsx_tap(sampler2DArray tex, int face, ivec2 i, ivec2 size) {
    return tsx_texel(texelFetch(tex, ivec3(clamp(i, ivec2(0), size - 1), face), 0));
}

// The LINEAR weights of position xs: X = Xs - 128, the first tap X >> 8,
// w = (X & 255) >> (8 - wb).
ivec2 tsx_linear_base(ivec2 xs) { return (xs - 128) >> 8; }
ivec2 tsx_linear_weights(ivec2 xs) { return ((xs - 128) & 255) >> (8 - TSX_WB); }

// (T00·(F-wx)·(F-wy) + T10·wx·(F-wy) + T01·(F-wx)·wy + T11·wx·wy
//  + 2^(2wb-1)) >> 2wb, F = 2^wb, per lane (arithmetic shift: floor).
ivec4 tsx_bilinear(ivec4 t00, ivec4 t10, ivec4 t01, ivec4 t11, ivec2 w) {
    int f = 1 << TSX_WB;
    return (t00 * ((f - w.x) * (f - w.y)) + t10 * (w.x * (f - w.y)) + t01 * ((f - w.x) * w.y)
            + t11 * (w.x * w.y) + (1 << (2 * TSX_WB - 1))) >> (2 * TSX_WB);
}

// POINT: the texel (Xs >> 8, Ys >> 8).
ivec4 tsx_point(sampler2D tex, ivec2 xs, ivec2 size, ivec2 mode, ivec4 border) {
    return tsx_tap(tex, xs >> 8, size, mode, border);
}
ivec4 tsx_point(sampler2DArray tex, int face, ivec2 xs, ivec2 size) {
    return tsx_tap(tex, face, xs >> 8, size);
}

// LINEAR: the four taps from (X >> 8, Y >> 8), T10 at (x0 + 1, y0).
ivec4 tsx_linear(sampler2D tex, ivec2 xs, ivec2 size, ivec2 mode, ivec4 border) {
    ivec2 i = tsx_linear_base(xs);
    return tsx_bilinear(tsx_tap(tex, i, size, mode, border), tsx_tap(tex, i + ivec2(1, 0), size, mode, border),
                        tsx_tap(tex, i + ivec2(0, 1), size, mode, border),
                        tsx_tap(tex, i + ivec2(1, 1), size, mode, border), tsx_linear_weights(xs));
}
ivec4 tsx_linear(sampler2DArray tex, int face, ivec2 xs, ivec2 size) {
    ivec2 i = tsx_linear_base(xs);
    return tsx_bilinear(tsx_tap(tex, face, i, size), tsx_tap(tex, face, i + ivec2(1, 0), size),
                        tsx_tap(tex, face, i + ivec2(0, 1), size), tsx_tap(tex, face, i + ivec2(1, 1), size),
                        tsx_linear_weights(xs));
}

// ---- Cube maps

// The face the direction selects and its integer position (face, Xs, Ys)
// on a face of n×n texels. The face and (sc, tc, ma = |r_A|) are the
// Vulkan table ("Cube Map Face Selection"; x before y before z on ties),
// as the reference's face selection orders its tests. ma zero, NaN or not
// a normal float: face +X, both positions at the face's centre (128·n).
// Otherwise E = the exponent of ma, P = 2^(14-E) (E held to [-112, 127]),
// MA = ma·P, S = floor(sc·P), T = floor(tc·P) (exact: scaling by a power
// of two) clamped to [-MA, MA]; with A = (S + MA)·n,
// Xs = (A / MA)·128 + ((A % MA)·128) / MA, Ys likewise from T.
//
// The doc gives no rule for an sc or tc that is NaN while ma is normal
// (a direction with one NaN component): it becomes 0 here, as q makes NaN
// 0, i.e. the face's centre on that axis. Below 2^-112 MA leaves
// [2^14, 2^15) (at least 1 for a normal ma: 2^-126 * 2^126); the
// position is coarser there, as the reference computes it.
ivec3 tsx_cube_position(vec3 dir, int n) {
    float rx = dir.x;
    float ry = dir.y;
    float rz = dir.z;
    float ax = abs(rx);
    float ay = abs(ry);
    float az = abs(rz);
    int face;
    float sc;
    float tc;
    float ma;
    if (ax >= ay && ax >= az) {
        if (rx >= 0.0) {
            face = 0; sc = -rz; tc = -ry; ma = rx;
        } else {
            face = 1; sc = rz; tc = -ry; ma = -rx;
        }
    } else if (ay >= az) {
        if (ry >= 0.0) {
            face = 2; sc = rx; tc = rz; ma = ry;
        } else {
            face = 3; sc = rx; tc = -rz; ma = -ry;
        }
    } else if (rz >= 0.0) {
        face = 4; sc = rx; tc = -ry; ma = rz;
    } else {
        face = 5; sc = -rx; tc = -ry; ma = -rz;
    }
    uint biased = (floatBitsToUint(ma) >> 23) & 0xffu;
    if (biased == 0u || biased == 255u) {
        return ivec3(0, 128 * n, 128 * n);
    }
    int e = clamp(int(biased) - 127, -112, 127);
    // 2^(14 - e): a normal float for every e in [-112, 127].
    float p = uintBitsToFloat(uint(127 + 14 - e) << 23);
    precise float map = ma * p;
    precise float scp = sc * p;
    precise float tcp = tc * p;
    int big = 1 << 30;
    int m = max(tsx_int(map, -big, big), 1);
    int s = clamp(tsx_int(floor(scp), -big, big), -m, m);
    int t = clamp(tsx_int(floor(tcp), -big, big), -m, m);
    int a = (s + m) * n;
    int b = (t + m) * n;
    return ivec3(face, (a / m) * 128 + ((a % m) * 128) / m, (b / m) * 128 + ((b % m) * 128) / m);
}

// ---- The ops. a0, a1, a2 are the arguments after the modifiers, alpha
// the raw register's alpha where a BLEND op names one; every result is
// clamped to [TSX_LO, TSX_HI]. The colour combiner keeps .rgb of the
// result and the alpha combiner .a.

ivec4 tsx_card(ivec4 x) { return clamp(x, ivec4(TSX_LO), ivec4(TSX_HI)); }

// COMPLEMENT: 255 - x (then ALPHAREPLICATE, by the caller).
ivec4 tsx_complement(ivec4 x) { return 255 - x; }

ivec4 tsx_selectarg1(ivec4 a1) { return tsx_card(a1); }
ivec4 tsx_selectarg2(ivec4 a2) { return tsx_card(a2); }
ivec4 tsx_modulate(ivec4 a1, ivec4 a2) { return tsx_card(tsx_m(a1, a2)); }
ivec4 tsx_modulate2x(ivec4 a1, ivec4 a2) { return tsx_card(2 * tsx_m(a1, a2)); }
ivec4 tsx_modulate4x(ivec4 a1, ivec4 a2) { return tsx_card(4 * tsx_m(a1, a2)); }
ivec4 tsx_add(ivec4 a1, ivec4 a2) { return tsx_card(a1 + a2); }
// The bias is 0x80.
ivec4 tsx_addsigned(ivec4 a1, ivec4 a2) { return tsx_card(a1 + a2 - 128); }
ivec4 tsx_addsigned2x(ivec4 a1, ivec4 a2) { return tsx_card(2 * (a1 + a2 - 128)); }
ivec4 tsx_subtract(ivec4 a1, ivec4 a2) { return tsx_card(a1 - a2); }
ivec4 tsx_addsmooth(ivec4 a1, ivec4 a2) { return tsx_card(a1 + tsx_m(a2, 255 - a1)); }
// BLENDDIFFUSE/TEXTURE/FACTOR/CURRENTALPHA.
ivec4 tsx_blend(ivec4 a1, ivec4 a2, int alpha) {
    return tsx_card(tsx_rdiv(a1 * alpha + a2 * (255 - alpha), 255));
}
ivec4 tsx_blendpm(ivec4 a1, ivec4 a2, int alpha) { return tsx_card(a1 + tsx_m(a2, ivec4(255 - alpha))); }
ivec4 tsx_modulatealpha_addcolor(ivec4 a1, ivec4 a2) { return tsx_card(a1 + tsx_m(ivec4(a1.a), a2)); }
ivec4 tsx_modulatecolor_addalpha(ivec4 a1, ivec4 a2) { return tsx_card(tsx_m(a1, a2) + a1.a); }
ivec4 tsx_modulateinvalpha_addcolor(ivec4 a1, ivec4 a2) {
    return tsx_card(a1 + tsx_m(ivec4(255 - a1.a), a2));
}
ivec4 tsx_modulateinvcolor_addalpha(ivec4 a1, ivec4 a2) { return tsx_card(tsx_m(255 - a1, a2) + a1.a); }
// rdiv(Σ_rgb (2·c(a1) - 255)·(2·c(a2) - 255), 255) on all four lanes,
// c = clamp to [0, 255] (EXPAND_NORMAL reads max(0, x)).
ivec4 tsx_dotproduct3(ivec4 a1, ivec4 a2) {
    ivec3 x = 2 * clamp(a1.rgb, 0, 255) - 255;
    ivec3 y = 2 * clamp(a2.rgb, 0, 255) - 255;
    return tsx_card(ivec4(tsx_rdiv(x.r * y.r + x.g * y.g + x.b * y.b, 255)));
}
ivec4 tsx_multiplyadd(ivec4 a0, ivec4 a1, ivec4 a2) { return tsx_card(a0 + tsx_m(a1, a2)); }
ivec4 tsx_lerp(ivec4 a0, ivec4 a1, ivec4 a2) { return tsx_card(tsx_rdiv(a0 * a1 + (255 - a0) * a2, 255)); }

// CURRENT where it leaves the cascade: [0, 255].
ivec4 tsx_output(ivec4 x) { return clamp(x, 0, 255); }

// ---- After the cascade

// D3DRS_SPECULARENABLE: rgb + specular.rgb, clamped to [0, 255].
ivec3 tsx_specular_add(ivec3 c, ivec4 specular) { return clamp(c + specular.rgb, 0, 255); }

// Vertex fog, factor f = the specular alpha (0..255), fog colour as bytes:
// rdiv(rgb·f + fog.rgb·(255 - f), 255).
ivec3 tsx_fog(ivec3 c, ivec3 fog, int f) { return tsx_rdiv(c * f + fog * (255 - f), 255); }

// ceil(255·x) of an f32 x as f64 computes it (exactly: 255·x needs 32
// mantissa bits): 255·x = 256·x - x, the rounded difference s and its
// exact error (Knuth's TwoSum), each step `precise`; the error is at most
// half an ulp of s, so it decides only when s is an integer. x is held to
// [-4096, 4096] first (a key bound beyond it compares with every texel as
// the bound does; NaN: 0).
int tsx_ceil255(float x) {
    float h = tsx_isnan(x) ? 0.0 : clamp(x, -4096.0, 4096.0);
    precise float a = 256.0 * h;
    precise float s = a - h;
    precise float bb = s - a;
    precise float err = (a - (s - bb)) + (-h - bb);
    float c = ceil(s);
    return int(c) + ((c == s && err > 0.0) ? 1 : 0);
}
ivec4 tsx_ceil255(vec4 x) {
    return ivec4(tsx_ceil255(x.x), tsx_ceil255(x.y), tsx_ceil255(x.z), tsx_ceil255(x.w));
}

// The source colour key: stage 0's filtered texel t is keyed when
// ceil(255·low) <= t < ceil(255·high) in every channel.
bool tsx_color_keyed(ivec4 t, vec4 low, vec4 high) {
    return all(greaterThanEqual(t, tsx_ceil255(low))) && all(lessThan(t, tsx_ceil255(high)));
}

// ---- The framebuffer

// A b-bit channel's level L read as an 8-bit value: e(L) = rdiv(L·255,
// 2^b - 1) (b = 8: L); a channel the format lacks (b = 0) reads 255.
int tsx_level_byte(int level, int b) {
    if (b == 0) {
        return 255;
    }
    return b == 8 ? level : tsx_rdiv(level * 255, (1 << b) - 1);
}
ivec4 tsx_target_bytes(uvec4 levels, ivec4 bits) {
    ivec4 l = ivec4(levels);
    return ivec4(tsx_level_byte(l.r, bits.r), tsx_level_byte(l.g, bits.g), tsx_level_byte(l.b, bits.b),
                 tsx_level_byte(l.a, bits.a));
}

// D3DBLEND_* codes (BOTHSRCALPHA and BOTHINVSRCALPHA are resolved by the
// generator into their two factors).
const int TSX_ZERO = 1;
const int TSX_ONE = 2;
const int TSX_SRCCOLOR = 3;
const int TSX_INVSRCCOLOR = 4;
const int TSX_SRCALPHA = 5;
const int TSX_INVSRCALPHA = 6;
const int TSX_DESTALPHA = 7;
const int TSX_INVDESTALPHA = 8;
const int TSX_DESTCOLOR = 9;
const int TSX_INVDESTCOLOR = 10;
const int TSX_SRCALPHASAT = 11;
const int TSX_BLENDFACTOR = 14;
const int TSX_INVBLENDFACTOR = 15;

// A blend factor in 0..255 per channel for source s and destination d
// (both 0..255), `bf` the D3DRS_BLENDFACTOR bytes.
ivec4 tsx_blend_factor(int code, ivec4 s, ivec4 d, ivec4 bf) {
    switch (code) {
    case TSX_ZERO: return ivec4(0);
    case TSX_ONE: return ivec4(255);
    case TSX_SRCCOLOR: return s;
    case TSX_INVSRCCOLOR: return 255 - s;
    case TSX_SRCALPHA: return ivec4(s.a);
    case TSX_INVSRCALPHA: return ivec4(255 - s.a);
    case TSX_DESTALPHA: return ivec4(d.a);
    case TSX_INVDESTALPHA: return ivec4(255 - d.a);
    case TSX_DESTCOLOR: return d;
    case TSX_INVDESTCOLOR: return 255 - d;
    case TSX_SRCALPHASAT: return ivec4(ivec3(min(s.a, 255 - d.a)), 255);
    case TSX_BLENDFACTOR: return bf;
    case TSX_INVBLENDFACTOR: return 255 - bf;
    }
    return ivec4(0);
}

// D3DBLENDOP_* codes.
const int TSX_OP_ADD = 1;
const int TSX_OP_SUBTRACT = 2;
const int TSX_OP_REVSUBTRACT = 3;
const int TSX_OP_MIN = 4;
const int TSX_OP_MAX = 5;

// The blend of source s and destination d: ADD rdiv(s·fs + d·fd, 255),
// SUBTRACT rdiv(s·fs - d·fd, 255), REVSUBTRACT rdiv(d·fd - s·fs, 255),
// MIN/MAX of s and d; clamped to [0, 255].
ivec4 tsx_blend_pixel(ivec4 s, ivec4 d, int src, int dst, int op, ivec4 bf) {
    ivec4 fs = tsx_blend_factor(src, s, d, bf);
    ivec4 fd = tsx_blend_factor(dst, s, d, bf);
    ivec4 v;
    switch (op) {
    case TSX_OP_SUBTRACT: v = tsx_rdiv(s * fs - d * fd, 255); break;
    case TSX_OP_REVSUBTRACT: v = tsx_rdiv(d * fd - s * fs, 255); break;
    case TSX_OP_MIN: v = min(s, d); break;
    case TSX_OP_MAX: v = max(s, d); break;
    default: v = tsx_rdiv(s * fs + d * fd, 255); break;
    }
    return clamp(v, 0, 255);
}

// The level v (0..255) is stored as in b bits: b = 8 keeps v, b = 0
// stores nothing (0, ignored by the host), else the high b bits,
// v >> (8 - b), as a card without dither wrote them (MAME's Voodoo
// renderer, its APPLY_DITHER macro: r >>= 3; g >>= 2; b >>= 3).
int tsx_store(int v, int b) {
    if (b == 0) {
        return 0;
    }
    return b >= 8 ? v : v >> (8 - b);
}

// The dithered level of v in b < 8 bits with the pattern's entry m of a
// side-s matrix: min(fdiv(v·(2^b-1)·2s² + 255·(2m+1), 255·2s²), 2^b - 1)
// (every operand non-negative).
int tsx_store_dithered(int v, int b, int m, int s) {
    if (b == 0) {
        return 0;
    }
    if (b >= 8) {
        return v;
    }
    int levels = (1 << b) - 1;
    int den = 2 * s * s;
    return min((v * levels * den + 255 * (2 * m + 1)) / (255 * den), levels);
}
