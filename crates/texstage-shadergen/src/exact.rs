//! The exact tier's parameters as the generated shader receives them
//! (docs/tiers.md, "exact"): the card's combiner precision, its bilinear
//! weight and bump-matrix bits, and the framebuffer the shader writes
//! itself (the target's bits and the blend it does in integers in place
//! of the driver's blender).

use std::fmt;

use texstage_model::post_cascade::EffectiveBlend;
use texstage_model::profile::{CombinerPrecision, Profile};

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

impl fmt::Display for ExactPrecision {
    /// `9 bits [-1, 1] per_stage, weights 8, bumpenv 8`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = &self.combiner;
        let clamp = match p.clamp {
            texstage_model::profile::ClampPoint::PerStage => "per_stage",
            texstage_model::profile::ClampPoint::Final => "final",
        };
        write!(
            f,
            "{} bits [{}, {}] {clamp}, weights {}, bumpenv {}",
            p.bits, p.range_min, p.range_max, self.bilinear_weight_bits, self.bump_env_bits
        )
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
