//! The exact tier's ubershader fragment stage: the exact generator
//! (`exact_gen.rs`'s `stage`, `post_cascade`, `framebuffer` and
//! `exact_sample.rs`'s `sample`) as an interpreter over the block's key,
//! calling `shaders/texstage_exact.glsl` as that code does. The card's
//! precision (`TSX_LO`, `TSX_HI`, `TSX_WB`, `TSX_EB`), each slot's sampler
//! state (filter, address modes, border) and the framebuffer (bits,
//! blend, dither) are in the block; the library reads its `#define`s only
//! in expressions, so they name block members here.
//!
//! The structure is the float tiers' (`fragment.rs`): every slot samples
//! in order, then a loop over the key's stages combines. Everything after
//! the interpolants is integer or `precise` float, so the order of
//! evaluation cannot part the two kinds.

use std::fmt::Write as _;

use super::layout::{self, SLOTS};
use super::vertex::{coord_location, COLOUR_VARYINGS};
use super::UberKey;
use crate::interface::PREVIOUS_TARGET_BINDING;
use texstage_model::post_cascade::CompareFunc;

pub(super) fn generate(key: &UberKey) -> String {
    let mut fs = String::new();
    let _ = writeln!(
        fs,
        "#version 450\n#extension GL_GOOGLE_include_directive : require"
    );
    let _ = writeln!(fs, "// texstage ubershader, fragment stage\n// key: {key}");
    fs.push_str(&layout::glsl_block());
    // exact.rs's defines, from the block.
    let _ = writeln!(
        fs,
        "#define TSX_LO (u.exact.x)\n#define TSX_HI (u.exact.y)\n#define TSX_WB (u.exact.z)\n#define TSX_EB (u.exact.w)"
    );
    let _ = writeln!(fs, "#include \"{}\"\n", key.helper_library());
    for (name, loc, flat) in COLOUR_VARYINGS {
        let flat = if flat { "flat " } else { "" };
        let _ = writeln!(fs, "layout(location = {loc}) {flat}in vec4 {name};");
    }
    for k in 0..SLOTS {
        let _ = writeln!(fs, "layout(location = {}) in vec4 v_stc{k};", coord_location(k));
    }
    for k in 0..SLOTS as u8 {
        let _ = writeln!(
            fs,
            "layout(set = 0, binding = {}) uniform sampler2D ts_tex2d{k};",
            layout::flat_binding(k)
        );
    }
    for k in 0..SLOTS as u8 {
        let _ = writeln!(
            fs,
            "layout(set = 0, binding = {}) uniform sampler2DArray ts_texcube{k}; // a cube's six faces",
            layout::cube_binding(k)
        );
    }
    let _ = writeln!(
        fs,
        "layout(set = 0, binding = {PREVIOUS_TARGET_BINDING}) uniform usampler2D ts_target; // the previous pass's levels"
    );
    let _ = writeln!(fs, "layout(location = 0) out uvec4 o_levels;");
    let _ = write!(
        fs,
        r#"
// The registers, as integers (x meaning x/255); as fragment.rs's.
ivec4 ts_texel[{SLOTS}];
ivec4 r_diffuse;
ivec4 r_specular;
ivec4 r_tfactor;
ivec4 cur;
ivec4 tmp;
ivec4 ts_read_cur;
ivec4 ts_t;
ivec4 ts_prev_t;

ivec4 tsu_source(int source, int k) {{
    switch (source) {{
    case 0: return r_diffuse;
    case 1: return ts_read_cur;
    case 2: return ts_t;
    case 3: return r_tfactor;
    case 4: return r_specular;
    case 5: return tmp;
    default: return tsx_bytes(u.constant[k]);
    }}
}}

// An argument: its source, then COMPLEMENT (255 - x), then ALPHAREPLICATE.
ivec4 tsu_arg(int arg, int k) {{
    ivec4 e = tsu_source(arg & 15, k);
    if ((arg & 16) != 0) e = tsx_complement(e);
    if ((arg & 32) != 0) e = e.aaaa;
    return e;
}}

ivec4 tsu_combine(int op, ivec4 args, int k) {{
    ivec4 a0 = tsu_arg(args.x, k);
    ivec4 a1 = tsu_arg(args.y, k);
    ivec4 a2 = tsu_arg(args.z, k);
    switch (op) {{
"#
    );
    for (op, call) in layout::op_calls("tsx_", "r_diffuse", "r_tfactor") {
        let _ = writeln!(fs, "    case {}: return {call}; // {}", op.code(), op.d3d_name());
    }
    let _ = write!(
        fs,
        r#"    default: return a1;
    }}
}}

// Phase 1: slot k's texel (exact_sample.rs): the set as interpolated, its
// texture matrix here in precise f32, the texel-space position, the bump
// offset, POINT or LINEAR over texelFetch taps (a cube face's position,
// the face clamped), the luminance last; then the colour key's test.
void tsu_sample(int k, sampler2D tex2d, sampler2DArray texcube, vec4 stc) {{
    ivec4 ops = u.stage_ops[k];
    ivec4 tex = u.stage_tex[k];
    ivec4 smp = u.stage_sampler[k];
    if (tex.x == {tex_unbound}) {{
        ts_t = TSX_UNBOUND; // unbound texture
    }} else if (tex.x == {tex_flat} || tex.x == {tex_cube}) {{
        vec4 tc = stc;
        if ((tex.y & {fragment_matrix}) != 0) {{
            tc = tsx_transform(stc, u.texmatrix[4 * k], u.texmatrix[4 * k + 1], u.texmatrix[4 * k + 2], u.texmatrix[4 * k + 3]);
        }}
        if (tex.x == {tex_cube}) {{
            vec3 dir = tex.z == 1 ? vec3(tc.x, 0.0, 0.0) : (tex.z == 2 ? vec3(tc.xy, 0.0) : tc.xyz);
            ivec2 size = textureSize(texcube, 0).xy;
            ivec3 pos = tsx_cube_position(dir, size.x); // face, Xs, Ys
            // A cube stage keeps its direction: a bump offset does not apply.
            if (smp.x != 0) {{
                ts_t = tsx_linear(texcube, pos.x, pos.yz, size);
            }} else {{
                ts_t = tsx_point(texcube, pos.x, pos.yz, size);
            }}
        }} else {{
            vec2 uv = tex.z == 1 ? vec2(tc.x, 0.0) : tc.xy;
            ivec2 size = textureSize(tex2d, 0);
            ivec2 xs = tsx_position(uv, size);
            if (tex.w != 0) xs += tsx_bump_offset(ts_prev_t, u.bumpenvmat[k], size);
            if (smp.x != 0) {{
                ts_t = tsx_linear(tex2d, xs, size, smp.yz, u.stage_border[k]);
            }} else {{
                ts_t = tsx_point(tex2d, xs, size, smp.yz, u.stage_border[k]);
            }}
        }}
        if (tex.w == 2) ts_t = tsx_m(ts_t, ivec4(tsx_luminance(ts_prev_t, u.bumpenvlum[k])));
    }}
    if ((ops.z & {color_key}) != 0) {{
        if (tsx_color_keyed(ts_t, u.colorkey_low, u.colorkey_high)) discard; // source colour key
    }}
    ts_texel[k] = ts_t;
    ts_prev_t = ts_t;
}}

{combine_stage}
void main() {{
    bool flat_colours = (u.frame.w & {flat}) != 0;
    r_diffuse = tsx_color_in(flat_colours ? v_diffuse_flat : v_diffuse);
    r_specular = tsx_color_in(flat_colours ? v_specular_flat : v_specular);
    r_tfactor = tsx_bytes(u.tfactor);
    // CURRENT starts as the diffuse colour, TEMP at (0, 0, 0, 0).
    cur = r_diffuse;
    tmp = ivec4(0);
    ts_read_cur = cur;
    ts_t = ivec4(0);
    ts_prev_t = ivec4(0);
    int stages = u.frame.x;
"#,
        tex_unbound = layout::TEX_UNBOUND,
        tex_flat = layout::TEX_FLAT,
        tex_cube = layout::TEX_CUBE,
        fragment_matrix = layout::COORD_FRAGMENT_MATRIX,
        color_key = layout::FLAG_COLOR_KEY,
        combine_stage = super::combine_stage::glsl("ivec4", "tsx_m(cur, ts_t)"),
        flat = layout::FRAME_FLAT,
    );
    for k in 0..SLOTS {
        let _ = writeln!(
            fs,
            "    if (stages > {k}) tsu_sample({k}, ts_tex2d{k}, ts_texcube{k}, v_stc{k});"
        );
    }
    let _ = writeln!(fs, "    for (int k = 0; k < stages; k++) tsu_combine_stage(k);");
    let _ = write!(
        fs,
        r#"    // CURRENT leaves the cascade clamped to [0, 255]; then the
    // post-cascade in Direct3D's order, in integers.
    cur = tsx_output(cur);
    if ((u.frame.w & {specular}) != 0) cur.rgb = tsx_specular_add(cur.rgb, r_specular);
    if (u.frame.y == 1) cur.rgb = tsx_fog(cur.rgb, tsx_bytes(u.fogcolor).rgb, r_specular.a); // vertex fog
    int r = int(u.alpharef.x);
    bool fails;
    switch (u.frame.z) {{
"#,
        specular = layout::FRAME_SPECULAR,
    );
    for &func in CompareFunc::ALL {
        let fails = match func {
            CompareFunc::Never => "true",
            CompareFunc::Less => "cur.a >= r",
            CompareFunc::Equal => "cur.a != r",
            CompareFunc::LessEqual => "cur.a > r",
            CompareFunc::Greater => "cur.a <= r",
            CompareFunc::NotEqual => "cur.a == r",
            CompareFunc::GreaterEqual => "cur.a < r",
            CompareFunc::Always => continue,
        };
        let _ = writeln!(
            fs,
            "    case {}: fails = {fails}; break; // {}",
            func.code(),
            func.d3d_name()
        );
    }
    let _ = write!(
        fs,
        r#"    default: fails = false; break;
    }}
    if (fails) discard; // D3DRS_ALPHAFUNC
    // The framebuffer (exact_gen.rs's `framebuffer`): the blend against
    // the previous pass's levels read as bytes, the dither, the levels.
    ivec4 tsx_bits = u.fb_bits;
    ivec4 px = cur;
    if (u.fb_blend.x != 0) {{
        ivec4 dst = tsx_target_bytes(texelFetch(ts_target, ivec2(gl_FragCoord.xy), 0), tsx_bits);
        px = tsx_blend_pixel(px, dst, u.fb_blend.y, u.fb_blend.z, u.fb_blend.w, tsx_bytes(u.blendfactor));
    }}
    int side = u.dither.x;
    if (side != 0) {{
        ivec2 ts_px = ivec2(floor(gl_FragCoord.xy)) % side;
        int i = ts_px.y * side + ts_px.x;
        int ts_m = u.dither_matrix[i / 4][i % 4];
        // Alpha is never dithered.
        o_levels = uvec4(ivec4(tsx_store_dithered(px.r, tsx_bits.r, ts_m, side), tsx_store_dithered(px.g, tsx_bits.g, ts_m, side), tsx_store_dithered(px.b, tsx_bits.b, ts_m, side), tsx_store(px.a, tsx_bits.a)));
    }} else {{
        o_levels = uvec4(ivec4(tsx_store(px.r, tsx_bits.r), tsx_store(px.g, tsx_bits.g), tsx_store(px.b, tsx_bits.b), tsx_store(px.a, tsx_bits.a)));
    }}
}}
"#
    );
    fs
}
