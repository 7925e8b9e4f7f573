//! What the viewer shows and how it draws it, apart from the window: the
//! scene last read without error, the card, tier and animation frame, and
//! the last good image. A frame is drawn exactly as `texstage render`
//! draws it (`prepare_at`, then `render`'s `draw_prepared` on the same
//! [`texstage::Renderer`]); the window is only another target for its
//! pixels. A scene that no longer parses, or a setup that no longer
//! draws, leaves the last good image up and the error (with its
//! `file:line:col`) in the title and on stderr.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use texstage_model::profile::Profile;
use texstage_model::scene::Scene;
use texstage_shadergen::TierKind;

use super::control::Action;

/// A drawn frame and what drew it.
pub(crate) struct Shown {
    pub width: u32,
    pub height: u32,
    /// RGBA8 rows, top first: the frame, or its difference heat map.
    pub rgba8: Vec<u8>,
    /// The technique drawn, e.g. `dot3` or `emboss (fallback)`.
    pub technique: String,
    pub passes: usize,
    /// Wall-clock milliseconds the draw took (prepare, draw, read back).
    pub ms: f64,
    /// The difference view's largest difference (1/255 steps), when shown.
    pub difference_max: Option<u8>,
}

/// The viewer's state (see the module notes).
pub(crate) struct Viewer {
    pub scene_path: PathBuf,
    /// `--size`: the render target's size instead of the scene's.
    pub size: Option<[u32; 2]>,
    /// The scene as last read without error.
    pub scene: Option<Scene>,
    /// `None` first (the scene as written), then every built-in profile.
    pub profiles: Vec<Option<Profile>>,
    pub profile: usize,
    pub tier: TierKind,
    pub frame: u32,
    pub paused: bool,
    pub difference: bool,
    /// The last good image.
    pub shown: Option<Shown>,
    /// Why the scene last failed to read, when it did.
    pub load_error: Option<String>,
    /// Why the last draw failed (a setup that does not parse, a card
    /// that refuses the tier), when it did.
    pub draw_error: Option<String>,
    /// The state changed since `shown` was drawn.
    pub dirty: bool,
    /// Print card lines and warnings with the next draw (a new scene, card or tier).
    announce: bool,
}

impl Viewer {
    /// The viewer of `scene_path`, the scene read (an error is kept, not returned).
    pub(crate) fn new(
        scene_path: &Path,
        size: Option<[u32; 2]>,
        profile: Option<Profile>,
        tier: TierKind,
        frame: u32,
    ) -> Viewer {
        let mut profiles: Vec<Option<Profile>> = vec![None];
        profiles.extend(texstage_model::profile::builtin().into_iter().map(Some));
        let index = match profile {
            None => 0,
            Some(p) => match profiles.iter().position(|q| q.as_ref().is_some_and(|q| q == &p)) {
                Some(i) => i,
                None => {
                    profiles.push(Some(p));
                    profiles.len() - 1
                }
            },
        };
        let mut viewer = Viewer {
            scene_path: scene_path.to_path_buf(),
            size,
            scene: None,
            profiles,
            profile: index,
            tier,
            frame,
            paused: false,
            difference: false,
            shown: None,
            load_error: None,
            draw_error: None,
            dirty: true,
            announce: true,
        };
        viewer.reload();
        viewer
    }

    /// Re-reads the scene file; on error keeps the last good scene.
    pub(crate) fn reload(&mut self) {
        match Scene::load(&self.scene_path) {
            Ok(mut scene) => {
                if let Some(size) = self.size {
                    scene.size = size;
                }
                self.scene = Some(scene);
                self.load_error = None;
            }
            Err(e) => self.load_error = Some(report(&anyhow::Error::from(e))),
        }
        self.dirty = true;
        self.announce = true;
    }

    /// The error shown: the scene's own first, then the draw's.
    pub(crate) fn error(&self) -> Option<&str> {
        self.load_error.as_deref().or(self.draw_error.as_deref())
    }

    /// The current card, `None` for the scene as written.
    pub(crate) fn profile(&self) -> Option<&Profile> {
        self.profiles[self.profile].as_ref()
    }

    /// Selects the profile named `name` (`None`: as written).
    pub(crate) fn select_profile(&mut self, name: Option<&str>) -> Result<()> {
        let index = match name {
            None => 0,
            Some(n) => match self
                .profiles
                .iter()
                .position(|p| p.as_ref().is_some_and(|p| p.name == n))
            {
                Some(i) => i,
                None => {
                    // The lookup's own message lists the profiles there are.
                    texstage_model::profile::find(n)?;
                    anyhow::bail!("no profile {n:?}")
                }
            },
        };
        self.set_profile(index);
        Ok(())
    }

    fn set_profile(&mut self, index: usize) {
        self.profile = index;
        self.dirty = true;
        self.announce = true;
    }

