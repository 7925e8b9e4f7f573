//! What the exact tier refuses (docs/tiers.md, "exact"): whatever needs a
//! division, a `log2` or an `exp` that no two drivers compute alike, or
//! integers wider than its `i32` products allow. A refused setup is an
//! error that says to use `--tier quantized`, never an approximation.

use texstage_model::post_cascade::FogFormula;
use texstage_model::{StageSetup, MAX_STAGES};

use crate::evaluate::StageTexture;
use crate::texture::MipFilter;
use crate::ReferenceError;

/// The largest width or height of a texture (a cube's face) the tier
/// samples: 8 sub-texel bits of 2048 texels keep every position and bump
/// offset inside an `i32`.
pub const MAX_SIDE: u32 = 2048;

fn refused(stage: Option<usize>, what: &'static str) -> ReferenceError {
    ReferenceError::NotModelledByExactTier { stage, what }
}

/// `Ok` when the exact tier can evaluate `setup` with `textures`, else
/// the first thing it refuses: fog computed from the depth (table fog, and
/// the vertex fog modes texstage computes the same way per pixel); and on
/// each active stage with a texture bound: `D3DTTFF_PROJECTED` taking
/// effect on a 2D stage (the reference never projects cube coordinates),
/// a stage that mipmaps (MIPFILTER not NONE, whatever the level count),
/// MIN ≠ MAG filters, a texture over [`MAX_SIDE`] texels a side.
pub fn check(
    setup: &StageSetup,
    textures: &[Option<StageTexture<'_>>; MAX_STAGES],
) -> Result<(), ReferenceError> {
    if setup.render.fog().is_some_and(|f| f != FogFormula::SpecularAlpha) {
        return Err(refused(
            None,
            "fog computed from the depth (table fog or a vertex fog mode: exp and division)",
        ));
    }
    for (n, stage) in setup.stages.iter().enumerate().take(setup.active_stage_count()) {
        let Some(t) = textures[n].filter(|t| !t.levels.is_empty()) else {
            continue;
        };
        if !t.cube && stage.transform.projected() {
            return Err(refused(Some(n), "D3DTTFF_PROJECTED coordinates (a division)"));
        }
        if t.sampler.mip_filter != MipFilter::None {
            return Err(refused(
                Some(n),
                "mipmapping (MIPFILTER not NONE: the level of detail is a log2)",
            ));
        }
        if t.sampler.min_filter != t.sampler.mag_filter {
            return Err(refused(
                Some(n),
                "different MIN and MAG filters (choosing between them needs the level of detail)",
            ));
        }
        let base = &t.levels[0];
        let side = if t.cube {
            base.width
        } else {
            base.width.max(base.height)
        };
        if side > MAX_SIDE {
            return Err(refused(Some(n), "a texture over 2048 texels a side"));
        }
    }
    Ok(())
}
