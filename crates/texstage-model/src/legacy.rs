//! The Direct3D 5/6 ("period") APIs the Permedia/Voodoo/TNT generation of
//! games drove the stages through: `D3DRENDERSTATE_TEXTUREMAPBLEND` and
//! DirectDraw source colour keys with `D3DRENDERSTATE_COLORKEYENABLE`.
//! The syntax and the choices are in `docs/tss-format.md` ("Direct3D 5/6
//! states"); the sources are docs/sources.md p.1 and p.2.
//!
//! - [`TextureMapBlend`]: a `D3DTBLEND_*` mode and the stage-0 states it
//!   writes ([`TextureMapBlend::stage_writes`]), as Wine's ddraw writes
//!   them (`dlls/ddraw/device.c`, `d3d_device3_SetRenderState`); MODULATE's
//!   alpha op depends on whether the texture's format has alpha, decided
//!   where the textures are known ([`resolve_texture_map_blend`]).
//! - [`ColorKey`]: a `DDCOLORKEY` as written; [`ColorKeyRange`]: the key in
//!   the texture's own format's channels, as unit floats, which the draw
//!   compares stage 0's sampled colour with ([`resolve_color_key`]).

use crate::format::TextureFormat;
use crate::stage::{Arg, ArgSource, TextureOp, MAX_STAGES};
use crate::StageSetup;

/// `D3DTEXTUREBLEND` (d3dtypes.h), the values of `D3DRENDERSTATE_TEXTUREMAPBLEND`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TextureMapBlend {
    /// `D3DTBLEND_DECAL` = 1: c = cTex, a = aTex.
    Decal,
    /// `D3DTBLEND_MODULATE` = 2: c = cSrc·cTex, a = aTex if the texture has
    /// an alpha channel, else aSrc.
    Modulate,
    /// `D3DTBLEND_DECALALPHA` = 3: c = cSrc·(1 − aTex) + aTex·cTex, a = aSrc.
    DecalAlpha,
    /// `D3DTBLEND_MODULATEALPHA` = 4: c = cSrc·cTex, a = aSrc·aTex.
    ModulateAlpha,
    /// `D3DTBLEND_DECALMASK` = 5: c = lsb(aTex) ? cTex : cSrc, a = aSrc.
    /// No stage states express it; not modelled.
    DecalMask,
    /// `D3DTBLEND_MODULATEMASK` = 6: c = lsb(aTex) ? cTex·cSrc : cSrc,
    /// a = aSrc. No stage states express it; not modelled.
    ModulateMask,
    /// `D3DTBLEND_COPY` = 7: as DECAL.
    Copy,
    /// `D3DTBLEND_ADD` = 8: c = cTex + cSrc, a = aSrc.
    Add,
}

/// A value [`TextureMapBlend::stage_writes`] writes to a stage-0 state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StageValue {
    /// A `D3DTOP_*` for COLOROP or ALPHAOP.
    Op(TextureOp),
    /// A `D3DTA_*` for an argument.
    Arg(Arg),
}

