//! The ubershader's state block (binding 0, a read-only storage buffer,
//! every member a `vec4` or an `ivec4`, so each is 16 bytes at a 16-byte
//! offset) and the encoding of a canonical [`ShaderKey`] in it.
//!
//! The block has two parts, in this order:
//! 1. the values the specialised shaders read as [`UniformSlot`]s
//!    ([`float_slots`]: TFACTOR, the post-cascade's, the colour key's, and
//!    per stage slot its CONSTANT, the bump matrix and luminance that act
//!    on it, its texture matrix), whose bytes the host writes as for a
//!    specialised shader (`texstage::host_data::uniform_bytes`), so both
//!    kinds read the same floats;
//! 2. the key ([`state_words`]): per stage slot its ops, arguments,
//!    texture and coordinates; the post-cascade, the dither and the
//!    quantized tier's precision.
//!
//! A stage slot is a position in [`ShaderKey::stages`] (the stages the
//! key keeps, in order); the stage's own index only picks which of the
//! setup's values fill the slot. Codes: ops by their `D3DTOP_*` value,
//! arguments by their `D3DTA_*` bits (source, COMPLEMENT 0x10,
//! ALPHAREPLICATE 0x20), alpha tests by their `D3DCMP_*` value.

use std::fmt::Write as _;

use texstage_model::post_cascade::FogFormula;
use texstage_model::stage::{Arg, ResultTarget, TextureOp, D3DTA_ALPHAREPLICATE, D3DTA_COMPLEMENT};
use texstage_model::texgen::TexGen;

use crate::interface::UniformSlot;
use crate::key::{KeyCombiner, KeyStage, KeyTransform, ShaderKey, StageTexture, Tier};

/// Stage slots: Direct3D's eight stages.
pub const SLOTS: usize = texstage_model::MAX_STAGES;

/// The 2D sampler binding of stage slot `slot`: the specialised shaders'
/// binding of the same stage index (1 + n).
pub fn flat_binding(slot: u8) -> u32 {
    1 + u32::from(slot)
}

/// The cube sampler binding of stage slot `slot`: 10 + n (binding 9 is the
/// exact tier's previous target, `crate::interface::PREVIOUS_TARGET_BINDING`).
pub fn cube_binding(slot: u8) -> u32 {
    10 + u32::from(slot)
}

/// `stage_ops.y` of a stage whose colour op writes alpha too (DOTPRODUCT3,
/// a bump op): no alpha combiner.
pub const ALPHA_FROM_COLOUR: i32 = 0;

/// `stage_ops.z` flag: the stage carries the source colour key's test.
pub const FLAG_COLOR_KEY: i32 = 1;
/// `stage_ops.z` flag: CURRENT reads see C·T in rgb (after PREMODULATE).
pub const FLAG_PREMOD_RGB: i32 = 2;
/// `stage_ops.z` flag: CURRENT reads see C·T in alpha.
pub const FLAG_PREMOD_ALPHA: i32 = 4;
/// `stage_ops.z` flag: the result goes to TEMP.
pub const FLAG_TEMP: i32 = 8;

/// `stage_tex.x`: the stage does not sample.
pub const TEX_NONE: i32 = 0;
/// `stage_tex.x`: the stage samples its 2D texture.
pub const TEX_FLAT: i32 = 1;
/// `stage_tex.x`: the stage samples its cube texture.
pub const TEX_CUBE: i32 = 2;
/// `stage_tex.x`: the stage samples, nothing is bound
/// ([`crate::key::UNBOUND_TEXTURE_RGBA`]).
pub const TEX_UNBOUND: i32 = 3;

/// `stage_tex.y` (low 4 bits): the coordinate source after the sets 0..=7.
pub const COORD_CAMERA_NORMAL: i32 = 8;
/// `stage_tex.y`: the camera-space position.
pub const COORD_CAMERA_POSITION: i32 = 9;
/// `stage_tex.y`: the camera-space reflection vector.
pub const COORD_REFLECTION: i32 = 10;
/// `stage_tex.y` flag: the vertex shader applies the stage's texture matrix.
pub const COORD_MATRIX: i32 = 16;
/// `stage_tex.y` flag: the fragment shader applies it (the exact tier,
/// `tsx_transform`, in the reference's order).
pub const COORD_FRAGMENT_MATRIX: i32 = 32;

