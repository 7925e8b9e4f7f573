//! Level of detail and mip selection, as the Vulkan specification defines
//! them ("Texel Filtering", "Scale Factor Operation, Level-of-Detail
//! Operation and Image Level(s) Selection"), with the sampler texstage
//! creates for a Direct3D 9 sampler state:
//!
//! - ρx = |(∂u/∂x·w, ∂v/∂x·h)|, ρy = |(∂u/∂y·w, ∂v/∂y·h)| for level 0 of
//!   w×h texels; λ_base = log2(max(ρx, ρy)) (the spec's exact form; lavapipe
//!   may approximate ρ for rotated footprints, not for axis-aligned ones).
//! - λ′ = λ_base + MIPMAPLODBIAS (clamped to ±15, Direct3D 9's mip limit, as DXVK does).
//! - λ = clamp(λ′, minLod, maxLod) with, for MIPFILTER NONE, minLod = 0 and
//!   maxLod = 0.25 (the spec's emulation of non-mipmapped minification:
//!   only level 0, MAG/MIN still chosen); otherwise minLod = MAXMIPLEVEL
//!   (at most the last level, as DXVK maps it) and no maxLod.
//! - λ ≤ 0 magnifies (MAGFILTER), λ > 0 minifies (MINFILTER).
//! - Level: POINT takes level 0 for λ ≤ ½, else ⌈λ + ½⌉ − 1; LINEAR blends
//!   ⌊λ⌋ and ⌊λ⌋ + 1 by frac(λ); both clamped to the last level.
//!
//! Without derivatives nothing tells magnification from minification: the
//! MAG filter and level 0 are used.

use texstage_model::TextureImage;

use crate::texture::{filtered, Filter, MipFilter, SamplerState};

/// Screen-space derivatives of one texture-coordinate set at a pixel, all
/// four components (u, v, w, q): 2D textures read (u, v), cube maps the
/// direction (u, v, w) after the texture transform ([`crate::cube`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Derivatives {
    /// (∂u/∂x, ∂v/∂x, ∂w/∂x, ∂q/∂x): per pixel to the right.
    pub dx: [f32; 4],
    /// (∂u/∂y, ∂v/∂y, ∂w/∂y, ∂q/∂y): per pixel down.
    pub dy: [f32; 4],
}

/// λ_base for a `width`×`height` level 0; −∞ for a zero footprint, 0 for
/// non-finite derivatives (which neither API defines).
pub fn lod_base(d: &Derivatives, width: u32, height: u32) -> f64 {
    let (w, h) = (f64::from(width), f64::from(height));
    if !d.dx[..2].iter().chain(&d.dy[..2]).all(|x| x.is_finite()) {
        return 0.0;
    }
    let rx = (f64::from(d.dx[0]) * w).hypot(f64::from(d.dx[1]) * h);
    let ry = (f64::from(d.dy[0]) * w).hypot(f64::from(d.dy[1]) * h);
    rx.max(ry).log2()
}

/// The clamped λ for `sampler` over a chain of `levels` levels.
pub fn lod(sampler: &SamplerState, d: &Derivatives, width: u32, height: u32, levels: usize) -> f64 {
    // The model's limit (texstage_model::sampler::MAX_LOD_BIAS).
    let bias = texstage_model::sampler::clamp_lod_bias(sampler.lod_bias);
    let lambda = lod_base(d, width, height) + f64::from(bias);
    let last = levels.saturating_sub(1) as f64;
    let (min, max) = match sampler.mip_filter {
        MipFilter::None => (0.0, 0.25),
        MipFilter::Point | MipFilter::Linear => (f64::from(sampler.max_mip_level).min(last), f64::INFINITY),
    };
    lambda.clamp(min, max)
}

