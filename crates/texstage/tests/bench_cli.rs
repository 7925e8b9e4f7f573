//! `texstage bench` end to end: rows of scene × profile × tier with their
//! cost and error columns, the JSON (read back with serde_json), the plot
//! PNG and the heat maps, and an unknown tier as an error listing the
//! tiers. Durations are only checked to be present, never timed.

mod common;
use common::*;

#[test]
fn bench_refuses_an_unknown_tier_and_lists_the_tiers() {
    let o = texstage(&["bench", &scene("dot3.toml"), "--tiers", "fast,exactish"]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(err.contains("unknown tier \"exactish\""), "{err}");
    assert!(err.contains("the tiers are fast"), "{err}");
}

fn number(v: &serde_json::Value, field: &str) -> f64 {
    v[field]
        .as_f64()
        .unwrap_or_else(|| panic!("{field} is a number in {v}"))
}

#[test]
fn gpu_bench_writes_a_row_per_scene_profile_and_tier_with_json_a_plot_and_heat_maps() {
    let dir = scratch("bench");
    let json = dir.path().join("bench.json");
    let plot = dir.path().join("plot.png");
    let heat = dir.path().join("heat");
    let o = texstage(&[
        "bench",
        &scene("dot3.toml"),
        &scene("emboss.toml"),
        "--profiles",
        "geforce256,riva_tnt2",
        "--size",
        "64x64",
        "--frames",
        "3",
        "--json",
        json.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
        "--heatmaps",
        heat.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let table: Vec<&str> = out.lines().filter(|l| l.contains(".toml | ")).collect();
    assert_eq!(table.len(), 4, "two scenes × two profiles × one tier:\n{out}");
    assert!(
        out.contains("| geforce256 | fast |") && out.contains("| riva_tnt2 | fast |"),
        "{out}"
    );

    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["frames"], 3);
    assert!(doc["device"].is_string() && doc["ideal"].is_string(), "{doc}");
    let rows = doc["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 4);
    for row in rows {
        assert!(row["refused"].is_null(), "both cards draw both scenes: {row}");
        assert_eq!(row["tier"], "fast");
        assert_eq!(
            (row["width"].as_u64(), row["height"].as_u64()),
            (Some(64), Some(64))
        );
        for field in [
            "first_frame_ms",
            "compile_ms",
            "pipeline_ms",
            "ms_per_frame",
            "mpix_per_s",
        ] {
            assert!(number(row, field) >= 0.0, "{field} in {row}");
        }
        assert!(
            row["fresh_key"].is_boolean() && row["passes"].as_u64() >= Some(1),
            "{row}"
        );
        for against in ["vs_reference", "vs_ideal"] {
            let e = &row[against];
            // At 64×64 the emboss meshes leave few pixels a pixel away from
            // every triangle edge (measured 40 compared on the TNT2's two passes).
            assert!(e["compared"].as_u64() >= Some(20), "{against} {e}");
            assert!(number(e, "mean") <= number(e, "max"), "{against} {e}");
            for share in ["differing_share", "over_one_share"] {
                assert!((0.0..=1.0).contains(&number(e, share)), "{against} {share} {e}");
            }
            // An infinite PSNR is written as null; a finite one is a number.
            assert!(e["psnr_db"].is_null() || number(e, "psnr_db") > 0.0, "{e}");
        }
        // The GPU against the CPU reference of the same draw: measured
        // 1.33/255 at most (two-pass emboss, each pass stored at 8 bits);
        // 2 leaves room for another lavapipe's rounding.
        assert!(number(&row["vs_reference"], "max") <= 2.0, "{row}");
    }
    let find = |scene: &str, profile: &str| {
        rows.iter()
            .find(|r| r["scene"].as_str().is_some_and(|s| s.ends_with(scene)) && r["profile"] == profile)
            .unwrap_or_else(|| panic!("a row for {scene} on {profile}"))
    };
    // DOT3 on the GeForce 256 is the scene as written: within the 8-bit
    // store's half step of the ideal (measured 0.50). The TNT2 has no DOT3
    // and draws the emboss fallback: far from the DOT3 ideal (measured
    // mean 48/255), though close to its own reference.
    let gf = find("dot3.toml", "geforce256");
    assert!(number(&gf["vs_ideal"], "max") <= 0.6, "{gf}");
    let tnt = find("dot3.toml", "riva_tnt2");
    assert_eq!(tnt["technique"], "emboss");
    assert!(number(&tnt["vs_ideal"], "mean") > 10.0, "{tnt}");
    assert!(number(&tnt["vs_reference"], "mean") < 1.0, "{tnt}");

    let png = image::open(&plot).expect("the plot is a PNG");
    assert_eq!(
        (png.width(), png.height()),
        (texstage::sheet::plot::WIDTH, texstage::sheet::plot::HEIGHT)
    );
    for s in ["dot3", "emboss"] {
        for p in ["geforce256", "riva_tnt2"] {
            for against in ["reference", "ideal"] {
                let path = heat.join(format!("{s}-{p}-fast-vs-{against}.png"));
                let map = image::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                assert_eq!((map.width(), map.height()), (64, 64));
            }
        }
    }
}

#[test]
fn bench_refuses_an_unknown_shader_kind_and_lists_the_kinds() {
    let o = texstage(&["bench", &scene("dot3.toml"), "--shaders", "uber,mega"]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(err.contains("unknown shader kind \"mega\""), "{err}");
    assert!(err.contains("the kinds are specialised, uber"), "{err}");
}

#[test]
fn gpu_bench_measures_both_shader_kinds_and_the_ubershader_compiles_nothing_for_a_row() {
    let dir = scratch("bench-kinds");
    let json = dir.path().join("bench.json");
    let o = texstage(&[
        "bench",
        &scene("dot3.toml"),
        "--shaders",
        "specialised,uber",
        "--size",
        "32x32",
        "--frames",
        "2",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.contains("| fast | specialised |") && out.contains("| fast | uber |"),
        "{out}"
    );
    let doc: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let rows = doc["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 2, "one scene × one tier × two kinds: {doc}");
    let kind = |k: &str| {
        rows.iter()
            .find(|r| r["shaders"] == k)
            .unwrap_or_else(|| panic!("a {k} row in {doc}"))
    };
    let (specialised, uber) = (kind("specialised"), kind("uber"));
    // The specialised row compiles its key; the warm ubershader nothing.
    assert!(number(specialised, "compile_ms") > 0.0, "{specialised}");
    assert_eq!(number(uber, "compile_ms"), 0.0, "{uber}");
    assert_eq!(number(uber, "pipeline_ms"), 0.0, "{uber}");
    assert!(out.contains("(nothing compiled)"), "the table says so:\n{out}");
    // The same image: the same error against the same references.
    for against in ["vs_reference", "vs_ideal"] {
        assert_eq!(specialised[against], uber[against], "{against}");
    }
}