    pub(crate) fn set_tier(&mut self, tier: TierKind) {
        self.tier = tier;
        self.dirty = true;
        self.announce = true;
    }

    /// Shows animation frame `frame`, paused.
    pub(crate) fn set_frame(&mut self, frame: u32) {
        self.frame = frame;
        self.paused = true;
        self.dirty = true;
    }

    /// Whether the frame counter moves on by itself.
    pub(crate) fn animating(&self) -> bool {
        !self.paused && self.scene.as_ref().is_some_and(Scene::is_animated)
    }

    /// After a frame is shown: the next animation frame, when animating.
    pub(crate) fn advance(&mut self) {
        if self.animating() {
            self.frame = self.frame.wrapping_add(1);
            self.dirty = true;
        }
    }

    /// Applies a key's action, except those the window itself handles
    /// (screenshot, reload, quit); returns `false` for those.
    pub(crate) fn apply(&mut self, action: &Action) -> bool {
        let n = self.profiles.len();
        let tiers = TierKind::ALL;
        let tier_at = tiers.iter().position(|&t| t == self.tier).unwrap_or(0);
        match action {
            Action::NextProfile => self.set_profile((self.profile + 1) % n),
            Action::PreviousProfile => self.set_profile((self.profile + n - 1) % n),
            Action::NextTier => self.set_tier(tiers[(tier_at + 1) % tiers.len()]),
            Action::PreviousTier => self.set_tier(tiers[(tier_at + tiers.len() - 1) % tiers.len()]),
            Action::TogglePause => self.paused = !self.paused,
            Action::StepForward => self.set_frame(self.frame.saturating_add(1)),
            Action::StepBack => self.set_frame(self.frame.saturating_sub(1)),
            Action::ToggleDifference => {
                self.difference = !self.difference;
                self.dirty = true;
            }
            Action::Screenshot | Action::Reload | Action::Quit => return false,
        }
        true
    }

    /// Draws the current frame if anything changed; an error keeps the
    /// last good image and is reported.
    pub(crate) fn draw(&mut self, renderer: &mut texstage::Renderer) {
        if !self.dirty {
            return;
        }
        self.dirty = false;
        let Some(scene) = &self.scene else { return };
        let start = Instant::now();
        let announce = std::mem::take(&mut self.announce);
        match self.draw_frame(scene, renderer, announce) {
            Ok(mut shown) => {
                shown.ms = start.elapsed().as_secs_f64() * 1e3;
                self.shown = Some(shown);
                self.draw_error = None;
            }
            Err(e) => self.draw_error = Some(report(&e)),
        }
    }

    fn draw_frame(&self, scene: &Scene, renderer: &mut texstage::Renderer, announce: bool) -> Result<Shown> {
        let profile = self.profile();
        let frame_scene = scene.at_frame(self.frame);
        let (prepared, passes, card_lines) = crate::cmd::prepare_at(frame_scene.clone(), profile, self.tier)?;
        let technique = match (profile, card_lines.first()) {
            (Some(p), Some(line)) => line
                .strip_prefix(&format!("{} on {}: ", prepared.file.display(), p.card))
                .and_then(|t| t.rsplit_once(", ").map(|(t, _)| t.to_owned()))
                .unwrap_or_else(|| line.clone()),
            _ => prepared.technique.clone(),
        };
        let out = crate::cmd::render::draw_prepared(renderer, &prepared, &passes, &card_lines, 1, announce)?;
        let mut shown = Shown {
            width: out.width,
            height: out.height,
            rgba8: out.rgba8,
            technique,
            passes: passes.len(),
            ms: 0.0,
            difference_max: None,
        };
        if self.difference {
            let reference = texstage_model::profile::find("reference")?;
            let (r_scene, r_passes, r_lines) =
                crate::cmd::prepare_at(frame_scene, Some(&reference), self.tier)?;
            let r = crate::cmd::render::draw_prepared(renderer, &r_scene, &r_passes, &r_lines, 1, false)?;
            let panel = |title: &str, rgba8: &[u8], w, h| texstage::sheet::Panel {
                title: title.to_owned(),
                lines: Vec::new(),
                width: w,
                height: h,
                rgba8: Some(rgba8.to_vec()),
            };
            let d = texstage::sheet::heatmap::difference(
                &panel("reference", &r.rgba8, r.width, r.height),
                &panel("shown", &shown.rgba8, shown.width, shown.height),
            )?;
            shown.rgba8 = d.heat_map().rgba8;
            shown.difference_max = Some(d.max);
        }
        Ok(shown)
    }

