//! The numerical extremes of issue 13 (`texstage::extremes`): one sweep
//! of every case at every tier on its profiles, then (1) the committed
//! report, docs/extremes.md and its plots, must be what this sweep writes
//! (regenerate with `texstage sweep -o docs/extremes.md`), and (2) every
//! draw is within its tier's bound of the CPU reference, and the defined
//! values are the ones the report states.

use std::path::Path;
use std::sync::OnceLock;

use texstage::extremes::{self, cases, report, Measured, Outcome, Row};
use texstage_shadergen::TierKind;

use crate::harness::with_renderer;

/// One sweep for both tests (it draws ~470 small scenes).
fn rows() -> &'static [Row] {
    static ROWS: OnceLock<Vec<Row>> = OnceLock::new();
    ROWS.get_or_init(|| {
        with_renderer(|r| extremes::run(r, &cases::all()).unwrap_or_else(|e| panic!("sweep: {e}")))
    })
}

fn docs() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs")
}

#[test]
fn gpu_the_committed_extremes_report_is_what_a_fresh_sweep_writes() {
    let rows = rows();
    let dir = tempfile::tempdir().unwrap();
    let fresh = dir.path().join("extremes.md");
    report::write(&fresh, &cases::all(), rows).unwrap();
    let committed = docs().join("extremes.md");
    let want = std::fs::read_to_string(&committed).unwrap_or_default();
    let got = std::fs::read_to_string(&fresh).unwrap();
    if want != got {
        let line = want
            .lines()
            .zip(got.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(want.lines().count().min(got.lines().count()));
        panic!(
            "docs/extremes.md differs from a fresh sweep from line {} on:\n  committed: {:?}\n  fresh:     {:?}\n\
             regenerate it with `texstage sweep -o docs/extremes.md`",
            line + 1,
            want.lines().nth(line),
            got.lines().nth(line)
        );
    }
    for case in cases::all() {
        let name = format!("{}.png", case.name);
        let want = std::fs::read(docs().join(report::PLOT_DIR).join(&name)).unwrap_or_default();
        let got = std::fs::read(dir.path().join(report::PLOT_DIR).join(&name)).unwrap();
        assert!(
            want == got,
            "docs/{}/{name} differs from a fresh sweep; regenerate it with `texstage sweep -o docs/extremes.md`",
            report::PLOT_DIR
        );
    }
}

fn measured<'a>(rows: &'a [Row], case: &str, value: f64, tier: TierKind, profile: &str) -> &'a Measured {
    let row = rows
        .iter()
        .find(|r| r.case == case && r.value == value && r.tier == tier && r.profile == profile)
        .unwrap_or_else(|| panic!("no row {case} {value} {tier:?} {profile}"));
    match &row.outcome {
        Outcome::Measured(m) => m,
        Outcome::Refused(why) => panic!("{case} {value} {tier:?} {profile} refused: {why}"),
    }
}

#[test]
fn gpu_every_extreme_is_within_its_tiers_bound_of_the_reference() {
    let mut off = Vec::new();
    let mut drawn = 0;
    for r in rows() {
        let Outcome::Measured(m) = &r.outcome else {
            continue;
        };
        drawn += 1;
        assert!(m.compared > 0, "{r:?} compares nothing");
        let sixteen_bit = r.case.ends_with("r5g6b5");
        let bound = match r.tier {
            // Bit for bit (docs/tiers.md, "exact").
            TierKind::Exact => 0,
            // Lavapipe blends a 16-bit target in 8-bit integers, the
            // reference in f32: one 5-bit level apart at most, which is 8
            // or 9 byte steps (e(L + 1) − e(L)); measured 9 on the dithered
            // DESTCOLOR passes.
            _ if sixteen_bit => 9,
            // One step: the GPU's rounding of a float result to 8 bits
            // against the reference's (measured 1 on LINEAR filtering).
            _ => 1,
        };
        // On the CPU rasteriser's own interpolants (f64 from the vertices)
        // the float tiers keep the same bound: the ±2048 clamp leaves no
        // f32-precision term (the issue measured 85 steps at offsets of
        // 10⁵–10⁷ before it). The exact tier reads the interpolant's f32
        // bits, so there it is bounded only where the coordinate's f32
        // step is below its 1/256-texel grid: one step, except the
        // 10⁶–10⁷ offsets (measured 45: the step is 1/16 of the texture).
        let cpu_bound = match r.tier {
            TierKind::Exact if r.case == "large_coords" && r.value >= 1e6 => 255,
            TierKind::Exact => 1,
            _ => bound,
        };
        if u32::from(m.gpu_vs_cpu_raster) > cpu_bound {
            off.push(format!(
                "{} {} {} {} on the CPU raster: {} > {cpu_bound}",
                r.case,
                r.value,
                r.tier.name(),
                r.profile,
                m.gpu_vs_cpu_raster
            ));
        }
        if u32::from(m.gpu_vs_reference) > bound {
            off.push(format!(
                "{} {} {} {}: {} > {bound}",
                r.case,
                r.value,
                r.tier.name(),
                r.profile,
                m.gpu_vs_reference
            ));
        }
    }
    assert!(drawn > 300, "drawn {drawn}");
    assert!(
        off.is_empty(),
        "{} draws off the reference:\n{}",
        off.len(),
        off.join("\n")
    );
}