/// `frame.w` flag: `D3DRS_SHADEMODE` FLAT (the key's `flat_colours`).
pub const FRAME_FLAT: i32 = 1;
/// `frame.w` flag: the quantized tier clamps per stage.
pub const FRAME_Q_CLAMP: i32 = 2;
/// `frame.w` flag: the quantized tier rounds to its grid.
pub const FRAME_Q_ROUND: i32 = 4;
/// `frame.w` flag: `D3DRS_SPECULARENABLE`.
pub const FRAME_SPECULAR: i32 = 8;

/// What a block member holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MemberType {
    /// Floats.
    Vec4,
    /// Integers.
    IVec4,
}

/// The block's members in order: name, type, array length (1: not an array).
pub const MEMBERS: &[(&str, MemberType, usize)] = &[
    ("tfactor", MemberType::Vec4, 1),
    ("alpharef", MemberType::Vec4, 1),
    ("fogcolor", MemberType::Vec4, 1),
    ("fogparams", MemberType::Vec4, 1),
    ("colorkey_low", MemberType::Vec4, 1),
    ("colorkey_high", MemberType::Vec4, 1),
    ("blendfactor", MemberType::Vec4, 1),
    ("constant", MemberType::Vec4, SLOTS),
    ("bumpenvmat", MemberType::Vec4, SLOTS),
    ("bumpenvlum", MemberType::Vec4, SLOTS),
    ("texmatrix", MemberType::Vec4, 4 * SLOTS),
    // (TS_Q_STEPS, TS_Q_STEP, TS_Q_LO, TS_Q_HI), as quantized.rs defines them.
    ("quant", MemberType::Vec4, 1),
    // The dither's levels per channel (2^n - 1), as floats.
    ("dither_levels", MemberType::Vec4, 1),
    // (stage slots used, fog formula, alpha func, FRAME_* flags).
    ("frame", MemberType::IVec4, 1),
    // (matrix side, side², 0, 0); side 0: no dither.
    ("dither", MemberType::IVec4, 1),
    // The matrix's up to 64 entries, four to a member.
    ("dither_matrix", MemberType::IVec4, 16),
    // (colour op, alpha op or ALPHA_FROM_COLOUR, FLAG_* flags, 0).
    ("stage_ops", MemberType::IVec4, SLOTS),
    // (ARG0, ARG1, ARG2, 0) of the colour and the alpha combiner.
    ("stage_color_args", MemberType::IVec4, SLOTS),
    ("stage_alpha_args", MemberType::IVec4, SLOTS),
    // (TEX_*, coordinate source | COORD_MATRIX, coordinate form, bump:
    // 0 none, 1 bumped by the previous slot, 2 with its luminance).
    ("stage_tex", MemberType::IVec4, SLOTS),
    // The exact tier (docs/tiers.md, "exact"; exact.rs's defines):
    // (TSX_LO, TSX_HI, TSX_WB, TSX_EB).
    ("exact", MemberType::IVec4, 1),
    // The framebuffer's bits per channel (r, g, b, a).
    ("fb_bits", MemberType::IVec4, 1),
    // (blends, source factor, destination factor, op): D3DBLEND and
    // D3DBLENDOP codes, BOTH* resolved.
    ("fb_blend", MemberType::IVec4, 1),
    // Per slot: (LINEAR, ADDRESSU, ADDRESSV, 0), D3DTADDRESS codes; the
    // border colour's bytes (r, g, b, a).
    ("stage_sampler", MemberType::IVec4, SLOTS),
    ("stage_border", MemberType::IVec4, SLOTS),
];

