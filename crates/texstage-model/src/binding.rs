//! What is bound to each texture stage, built once when a scene is
//! prepared: the texture's kind (2D or cube), its levels as the stage
//! samples them, and the stage's sampler state.
//!
//! One [`Bindings`] is what the shader key reads ([`Bindings::kinds`]),
//! what the CPU reference samples and what the GPU glue uploads, so the
//! levels are built here, once, instead of per draw and per comparison:
//!
//! - level 0 is the stage image ([`stage_image`]): a bump stage's RGBA8
//!   texture of no declared format decoded to signed du/dv
//!   ([`TextureImage::bump_decoded`], float-stored so filtering sees the
//!   signed values); any other image as loaded;
//! - with MIPFILTER POINT or LINEAR ([`SamplerState::uses_mips`]) the
//!   box-filtered chain follows ([`crate::texture::mip_levels`]; a cube's
//!   per-face [`crate::cube::cube_mip_levels`]); with NONE, level 0 only.

use crate::sampler::SamplerState;
use crate::scene_texture::TextureSource;
use crate::texture::{self, TextureImage};
use crate::{StageSetup, MAX_STAGES};

/// What kind of texture a stage has bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TextureKind {
    /// A 2D texture, sampled with (u, v).
    Flat,
    /// A cube map: six square faces stacked in one image
    /// ([`crate::cube::CubeTexture::stacked`]), sampled with (u, v, w).
    Cube,
}

impl TextureKind {
    /// The kind a scene texture entry binds (`kind = "cube"` or a 2D texture).
    pub fn of_source(source: &TextureSource) -> Self {
        match source {
            TextureSource::Cube(_) => TextureKind::Cube,
            TextureSource::File { .. } | TextureSource::Inline { .. } => TextureKind::Flat,
        }
    }
}

/// Each stage's bound texture kind, `None` where nothing is bound: all a
/// shader key needs to know about the bindings.
pub type StageKinds = [Option<TextureKind>; MAX_STAGES];

/// 2D textures on the stages `mask` marks, nothing elsewhere.
pub fn flat_kinds(mask: &[bool; MAX_STAGES]) -> StageKinds {
    mask.map(|bound| bound.then_some(TextureKind::Flat))
}

/// What a stage setup and a scene's `[textures]` entries bind, before any
/// file is loaded: the setup's `SetTexture` calls (2D), overridden by the
/// scene's entries (2D or cube). What [`Bindings::kinds`] gives once the
/// textures are loaded by texstage's `prepare`.
pub fn declared_kinds(setup: &StageSetup, sources: &[(usize, TextureSource)]) -> StageKinds {
    let mut kinds: StageKinds =
        std::array::from_fn(|n| setup.textures[n].as_ref().map(|_| TextureKind::Flat));
    for (stage, source) in sources {
        if let Some(k) = kinds.get_mut(*stage) {
            *k = Some(TextureKind::of_source(source));
        }
    }
    kinds
}

/// True when stage `stage` of `setup` is a bump stage (colour op
/// BUMPENVMAP or BUMPENVMAPLUMINANCE).
fn is_bump_stage(setup: &StageSetup, stage: usize) -> bool {
    setup.stages.get(stage).is_some_and(|s| s.color.op.is_bump())
}

/// The image stage `stage` samples: a bump stage's RGBA8 texture of no
/// declared format decoded as `X8L8V8U8`-like signed du/dv and unsigned L
/// ([`TextureImage::bump_decoded`], float-stored so the GPU filters the
/// signed values); any other image as it is.
pub fn stage_image(setup: &StageSetup, stage: usize, image: TextureImage) -> TextureImage {
    if is_bump_stage(setup, stage) {
        image.bump_decoded()
    } else {
        image
    }
}