#[test]
fn gpu_the_extremes_give_their_defined_values() {
    let rows = rows();
    let fast = TierKind::Fast;
    // w = 0 and a denormal w give the coordinate (0, 0): the same texels
    // as each other, on every float tier (LINEAR at (0, 0): the mean of
    // the four corner texels under WRAP).
    for tier in [TierKind::Fast, TierKind::Quantized] {
        let zero = measured(rows, "projected_w", 0.0, tier, "reference").centre;
        assert_eq!(
            zero,
            measured(rows, "projected_w", 1e-38, tier, "reference").centre
        );
        assert_eq!(zero, [0x82, 0x82, 0x8c, 0xff]);
    }
    // A zero or denormal cube direction reads the +X face's centre texel
    // of the 16² normalisation cube, (255, 120, 120), on every tier.
    for tier in TierKind::ALL {
        for scale in [0.0, 1e-40, 1e-38] {
            let m = measured(rows, "cube_direction", scale, tier, "reference");
            assert_eq!(m.centre, [0xff, 0x78, 0x78, 0xff], "{scale} {tier:?}");
        }
        // A huge direction reads what its unit direction reads.
        let unit = measured(rows, "cube_direction", 1.0, tier, "reference").centre;
        assert_eq!(
            measured(rows, "cube_direction", 3e38, tier, "reference").centre,
            unit,
            "{tier:?}"
        );
    }
    // Up to 10³ an integer offset under WRAP reads the texels of offset 0
    // (within one LINEAR rounding step); from 10⁴ on every coordinate is
    // clamped to 2048, one colour over the quad, the same from 10⁴ to 10⁷,
    // and the GPU reads it as the reference does.
    for tier in [TierKind::Fast, TierKind::Quantized] {
        let m = measured(rows, "large_coords", 1e3, tier, "reference");
        assert!(m.gpu_vs_ideal.unwrap() <= 1.0, "{m:?}");
        let clamped = measured(rows, "large_coords", 1e4, tier, "reference").centre;
        for offset in [1e5, 1e6, 1e7] {
            let m = measured(rows, "large_coords", offset, tier, "reference");
            assert_eq!((m.centre, m.gpu_vs_reference), (clamped, 0), "{offset} {tier:?}");
        }
    }
    // Eight additive 0x05 passes into R5G6B5 without dither: red and blue
    // keep level 0 (0x05 >> 3), green reaches level 8 (e(8) = 32), GPU and
    // reference alike, on every tier (the exact tier, too, keeps the high
    // bits).
    for tier in TierKind::ALL {
        let m = measured(rows, "additive_r5g6b5", 8.0, tier, "reference");
        assert_eq!(m.centre, [0x00, 0x20, 0x00, 0xff], "{tier:?}");
        assert_eq!(m.gpu_vs_reference, 0, "{tier:?}");
    }
    // Eight MODULATE4X(·, 0x40) stages from 0x80: float 132 (the ideal
    // 132.07), quantized 136 (each stage rounds up), exact 128 (held).
    let chain = |tier| measured(rows, "modulate4x_chain", 8.0, tier, "geforce256").centre[0];
    assert_eq!(
        (
            chain(TierKind::Fast),
            chain(TierKind::Quantized),
            chain(TierKind::Exact)
        ),
        (132, 136, 128)
    );
    // ADDSIGNED2X(·, 0x40) from 0x80: the exact bias of ½ runs away to
    // 255 on the float tiers; the exact tier's 0x80 bias holds 128.
    let signed2x = |tier| measured(rows, "addsigned2x_chain", 8.0, tier, "geforce256").centre[0];
    assert_eq!(
        (
            signed2x(TierKind::Fast),
            signed2x(TierKind::Quantized),
            signed2x(TierKind::Exact)
        ),
        (255, 255, 128)
    );
    // SUBTRACT below 0 survives on the GeForce 256's signed combiner at
    // the quantized and exact tiers, is clamped on the TNT2.
    let sub = |tier, p| measured(rows, "subtract_chain", 3.0, tier, p).centre[0];
    assert_eq!(sub(TierKind::Quantized, "geforce256"), 128);
    assert_eq!(sub(TierKind::Exact, "geforce256"), 128);
    assert_eq!(sub(TierKind::Exact, "riva_tnt2"), 192);
    // The 1² normalisation cube: the exact tier clamps inside the face and
    // returns the +Z axis vector at the centre; the float tiers blend.
    assert_eq!(
        measured(rows, "norm_cube", 1.0, TierKind::Exact, "reference").centre,
        [0x80, 0x80, 0xff, 0xff]
    );
    // A light 1 above the quad's centre: the interpolated vertex vectors
    // shorten (measured 107 steps off N·L̂), the normalisation cube reads
    // unit vectors again (measured 1.04; 2 of margin for its 32² faces).
    let light = |case| {
        measured(rows, case, 1.0, fast, "reference")
            .reference_vs_ideal
            .unwrap()
    };
    assert!(
        light("light_interpolated") > 100.0,
        "{}",
        light("light_interpolated")
    );
    assert!(light("light_normcube") < 3.0, "{}", light("light_normcube"));
    // Extreme minification reads the 1×1 level: the pattern's mean.
    assert_eq!(
        measured(rows, "minification", 65536.0, fast, "reference").gpu_vs_ideal,
        Some(0.0)
    );
}

