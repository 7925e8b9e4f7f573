//! The ubershader's phase 2, one slot's combiners (`tsu_combine_stage`),
//! shared by the float tiers' fragment shader ([`super::fragment`]) and
//! the exact tier's ([`super::exact`]): the same control flow over the
//! slot's packed ops, in `vec4` or in `ivec4` integers.

use super::layout;
use texstage_model::stage::TextureOp;

/// The GLSL of `tsu_combine_stage` with registers of type `ty` (`vec4` or
/// `ivec4`), where `product` is PREMODULATE's CURRENT × TEXTURE of that
/// type (`cur * ts_t`, the quantized tier's rounded product, the exact
/// tier's `tsx_m(cur, ts_t)`).
pub(super) fn glsl(ty: &str, product: &str) -> String {
    format!(
        r#"// Phase 2: slot k's combiners.
void tsu_combine_stage(int k) {{
    ivec4 ops = u.stage_ops[k];
    int flags = ops.z;
    bool bump_stage = ops.x == {bump} || ops.x == {bump_lum};
    ts_t = ts_texel[k];
    if ((flags & {pm}) != 0) {{
        // After PREMODULATE: C·T.
        {ty} product = {product};
        ts_read_cur = {ty}((flags & {pm_rgb}) != 0 ? product.rgb : cur.rgb, (flags & {pm_a}) != 0 ? product.a : cur.a);
    }} else {{
        ts_read_cur = cur;
    }}
    if (!bump_stage) {{
        // The bump stage's own result is CURRENT unchanged (docs/sources.md b.8).
        bool to_temp = (flags & {temp}) != 0;
        {ty} dst = to_temp ? tmp : cur;
        {ty} color = tsu_combine(ops.x, u.stage_color_args[k], k);
        if (ops.y == {from_colour}) {{
            dst = color;
        }} else if (ops.y == {disable}) {{
            // ALPHAOP=DISABLE keeps the destination's previous alpha (docs/sources.md d.10).
            dst.rgb = (color).rgb;
        }} else {{
            dst = {ty}((color).rgb, (tsu_combine(ops.y, u.stage_alpha_args[k], k)).a);
        }}
        if (to_temp) {{
            tmp = dst;
        }} else {{
            cur = dst;
        }}
    }}
}}
"#,
        bump = TextureOp::BumpEnvMap.code(),
        bump_lum = TextureOp::BumpEnvMapLuminance.code(),
        pm = layout::FLAG_PREMOD_RGB | layout::FLAG_PREMOD_ALPHA,
        pm_rgb = layout::FLAG_PREMOD_RGB,
        pm_a = layout::FLAG_PREMOD_ALPHA,
        temp = layout::FLAG_TEMP,
        from_colour = layout::ALPHA_FROM_COLOUR,
        disable = TextureOp::Disable.code(),
    )
}
