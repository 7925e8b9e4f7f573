//! The ubershader's fragment stage: the specialised generator's stage
//! writer (`glsl.rs`'s `Writer::stage`, `sample`, `coordinate`,
//! `post_cascade`) as one interpreter over the block's key, calling the
//! same helper-library functions on the same values in the same order.
//!
//! Two phases. First each stage slot samples its texture (`tsu_sample`,
//! one call per slot with the slot's own 2D and cube samplers: a sampler
//! is a function argument, so the eight calls share one body), in slot
//! order so a bump stage's texel moves the next slot's coordinates, with
//! the colour key's test at slot 0. Then a loop over the key's stages
//! combines (`tsu_combine_stage`): the loop is the one construct that
//! skips work on llvmpipe, which runs both sides of every `if` under a
//! lane mask (Mesa's gallivm `lp_exec_mask_cond_push`) but leaves a loop
//! once no lane is in it (`lp_exec_endloop`), so the combiners cost the
//! stages drawn, not eight. Every branch depends on the block only, so
//! control flow is uniform and the implicit-derivative samples are as
//! defined as the specialised shader's.

use std::fmt::Write as _;

use super::layout::{self, SLOTS};
use super::vertex::{coord_location, COLOUR_VARYINGS};
use super::UberKey;
use crate::interface::UNIFORM_BINDING;