/// Every measured row of `case` (all values, tiers and profiles).
fn all_measured<'a>(rows: &'a [Row], case: &'a str) -> impl Iterator<Item = (&'a Row, &'a Measured)> {
    rows.iter()
        .filter(move |r| r.case == case)
        .filter_map(|r| match &r.outcome {
            Outcome::Measured(m) => Some((r, m)),
            Outcome::Refused(_) => None,
        })
}

#[test]
fn gpu_the_lecture_operations_at_their_ends_keep_their_defined_values() {
    let rows = rows();
    // Where a case follows Direct3D's formula on every tier, each draw is
    // within one rounding step of the f64 ideal (measured at most 0.88 on
    // the emboss ramp, 0.50 on the bump offset, 0.29 on DOT3, 0 on the 1×1
    // texture), and 1.5 on the light from the zenith to the horizon
    // (measured 1.00: the quantized tiers round the encoded light to 8
    // bits, half a step a component, before DOT3 doubles it).
    for (case, bound) in [
        ("emboss_scale", 1.0),
        ("dot3_with_white", 1.0),
        ("dot3_squared", 1.0),
        ("bump_extremes", 1.0),
        ("light_elevation", 1.5),
        // The frames stated by hand (measured at most 0.97: the quantized
        // tiers' 8-bit encoded light).
        ("tangent_frame", 1.0),
    ] {
        let mut n = 0;
        for (r, m) in all_measured(rows, case) {
            n += 1;
            let off = m.gpu_vs_ideal.unwrap();
            assert!(
                off <= bound,
                "{case} {} {:?} {}: {off}",
                r.value,
                r.tier,
                r.profile
            );
        }
        assert!(n > 20, "{case}: {n} draws");
    }
    for tier in TierKind::ALL {
        // Scale 0: the emboss reads cancel to the bias (float 127.5 rounded
        // up, exact h + (255 − h) − 0x80).
        let bias = if tier == TierKind::Exact { 0x7f } else { 0x80 };
        assert_eq!(
            measured(rows, "emboss_scale", 0.0, tier, "riva_tnt2").centre[0],
            bias
        );
        // Scale 10 reads as 1: CLAMP holds the shifted read at the last texel.
        assert_eq!(
            measured(rows, "emboss_scale", 10.0, tier, "reference").centre,
            measured(rows, "emboss_scale", 1.0, tier, "reference").centre
        );
        // The zenith saturates DOT3 to 255; below the horizon it is black.
        assert_eq!(
            measured(rows, "light_elevation", 90.0, tier, "geforce256").centre,
            [255; 4]
        );
        for below in [-1.0, -10.0, -90.0] {
            assert_eq!(
                measured(rows, "light_elevation", below, tier, "geforce256").centre,
                [0, 0, 0, 0],
                "{below} {tier:?}"
            );
        }
        // Both ends of the byte range: 0x00·0xFF saturates to 0,
        // 0x00·0x00 and 0xFF·0xFF (a negative times a negative) to 255.
        assert_eq!(
            measured(rows, "dot3_with_white", 0.0, tier, "radeon8500").centre,
            [0; 4]
        );
        assert_eq!(
            measured(rows, "dot3_with_white", 255.0, tier, "radeon8500").centre,
            [255; 4]
        );
        assert_eq!(
            measured(rows, "dot3_squared", 0.0, tier, "radeon8500").centre,
            [255; 4]
        );
        assert_eq!(
            measured(rows, "dot3_squared", 255.0, tier, "radeon8500").centre,
            [255; 4]
        );
        // V8U8 −128 reads as −127 (max(d/127, −1)).
        for p in ["reference", "g400", "radeon8500"] {
            assert_eq!(
                measured(rows, "bump_extremes", -128.0, tier, p).centre,
                measured(rows, "bump_extremes", -127.0, tier, p).centre,
                "{p} {tier:?}"
            );
        }
        // A negative LSCALE or LOFFSET darkens to black.
        assert_eq!(
            measured(rows, "luminance_scale", -4.0, tier, "radeon8500").centre[..3],
            [0; 3]
        );
        assert_eq!(
            measured(rows, "luminance_offset", -1.0, tier, "radeon8500").centre[..3],
            [0; 3]
        );
    }
    // LSCALE 16 with L = 0x10: the float tiers reach the texel itself
    // (k = 1.0), the exact tier holds LSCALE at 8 and reads what 8 reads.
    for tier in [TierKind::Fast, TierKind::Quantized] {
        let m = measured(rows, "luminance_scale", 16.0, tier, "radeon8500");
        assert!(m.gpu_vs_ideal.unwrap() <= 1.0, "{tier:?} {m:?}");
    }
    assert_eq!(
        measured(rows, "luminance_scale", 16.0, TierKind::Exact, "radeon8500").centre,
        measured(rows, "luminance_scale", 8.0, TierKind::Exact, "radeon8500").centre
    );
    // Zero-area and collinear coordinates take the fallback frame, which
    // for N = +z is the ordinary one; mirroring and T along N change it.
    for tier in TierKind::ALL {
        let frame = |m| measured(rows, "tangent_frame", m, tier, "reference").centre;
        assert_eq!(frame(3.0), frame(0.0), "{tier:?}");
        assert_eq!(frame(4.0), frame(0.0), "{tier:?}");
        for m in [1.0, 2.0, 5.0] {
            assert_ne!(frame(m), frame(0.0), "{m} {tier:?}");
        }
    }
    // A 1×1 texture reads its texel under every address mode and filter
    // (exactly, into an 8-bit target); the Voodoo3's dithered 16-bit
    // framebuffer keeps it within one 5-bit level (e(L + 1) − e(L) ≤ 9).
    for (r, m) in all_measured(rows, "tiny_texture") {
        let bound = if r.profile == "voodoo3" { 9.0 } else { 0.0 };
        assert!(m.gpu_vs_ideal.unwrap() <= bound, "{r:?}");
    }
    // A point light on a vertex: the vertex's zero vector is +Z, lit where
    // the true N·L is 0 (measured 239 steps off); the error falls as the
    // light rises (measured 33 at 1).
    let at = |h| {
        measured(rows, "light_at_vertex", h, TierKind::Fast, "reference")
            .reference_vs_ideal
            .unwrap()
    };
    assert!(
        at(0.0) > 200.0 && at(1.0) < 40.0 && at(0.1) < at(0.01),
        "{} {}",
        at(0.0),
        at(1.0)
    );
}
