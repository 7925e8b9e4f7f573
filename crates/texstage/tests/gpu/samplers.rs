//! Sampler state on the GPU against the reference: POINT and LINEAR
//! filters, MAG and MIN apart, the five address modes over texture
//! coordinates -1..2, border colours (the three core ones and a custom
//! one), and mipmapping (POINT and LINEAR mip filters, LOD bias,
//! MAXMIPLEVEL) over texstage's box-filtered chain.
//!
//! Every render is a full-screen quad whose one stage modulates its texture
//! by a white diffuse (MODULATE, SELECTARG1 alpha: the texel itself).
//! Coordinates are chosen so no point sample lands on a texel edge; point
//! sampling is then exact ([`EXACT`]). Linear filtering is held to the
//! 8-bit rounding ([`ROUNDING`]; trilinear at an odd λ: 2/255): with
//! llvmpipe's float sampling path (texstage_vk::software_sampling) the
//! device filters as the Vulkan spec's formula, which the f64 reference
//! implements.

use texstage::PreparedSetup;
use texstage_model::sampler::{MipFilter, SamplerState, TextureAddress, TextureFilter};
use texstage_model::texture::TextureImage;
use texstage_model::{StageSetup, MAX_STAGES};

use crate::harness::{
    assert_within, render_and_compare_uv, with_renderer, UvRange, EXACT, ROUNDING, UNIT_UV,
};

const WHITE: [f32; 4] = [1.0; 4];
/// -1..2 on both axes: three periods.
const WIDE_UV: UvRange = ([-1.0, -1.0], [2.0, 2.0]);

/// Bilinear filtering (magnified 16×, minified 2.5×, a mip level at
/// half-texel offsets, trilinear at λ = 2.5 (a weight of ½), every
/// address mode and border colour), float
/// sampling path: measured 0.50/255 at most. Point-sampled cases, mipmapped
/// ones included, measured 0.00/255 and are held to [`EXACT`].
const LINEAR_MAG: f32 = ROUNDING;
/// Trilinear at a fraction no 8-bit weight holds (λ = 1.415): llvmpipe
/// still computes the level of detail with an approximate log2, so the mip
/// weight differs slightly. Measured 1.82/255 on the float path (2.29/255
/// with the 8-bit AoS shortcut); held to 2/255, a tenth more, for the
/// approximate log2 of another Mesa or LLVM build.
const TRILINEAR: f32 = 2.0;

/// A `size`×`size` texture of distinct, high-contrast texels (alpha too).
fn noise(size: u32, seed: u32) -> TextureImage {
    let mut state = seed.wrapping_mul(2_654_435_761).wrapping_add(1);
    let rgba8 = (0..size * size * 4)
        .map(|_| {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 24) as u8
        })
        .collect();
    TextureImage {
        width: size,
        height: size,
        rgba8,
        rgba16f: Vec::new(),
    }
}

fn one_stage(texture: TextureImage, sampler: SamplerState) -> PreparedSetup {
    let mut setup = StageSetup::default();
    setup.samplers[0] = sampler;
    let mut textures: [Option<TextureImage>; MAX_STAGES] = Default::default();
    textures[0] = Some(texture);
    PreparedSetup::flat(setup, textures)
}

fn filters(mag: TextureFilter, min: TextureFilter) -> SamplerState {
    SamplerState {
        mag_filter: mag,
        min_filter: min,
        ..SamplerState::default()
    }
}

fn check(
    r: &mut texstage::Renderer,
    texture: &TextureImage,
    sampler: SamplerState,
    size: u32,
    uv: UvRange,
    tolerance: f32,
    what: &str,
) -> f32 {
    let cmp = render_and_compare_uv(
        r,
        &one_stage(texture.clone(), sampler),
        WHITE,
        [0.0; 4],
        [size; 2],
        uv,
    );
    println!(
        "{what}: max {:.2}/255 at {:?}",
        cmp.max_error,
        (cmp.worst.0, cmp.worst.1)
    );
    assert_within(&cmp, tolerance, what);
    cmp.max_error
}

#[test]
fn gpu_point_and_linear_magnification() {
    with_renderer(|r| {
        let tex = noise(4, 1);
        use TextureFilter::{Linear, Point};
        check(
            r,
            &tex,
            filters(Point, Point),
            64,
            UNIT_UV,
            EXACT,
            "point, 4x4 on 64x64",
        );
        check(
            r,
            &tex,
            filters(Linear, Linear),
            64,
            UNIT_UV,
            LINEAR_MAG,
            "linear, 4x4 on 64x64",
        );
        // Direct3D's default state is POINT: a default setup samples like it.
        check(
            r,
            &tex,
            SamplerState::default(),
            64,
            UNIT_UV,
            EXACT,
            "default (point)",
        );
    });
}

