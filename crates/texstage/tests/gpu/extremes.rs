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
