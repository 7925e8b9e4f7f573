//! A scene on a virtual card ([`texstage_model::profile`]): the first of
//! its techniques ([`Scene::techniques`]) that the card runs — every pass
//! validated, or split into passes where framebuffer blending gives the
//! same result ([`texstage_model::multipass`]) — with what the card cannot
//! store adapted ([`texstage_model::adapt`]): textures converted to a
//! format it has and shrunk to its limits, the framebuffer changed to one
//! it has, its dither pattern. A setup no technique runs is an error
//! naming each technique's refusal, never a silent approximation.

use texstage_model::adapt;
use texstage_model::binding::{Bindings, TextureKind};
use texstage_model::multipass::plan_passes;
use texstage_model::profile::Profile;
use texstage_model::scene::Scene;
use texstage_model::texture::{mip_levels, TextureImage};
use texstage_model::validate_device::Refusal;
use texstage_model::MAX_STAGES;

use texstage_shadergen::{Tier, TierKind};

use crate::error::RenderError;
use crate::prepare::{prepare_passes, PreparedSetup};

/// What a card draws for a scene.
#[derive(Debug, Clone)]
pub struct CardDraw {
    /// The technique drawn (the scene's own, or a fallback's name).
    pub technique: String,
    /// 0 for the scene's own technique, n for its n-th fallback.
    pub fallback: usize,
    /// The technique as a scene (setup, geometry, passes), its target
    /// format the card's.
    pub scene: Scene,
    /// The passes drawn, in order, each knowing the scene pass whose
    /// geometry it draws ([`PreparedSetup::pass`]).
    pub passes: Vec<PreparedSetup>,
    /// How each drawn pass came about ("one pass", "stage 2 (MODULATE2X)
    /// as a pass blended DESTCOLOR / SRCCOLOR").
    pub pass_notes: Vec<String>,
    /// What was adapted to the card (texture formats and sizes, framebuffer).
    pub adapted: Vec<String>,
    /// The techniques tried before this one, with why the card refused each.
    pub refused: Vec<(String, Refusal)>,
}

impl CardDraw {
    /// The number of passes drawn.
    pub fn pass_count(&self) -> usize {
        self.passes.len()
    }
}

/// Why a scene cannot be drawn on a card.
#[derive(Debug, thiserror::Error)]
pub enum CardError {
    /// No technique validates, even split into passes.
    #[error("{card} cannot draw {scene}: {}", refusal_list(.refused))]
    Refused {
        /// The card's name.
        card: String,
        /// The scene file.
        scene: String,
        /// Each technique with the card's answer.
        refused: Vec<(String, Refusal)>,
    },
    /// A technique could not be loaded.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The technique the card runs uses a state the exact tier refuses
    /// ([`crate::exact::check_passes`]).
    #[error(transparent)]
    Exact(#[from] Box<crate::exact::ExactRefusal>),
}

fn refusal_list(refused: &[(String, Refusal)]) -> String {
    refused
        .iter()
        .map(|(t, r)| format!("\n  technique {t:?}: {}", r.to_string().replace('\n', "\n    ")))
        .collect::<String>()
        + "\n  help: add a [[fallback]] technique the card can run (docs/scene-format.md, \"Fallback techniques\")"
}

/// The first technique of `scene` that `profile` runs, adapted to it, at the fast tier.
pub fn plan_on_card(scene: &Scene, profile: &Profile) -> Result<CardDraw, CardError> {
    plan_on_card_at(scene, profile, TierKind::Fast)
}

/// [`plan_on_card`] with every pass drawn at `tier` with the card's
/// combiner precision ([`PreparedSetup::tier`]; docs/tiers.md). At the
/// exact tier, a drawn pass that uses a state the tier refuses is a
/// [`CardError::Exact`].
pub fn plan_on_card_at(scene: &Scene, profile: &Profile, tier: TierKind) -> Result<CardDraw, CardError> {
    Techniques::new(scene).plan_at(profile, tier)
}

/// A scene's techniques ([`Scene::techniques`]), each prepared (setups
/// loaded, textures decoded and bound) the first time a card asks for it
/// and kept: planning one scene on many cards (`validate --all-profiles`,
/// `compare`, `bench`) prepares each technique once.
#[derive(Debug)]
pub struct Techniques {
    scene_file: String,
    techniques: Vec<(Scene, Option<Vec<PreparedSetup>>)>,
}

impl Techniques {
    /// `scene`'s own technique and its fallbacks, none prepared yet.
    pub fn new(scene: &Scene) -> Self {
        Self {
            scene_file: scene.file.display().to_string(),
            techniques: scene.techniques().into_iter().map(|t| (t, None)).collect(),
        }
    }

    /// Technique `n`'s passes as written, prepared on first use.
    fn prepared(&mut self, n: usize) -> Result<&[PreparedSetup], RenderError> {
        let (scene, slot) = &mut self.techniques[n];
        if slot.is_none() {
            *slot = Some(prepare_passes(scene)?);
        }
        Ok(slot.as_deref().unwrap_or_default())
    }

    /// The scene's own technique's passes as written (what ValidateDevice
    /// is asked about).
    pub fn own_passes(&mut self) -> Result<&[PreparedSetup], RenderError> {
        self.prepared(0)
    }

