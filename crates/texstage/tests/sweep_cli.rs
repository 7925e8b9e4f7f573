//! `texstage sweep` on the command line: `--list` names every case,
//! `--only` draws a partial report into the file `-o` names (and refuses
//! to replace the whole sweep's docs/extremes.md with one), and an unknown
//! case is an error that lists the names.

mod common;
use common::*;

#[test]
fn list_names_every_case_in_the_reports_order() {
    let o = texstage(&["sweep", "--list"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let names: Vec<String> = stdout(&o)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect();
    let want: Vec<String> = texstage::extremes::cases::all()
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    assert_eq!(names, want);
    assert!(names.len() >= 26 && names.contains(&"tangent_frame".to_string()));
}

#[test]
fn an_unknown_case_is_an_error_naming_the_cases() {
    let o = texstage(&["sweep", "--only", "emboss_scale,no_such_case", "-o", "unused.md"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("no case named \"no_such_case\""), "{err}");
    assert!(err.contains("emboss_scale, light_elevation"), "{err}");
    assert!(!std::path::Path::new("unused.md").exists());
}

#[test]
fn a_partial_sweep_needs_its_own_output_file() {
    let o = texstage(&["sweep", "--only", "emboss_scale"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("give it a file with -o"), "{}", stderr(&o));
}

#[test]
fn gpu_only_draws_the_named_cases_into_the_given_report() {
    let dir = scratch("sweep-only");
    let report = dir.path().join("part.md");
    let o = texstage(&[
        "sweep",
        "--only",
        "tiny_texture,dot3_squared",
        "-o",
        report.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&report).unwrap();
    // The report's order, not the command line's; no other case.
    let dot3 = text.find("<a id=\"dot3-squared\"></a>").expect("dot3_squared");
    let tiny = text.find("<a id=\"tiny-texture\"></a>").expect("tiny_texture");
    assert!(dot3 < tiny);
    assert!(!text.contains("<a id=\"emboss-scale\"></a>"));
    assert!(dir.path().join("extremes/tiny_texture.png").exists());
    assert!(!dir.path().join("extremes/emboss_scale.png").exists());
    assert!(stdout(&o).contains("2 cases"), "{}", stdout(&o));
}
