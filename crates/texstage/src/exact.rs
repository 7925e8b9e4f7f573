//! The host side of the exact tier (docs/tiers.md, "exact"): what the tier
//! refuses before anything is drawn ([`check_passes`]), the framebuffer
//! its shader is keyed for ([`key_framebuffer`]), the target's clear
//! levels ([`clear_levels`]) and how the levels the GPU stores become the
//! image's bytes ([`levels_to_rgba8`], `e(L) = rdiv(L·255, 2^b − 1)`).

use texstage_model::diag::SourceLocation;
use texstage_model::render_target::target_clear;
use texstage_model::scene::TargetFormat;
use texstage_model::setup::StateRef;
use texstage_model::StageSetup;
use texstage_shadergen::exact::KeyFramebuffer;
use texstage_shadergen::key::StageTexture;
use texstage_shadergen::{ShaderKey, Tier};

use crate::prepare::PreparedSetup;

/// The largest texture side the exact tier draws: its texel-space
/// positions carry 8 sub-texel bits in an `i32` (docs/tiers.md,
/// "Coordinates").
pub const MAX_TEXTURE_SIDE: u32 = 2048;

/// A setup the exact tier cannot draw, found when the scene is planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "{scene}: error: the exact tier cannot draw pass {pass}: {}: {what}{}\n  help: use --tier quantized, or {help}",
    state,
    at.as_ref().map(|l| format!(" (set at {l})")).unwrap_or_default()
)]
pub struct ExactRefusal {
    /// The scene file.
    pub scene: String,
    /// The pass, from 1.
    pub pass: usize,
    /// The stage and state at fault.
    pub state: StateRef,
    /// What the state asks for that the tier cannot do.
    pub what: String,
    /// Where the setup wrote the state, when it did.
    pub at: Option<SourceLocation>,
    /// What to change for the exact tier to draw it.
    pub help: &'static str,
}

const FILTER_HELP: &str = "set MINFILTER = MAGFILTER and MIPFILTER = NONE";

/// The first state of `passes` (the passes of the scene file `scene`, as
/// drawn) the exact tier refuses: `D3DTTFF_PROJECTED` on a stage that
/// samples a 2D texture (a division), a stage that mipmaps or whose MIN and
/// MAG filters differ (the level of detail), table fog (EXP, EXP2, LINEAR of
/// the depth), a texture over [`MAX_TEXTURE_SIDE`] texels a side.
pub fn check_passes(scene: &str, passes: &[PreparedSetup]) -> Result<(), Box<ExactRefusal>> {
    for (n, p) in passes.iter().enumerate() {
        check_setup(&p.setup, &p.bindings).map_err(|(state, what, help)| {
            Box::new(ExactRefusal {
                scene: scene.to_string(),
                pass: n + 1,
                state,
                what,
                at: p.setup.origin(state).cloned(),
                help,
            })
        })?;
    }
    Ok(())
}

/// [`check_passes`] for one setup: the state, what is wrong, the help.
fn check_setup(
    setup: &StageSetup,
    bindings: &texstage_model::Bindings,
) -> Result<(), (StateRef, String, &'static str)> {
    use texstage_model::post_cascade::FogFormula;
    // Which stages sample their texture, as the shader key sees it.
    let key = ShaderKey::new(setup, &bindings.kinds(), Tier::Fast);
    for ks in &key.stages {
        let n = usize::from(ks.index);
        let samples = matches!(ks.texture, StageTexture::Bound { .. }) || (n == 0 && key.color_key);
        let Some(binding) = bindings.get(n).filter(|_| samples) else {
            continue;
        };
        if ks.transform.is_some_and(|t| t.projected) {
            return Err((
                StateRef::stage(n, "TEXTURETRANSFORMFLAGS"),
                "D3DTTFF_PROJECTED divides the coordinates, which the tier's integer texel positions do not"
                    .into(),
                "drop D3DTTFF_PROJECTED",
            ));
        }
        let s = binding.sampler();
        // Refused whatever the level count, as the shader key does (it sees
        // the sampler state, not the texture): a 1×1 texture's one-level
        // chain is refused too, so the host, the key and the reference agree.
        if s.uses_mips() {
            return Err((
                StateRef::stage(n, "MIPFILTER"),
                format!(
                    "MIPFILTER {} mipmaps a {}x{} texture: choosing a level needs the level of detail",
                    filter_name(s.mip_filter.code()),
                    binding.extent()[0],
                    binding.extent()[1]
                ),
                FILTER_HELP,
            ));
        }
        if s.min_filter != s.mag_filter {
            return Err((
                StateRef::stage(n, "MINFILTER"),
                format!(
                    "MINFILTER {} differs from MAGFILTER {}: choosing between them needs the level of detail",
                    filter_name(s.min_filter.code()),
                    filter_name(s.mag_filter.code())
                ),
                FILTER_HELP,
            ));
        }
        let [w, h] = binding.extent();
        if w.max(h) > MAX_TEXTURE_SIDE {
            return Err((
                StateRef::stage(n, "TEXTURE"),
                format!("the texture is {w}x{h}, over {MAX_TEXTURE_SIDE} texels a side"),
                "a texture of at most 2048 texels a side",
            ));
        }
    }
    if let Some(f) = setup.render.fog().filter(|f| *f != FogFormula::SpecularAlpha) {
        let state = if setup.render.fog_table_mode != texstage_model::post_cascade::FogMode::None {
            "FOGTABLEMODE"
        } else {
            "FOGVERTEXMODE"
        };
        return Err((
            StateRef::render(state),
            format!(
                "{} fog of the depth needs exp or a division",
                match f {
                    FogFormula::Linear => "D3DFOG_LINEAR",
                    FogFormula::Exp => "D3DFOG_EXP",
                    _ => "D3DFOG_EXP2",
                }
            ),
            "fog through the specular alpha (FOGTABLEMODE = NONE, FOGVERTEXMODE = NONE)",
        ));
    }
    Ok(())
}

