//! The exact tier's framebuffer (docs/tiers.md, "exact", "The
//! framebuffer"): the target holds integer levels, each read as the 8-bit
//! value e(L); the blend is integer arithmetic on 0..255; the blended value
//! is stored in the channel's bits, dithered where the card dithers
//! (after the blend, as the cards' blenders wrote it: unlike the fast
//! tier, which dithers the shader's colour before Vulkan's blend).

use texstage_model::post_cascade::{Blend, BlendOp};
use texstage_model::scene::TargetFormat;
use texstage_model::RenderState;

use super::arith::{rdiv, I4};
use crate::dither::{dithered_level_of_byte, Threshold};

/// The largest level of a `bits`-bit channel, 2^b − 1.
pub fn max_level(bits: u32) -> i32 {
    (1 << bits) - 1
}

/// e(L): level `level` of a `bits`-bit channel read as an 8-bit value,
/// `rdiv(L·255, 2^b − 1)` (b = 8: L); a channel the format lacks (0 bits)
/// reads 255.
pub fn expand(level: i32, bits: u32) -> i32 {
    if bits == 0 {
        return 255;
    }
    rdiv(level * 255, max_level(bits))
}

/// The 8-bit value `v` (0..255) stored in `bits` bits: b = 8 keeps v;
/// with a dither threshold `dithered_level_of_byte(v, b, t)` =
/// `min(fdiv(v·(2^b−1)·2s² + 255·(2m+1), 255·2s²), 2^b − 1)`; without
/// one the high b bits, `v >> (8 − b)`, as a period card wrote its 8-bit
/// colour when dithering was off: MAME's Voodoo renderer (its
/// `APPLY_DITHER` macro, src/devices/video/voodoo: `r >>= 3; g >>= 2;
/// b >>= 3`, kept in 86Box's vid_voodoo_render.h). The float tiers' walk
/// stores the same way (`crate::frame::walk::stored`).
pub fn store(v: i32, bits: u32, dither: Option<Threshold>) -> i32 {
    let v = v.clamp(0, 255);
    if bits >= 8 {
        return v;
    }
    match dither {
        Some(t) => dithered_level_of_byte(v as u8, bits, t) as i32,
        None => v >> (8 - bits),
    }
}

/// The levels a target of `format` holds before the first pass, from the
/// cleared colour as `TargetFormat::store` rounds it (`stored`, unit
/// floats: level / (2^b − 1)); 0 for a channel the format lacks.
pub fn clear_levels(stored: [f32; 4], format: TargetFormat) -> I4 {
    let bits = format.bits();
    std::array::from_fn(|i| {
        if bits[i] == 0 {
            return 0;
        }
        let max = max_level(bits[i]);
        ((stored[i] * max as f32).round() as i32).clamp(0, max)
    })
}

/// What the target's `levels` read as: e(L) per channel, 255 where the
/// format lacks the channel.
pub fn read(levels: I4, format: TargetFormat) -> I4 {
    let bits = format.bits();
    std::array::from_fn(|i| expand(levels[i], bits[i]))
}

/// One `D3DBLEND` factor's four lanes in 0..255 for source `s`,
/// destination `d` and `D3DRS_BLENDFACTOR` bytes `k`.
fn factor(b: Blend, s: I4, d: I4, k: I4) -> I4 {
    let inv = |v: I4| v.map(|x| 255 - x);
    match b {
        Blend::Zero => [0; 4],
        Blend::One => [255; 4],
        Blend::SrcColor => s,
        Blend::InvSrcColor => inv(s),
        // RenderState::blend resolves BOTH*: as a lone factor they read as
        // SRCALPHA / INVSRCALPHA, as the float blender reads them.
        Blend::SrcAlpha | Blend::BothSrcAlpha => [s[3]; 4],
        Blend::InvSrcAlpha | Blend::BothInvSrcAlpha => [255 - s[3]; 4],
        Blend::DestAlpha => [d[3]; 4],
        Blend::InvDestAlpha => [255 - d[3]; 4],
        Blend::DestColor => d,
        Blend::InvDestColor => inv(d),
        Blend::SrcAlphaSat => {
            let f = s[3].min(255 - d[3]);
            [f, f, f, 255]
        }
        Blend::BlendFactor => k,
        Blend::InvBlendFactor => inv(k),
    }
}

/// The blender's value for source `s` (the pixel, 0..255) over destination
/// `d` (e(L), 0..255) under `render`: ADD `rdiv(s·fs + d·fd, 255)`,
/// SUBTRACT `rdiv(s·fs − d·fd, 255)`, REVSUBTRACT `rdiv(d·fd − s·fs,
/// 255)`, MIN/MAX of s and d, clamped to [0, 255]; without
/// ALPHABLENDENABLE, s.
pub fn blend(s: I4, d: I4, render: &RenderState) -> I4 {
    let s = s.map(|x| x.clamp(0, 255));
    let Some(b) = render.blend() else {
        return s;
    };
    let [a, r, g, bl] = render.blend_factor.to_be_bytes().map(i32::from);
    let k = [r, g, bl, a];
    let fs = factor(b.src, s, d, k);
    let fd = factor(b.dst, s, d, k);
    std::array::from_fn(|i| {
        let (src, dst) = (s[i] * fs[i], d[i] * fd[i]);
        let v = match b.op {
            BlendOp::Add => rdiv(src + dst, 255),
            BlendOp::Subtract => rdiv(src - dst, 255),
            BlendOp::RevSubtract => rdiv(dst - src, 255),
            BlendOp::Min => s[i].min(d[i]),
            BlendOp::Max => s[i].max(d[i]),
        };
        v.clamp(0, 255)
    })
}

/// The target's levels after one pass at one pixel: `levels` unchanged
/// when the pixel is discarded (`pixel` `None`: alpha test, colour key);
/// else the pixel blended over e(`levels`) and stored per channel, except
/// a channel COLORWRITEENABLE masks off or the format lacks, which keeps
/// its level. `render` is the pass's render state as the target applies
/// it (`texstage_model::render_target::target_render_state`); `dither`
/// the card's threshold at the pixel when the pass dithers (colour
/// channels only: alpha is never dithered, as [`crate::dither`] says).
pub fn write(
    levels: I4,
    pixel: Option<I4>,
    render: &RenderState,
    format: TargetFormat,
    dither: Option<Threshold>,
) -> I4 {
    let Some(s) = pixel else {
        return levels;
    };
    let bits = format.bits();
    let value = blend(s, read(levels, format), render);
    let mask = render.color_write_mask();
    std::array::from_fn(|i| {
        if bits[i] == 0 || mask & (1 << i) == 0 {
            return levels[i];
        }
        store(value[i], bits[i], if i < 3 { dither } else { None })
    })
}