/// Samples a mip chain (`levels[0]` the full image) at (u, v), choosing
/// the filter and the levels from `derivatives` (see the module docs).
pub fn sample_levels(
    levels: &[TextureImage],
    sampler: &SamplerState,
    u: f32,
    v: f32,
    derivatives: Option<&Derivatives>,
    decode: impl Fn([u8; 4]) -> [f32; 4],
) -> [f32; 4] {
    let Some(base) = levels.first() else {
        return [0.0; 4];
    };
    let lambda = derivatives.map(|d| lod(sampler, d, base.width, base.height, levels.len()));
    let last = levels.len() - 1;
    filter_levels(sampler, lambda, last, |level, filter| {
        filtered(&levels[level.min(last)], sampler, filter, u, v, &decode)
    })
}

/// The filter and level blend of the module docs for a clamped `lambda`
/// (`None`: no derivatives, so MAGFILTER at level 0) over levels
/// `0..=last`; `at(level, filter)` samples one level. Shared by 2D and cube
/// textures (`crate::cube`).
pub(crate) fn filter_levels(
    sampler: &SamplerState,
    lambda: Option<f64>,
    last: usize,
    at: impl Fn(usize, Filter) -> [f32; 4],
) -> [f32; 4] {
    let Some(lambda) = lambda else {
        return at(0, sampler.mag_filter);
    };
    let filter = if lambda <= 0.0 {
        sampler.mag_filter
    } else {
        sampler.min_filter
    };
    let at = |level: usize| at(level.min(last), filter);
    let d = lambda.clamp(0.0, last as f64);
    match sampler.mip_filter {
        MipFilter::None => at(0),
        MipFilter::Point => {
            let level = if d <= 0.5 {
                0
            } else {
                (d + 0.5).ceil() as usize - 1
            };
            at(level)
        }
        MipFilter::Linear => {
            let hi = d.floor();
            let delta = (d - hi) as f32;
            let hi = hi as usize;
            if delta == 0.0 || hi >= last {
                return at(hi);
            }
            let (a, b) = (at(hi), at(hi + 1));
            std::array::from_fn(|c| a[c] * (1.0 - delta) + b[c] * delta)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::texture::{decode_unorm, Address};

    fn chain() -> Vec<TextureImage> {
        // 4×4 red, 2×2 green, 1×1 blue: each level tells which was read.
        vec![
            TextureImage::solid(4, 4, [255, 0, 0, 255]),
            TextureImage::solid(2, 2, [0, 255, 0, 255]),
            TextureImage::solid(1, 1, [0, 0, 255, 255]),
        ]
    }

    fn scale(texels_per_pixel: f32) -> Derivatives {
        Derivatives {
            dx: [texels_per_pixel / 4.0, 0.0, 0.0, 0.0],
            dy: [0.0, texels_per_pixel / 4.0, 0.0, 0.0],
        }
    }

    fn mip(filter: MipFilter) -> SamplerState {
        SamplerState {
            mip_filter: filter,
            min_filter: Filter::Linear,
            address_u: Address::Clamp,
            address_v: Address::Clamp,
            ..SamplerState::default()
        }
    }

    fn at(s: &SamplerState, texels_per_pixel: f32) -> [f32; 4] {
        sample_levels(
            &chain(),
            s,
            0.5,
            0.5,
            Some(&scale(texels_per_pixel)),
            decode_unorm,
        )
    }

    #[test]
    fn lod_is_log2_of_the_footprint() {
        assert_eq!(lod_base(&scale(4.0), 4, 4), 2.0);
        assert_eq!(lod_base(&scale(0.5), 4, 4), -1.0);
        let rotated = Derivatives {
            dx: [0.75, 0.0, 0.0, 0.0],
            dy: [0.0, 0.25, 0.0, 0.0],
        };
        assert_eq!(lod_base(&rotated, 4, 4), 3.0f64.log2());
        assert_eq!(lod_base(&Derivatives::default(), 4, 4), f64::NEG_INFINITY);
        let bad = Derivatives {
            dx: [f32::NAN, 0.0, 0.0, 0.0],
            dy: [0.0; 4],
        };
        assert_eq!(lod_base(&bad, 4, 4), 0.0);
    }

    #[test]
    fn point_mips_round_to_the_nearest_level() {
        let s = mip(MipFilter::Point);
        assert_eq!(at(&s, 1.0), [1.0, 0.0, 0.0, 1.0]);
        assert_eq!(at(&s, 1.4), [1.0, 0.0, 0.0, 1.0]); // λ = 0.49
        assert_eq!(at(&s, 2.0), [0.0, 1.0, 0.0, 1.0]);
        assert_eq!(at(&s, 64.0), [0.0, 0.0, 1.0, 1.0]); // clamped to the last level
    }

    #[test]
    fn linear_mips_blend_two_levels() {
        let s = mip(MipFilter::Linear);
        let half = 2.0f32.powf(1.5); // λ = 1.5: half green, half blue
        let c = at(&s, half);
        assert!((c[1] - 0.5).abs() < 1e-5 && (c[2] - 0.5).abs() < 1e-5, "{c:?}");
        let biased = SamplerState { lod_bias: -1.0, ..s };
        assert_eq!(at(&biased, 2.0), [1.0, 0.0, 0.0, 1.0]);
    }

    #[test]
    fn no_mip_filter_reads_level_zero_and_max_mip_level_clamps() {
        assert_eq!(at(&mip(MipFilter::None), 4.0), [1.0, 0.0, 0.0, 1.0]);
        let s = SamplerState {
            max_mip_level: 1,
            ..mip(MipFilter::Point)
        };
        assert_eq!(at(&s, 0.25), [0.0, 1.0, 0.0, 1.0]);
        let beyond = SamplerState {
            max_mip_level: 9,
            ..mip(MipFilter::Point)
        };
        assert_eq!(at(&beyond, 1.0), [0.0, 0.0, 1.0, 1.0]);
    }

    #[test]
    fn mag_and_min_filters_follow_the_sign_of_lambda() {
        let img = vec![TextureImage {
            width: 2,
            height: 1,
            rgba8: [[0, 0, 0, 255], [255, 255, 255, 255]].concat(),
            rgba16f: Vec::new(),
        }];
        let s = SamplerState {
            mag_filter: Filter::Point,
            min_filter: Filter::Linear,
            address_u: Address::Clamp,
            ..SamplerState::default()
        };
        let d = |t: f32| Derivatives {
            dx: [t / 2.0, 0.0, 0.0, 0.0],
            dy: [0.0, t, 0.0, 0.0],
        };
        // u = 0.5 is the edge between the texels: point picks white, linear mixes.
        let mag = sample_levels(&img, &s, 0.5, 0.5, Some(&d(0.5)), decode_unorm);
        assert_eq!(mag, [1.0; 4]);
        // With MIPFILTER NONE, maxLod 0.25 still lets λ > 0 pick MINFILTER.
        let min = sample_levels(&img, &s, 0.5, 0.5, Some(&d(2.0)), decode_unorm);
        assert!((min[0] - 0.5).abs() < 1e-6, "{min:?}");
        // No derivatives: MAGFILTER.
        assert_eq!(sample_levels(&img, &s, 0.5, 0.5, None, decode_unorm), [1.0; 4]);
        assert_eq!(sample_levels(&[], &s, 0.5, 0.5, None, decode_unorm), [0.0; 4]);
    }

    #[test]
    fn model_sampler_state_converts() {
        use texstage_model::sampler::{MipFilter as M, SamplerState as Model, TextureAddress, TextureFilter};
        let m = Model {
            address_u: TextureAddress::Border,
            address_v: TextureAddress::MirrorOnce,
            border_color: 0x80ff_4020,
            mag_filter: TextureFilter::Linear,
            mip_filter: M::Linear,
            mip_lod_bias: -0.5,
            max_mip_level: 2,
            ..Model::default()
        };
        let r = SamplerState::from(&m);
        assert_eq!(r.address_u, Address::Border([0xff, 0x40, 0x20, 0x80]));
        assert_eq!(r.address_v, Address::MirrorOnce);
        assert_eq!((r.mag_filter, r.min_filter), (Filter::Linear, Filter::Point));
        assert_eq!(
            (r.mip_filter, r.lod_bias, r.max_mip_level),
            (MipFilter::Linear, -0.5, 2)
        );
        assert_eq!(SamplerState::from(&Model::default()), SamplerState::default());
    }
}
