// texstage helper library, "quantized" tier (docs/tiers.md): the card's
// combiner precision. Every op's result is clamped to the card's range
// (per stage) and rounded to its grid; the texture samples and the
// interpolated colours are rounded to 8 bits before the cascade; CURRENT
// is clamped to [0, 1] where it leaves the cascade.
//
// The generator defines, ahead of this file (texstage-shadergen's
// quantized.rs): TS_Q_ROUND (0 for a float combiner), TS_Q_STEPS (2^f - 1
// grid steps per unit) and TS_Q_STEP (1 / TS_Q_STEPS), TS_Q_CLAMP (1 when
// the card clamps per stage), TS_Q_LO and TS_Q_HI (its range); the
// ubershader defines TS_Q_RUNTIME and the same names as expressions on its
// uniform block.
//
// The tier-independent helpers (bump offsets, post-cascade, dither) are
// the fast tier's; its ts_<op> functions are not called by quantized
// shaders, which call the tsq_<op> functions below.
#include "texstage_fast.glsl"

// Round to nearest on a grid of `steps` per unit; 2^-10 of a step above
// the half makes an exact tie round up whatever the last float bit says
// (the CPU reference does the same, texstage-reference quantized.rs).
vec4 tsq_round(vec4 x, float steps, float step) {
    return floor(x * steps + 0.5009765625) * step;
}

// An op's result as the card's combiner holds it.
#ifdef TS_Q_RUNTIME
// The ubershader (texstage-shadergen's uber) reads the card's precision
// from its uniform block: TS_Q_CLAMP and TS_Q_ROUND are booleans there,
// the same tests made at run time.
vec4 tsq_card(vec4 x) {
    if (TS_Q_CLAMP) x = clamp(x, TS_Q_LO, TS_Q_HI);
    if (TS_Q_ROUND) x = tsq_round(x, TS_Q_STEPS, TS_Q_STEP);
    return x;
}
#else
vec4 tsq_card(vec4 x) {
#if TS_Q_CLAMP
    x = clamp(x, TS_Q_LO, TS_Q_HI);
#endif
#if TS_Q_ROUND
    x = tsq_round(x, TS_Q_STEPS, TS_Q_STEP);
#endif
    return x;
}
#endif

// A texture sample or interpolated colour rounded to 8 bits, unclamped.
vec4 tsq_in8(vec4 x) { return tsq_round(x, 255.0, 0.003921569); }

// CURRENT where it leaves the cascade: the final combiner reads [0, 1].
vec4 tsq_output(vec4 x) { return clamp(x, 0.0, 1.0); }

// The ops: the fast tier's formulas without its saturation, then the card.
vec4 tsq_selectarg1(vec4 a1) { return tsq_card(a1); }
vec4 tsq_selectarg2(vec4 a2) { return tsq_card(a2); }
vec4 tsq_modulate(vec4 a1, vec4 a2) { return tsq_card(a1 * a2); }
vec4 tsq_modulate2x(vec4 a1, vec4 a2) { return tsq_card(2.0 * a1 * a2); }
vec4 tsq_modulate4x(vec4 a1, vec4 a2) { return tsq_card(4.0 * a1 * a2); }
vec4 tsq_add(vec4 a1, vec4 a2) { return tsq_card(a1 + a2); }
vec4 tsq_addsigned(vec4 a1, vec4 a2) { return tsq_card(a1 + a2 - 0.5); }
vec4 tsq_addsigned2x(vec4 a1, vec4 a2) { return tsq_card(2.0 * (a1 + a2 - 0.5)); }
vec4 tsq_subtract(vec4 a1, vec4 a2) { return tsq_card(a1 - a2); }
vec4 tsq_addsmooth(vec4 a1, vec4 a2) { return tsq_card(a1 + a2 * (1.0 - a1)); }
vec4 tsq_blend(vec4 a1, vec4 a2, float alpha) { return tsq_card(a1 * alpha + a2 * (1.0 - alpha)); }
vec4 tsq_blendpm(vec4 a1, vec4 a2, float alpha) { return tsq_card(a1 + a2 * (1.0 - alpha)); }
vec4 tsq_modulatealpha_addcolor(vec4 a1, vec4 a2) { return tsq_card(a1 + a1.a * a2); }
vec4 tsq_modulatecolor_addalpha(vec4 a1, vec4 a2) { return tsq_card(a1 * a2 + a1.a); }
vec4 tsq_modulateinvalpha_addcolor(vec4 a1, vec4 a2) { return tsq_card(a1 + (1.0 - a1.a) * a2); }
vec4 tsq_modulateinvcolor_addalpha(vec4 a1, vec4 a2) { return tsq_card((1.0 - a1) * a2 + a1.a); }
vec4 tsq_dotproduct3(vec4 a1, vec4 a2) { return tsq_card(vec4(4.0 * dot(a1.rgb - 0.5, a2.rgb - 0.5))); }
vec4 tsq_multiplyadd(vec4 a0, vec4 a1, vec4 a2) { return tsq_card(a1 * a2 + a0); }
vec4 tsq_lerp(vec4 a0, vec4 a1, vec4 a2) { return tsq_card(a0 * a1 + (1.0 - a0) * a2); }
