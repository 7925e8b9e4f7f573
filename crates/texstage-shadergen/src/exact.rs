//! The exact tier's parameters as the generated shader receives them
//! (docs/tiers.md, "exact"): the card's combiner precision, its bilinear
//! weight and bump-matrix bits, and the framebuffer the shader writes
//! itself (the target's bits and the blend it does in integers in place
//! of the driver's blender), the sampler state its hand filtering reads,
//! and the `#define`s ahead of `shaders/texstage_exact.glsl` (the
//! doc's holds restated here, not shared with the CPU reference).

use std::fmt;
use std::fmt::Write as _;

use texstage_model::post_cascade::EffectiveBlend;
use texstage_model::profile::{ClampPoint, CombinerPrecision, Profile};
use texstage_model::sampler::{SamplerState, TextureAddress, TextureFilter};

/// What the exact tier's arithmetic reads of a card.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ExactPrecision {
    /// The combiners' bits, range and clamp point.
    pub combiner: CombinerPrecision,
    /// `bilinear_weight_bits` as the profile gives it (the tier holds it to 1..=8).
    pub bilinear_weight_bits: u8,
    /// `bump_env_bits` as the profile gives it (the tier holds it to 1..=8).
    pub bump_env_bits: u8,
}

impl ExactPrecision {
    /// The exact tier's reading of `profile`.
    pub fn of(profile: &Profile) -> Self {
        Self {
            combiner: profile.combiner.value,
            bilinear_weight_bits: profile.bilinear_weight_bits.value,
            bump_env_bits: profile.bump_env_bits.value,
        }
    }
}

/// With clamp `"final"` every op's result is held to ±16 (±4080 on the
/// 255 scale), which keeps every product below 2²⁵.
pub const GUARD_RANGE: i32 = 4080;

impl ExactPrecision {
    /// The op results' clamp `[lo, hi]` on the 255 scale: `255·range` per
    /// stage, the guard range with clamp `"final"`; a float combiner (more
    /// than 20 fraction bits, [`crate::quantized::grid_steps`]) runs as an
    /// 8-bit unsigned [0, 1] per-stage card.
    pub fn op_range(&self) -> (i32, i32) {
        let p = &self.combiner;
        if crate::quantized::grid_steps(p).is_none() {
            return (0, 255);
        }
        match p.clamp {
            ClampPoint::PerStage => (255 * i32::from(p.range_min), 255 * i32::from(p.range_max)),
            ClampPoint::Final => (-GUARD_RANGE, GUARD_RANGE),
        }
    }

    /// `bilinear_weight_bits` held to 1..=8.
    pub fn weight_bits(&self) -> u8 {
        self.bilinear_weight_bits.clamp(1, 8)
    }

    /// `bump_env_bits` held to 1..=8 (finer matrices run at 8 bits: more
    /// would overflow the `i32` products).
    pub fn bump_bits(&self) -> u8 {
        self.bump_env_bits.clamp(1, 8)
    }

    /// The `#define`s the exact helper library reads: `TSX_LO`/`TSX_HI`
    /// ([`ExactPrecision::op_range`]), `TSX_WB` and `TSX_EB`.
    pub fn defines(&self) -> String {
        let (lo, hi) = self.op_range();
        let mut s = String::new();
        let _ = writeln!(s, "#define TSX_LO ({lo})");
        let _ = writeln!(s, "#define TSX_HI ({hi})");
        let _ = writeln!(s, "#define TSX_WB {}", self.weight_bits());
        let _ = writeln!(s, "#define TSX_EB {}", self.bump_bits());
        s
    }
}

impl fmt::Display for ExactPrecision {
    /// `9 bits [-1, 1] per_stage, weights 8, bumpenv 8`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.combiner;
        let clamp = match p.clamp {
            ClampPoint::PerStage => "per_stage",
            ClampPoint::Final => "final",
        };
        write!(
            f,
            "{} bits [{}, {}] {clamp}, weights {}, bumpenv {}",
            p.bits, p.range_min, p.range_max, self.bilinear_weight_bits, self.bump_env_bits
        )
    }
}

