//! One module per `texstage` subcommand.

pub(crate) mod bench;
pub(crate) mod bench_report;
pub(crate) mod bench_shaders;
pub(crate) mod check;
pub(crate) mod compare;
pub(crate) mod explain;
pub(crate) mod info;
pub(crate) mod keys;
pub(crate) mod numbers;
pub(crate) mod profiles;
pub(crate) mod render;
pub(crate) mod sheet;
pub(crate) mod sweep;
pub(crate) mod trace;
pub(crate) mod validate;
pub(crate) mod view;

use anyhow::Result;
use texstage::render::PreparedSetup;
use texstage_model::profile::Profile;
use texstage_model::scene::Scene;
use texstage_shadergen::TierKind;

/// The scene's passes as drawn, every pass at `tier` (docs/tiers.md): as
/// written without a profile (at the `reference` profile's precision,
/// float: the quantized tier then draws as the fast one, up to its 8-bit
/// inputs); on a card, the technique it runs, its passes and adapted
/// textures at the card's combiner precision, with lines saying which, for
/// `render`, `trace` and `explain`.
pub(crate) fn prepare_at(
    scene: Scene,
    profile: Option<&Profile>,
    tier: TierKind,
) -> Result<(Scene, Vec<PreparedSetup>, Vec<String>)> {
    let Some(p) = profile else {
        let reference = texstage_model::profile::find("reference")?;
        let passes: Vec<PreparedSetup> = texstage::render::prepare_passes(&scene)?
            .into_iter()
            .map(|pass| pass.at_tier(tier, &reference))
            .collect();
        if tier == TierKind::Exact {
            texstage::exact::check_passes(&scene.file.display().to_string(), &passes)?;
        }
        return Ok((scene, passes, Vec::new()));
    };
    let draw = texstage::card::plan_on_card_at(&scene, p, tier)?;
    let mut lines = vec![format!(
        "{} on {}: {}",
        scene.file.display(),
        p.card,
        validate::draws_text(&draw)
    )];
    for (technique, r) in &draw.refused {
        lines.push(format!("  technique {technique:?} refused: {}", r.error.name()));
    }
    for note in draw.pass_notes.iter().chain(&draw.adapted) {
        lines.push(format!("  {note}"));
    }
    Ok((draw.scene, draw.passes, lines))
}