/// One stage-0 state a blend mode writes: the `D3DTSS_*` name without its
/// prefix (`"COLOROP"`, `"ALPHAARG2"`, ...) and the value.
pub type StageWrite = (&'static str, StageValue);

impl TextureMapBlend {
    /// Every mode, in code order.
    pub const ALL: [TextureMapBlend; 8] = [
        Self::Decal,
        Self::Modulate,
        Self::DecalAlpha,
        Self::ModulateAlpha,
        Self::DecalMask,
        Self::ModulateMask,
        Self::Copy,
        Self::Add,
    ];

    /// The prefix of the value names.
    pub const PREFIX: &'static str = "D3DTBLEND_";

    /// The `D3DTEXTUREBLEND` code.
    pub fn code(self) -> u32 {
        match self {
            Self::Decal => 1,
            Self::Modulate => 2,
            Self::DecalAlpha => 3,
            Self::ModulateAlpha => 4,
            Self::DecalMask => 5,
            Self::ModulateMask => 6,
            Self::Copy => 7,
            Self::Add => 8,
        }
    }

    /// The mode of `code`.
    pub fn from_code(code: u32) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.code() == code)
    }

    /// The name after `D3DTBLEND_`.
    pub fn d3d_name(self) -> &'static str {
        match self {
            Self::Decal => "DECAL",
            Self::Modulate => "MODULATE",
            Self::DecalAlpha => "DECALALPHA",
            Self::ModulateAlpha => "MODULATEALPHA",
            Self::DecalMask => "DECALMASK",
            Self::ModulateMask => "MODULATEMASK",
            Self::Copy => "COPY",
            Self::Add => "ADD",
        }
    }

    /// The mode named `name`, any case, with or without `D3DTBLEND_`.
    pub fn from_name(name: &str) -> Option<Self> {
        let upper = name.to_ascii_uppercase();
        let bare = upper.strip_prefix(Self::PREFIX).unwrap_or(&upper);
        Self::ALL.into_iter().find(|m| m.d3d_name() == bare)
    }

    /// The stage-0 states the mode writes, in Wine's order
    /// (`d3d_device3_SetRenderState`; the Direct3D 6 page "Legacy Blending
    /// Modes and Texture Stages" gives the same states with DIFFUSE for
    /// CURRENT, which stage 0 reads as the same value). MODULATE's ALPHAOP
    /// is SELECTARG1(TEXTURE) when `texture_has_alpha`, else
    /// SELECTARG2(CURRENT) (Wine's `fixup_texture_alpha_op`). `None` for
    /// DECALMASK and MODULATEMASK, which no stage states express (Wine
    /// leaves the stages alone for them).
    pub fn stage_writes(self, texture_has_alpha: bool) -> Option<Vec<StageWrite>> {
        use StageValue::{Arg as A, Op};
        let tex = A(Arg::plain(ArgSource::Texture));
        let cur = A(Arg::plain(ArgSource::Current));
        Some(match self {
            Self::Modulate => vec![
                ("ALPHAOP", Op(modulate_alpha_op(texture_has_alpha))),
                ("ALPHAARG1", tex),
                ("ALPHAARG2", cur),
                ("COLORARG1", tex),
                ("COLORARG2", cur),
                ("COLOROP", Op(TextureOp::Modulate)),
            ],
            Self::Add => vec![
                ("COLOROP", Op(TextureOp::Add)),
                ("COLORARG1", tex),
                ("COLORARG2", cur),
                ("ALPHAOP", Op(TextureOp::SelectArg2)),
                ("ALPHAARG2", cur),
            ],
            Self::ModulateAlpha => vec![
                ("COLORARG1", tex),
                ("ALPHAARG1", tex),
                ("COLORARG2", cur),
                ("ALPHAARG2", cur),
                ("COLOROP", Op(TextureOp::Modulate)),
                ("ALPHAOP", Op(TextureOp::Modulate)),
            ],
            Self::Copy | Self::Decal => vec![
                ("COLORARG1", tex),
                ("ALPHAARG1", tex),
                ("COLOROP", Op(TextureOp::SelectArg1)),
                ("ALPHAOP", Op(TextureOp::SelectArg1)),
            ],
            Self::DecalAlpha => vec![
                ("COLOROP", Op(TextureOp::BlendTextureAlpha)),
                ("COLORARG1", tex),
                ("COLORARG2", cur),
                ("ALPHAOP", Op(TextureOp::SelectArg2)),
                ("ALPHAARG2", cur),
            ],
            Self::DecalMask | Self::ModulateMask => return None,
        })
    }
}

/// MODULATE's alpha op: the texture's alpha when it has one, else CURRENT's.
fn modulate_alpha_op(texture_has_alpha: bool) -> TextureOp {
    if texture_has_alpha {
        TextureOp::SelectArg1
    } else {
        TextureOp::SelectArg2
    }
}

/// What a setup's `D3DRENDERSTATE_TEXTUREMAPBLEND` left to decide.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LegacyBlend {
    /// The last mode written.
    pub mode: TextureMapBlend,
    /// Stage 0's ALPHAOP is still the one a MODULATE wrote (no later line
    /// wrote ALPHAOP): [`resolve_texture_map_blend`] sets it from the
    /// texture's format.
    pub alpha_op_pending: bool,
}