pub(super) fn generate(key: &UberKey) -> String {
    let q = key.quantized();
    // The tier's op prefix and its 8-bit input rounding (glsl.rs's `op_fn`, `varying`).
    let prefix = if q { "tsq_" } else { "ts_" };
    let in8 = |e: &str| if q { format!("tsq_in8({e})") } else { e.to_string() };
    let mut fs = String::new();
    let _ = writeln!(
        fs,
        "#version 450\n#extension GL_GOOGLE_include_directive : require"
    );
    let _ = writeln!(fs, "// texstage ubershader, fragment stage\n// key: {key}");
    debug_assert_eq!(UNIFORM_BINDING, 0);
    fs.push_str(&layout::glsl_block());
    if q {
        // The card's precision from the block (texstage_quantized.glsl's
        // TS_Q_RUNTIME branch of tsq_card).
        let _ = writeln!(
            fs,
            "#define TS_Q_RUNTIME 1\n\
             #define TS_Q_CLAMP ((u.frame.w & {clamp}) != 0)\n\
             #define TS_Q_ROUND ((u.frame.w & {round}) != 0)\n\
             #define TS_Q_STEPS u.quant.x\n\
             #define TS_Q_STEP u.quant.y\n\
             #define TS_Q_LO u.quant.z\n\
             #define TS_Q_HI u.quant.w",
            clamp = layout::FRAME_Q_CLAMP,
            round = layout::FRAME_Q_ROUND,
        );
    }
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
            "layout(set = 0, binding = {}) uniform samplerCube ts_texcube{k};",
            layout::cube_binding(k)
        );
    }
    let _ = writeln!(fs, "layout(location = 0) out vec4 o_color;");
    let _ = write!(
        fs,
        r#"
// The registers. ts_read_cur is what this stage's CURRENT reads see (C·T
// after a PREMODULATE stage); ts_t this stage's texel, ts_prev_t the
// previous slot's (a bump stage's du, dv, L); ts_texel each slot's.
vec4 ts_texel[{SLOTS}];
vec4 ts_diffuse;
vec4 ts_specular;
vec4 cur;
vec4 tmp;
vec4 ts_read_cur;
vec4 ts_t;
vec4 ts_prev_t;

vec4 tsu_source(int source, int k) {{
    switch (source) {{
    case 0: return ts_diffuse;
    case 1: return ts_read_cur;
    case 2: return ts_t;
    case 3: return u.tfactor;
    case 4: return ts_specular;
    case 5: return tmp;
    default: return u.constant[k];
    }}
}}

// An argument: its source, then COMPLEMENT, then ALPHAREPLICATE.
vec4 tsu_arg(int arg, int k) {{
    vec4 e = tsu_source(arg & 15, k);
    if ((arg & 16) != 0) e = (1.0 - e);
    if ((arg & 32) != 0) e = e.aaaa;
    return e;
}}

vec4 tsu_combine(int op, ivec4 args, int k) {{
    vec4 a0 = tsu_arg(args.x, k);
    vec4 a1 = tsu_arg(args.y, k);
    vec4 a2 = tsu_arg(args.z, k);
    switch (op) {{
"#
    );
    for (op, call) in layout::op_calls(prefix, "ts_diffuse", "u.tfactor") {
        let _ = writeln!(fs, "    case {}: return {call}; // {}", op.code(), op.d3d_name());
    }
    let _ = write!(
        fs,
        r#"    default: return a1;
    }}
}}

// A 2D stage's (u, v) and a cube stage's (u, v, w) from its coordinate
// (layout.rs's coordinate forms).
vec2 tsu_uv(vec4 c, int form) {{
    switch (form) {{
    case 1: return vec2(c.x, 0.0);
    case 2: return ts_project(vec2(c.x, 0.0), c.y);
    case 3: return ts_project(c.xy, c.z);
    case 4: return ts_project(c.xy, c.w);
    default: return c.xy;
    }}
}}

vec3 tsu_uvw(vec4 c, int form) {{
    switch (form) {{
    case 1: return vec3(c.x, 0.0, 0.0);
    case 2: return vec3(c.xy, 0.0);
    default: return c.xyz;
    }}
}}

// Phase 1: slot k's texel.
void tsu_sample(int k, sampler2D tex2d, samplerCube texcube, vec4 stc) {{
    ivec4 ops = u.stage_ops[k];
    ivec4 tex = u.stage_tex[k];
    int flags = ops.z;
    bool bump_stage = ops.x == {bump} || ops.x == {bump_lum};
    bool keyed = (flags & {color_key}) != 0;
    bool bound = tex.x == {tex_flat} || tex.x == {tex_cube};
    if (tex.x == {tex_unbound}) {{
        ts_t = vec4(0.0, 0.0, 0.0, 1.0); // unbound texture
    }} else if (bound) {{
        if (tex.x == {tex_cube}) {{
            // A cube stage keeps its (u, v, w): the 2D offset does not apply.
            ts_t = texture(texcube, ts_cube_dir(tsu_uvw(stc, tex.z)));
        }} else {{
            vec2 uv = tsu_uv(stc, tex.z);
            // The offset is added after the projective divide (docs/sources.md b.8).
            if (tex.w != 0) uv = uv + ts_bump_offset(ts_prev_t, u.bumpenvmat[k]);
            // Clamped to the repeat range at the extremes; the level of
            // detail reads the derivatives before the clamp (docs/extremes.md).
            ts_t = textureGrad(tex2d, ts_coord(uv), dFdx(uv), dFdy(uv));
        }}
"#,
        bump = texstage_model::stage::TextureOp::BumpEnvMap.code(),
        bump_lum = texstage_model::stage::TextureOp::BumpEnvMapLuminance.code(),
        color_key = layout::FLAG_COLOR_KEY,
        tex_flat = layout::TEX_FLAT,
        tex_cube = layout::TEX_CUBE,
        tex_unbound = layout::TEX_UNBOUND,
    );
    if q {
        // The texture unit hands 8 bits on, after the colour key's test of
        // the sample as stored; a bump stage's texel only moves coordinates.
        let _ = writeln!(fs, "        if (!bump_stage && !keyed) ts_t = tsq_in8(ts_t);");
    }
    let _ = write!(
        fs,
        r#"        if (tex.w == 2) ts_t *= ts_bump_luminance(ts_prev_t, u.bumpenvlum[k]);
    }}
    if (keyed) {{
        if (all(greaterThanEqual(ts_t, u.colorkey_low)) && all(lessThan(ts_t, u.colorkey_high))) discard; // source colour key
"#
    );
    if q {
        let _ = writeln!(fs, "        if (bound) ts_t = tsq_in8(ts_t);");
    }
    // The quantized tier's product is unrounded: the op reading it rounds.
    let product = if q {
        "(cur * ts_t)"
    } else {
        "ts_modulate(cur, ts_t)"
    };
    let _ = write!(
        fs,
        r#"    }}
    ts_texel[k] = ts_t;
    ts_prev_t = ts_t;
}}

{combine_stage}
void main() {{
    bool flat_colours = (u.frame.w & {flat}) != 0;
    ts_diffuse = {diffuse};
    ts_specular = {specular};
    // CURRENT starts as the diffuse colour, TEMP at (0,0,0,0) (docs/sources.md d.9).
    cur = ts_diffuse;
    tmp = vec4(0.0);
    ts_read_cur = cur;
    ts_t = vec4(0.0);
    ts_prev_t = vec4(0.0);
    int stages = u.frame.x;
"#,
        combine_stage = super::combine_stage::glsl("vec4", product),
        flat = layout::FRAME_FLAT,
        diffuse = in8("(flat_colours ? v_diffuse_flat : v_diffuse)"),
        specular = in8("(flat_colours ? v_specular_flat : v_specular)"),
    );
    for k in 0..SLOTS {
        let _ = writeln!(
            fs,
            "    if (stages > {k}) tsu_sample({k}, ts_tex2d{k}, ts_texcube{k}, v_stc{k});"
        );
    }
    let _ = writeln!(fs, "    for (int k = 0; k < stages; k++) tsu_combine_stage(k);");
    if q {
        // The final combiner reads [0, 1] (docs/tiers.md).
        let _ = writeln!(fs, "    cur = tsq_output(cur);");
    }
    let _ = write!(
        fs,
        r#"    // After the cascade, in Direct3D's order (docs/sources.md d.15).
    if ((u.frame.w & {specular_flag}) != 0) cur.rgb = ts_specular_add(cur.rgb, ts_specular);
    int fog = u.frame.y;
    if (fog != 0) {{
        float f;
        switch (fog) {{
        case 1: f = ts_fog_vertex(ts_specular); break;
        case 2: f = ts_fog_linear(gl_FragCoord.z, u.fogparams); break;
        case 3: f = ts_fog_exp(gl_FragCoord.z, u.fogparams); break;
        default: f = ts_fog_exp2(gl_FragCoord.z, u.fogparams); break;
        }}
        cur.rgb = ts_fog(cur.rgb, u.fogcolor.rgb, f);
    }}
    int alpha_func = u.frame.z;
    if (alpha_func != 0) {{
        float a = ts_alpha8(cur.a);
        float r = u.alpharef.x;
        bool pass;
        switch (alpha_func) {{
"#,
        specular_flag = layout::FRAME_SPECULAR,
    );
    for &func in texstage_model::post_cascade::CompareFunc::ALL {
        if func == texstage_model::post_cascade::CompareFunc::Always {
            continue;
        }
        let _ = writeln!(
            fs,
            "        case {}: pass = ts_alpha_{}(a, r); break;",
            func.code(),
            func.d3d_name().to_ascii_lowercase()
        );
    }
    let _ = write!(
        fs,
        r#"        default: pass = true; break;
        }}
        if (!pass) discard; // D3DRS_ALPHAFUNC
    }}
    int side = u.dither.x;
    if (side != 0) {{
        // The card's ordered dither to the target's bits.
        ivec2 ts_px = ivec2(floor(gl_FragCoord.xy)) % side;
        int m = ts_px.y * side + ts_px.x;
        cur.rgb = ts_dither(cur.rgb, u.dither_levels.rgb, u.dither_matrix[m / 4][m % 4], u.dither.y);
    }}
    o_color = cur;
}}
"#
    );
    fs
}