#[test]
fn gpu_every_address_mode_over_three_periods() {
    with_renderer(|r| {
        let tex = noise(4, 2);
        let modes = [
            TextureAddress::Wrap,
            TextureAddress::Mirror,
            TextureAddress::Clamp,
            TextureAddress::Border,
            TextureAddress::MirrorOnce,
        ];
        for mode in modes {
            for (filter, tolerance) in [(TextureFilter::Point, EXACT), (TextureFilter::Linear, LINEAR_MAG)] {
                let s = SamplerState {
                    address_u: mode,
                    address_v: mode,
                    border_color: 0xff00_0000,
                    ..filters(filter, filter)
                };
                check(
                    r,
                    &tex,
                    s,
                    64,
                    WIDE_UV,
                    tolerance,
                    &format!("{mode:?} {filter:?}"),
                );
            }
        }
        // U and V apart.
        let s = SamplerState {
            address_u: TextureAddress::Mirror,
            address_v: TextureAddress::Clamp,
            ..filters(TextureFilter::Point, TextureFilter::Point)
        };
        check(r, &tex, s, 64, WIDE_UV, EXACT, "mirror u, clamp v");
    });
}

#[test]
fn gpu_border_colours_core_and_custom() {
    with_renderer(|r| {
        let tex = noise(4, 3);
        for colour in [0x0000_0000, 0xff00_0000, 0xffff_ffff, 0x80ff_4020, 0x0033_66cc] {
            for (filter, tolerance) in [(TextureFilter::Point, EXACT), (TextureFilter::Linear, LINEAR_MAG)] {
                let s = SamplerState {
                    address_u: TextureAddress::Border,
                    address_v: TextureAddress::Wrap,
                    border_color: colour,
                    ..filters(filter, filter)
                };
                check(
                    r,
                    &tex,
                    s,
                    64,
                    WIDE_UV,
                    tolerance,
                    &format!("border {colour:#010x} {filter:?}"),
                );
            }
        }
    });
}

#[test]
fn gpu_mag_and_min_filters_apart() {
    use TextureFilter::{Linear, Point};
    with_renderer(|r| {
        // Magnified (λ = -4): MAGFILTER decides.
        let small = noise(4, 4);
        check(
            r,
            &small,
            filters(Point, Linear),
            64,
            UNIT_UV,
            EXACT,
            "magnified, mag point",
        );
        check(
            r,
            &small,
            filters(Linear, Point),
            64,
            UNIT_UV,
            LINEAR_MAG,
            "magnified, mag linear",
        );
        // Minified 2.5× (40×40 on 16×16, λ = 1.32), no mips: MINFILTER decides.
        let big = noise(40, 5);
        check(
            r,
            &big,
            filters(Linear, Point),
            16,
            UNIT_UV,
            EXACT,
            "minified, min point",
        );
        check(
            r,
            &big,
            filters(Point, Linear),
            16,
            UNIT_UV,
            LINEAR_MAG,
            "minified, min linear",
        );
    });
}

#[test]
fn gpu_mip_filters_bias_and_max_mip_level() {
    use TextureFilter::{Linear, Point};
    with_renderer(|r| {
        // 64×64 on 16×16: λ = 2, level 2 is 16×16, every sample a texel centre.
        let tex = noise(64, 6);
        let mip = |filter: MipFilter, min: TextureFilter| SamplerState {
            mip_filter: filter,
            ..filters(Linear, min)
        };
        check(
            r,
            &tex,
            mip(MipFilter::Point, Point),
            16,
            UNIT_UV,
            EXACT,
            "mip point, λ 2",
        );
        check(
            r,
            &tex,
            mip(MipFilter::Point, Linear),
            16,
            UNIT_UV,
            EXACT,
            "mip point, linear, λ 2",
        );
        check(
            r,
            &tex,
            mip(MipFilter::Linear, Linear),
            16,
            UNIT_UV,
            EXACT,
            "mip linear, λ 2",
        );
        // Bias -1: level 1 (32×32), halfway between texel pairs.
        let biased = SamplerState {
            mip_lod_bias: -1.0,
            ..mip(MipFilter::Point, Linear)
        };
        check(r, &tex, biased, 16, UNIT_UV, LINEAR_MAG, "mip point, bias -1");
        // MAXMIPLEVEL 3: never more detailed than level 3 (8×8).
        let max3 = SamplerState {
            max_mip_level: 3,
            ..mip(MipFilter::Point, Point)
        };
        check(r, &tex, max3, 16, UNIT_UV, EXACT, "mip point, maxmiplevel 3");
        // λ = 2.5: half level 2, half level 3.
        let half = SamplerState {
            mip_lod_bias: 0.5,
            ..mip(MipFilter::Linear, Linear)
        };
        check(r, &tex, half, 16, UNIT_UV, LINEAR_MAG, "trilinear, λ 2.5");
        // 64×64 on 24×24: λ = 1.415, a fraction no weight table holds exactly.
        check(
            r,
            &tex,
            mip(MipFilter::Linear, Linear),
            24,
            UNIT_UV,
            TRILINEAR,
            "trilinear, λ 1.415",
        );
        // Over three periods with wrap: the chain repeats like the image.
        check(
            r,
            &tex,
            mip(MipFilter::Point, Point),
            16,
            WIDE_UV,
            EXACT,
            "mip point, wrap, λ 3.58",
        );
    });
}