/// Whether a texture of `format` "has an alpha channel" for
/// `D3DTBLEND_MODULATE`: its format has alpha bits (Wine tests the
/// DirectDraw pixel format's `dwRGBAlphaBitMask`, `fixup_texture_alpha_op`).
/// texstage counts A8R8G8B8, A1R5G5B5, A4R4G4B4, A8, A8L8, A4L4 and DXT1–5
/// (DXT1's one-bit alpha included); not P8 (a palettised DirectDraw
/// surface has no alpha mask), the X-, RGB-only, luminance-only and signed
/// formats. Wine's FourCC formats have no alpha mask, so Wine reads
/// diffuse alpha for DXT textures; texstage follows the Direct3D 6
/// wording ("if the texture has an alpha channel") instead.
pub fn format_has_alpha(format: TextureFormat) -> bool {
    use TextureFormat as F;
    matches!(
        format,
        F::A8R8G8B8
            | F::A1R5G5B5
            | F::A4R4G4B4
            | F::A8
            | F::A8L8
            | F::A4L4
            | F::Dxt1
            | F::Dxt2
            | F::Dxt3
            | F::Dxt4
            | F::Dxt5
    )
}

/// The format texstage takes a PNG of no named format to be stored in:
/// A8R8G8B8 when the file has an alpha channel (RGBA, grey+alpha, or a
/// palette with transparency), else X8R8G8B8.
pub fn png_format(has_alpha_channel: bool) -> TextureFormat {
    if has_alpha_channel {
        TextureFormat::A8R8G8B8
    } else {
        TextureFormat::X8R8G8B8
    }
}

/// Sets stage 0's ALPHAOP where a `D3DTBLEND_MODULATE` left it to the
/// texture ([`LegacyBlend::alpha_op_pending`]): SELECTARG1(TEXTURE) when
/// `texture_has_alpha[0]`, else SELECTARG2(CURRENT). Pass `true` for an
/// unbound stage (Wine's default; with nothing bound the op reads CURRENT
/// anyway). Called once the textures are loaded (texstage's `prepare`), so
/// the reference and the GPU see the same resolved stages. Only stage 0 is
/// read: TEXTUREMAPBLEND drives stage 0 only.
pub fn resolve_texture_map_blend(setup: &mut StageSetup, texture_has_alpha: [bool; MAX_STAGES]) {
    if let Some(LegacyBlend {
        mode: TextureMapBlend::Modulate,
        alpha_op_pending: true,
    }) = setup.texture_map_blend
    {
        setup.stages[0].alpha.op = modulate_alpha_op(texture_has_alpha[0]);
    }
}

/// A `DDCOLORKEY` as written: `dwColorSpaceLowValue`, `dwColorSpaceHighValue`,
/// each a texel value in the texture's own format (0x00FF00FF is magenta in
/// X8R8G8B8, 0xF81F in R5G6B5). Without `DDCKEY_COLORSPACE`, high is low.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ColorKey {
    /// The lowest keyed texel value.
    pub low: u32,
    /// The highest keyed texel value.
    pub high: u32,
}

/// A [`ColorKey`] in the channels of its texture's format, as unit floats:
/// a sampled colour `t` is keyed when `low[c] <= t[c] < high[c]` for every
/// channel c (R, G, B, A). Each channel the format has spans its decoded
/// low and high values widened by half a step of its bit depth (Wine's
/// `wined3d_format_get_float_color_key`), so exactly the texels whose
/// stored channel lies in [low, high] are keyed; a channel the format lacks
/// is not compared (−1 to 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColorKeyRange {
    /// Lower bounds, inclusive.
    pub low: [f32; 4],
    /// Upper bounds, exclusive.
    pub high: [f32; 4],
}

/// A colour key that cannot be applied to its texture.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ColorKeyError {
    /// The format has no channel bit fields to compare (palettised, block
    /// compressed, signed).
    #[error("texstage compares colour keys in a texture's channel bits, and {0} has none it can key")]
    Format(TextureFormat),
    /// A channel's low value is above its high value: nothing would be keyed.
    #[error("the key's {channel} channel runs from {low} down to {high} in {format}: nothing is keyed")]
    EmptyChannel {
        /// "red", "green", "blue" or "alpha".
        channel: &'static str,
        /// The texture's format.
        format: TextureFormat,
        /// The channel of the low value, as stored.
        low: u32,
        /// The channel of the high value, as stored.
        high: u32,
    },
}