/// What the exact tier's hand filtering reads of a stage's `D3DSAMP_*`
/// state (docs/tiers.md, "Filtering"): recorded in the key of an
/// exact-tier stage that samples a bound texture, and only there (the fast
/// and quantized tiers leave sampling to Vulkan sampler objects, outside
/// the key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ExactSampler {
    /// `D3DSAMP_MAGFILTER`: the filter level 0 is read with.
    pub mag: TextureFilter,
    /// `D3DSAMP_MINFILTER`: the tier refuses one that differs from MAG.
    pub min: TextureFilter,
    /// MIPFILTER is not NONE (the stage's binding then holds a mip chain):
    /// refused, whatever the level count (the key sees the sampler state,
    /// not the texture; the host's check and the reference refuse a 1×1
    /// texture under a MIPFILTER too).
    pub mipmapped: bool,
    /// `D3DSAMP_ADDRESSU`, `ADDRESSV`; CLAMP on both for a cube stage,
    /// whose face is clamped inside itself.
    pub address: [TextureAddress; 2],
    /// `D3DSAMP_BORDERCOLOR` (`0xAARRGGBB`), where an axis is BORDER.
    pub border: Option<u32>,
}

impl ExactSampler {
    /// The exact tier's reading of `sampler` for a 2D or (`cube`) cube stage.
    pub fn new(sampler: &SamplerState, cube: bool) -> Self {
        let address = if cube {
            [TextureAddress::Clamp; 2]
        } else {
            [sampler.address_u, sampler.address_v]
        };
        Self {
            mag: sampler.mag_filter,
            min: sampler.min_filter,
            mipmapped: sampler.uses_mips(),
            address,
            border: address
                .contains(&TextureAddress::Border)
                .then_some(sampler.border_color),
        }
    }

    /// The border colour's bytes (r, g, b, a), black where no axis is BORDER.
    pub fn border_bytes(&self) -> [u8; 4] {
        let c = self.border.unwrap_or(0);
        [(c >> 16) as u8, (c >> 8) as u8, c as u8, (c >> 24) as u8]
    }
}

fn filter_name(f: TextureFilter) -> &'static str {
    match f {
        TextureFilter::Point => "point",
        TextureFilter::Linear => "linear",
    }
}

impl fmt::Display for ExactSampler {
    /// `linear wrap,clamp`, then ` border=0xff00ff00`, ` min=point` (MIN
    /// differs) and ` mips` where they apply.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [u, v] = self.address.map(|a| a.d3d_name().to_ascii_lowercase());
        write!(f, "{} {u},{v}", filter_name(self.mag))?;
        if let Some(c) = self.border {
            write!(f, " border={c:#010x}")?;
        }
        if self.min != self.mag {
            write!(f, " min={}", filter_name(self.min))?;
        }
        if self.mipmapped {
            f.write_str(" mips")?;
        }
        Ok(())
    }
}

/// The framebuffer an exact-tier shader writes: the target's bits per
/// channel (r, g, b, a; 0 where the format has no such channel) and the
/// blend it does itself against the previous pass's levels
/// (`None`: ALPHABLENDENABLE FALSE, the pixel is written as it is).
/// The shader's output is the target's levels (an `R8G8B8A8_UINT`
/// attachment, [`crate::interface::OutputKind::Levels`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct KeyFramebuffer {
    /// Bits per channel of the card's framebuffer format.
    pub bits: [u8; 4],
    /// The blend, with BOTH(INV)SRCALPHA resolved.
    pub blend: Option<EffectiveBlend>,
}

impl KeyFramebuffer {
    /// What a key without a framebuffer (`ShaderKey::framebuffer` `None`,
    /// as [`crate::ShaderKey::new`] leaves it, e.g. for `explain`) is
    /// generated for: an A8R8G8B8 target without blending.
    pub const DEFAULT: KeyFramebuffer = KeyFramebuffer {
        bits: [8, 8, 8, 8],
        blend: None,
    };
}

impl fmt::Display for KeyFramebuffer {
    /// `target r5g6b5a0 blend SRCALPHA INVSRCALPHA ADD` (or `no blend`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [r, g, b, a] = self.bits;
        write!(f, "target r{r}g{g}b{b}a{a} ")?;
        match self.blend {
            Some(bl) => write!(
                f,
                "blend {} {} {}",
                bl.src.d3d_name(),
                bl.dst.d3d_name(),
                bl.op.d3d_name()
            ),
            None => f.write_str("no blend"),
        }
    }
}