/// A scene texture as bump stage `stage` reads it, before [`stage_image`]:
/// a texture in a named unsigned format is read as the unsigned values it
/// holds (du, dv in 0..1, as Direct3D reads unsigned data; BUMPENVMAP over
/// such formats failed ValidateDevice on most cards), so it is float-stored
/// here and [`stage_image`] leaves it alone. Signed formats are float
/// already; a PNG of no named format keeps the `X8L8V8U8`-like reading; any
/// other stage gets `image` unchanged.
pub fn bump_view(
    setup: &StageSetup,
    stage: usize,
    source: &TextureSource,
    image: TextureImage,
) -> TextureImage {
    let named_unsigned = match source {
        TextureSource::File { format, .. } => format.is_some_and(|f| !f.is_signed()),
        TextureSource::Inline { format, .. } => !format.is_signed(),
        TextureSource::Cube(_) => false,
    };
    if !is_bump_stage(setup, stage) || !named_unsigned || image.is_float() {
        return image;
    }
    let texels: Vec<[f32; 4]> = image
        .rgba8
        .chunks_exact(4)
        .map(|t| [0, 1, 2, 3].map(|c| f32::from(t[c]) / 255.0))
        .collect();
    TextureImage::from_f32(image.width, image.height, &texels)
}

/// One stage's bound texture: its kind, the levels it samples (level 0
/// first) and its sampler state. Built only by [`StageBinding::new`], so
/// the levels always agree with the sampler state and there is a level 0.
#[derive(Debug, Clone, PartialEq)]
pub struct StageBinding {
    kind: TextureKind,
    levels: Vec<TextureImage>,
    sampler: SamplerState,
}

impl StageBinding {
    /// Stage `stage`'s binding of `image` (a cube's faces stacked) under
    /// `setup`: the stage image and, when the stage mipmaps, its chain.
    pub fn new(setup: &StageSetup, stage: usize, image: TextureImage, kind: TextureKind) -> Self {
        let sampler = setup.samplers.get(stage).copied().unwrap_or_default();
        let levels = match kind {
            TextureKind::Flat => {
                let base = stage_image(setup, stage, image);
                let below = if sampler.uses_mips() {
                    texture::mip_levels(&base)
                } else {
                    Vec::new()
                };
                std::iter::once(base).chain(below).collect()
            }
            // Cube faces are sampled as stored: bump decoding is for 2D
            // textures only.
            TextureKind::Cube => {
                let below = if sampler.uses_mips() {
                    crate::cube::cube_mip_levels(&image)
                } else {
                    Vec::new()
                };
                std::iter::once(image).chain(below).collect()
            }
        };
        Self {
            kind,
            levels,
            sampler,
        }
    }

    /// The same binding (kind, sampler) with `base` as its level 0, the
    /// chain rebuilt from it when the stage mipmaps: a texture converted or
    /// shrunk for a card ([`crate::adapt`]). `base` is taken as the stage
    /// samples it (not bump-decoded again).
    pub fn rebuilt(&self, base: TextureImage) -> Self {
        let below = match (self.sampler.uses_mips(), self.kind) {
            (false, _) => Vec::new(),
            (true, TextureKind::Flat) => texture::mip_levels(&base),
            (true, TextureKind::Cube) => crate::cube::cube_mip_levels(&base),
        };
        Self {
            kind: self.kind,
            levels: std::iter::once(base).chain(below).collect(),
            sampler: self.sampler,
        }
    }

    /// 2D or cube.
    pub fn kind(&self) -> TextureKind {
        self.kind
    }

    /// Level 0 first; more only when [`SamplerState::uses_mips`]. A cube's
    /// levels are each six stacked square faces.
    pub fn levels(&self) -> &[TextureImage] {
        &self.levels
    }

    /// The stage's `D3DSAMP_*` state.
    pub fn sampler(&self) -> &SamplerState {
        &self.sampler
    }

    /// Level 0.
    pub fn base(&self) -> &TextureImage {
        &self.levels[0]
    }

    /// The levels below level 0.
    pub fn mips(&self) -> &[TextureImage] {
        &self.levels[1..]
    }

    /// Width and height of one layer of level 0: a cube's face size, a 2D
    /// texture's own.
    pub fn extent(&self) -> [u32; 2] {
        let base = self.base();
        match self.kind {
            TextureKind::Flat => [base.width, base.height],
            TextureKind::Cube => [base.width, base.width],
        }
    }

    /// Layers per level: six for a cube, one for a 2D texture.
    pub fn layers(&self) -> u32 {
        match self.kind {
            TextureKind::Flat => 1,
            TextureKind::Cube => 6,
        }
    }
}