/// A `D3DTEXF_*` code's name.
fn filter_name(code: u32) -> &'static str {
    match code {
        0 => "D3DTEXF_NONE",
        1 => "D3DTEXF_POINT",
        _ => "D3DTEXF_LINEAR",
    }
}

/// The setup an exact-tier pass's shader is generated for: texgen done on
/// the host, each active stage reading its own coordinate set
/// (`texstage_reference::frame::reference_vertices`, what
/// `Renderer::draw` draws at the exact tier), for `explain` to show the
/// shader the draw uses.
pub fn shader_setup(setup: &StageSetup) -> StageSetup {
    texstage_reference::frame::reference_vertices(setup, &[]).1
}

/// The framebuffer an exact-tier shader for `setup` drawn into a `format`
/// target writes: the format's bits and the setup's blend.
pub fn key_framebuffer(setup: &StageSetup, format: TargetFormat) -> KeyFramebuffer {
    KeyFramebuffer {
        bits: format.bits().map(|b| b as u8),
        blend: setup.render.blend(),
    }
}

/// The levels a `format` target holds once cleared to `clear` (unit RGBA):
/// `TargetFormat::store` of the clear colour (alpha 1 without alpha bits),
/// as integers; 0 in a channel the format lacks.
pub fn clear_levels(clear: [f32; 4], format: TargetFormat) -> [u32; 4] {
    let stored = format.store(target_clear(clear, format));
    let bits = format.bits();
    std::array::from_fn(|i| {
        let max = (1u32 << bits[i]) - 1;
        (stored[i] * max as f32).round() as u32
    })
}

/// A level `level` of a `bits`-bit channel as the image's byte:
/// `rdiv(L·255, 2^b − 1)`, to nearest (255 · L over an odd divisor never
/// ties); `level` itself for 8 bits, 255 for a channel of 0 bits.
pub fn level_byte(level: u8, bits: u32) -> u8 {
    match bits {
        0 => 255,
        8 => level,
        b => {
            let max = (1u32 << b) - 1;
            ((u32::from(level) * 255 + max / 2) / max) as u8
        }
    }
}

/// The target's levels (RGBA, 4 bytes a pixel) as the image's RGBA8 bytes
/// ([`level_byte`] per channel).
pub fn levels_to_rgba8(levels: &[u8], format: TargetFormat) -> Vec<u8> {
    let bits = format.bits();
    levels
        .chunks_exact(4)
        .flat_map(|p| std::array::from_fn::<u8, 4, _>(|c| level_byte(p[c], bits[c])))
        .collect()
}

/// RGBA8 bytes as a `format` target's levels, to nearest: what an earlier
/// pass drawn at another tier left, for an exact-tier pass to read.
pub fn rgba8_to_levels(rgba8: &[u8], format: TargetFormat) -> Vec<u8> {
    let bits = format.bits();
    rgba8
        .chunks_exact(4)
        .flat_map(|p| {
            std::array::from_fn::<u8, 4, _>(|c| {
                let max = (1u32 << bits[c]) - 1;
                ((u32::from(p[c]) * max * 2 + 255) / 510) as u8
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_level_reads_as_the_nearest_byte() {
        // 5 bits: 1 -> 255/31 = 8.2 -> 8; 16 -> 131.6 -> 132; 31 -> 255.
        assert_eq!(
            [level_byte(1, 5), level_byte(16, 5), level_byte(31, 5)],
            [8, 132, 255]
        );
        // 6 bits: 1 -> 4.05 -> 4; 1 bit: 1 -> 255; 0 bits (no alpha): 255.
        assert_eq!(
            [level_byte(1, 6), level_byte(1, 1), level_byte(0, 0)],
            [4, 255, 255]
        );
        assert_eq!(level_byte(77, 8), 77);
        // Every level of 5 and 6 bits survives the round trip through its byte.
        for l in 0..64u8 {
            let px = [
                level_byte(l & 31, 5),
                level_byte(l, 6),
                level_byte(l & 31, 5),
                255,
            ];
            assert_eq!(
                rgba8_to_levels(&px, TargetFormat::R5G6B5)[..3],
                [l & 31, l, l & 31]
            );
        }
        assert_eq!(
            levels_to_rgba8(&[31, 63, 0, 0], TargetFormat::R5G6B5),
            [255, 255, 0, 255]
        );
    }

    #[test]
    fn the_clear_colour_is_stored_to_nearest() {
        // 0.5 · 31 = 15.5 -> 16; 0.5 · 63 = 31.5 -> 32; no alpha channel: 0.
        assert_eq!(
            clear_levels([0.5, 0.5, 0.0, 0.0], TargetFormat::R5G6B5),
            [16, 32, 0, 0]
        );
        assert_eq!(
            clear_levels([1.0, 0.2, 0.0, 0.6], TargetFormat::A8R8G8B8),
            [255, 51, 0, 153]
        );
    }
}