/// The number of `vec4`s of part 1 (the [`float_slots`]).
pub const FLOAT_SLOTS: usize = 7 + 3 * SLOTS + 4 * SLOTS;

/// The block's size in bytes.
pub fn block_bytes() -> usize {
    MEMBERS.iter().map(|&(_, _, n)| 16 * n).sum()
}

/// The block's GLSL declaration (`u` in both stages): a read-only
/// storage buffer, not a uniform block, so lavapipe does not inline its
/// values into a new shader variant at each draw (Mesa's
/// `lvp_inline_uniforms`, which inlines uniform-block values that control
/// flow reads: a JIT per new state, the cost the ubershader exists to
/// avoid). std430 lays these members out as std140 would.
pub fn glsl_block() -> String {
    let mut s = format!(
        "layout(set = 0, binding = {}, std430) readonly buffer TsUber {{\n",
        crate::interface::UNIFORM_BINDING
    );
    for &(name, ty, n) in MEMBERS {
        let ty = match ty {
            MemberType::Vec4 => "vec4",
            MemberType::IVec4 => "ivec4",
        };
        let array = if n > 1 { format!("[{n}]") } else { String::new() };
        let _ = writeln!(s, "    {ty} {name}{array};");
    }
    s.push_str("} u;\n");
    s
}

/// The setup index whose values fill stage slot `slot` of `key`: the
/// slot's stage, or (an unused slot) the slot's own index.
fn stage_of(key: &ShaderKey, slot: usize) -> u8 {
    key.stages.get(slot).map_or(slot as u8, |st| st.index)
}

/// Part 1 of the block for `key`: the [`UniformSlot`] of each `vec4`, in
/// block order. Slot k's bump matrix and luminance are those of the bump
/// stage before it (the specialised shader's `ts_bump_offset(t{prev},
/// bumpenvmat{prev})`), or its own stage's where none is.
pub fn float_slots(key: &ShaderKey) -> Vec<UniformSlot> {
    let mut slots = vec![
        UniformSlot::TFactor,
        UniformSlot::AlphaRef,
        UniformSlot::FogColor,
        UniformSlot::FogParams,
        UniformSlot::ColorKeyLow,
        UniformSlot::ColorKeyHigh,
        UniformSlot::BlendFactor,
    ];
    let bumper = |k: usize| {
        if k > 0 && k < key.stages.len() && key.stages[k].bumped_by_previous.is_some() {
            key.stages[k - 1].index
        } else {
            stage_of(key, k)
        }
    };
    slots.extend((0..SLOTS).map(|k| UniformSlot::Constant(stage_of(key, k))));
    slots.extend((0..SLOTS).map(|k| UniformSlot::BumpEnvMat(bumper(k))));
    slots.extend((0..SLOTS).map(|k| UniformSlot::BumpEnvLuminance(bumper(k))));
    for k in 0..SLOTS {
        slots.extend((0..4).map(|r| UniformSlot::TexMatrix(stage_of(key, k), r)));
    }
    debug_assert_eq!(slots.len(), FLOAT_SLOTS);
    slots
}

/// An argument's `D3DTA_*` bits; an unread argument is 0 (DIFFUSE, read
/// by nothing).
fn arg_code(arg: Option<Arg>) -> i32 {
    arg.map_or(0, |a| {
        let mut code = a.source as u32;
        if a.complement {
            code |= D3DTA_COMPLEMENT;
        }
        if a.alpha_replicate {
            code |= D3DTA_ALPHAREPLICATE;
        }
        code as i32
    })
}

fn args_word(c: Option<&KeyCombiner>) -> [i32; 4] {
    let args = c.map_or([None; 3], |c| c.args);
    [arg_code(args[0]), arg_code(args[1]), arg_code(args[2]), 0]
}