/// Bit widths and positions of R, G, B, A in `format`'s texel (0 bits: the
/// channel is absent or replicated from luminance, where it is compared
/// through R); `None` where texstage cannot key the format.
fn channel_fields(format: TextureFormat) -> Option<[(u32, u32); 4]> {
    use TextureFormat as F;
    // (bits, shift) per channel.
    Some(match format {
        F::A8R8G8B8 => [(8, 16), (8, 8), (8, 0), (8, 24)],
        F::X8R8G8B8 => [(8, 16), (8, 8), (8, 0), (0, 0)],
        F::R5G6B5 => [(5, 11), (6, 5), (5, 0), (0, 0)],
        F::X1R5G5B5 => [(5, 10), (5, 5), (5, 0), (0, 0)],
        F::A1R5G5B5 => [(5, 10), (5, 5), (5, 0), (1, 15)],
        F::A4R4G4B4 => [(4, 8), (4, 4), (4, 0), (4, 12)],
        F::R3G3B2 => [(3, 5), (3, 2), (2, 0), (0, 0)],
        F::A8 => [(0, 0), (0, 0), (0, 0), (8, 0)],
        F::L8 => [(8, 0), (0, 0), (0, 0), (0, 0)],
        F::A8L8 => [(8, 0), (0, 0), (0, 0), (8, 8)],
        F::A4L4 => [(4, 0), (0, 0), (0, 0), (4, 4)],
        _ => return None,
    })
}

const CHANNELS: [&str; 4] = ["red", "green", "blue", "alpha"];

impl ColorKeyRange {
    /// `key` read in `format`'s channels.
    pub fn new(key: ColorKey, format: TextureFormat) -> Result<Self, ColorKeyError> {
        let fields = channel_fields(format).ok_or(ColorKeyError::Format(format))?;
        let mut low = [-1.0; 4];
        let mut high = [2.0; 4];
        for (c, &(bits, shift)) in fields.iter().enumerate() {
            if bits == 0 {
                continue;
            }
            let max = (1u32 << bits) - 1;
            let (lo, hi) = ((key.low >> shift) & max, (key.high >> shift) & max);
            if lo > hi {
                return Err(ColorKeyError::EmptyChannel {
                    channel: CHANNELS[c],
                    format,
                    low: lo,
                    high: hi,
                });
            }
            // The stored value as texstage decodes it (8 bits), then half a
            // step of the format's own depth either side.
            let unit = |v: u32| f32::from(crate::format::unorm8(v, bits)) / 255.0;
            let slop = 0.5 / max as f32;
            low[c] = unit(lo) - slop;
            high[c] = unit(hi) + slop;
        }
        // Luminance formats decode L into R, G and B alike: G and B repeat R.
        if fields[0].0 > 0 && fields[1].0 == 0 && fields[2].0 == 0 {
            low[1] = low[0];
            low[2] = low[0];
            high[1] = high[0];
            high[2] = high[0];
        }
        Ok(Self { low, high })
    }
}