/// Every stage's [`StageBinding`], `None` where no texture is bound.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bindings(pub [Option<StageBinding>; MAX_STAGES]);

impl Bindings {
    /// The bindings of `textures` (each image with its kind) under `setup`.
    pub fn new(setup: &StageSetup, textures: [Option<(TextureImage, TextureKind)>; MAX_STAGES]) -> Self {
        let mut stage = 0;
        Self(textures.map(|t| {
            let binding = t.map(|(image, kind)| StageBinding::new(setup, stage, image, kind));
            stage += 1;
            binding
        }))
    }

    /// [`Bindings::new`] with 2D textures only.
    pub fn flat(setup: &StageSetup, textures: [Option<TextureImage>; MAX_STAGES]) -> Self {
        Self::new(setup, textures.map(|t| t.map(|image| (image, TextureKind::Flat))))
    }

    /// Stage `stage`'s binding.
    pub fn get(&self, stage: usize) -> Option<&StageBinding> {
        self.0.get(stage).and_then(Option::as_ref)
    }

    /// Which stages have a texture.
    pub fn bound_mask(&self) -> [bool; MAX_STAGES] {
        std::array::from_fn(|n| self.0[n].is_some())
    }

    /// Each stage's texture kind.
    pub fn kinds(&self) -> StageKinds {
        std::array::from_fn(|n| self.0[n].as_ref().map(|b| b.kind))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::MipFilter;
    use crate::TextureOp;

    #[test]
    fn cube_chains_have_face_mips_only_when_the_stage_mipmaps() {
        let mut setup = StageSetup::default();
        let cube = crate::cube::CubeTexture::normalization(4).stacked();
        let b = StageBinding::new(&setup, 2, cube.clone(), TextureKind::Cube);
        assert_eq!((b.levels().len(), b.extent(), b.layers()), (1, [4, 4], 6));
        setup.samplers[2].mip_filter = MipFilter::Point;
        let b = StageBinding::new(&setup, 2, cube, TextureKind::Cube);
        let heights: Vec<u32> = b.levels().iter().map(|l| l.height).collect();
        assert_eq!(heights, [24, 12, 6]);
    }

    #[test]
    fn mips_follow_the_mip_filter() {
        let mut setup = StageSetup::default();
        let image = TextureImage::solid(8, 4, [9; 4]);
        assert!(StageBinding::new(&setup, 0, image.clone(), TextureKind::Flat)
            .mips()
            .is_empty());
        setup.samplers[0].mip_filter = MipFilter::Linear;
        let b = StageBinding::new(&setup, 0, image, TextureKind::Flat);
        assert_eq!((b.levels().len(), b.extent()), (4, [8, 4]));
        assert_eq!(b.sampler().mip_filter, MipFilter::Linear);
    }

    #[test]
    fn a_bump_stage_samples_its_texture_decoded() {
        let mut setup = StageSetup::default();
        setup.stages[1].color.op = TextureOp::BumpEnvMap;
        let image = TextureImage::solid(2, 2, [255, 1, 128, 7]);
        let bindings = Bindings::flat(&setup, std::array::from_fn(|_| Some(image.clone())));
        assert!(!bindings.get(0).unwrap().base().is_float());
        assert_eq!(bindings.get(1).unwrap().base(), &image.bump_decoded());
    }

    #[test]
    fn masks_and_kinds_say_what_is_bound() {
        let setup = StageSetup::default();
        let mut t: [Option<(TextureImage, TextureKind)>; MAX_STAGES] = Default::default();
        t[1] = Some((TextureImage::solid(1, 1, [0; 4]), TextureKind::Flat));
        t[3] = Some((
            crate::cube::CubeTexture::normalization(1).stacked(),
            TextureKind::Cube,
        ));
        let b = Bindings::new(&setup, t);
        let mask = b.bound_mask();
        assert_eq!(mask, [false, true, false, true, false, false, false, false]);
        let kinds = b.kinds();
        assert_eq!(
            (kinds[1], kinds[3], kinds[0]),
            (Some(TextureKind::Flat), Some(TextureKind::Cube), None)
        );
    }
}