/// The coordinate form of a 2D stage: 0 `.xy`, 1 `(x, 0)`, 2 `(x/y, 0)`,
/// 3 `xy/z`, 4 `xy/w`; of a cube stage: 0 `.xyz`, 1 `(x, 0, 0)`, 2 `(x, y, 0)`
/// (the specialised generator's `coordinate`).
fn coordinate_form(transform: Option<KeyTransform>, cube: bool) -> i32 {
    let Some(t) = transform else { return 0 };
    match (cube, t.projected, t.count) {
        (true, _, 1) => 1,
        (true, _, 2) => 2,
        (true, _, _) => 0,
        (false, false, 1) => 1,
        (false, false, _) => 0,
        (false, true, 2) => 2,
        (false, true, 3) => 3,
        (false, true, _) => 4,
    }
}

fn tex_word(st: &KeyStage, exact: bool) -> [i32; 4] {
    let mode = match st.texture {
        StageTexture::None => TEX_NONE,
        StageTexture::Unbound => TEX_UNBOUND,
        StageTexture::Bound { .. } if st.cube => TEX_CUBE,
        StageTexture::Bound { .. } => TEX_FLAT,
    };
    let mut source = match (st.texture, st.texgen) {
        (_, TexGen::CameraSpaceNormal) => COORD_CAMERA_NORMAL,
        (_, TexGen::CameraSpacePosition) => COORD_CAMERA_POSITION,
        (_, TexGen::CameraSpaceReflectionVector) => COORD_REFLECTION,
        (StageTexture::Bound { texcoord }, _) => i32::from(texcoord),
        _ => 0,
    };
    if st.transform.is_some_and(|t| t.matrix) {
        source |= if exact {
            COORD_FRAGMENT_MATRIX
        } else {
            COORD_MATRIX
        };
    }
    let bump = match (st.texture, st.bumped_by_previous) {
        (StageTexture::Bound { .. }, Some(true)) => 2,
        (StageTexture::Bound { .. }, Some(false)) => 1,
        _ => 0,
    };
    [mode, source, coordinate_form(st.transform, st.cube), bump]
}

fn ops_word(key: &ShaderKey, st: &KeyStage) -> [i32; 4] {
    let alpha = st.alpha.map_or(ALPHA_FROM_COLOUR, |a| a.op.code() as i32);
    let mut flags = 0;
    if key.color_key && st.index == 0 {
        flags |= FLAG_COLOR_KEY;
    }
    if st.premodulated.0 {
        flags |= FLAG_PREMOD_RGB;
    }
    if st.premodulated.1 {
        flags |= FLAG_PREMOD_ALPHA;
    }
    if st.result == ResultTarget::Temp && !st.color.op.is_bump() {
        flags |= FLAG_TEMP;
    }
    [st.color.op.code() as i32, alpha, flags, 0]
}

fn fog_code(fog: Option<FogFormula>) -> i32 {
    match fog {
        None => 0,
        Some(FogFormula::SpecularAlpha) => 1,
        Some(FogFormula::Linear) => 2,
        Some(FogFormula::Exp) => 3,
        Some(FogFormula::Exp2) => 4,
    }
}

/// One member's 16 bytes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Word {
    /// A `vec4`.
    Float([f32; 4]),
    /// An `ivec4`.
    Int([i32; 4]),
}

impl Word {
    /// The member's bytes, little-endian.
    pub fn bytes(self) -> [u8; 16] {
        let mut out = [0u8; 16];
        for i in 0..4 {
            let b = match self {
                Word::Float(v) => v[i].to_le_bytes(),
                Word::Int(v) => v[i].to_le_bytes(),
            };
            out[4 * i..4 * i + 4].copy_from_slice(&b);
        }
        out
    }
}