    /// The window title: scene, card, tier, technique, passes, ms/frame,
    /// frame, and the error when there is one.
    pub(crate) fn title(&self) -> String {
        let name = self.scene_path.file_name().map_or_else(
            || self.scene_path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let card = self.profile().map_or("as written", |p| p.card.as_str());
        let mut parts = vec![
            format!("texstage view {name}"),
            card.to_owned(),
            self.tier.name().to_owned(),
        ];
        if let Some(s) = &self.shown {
            parts.push(s.technique.clone());
            parts.push(format!(
                "{} pass{}",
                s.passes,
                if s.passes == 1 { "" } else { "es" }
            ));
            parts.push(format!("{:.1} ms/frame", s.ms));
            if let Some(max) = s.difference_max {
                parts.push(format!("difference from reference, max {max}/255"));
            }
        }
        let animated = self.scene.as_ref().is_some_and(Scene::is_animated);
        if animated || self.frame != 0 {
            parts.push(format!(
                "frame {}{}",
                self.frame,
                if self.paused { " (paused)" } else { "" }
            ));
        }
        if let Some(e) = self.error() {
            parts.push(format!("ERROR {}", e.lines().next().unwrap_or_default()));
        }
        parts.join(" | ")
    }

    /// A screenshot name in the current directory that does not exist yet:
    /// `SCENE-CARD-TIER-fFRAME.png`, then `-2`, `-3`, ...
    pub(crate) fn screenshot_name(&self) -> PathBuf {
        let stem = self
            .scene_path
            .file_stem()
            .map_or_else(|| "scene".to_owned(), |s| s.to_string_lossy().into_owned());
        let card = self.profile().map_or("as-written", |p| p.name.as_str());
        let base = format!("{stem}-{card}-{}-f{}", self.tier.name(), self.frame);
        (1..)
            .map(|n| {
                if n == 1 {
                    PathBuf::from(format!("{base}.png"))
                } else {
                    PathBuf::from(format!("{base}-{n}.png"))
                }
            })
            .find(|p| !p.exists())
            .unwrap_or_else(|| PathBuf::from(format!("{base}.png")))
    }
}

/// Prints an error on stderr as `texstage` prints one (message, then
/// causes it does not already show) and returns that text.
fn report(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let cause = cause.to_string();
        if !text.contains(&cause) {
            text.push_str(&format!("\n  caused by: {cause}"));
        }
    }
    eprintln!("texstage view: {text}");
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    fn viewer() -> Viewer {
        let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/dot3_sphere.toml");
        Viewer::new(&scene, Some([64, 32]), None, TierKind::Fast, 0)
    }

    #[test]
    fn keys_cycle_cards_and_tiers_and_step_frames() {
        let mut v = viewer();
        assert!(v.load_error.is_none(), "{:?}", v.load_error);
        assert_eq!(v.scene.as_ref().map(|s| s.size), Some([64, 32]), "--size");
        assert!(v.animating(), "dot3_sphere's light orbits");
        let n = v.profiles.len();
        assert!(n > 2);
        assert!(v.apply(&Action::PreviousProfile));
        assert_eq!(
            v.profile,
            n - 1,
            "back from the scene as written wraps to the last card"
        );
        assert!(v.apply(&Action::NextProfile));
        assert_eq!((v.profile, v.profile().map(|p| p.name.as_str())), (0, None));
        v.apply(&Action::NextTier);
        v.apply(&Action::NextTier);
        assert_eq!(v.tier, TierKind::Exact);
        v.apply(&Action::NextTier);
        assert_eq!(v.tier, TierKind::Fast);
        v.apply(&Action::PreviousTier);
        assert_eq!(v.tier, TierKind::Exact);
        v.apply(&Action::StepBack);
        assert_eq!((v.frame, v.paused), (0, true), "frame 0 has no frame before it");
        v.apply(&Action::StepForward);
        assert_eq!(v.frame, 1);
        assert!(!v.animating(), "a step pauses");
        v.apply(&Action::TogglePause);
        assert!(v.animating());
        assert!(!v.apply(&Action::Screenshot), "the window saves screenshots");
        v.select_profile(Some("voodoo3")).unwrap();
        assert_eq!(v.profile().map(|p| p.name.as_str()), Some("voodoo3"));
        let e = v.select_profile(Some("voodoo9")).unwrap_err().to_string();
        assert!(e.contains("voodoo9"), "{e}");
        let name = v.screenshot_name();
        assert!(
            name.to_string_lossy().starts_with("dot3_sphere-voodoo3-exact-f1"),
            "{name:?}"
        );
    }

    #[test]
    fn a_scene_that_does_not_parse_is_an_error_with_its_location_not_a_panic() {
        let dir = tempfile::tempdir().unwrap();
        let scene = dir.path().join("bad.toml");
        std::fs::write(&scene, "setup = \"a.tss\"\nsize = [0, 4]\n").unwrap();
        let v = Viewer::new(&scene, None, None, TierKind::Fast, 0);
        let e = v.error().expect("an error");
        assert!(e.contains("bad.toml:2:"), "{e}");
        assert!(v.scene.is_none() && v.shown.is_none());
        assert!(v.title().contains("ERROR"), "{}", v.title());
    }
}