/// Sets [`StageSetup::color_key_test`]: the key of stage 0's texture in its
/// format, when `D3DRENDERSTATE_COLORKEYENABLE` is TRUE, stage 0 is active
/// and not a bump stage, and a 2D texture of `formats[0]` with a key is
/// bound there (Wine keys texture 0 only: `shader_glsl_load_color_key_constant`
/// reads `state->textures[0]`). `formats[n]` is stage n's 2D texture's
/// format (`None`: nothing or a cube bound). Keys of other stages'
/// textures change nothing. On error, the stage whose key is at fault.
pub fn resolve_color_key(
    setup: &mut StageSetup,
    formats: &[Option<TextureFormat>; MAX_STAGES],
) -> Result<(), (usize, ColorKeyError)> {
    setup.color_key_test = None;
    let (Some(key), Some(format)) = (setup.color_keys[0], formats[0]) else {
        return Ok(());
    };
    let range = ColorKeyRange::new(key, format).map_err(|e| (0, e))?;
    let stage0 = &setup.stages[0];
    if setup.render.color_key_enable && setup.active_stage_count() > 0 && !stage0.color.op.is_bump() {
        setup.color_key_test = Some(range);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for m in TextureMapBlend::ALL {
            assert_eq!(TextureMapBlend::from_code(m.code()), Some(m));
        }
        assert_eq!(TextureMapBlend::from_code(0), None);
        assert_eq!(TextureMapBlend::from_code(9), None);
        assert_eq!(TextureMapBlend::Add.code(), 8);
    }

    #[test]
    fn a_single_magenta_key_spans_half_a_step_each_way() {
        let r = ColorKeyRange::new(
            ColorKey {
                low: 0x00ff_00ff,
                high: 0x00ff_00ff,
            },
            TextureFormat::X8R8G8B8,
        )
        .unwrap();
        let h = 0.5 / 255.0;
        assert_eq!(r.low, [1.0 - h, -h, 1.0 - h, -1.0]);
        assert_eq!(r.high, [1.0 + h, h, 1.0 + h, 2.0]);
    }

    #[test]
    fn sixteen_bit_keys_compare_their_own_channels() {
        // R5G6B5 magenta: R = 31, G = 0, B = 31.
        let r = ColorKeyRange::new(
            ColorKey {
                low: 0xf81f,
                high: 0xf81f,
            },
            TextureFormat::R5G6B5,
        )
        .unwrap();
        assert_eq!(r.low[0], 1.0 - 0.5 / 31.0);
        assert_eq!(r.high[1], 0.5 / 63.0);
        // The next red value down (30 -> 247/255) is outside.
        assert!(247.0 / 255.0 < r.low[0]);
    }

    #[test]
    fn empty_channels_and_unkeyable_formats_are_errors() {
        let key = ColorKey {
            low: 0x0000_ff00,
            high: 0x00ff_0000,
        };
        assert_eq!(
            ColorKeyRange::new(key, TextureFormat::X8R8G8B8),
            Err(ColorKeyError::EmptyChannel {
                channel: "green",
                format: TextureFormat::X8R8G8B8,
                low: 255,
                high: 0
            })
        );
        assert_eq!(
            ColorKeyRange::new(key, TextureFormat::Dxt1),
            Err(ColorKeyError::Format(TextureFormat::Dxt1))
        );
    }

    #[test]
    fn modulate_alpha_follows_the_texture_unless_written_later() {
        let mut s = StageSetup {
            texture_map_blend: Some(LegacyBlend {
                mode: TextureMapBlend::Modulate,
                alpha_op_pending: true,
            }),
            ..StageSetup::default()
        };
        resolve_texture_map_blend(&mut s, [false; MAX_STAGES]);
        assert_eq!(s.stages[0].alpha.op, TextureOp::SelectArg2);
        resolve_texture_map_blend(&mut s, [true; MAX_STAGES]);
        assert_eq!(s.stages[0].alpha.op, TextureOp::SelectArg1);
        s.texture_map_blend = Some(LegacyBlend {
            mode: TextureMapBlend::Modulate,
            alpha_op_pending: false,
        });
        s.stages[0].alpha.op = TextureOp::Modulate;
        resolve_texture_map_blend(&mut s, [false; MAX_STAGES]);
        assert_eq!(s.stages[0].alpha.op, TextureOp::Modulate);
    }

    #[test]
    fn the_key_applies_only_when_enabled_on_stage_zero() {
        let mut s = StageSetup::default();
        s.color_keys[0] = Some(ColorKey { low: 0, high: 0 });
        s.color_keys[1] = Some(ColorKey { low: 0, high: 0 });
        let mut formats = [None; MAX_STAGES];
        formats[0] = Some(TextureFormat::X8R8G8B8);
        formats[1] = Some(TextureFormat::X8R8G8B8);
        resolve_color_key(&mut s, &formats).unwrap();
        assert_eq!(s.color_key_test, None, "COLORKEYENABLE is FALSE");
        s.render.color_key_enable = true;
        resolve_color_key(&mut s, &formats).unwrap();
        assert!(s.color_key_test.is_some());
        s.color_keys[0] = None;
        resolve_color_key(&mut s, &formats).unwrap();
        assert_eq!(s.color_key_test, None, "stage 1's key changes nothing");
    }
}