/// Part 2 of the block for `key`: everything after the [`float_slots`], one
/// [`Word`] per `vec4`/`ivec4`, in block order.
pub fn state_words(key: &ShaderKey) -> Vec<Word> {
    let mut words = Vec::new();
    let mut flags = 0;
    // The quantized tier's grid and range, with the values and the f32
    // arithmetic of quantized.rs's defines.
    let mut quant = [1.0, 1.0, 0.0, 0.0];
    if let Tier::Quantized(p) = key.tier {
        let steps = crate::quantized::grid_steps(&p);
        let n = steps.unwrap_or(1) as f32;
        quant = [n, 1.0 / n, f32::from(p.range_min), f32::from(p.range_max)];
        if steps.is_some() {
            flags |= FRAME_Q_ROUND;
        }
        if p.clamp == texstage_model::profile::ClampPoint::PerStage {
            flags |= FRAME_Q_CLAMP;
        }
    }
    if key.flat_colours {
        flags |= FRAME_FLAT;
    }
    if key.post.specular_add {
        flags |= FRAME_SPECULAR;
    }
    words.push(Word::Float(quant));
    let (levels, dither, matrix) = match &key.dither {
        Some(d) => {
            let levels = d.bits.map(|n| ((1u32 << n) - 1) as f32);
            let side = i32::from(d.side);
            let mut m = [0i32; 64];
            for (slot, &v) in m.iter_mut().zip(&d.matrix) {
                *slot = i32::from(v);
            }
            (
                [levels[0], levels[1], levels[2], 0.0],
                [side, side * side, 0, 0],
                m,
            )
        }
        None => ([0.0; 4], [0; 4], [0; 64]),
    };
    words.push(Word::Float(levels));
    let alpha_func = key.post.alpha_test.map_or(0, |f| f.code() as i32);
    words.push(Word::Int([
        key.stages.len() as i32,
        fog_code(key.post.fog),
        alpha_func,
        flags,
    ]));
    words.push(Word::Int(dither));
    for chunk in matrix.chunks(4) {
        words.push(Word::Int([chunk[0], chunk[1], chunk[2], chunk[3]]));
    }
    let per_slot = |f: &dyn Fn(&KeyStage) -> [i32; 4]| -> Vec<Word> {
        (0..SLOTS)
            .map(|k| Word::Int(key.stages.get(k).map_or([0; 4], f)))
            .collect()
    };
    words.extend(per_slot(&|st| ops_word(key, st)));
    words.extend(per_slot(&|st| args_word(Some(&st.color))));
    words.extend(per_slot(&|st| args_word(st.alpha.as_ref())));
    let exact = matches!(key.tier, Tier::Exact(_));
    words.extend(per_slot(&|st| tex_word(st, exact)));
    words.extend(exact_words(key));
    debug_assert_eq!(FLOAT_SLOTS + words.len(), block_bytes() / 16);
    words
}

/// The exact tier's part of the block: its precision, the framebuffer and
/// each slot's sampler state (all zero at the other tiers).
fn exact_words(key: &ShaderKey) -> Vec<Word> {
    let mut words = Vec::new();
    let (precision, fb) = match key.tier {
        Tier::Exact(p) => {
            let (lo, hi) = p.op_range();
            let fb = key.framebuffer.unwrap_or(crate::exact::KeyFramebuffer::DEFAULT);
            (
                [lo, hi, i32::from(p.weight_bits()), i32::from(p.bump_bits())],
                Some(fb),
            )
        }
        _ => ([0; 4], None),
    };
    words.push(Word::Int(precision));
    words.push(Word::Int(fb.map_or([0; 4], |f| f.bits.map(i32::from))));
    let blend = fb.and_then(|f| f.blend).map_or([0; 4], |b| {
        [1, blend_code(b.src), blend_code(b.dst), b.op.code() as i32]
    });
    words.push(Word::Int(blend));
    let sampler = |st: &KeyStage| -> ([i32; 4], [i32; 4]) {
        let Some(s) = st
            .exact_sampler
            .filter(|_| matches!(st.texture, StageTexture::Bound { .. }))
        else {
            return ([0; 4], [0; 4]);
        };
        let linear = i32::from(s.mag == texstage_model::sampler::TextureFilter::Linear);
        let [u, v] = s.address.map(|a| a.code() as i32);
        ([linear, u, v, 0], s.border_bytes().map(i32::from))
    };
    for k in 0..SLOTS {
        words.push(Word::Int(key.stages.get(k).map_or([0; 4], |st| sampler(st).0)));
    }
    for k in 0..SLOTS {
        words.push(Word::Int(key.stages.get(k).map_or([0; 4], |st| sampler(st).1)));
    }
    words
}