    /// The first technique `profile` runs, adapted to it, every pass at
    /// `tier` with the card's combiner precision.
    pub fn plan_at(&mut self, profile: &Profile, tier: TierKind) -> Result<CardDraw, CardError> {
        let mut refused = Vec::new();
        for n in 0..self.techniques.len() {
            let planned = plan_technique(self.prepared(n)?, profile);
            let technique = &self.techniques[n].0;
            match planned {
                Ok((passes, pass_notes)) => {
                    let mut draw = CardDraw {
                        technique: technique.technique.clone(),
                        fallback: n,
                        scene: technique.clone(),
                        passes,
                        pass_notes,
                        adapted: Vec::new(),
                        refused,
                    };
                    adapt_draw(&mut draw, profile);
                    draw.passes = std::mem::take(&mut draw.passes)
                        .into_iter()
                        .map(|p| p.at_tier(tier, profile))
                        .collect();
                    if tier == TierKind::Exact {
                        crate::exact::check_passes(&self.scene_file, &draw.passes)?;
                    }
                    return Ok(draw);
                }
                Err(r) => refused.push((technique.technique.clone(), r)),
            }
        }
        Err(CardError::Refused {
            card: profile.card.clone(),
            scene: self.scene_file.clone(),
            refused,
        })
    }
}

/// Every pass of a technique planned on the card, or the first refusal.
fn plan_technique(
    prepared: &[PreparedSetup],
    profile: &Profile,
) -> Result<(Vec<PreparedSetup>, Vec<String>), Refusal> {
    let mut passes = Vec::new();
    let mut notes = Vec::new();
    for p in prepared {
        let plan = plan_passes(&p.setup, &p.stage_textures(), profile)?;
        let split = plan.is_split();
        for planned in plan.passes {
            let bindings = Bindings(std::array::from_fn(|i| {
                planned
                    .stage_of
                    .get(i)
                    .and_then(|&orig| p.bindings.get(orig).cloned())
            }));
            let formats = std::array::from_fn(|i| planned.stage_of.get(i).and_then(|&orig| p.formats[orig]));
            notes.push(if split {
                format!("scene pass {}: {}", p.pass + 1, planned.how)
            } else {
                format!("scene pass {}: one pass", p.pass + 1)
            });
            passes.push(PreparedSetup {
                setup: planned.setup,
                bindings,
                formats,
                pass: p.pass,
                dither: profile.dither.value.clone(),
                tier: Tier::Fast,
            });
        }
    }
    Ok((passes, notes))
}

/// Textures converted and shrunk, the framebuffer changed, as the card needs.
fn adapt_draw(draw: &mut CardDraw, profile: &Profile) {
    let target = adapt::framebuffer_format(profile, draw.scene.format);
    if target != draw.scene.format {
        draw.adapted.push(format!(
            "framebuffer {:?} -> {target:?} (the card has {})",
            draw.scene.format,
            profile
                .framebuffer_formats
                .value
                .iter()
                .map(|f| format!("{f:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        draw.scene.format = target;
    }
    for (n, pass) in draw.passes.iter_mut().enumerate() {
        for stage in 0..MAX_STAGES {
            let (Some(binding), Some(format)) = (pass.bindings.get(stage), pass.formats[stage]) else {
                continue;
            };
            let mut base = binding.base().clone();
            let mut changed = false;
            if let Some(stored) = adapt::texture_format(profile, format) {
                if stored != format && !base.is_float() {
                    if let Some(q) = stored.quantise(&base) {
                        draw.adapted.push(format!(
                            "pass {} stage {stage}: texture {format} -> {stored} (the card lacks {format})",
                            n + 1
                        ));
                        base = q;
                        pass.formats[stage] = Some(stored);
                        changed = true;
                    }
                }
            }
            let (limit, what) = match binding.kind() {
                TextureKind::Flat => (profile.max_texture_size.value, "MaxTextureWidth/Height"),
                TextureKind::Cube => (profile.cube_maps.value.unwrap_or(u32::MAX), "the cube face limit"),
            };
            let extent = binding.extent();
            let halvings = adapt::halvings_to_fit(extent, limit);
            if halvings > 0 {
                base = shrink(&base, binding.kind(), halvings);
                let now = match binding.kind() {
                    TextureKind::Flat => [base.width, base.height],
                    TextureKind::Cube => [base.width, base.width],
                };
                draw.adapted.push(format!(
                    "pass {} stage {stage}: texture {}x{} -> {}x{} ({what} = {limit})",
                    n + 1,
                    extent[0],
                    extent[1],
                    now[0],
                    now[1]
                ));
                changed = true;
            }
            if binding.kind() == TextureKind::Flat {
                let before = [base.width, base.height];
                for _ in 0..adapt::halvings_to_aspect(before, profile.max_texture_aspect.value) {
                    base = adapt::halve_axis(&base, base.width > base.height);
                }
                if [base.width, base.height] != before {
                    draw.adapted.push(format!(
                        "pass {} stage {stage}: texture {}x{} -> {}x{} (max aspect {})",
                        n + 1,
                        before[0],
                        before[1],
                        base.width,
                        base.height,
                        profile.max_texture_aspect.value
                    ));
                    changed = true;
                }
            }
            if changed {
                pass.bindings.0[stage] = Some(binding.rebuilt(base));
            }
        }
    }
}

/// `image` halved `times` times: the box-filtered mip level the card
/// would sample at the largest size it takes.
fn shrink(image: &TextureImage, kind: TextureKind, times: u32) -> TextureImage {
    let levels = match kind {
        TextureKind::Flat => mip_levels(image),
        TextureKind::Cube => texstage_model::cube::cube_mip_levels(image),
    };
    levels
        .into_iter()
        .nth(times as usize - 1)
        .unwrap_or_else(|| image.clone())
}
