//! Which arithmetic the reference evaluates a pass with, chosen at run
//! time (a pass drawn at a tier on a card): the float tier, the quantized
//! tier at the card's combiner precision, or the exact tier with what it
//! knows of the card (docs/tiers.md).

use texstage_model::profile::CombinerPrecision;
use texstage_model::{Bindings, StageSetup, MAX_STAGES};

use crate::evaluate::{evaluate_pixel_at, evaluate_pixel_with};
use crate::exact::{ExactArith, ExactParams};
use crate::{Derivatives, FloatArith, PixelInputs, PixelResult, Precision, QuantizedArith, ReferenceError};

/// A tier of the reference, with what it needs to know of the card.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ArithTier {
    /// [`FloatArith`]: f32, saturated inside each op.
    #[default]
    Float,
    /// [`QuantizedArith`] at a card's precision.
    Quantized(Precision),
    /// [`ExactArith`] on a card: its passes are also blended in integers
    /// into the target's levels ([`crate::frame::Frame`]).
    Exact(ExactParams),
}

impl ArithTier {
    /// The quantized tier on a card whose combiners are `c`.
    pub fn quantized(c: &CombinerPrecision) -> Self {
        ArithTier::Quantized(Precision::of(c))
    }

    /// The exact tier on `profile`'s card ([`ExactParams::of_profile`]).
    pub fn exact(profile: &texstage_model::profile::Profile) -> Self {
        ArithTier::Exact(ExactParams::of_profile(profile))
    }

    /// True for [`ArithTier::Exact`].
    pub fn is_exact(&self) -> bool {
        matches!(self, ArithTier::Exact(_))
    }

    /// [`crate::evaluate_pixel`] with this tier's arithmetic.
    pub fn evaluate_pixel(
        &self,
        setup: &StageSetup,
        bindings: &Bindings,
        inputs: &PixelInputs,
        derivatives: Option<&[Derivatives; MAX_STAGES]>,
    ) -> Result<PixelResult, ReferenceError> {
        match self {
            ArithTier::Float => {
                evaluate_pixel_at::<FloatArith>(setup, bindings, inputs, derivatives, &Precision::FLOAT)
            }
            ArithTier::Quantized(p) => {
                evaluate_pixel_at::<QuantizedArith>(setup, bindings, inputs, derivatives, p)
            }
            ArithTier::Exact(p) => evaluate_pixel_with::<ExactArith>(setup, bindings, inputs, derivatives, p),
        }
    }
}