/// A blend factor's `D3DBLEND` code as `texstage_exact.glsl`'s
/// `tsx_blend_factor` reads it, BOTHSRCALPHA and BOTHINVSRCALPHA as the
/// source factors they name (exact_gen.rs's `blend_factor_constant`).
fn blend_code(b: texstage_model::post_cascade::Blend) -> i32 {
    use texstage_model::post_cascade::Blend;
    match b {
        Blend::BothSrcAlpha => Blend::SrcAlpha.code() as i32,
        Blend::BothInvSrcAlpha => Blend::InvSrcAlpha.code() as i32,
        b => b.code() as i32,
    }
}

/// The ops the interpreter dispatches (every op that combines), with the
/// helper-library call the specialised generator writes for each
/// (`glsl.rs`'s and `exact_gen.rs`'s `combiner`), given `prefix` (`ts_`,
/// `tsq_` or `tsx_`) and the names of the DIFFUSE and TFACTOR registers:
/// arguments `a0`, `a1`, `a2`, the BLEND*ALPHA ops' alpha from those,
/// `ts_t` and `ts_read_cur`.
pub(crate) fn op_calls(prefix: &str, diffuse: &str, tfactor: &str) -> Vec<(TextureOp, String)> {
    TextureOp::ALL
        .iter()
        .filter(|op| op.combines())
        .map(|&op| {
            let reads = op.reads_args();
            let args: Vec<&str> = ["a0", "a1", "a2"]
                .into_iter()
                .zip(reads)
                .filter_map(|(a, r)| r.then_some(a))
                .collect();
            let args = args.join(", ");
            let call = match op {
                TextureOp::BlendDiffuseAlpha => format!("{prefix}blend({args}, {diffuse}.a)"),
                TextureOp::BlendTextureAlpha => format!("{prefix}blend({args}, ts_t.a)"),
                TextureOp::BlendFactorAlpha => format!("{prefix}blend({args}, {tfactor}.a)"),
                TextureOp::BlendCurrentAlpha => format!("{prefix}blend({args}, ts_read_cur.a)"),
                TextureOp::BlendTextureAlphaPm => format!("{prefix}blendpm({args}, ts_t.a)"),
                TextureOp::PreModulate => format!("{prefix}selectarg1({args})"),
                op => format!("{prefix}{}({args})", op.d3d_name().to_ascii_lowercase()),
            };
            (op, call)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use texstage_model::StageSetup;

    #[test]
    fn the_block_is_its_two_parts() {
        let key = ShaderKey::new(&StageSetup::default(), &[None; 8], Tier::Fast);
        assert_eq!(float_slots(&key).len(), FLOAT_SLOTS);
        assert_eq!(16 * (FLOAT_SLOTS + state_words(&key).len()), block_bytes());
        // Under lavapipe's and the Vulkan minimum maxUniformBufferRange (16 KiB).
        assert!(block_bytes() <= 16384, "{}", block_bytes());
        let block = glsl_block();
        assert!(block.contains("vec4 texmatrix[32];"), "{block}");
        assert!(block.contains("ivec4 stage_tex[8];"), "{block}");
    }

    #[test]
    fn every_combining_op_has_a_call() {
        let calls = op_calls("ts_", "ts_diffuse", "u.tfactor");
        assert_eq!(calls.len(), TextureOp::ALL.len() - 3);
        let find = |op| calls.iter().find(|(o, _)| *o == op).map(|(_, c)| c.as_str());
        assert_eq!(find(TextureOp::Lerp), Some("ts_lerp(a0, a1, a2)"));
        assert_eq!(find(TextureOp::SelectArg2), Some("ts_selectarg2(a2)"));
        assert_eq!(
            find(TextureOp::BlendCurrentAlpha),
            Some("ts_blend(a1, a2, ts_read_cur.a)")
        );
    }
}
