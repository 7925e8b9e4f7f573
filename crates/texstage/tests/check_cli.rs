//! `texstage check` end to end, on lavapipe: blessing, passing, the
//! metrics' verdicts on a golden one step off and on a visibly broken one,
//! `--bless` touching only what differs, bad goldens as clear errors, and
//! the failure outputs (images, HTML, JUnit checked against the JUnit
//! schema's rules).

mod common;

use std::path::{Path, PathBuf};

use common::{scene, scratch, stderr, stdout, texstage};

/// A manifest in `dir` checking the shipped dot3 scene as written at 48²
/// on the fast and quantized tiers, plus the fast tier held to the exact
/// metric (the one-step test's third verdict).
fn manifest(dir: &Path) -> PathBuf {
    let path = dir.join("checks.toml");
    let dot3 = scene("dot3.toml");
    let text = format!(
        "size = [48, 48]\n[[check]]\nscenes = [{dot3:?}]\ntiers = [\"fast\", \"quantized\"]\n\
         [[check]]\nscenes = [{dot3:?}]\nsize = [40, 40]\nmetric = {{ kind = \"exact\" }}\n"
    );
    std::fs::write(&path, text).unwrap();
    path
}

fn check(manifest: &Path, golden: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let (m, g, o) = (
        manifest.display().to_string(),
        golden.display().to_string(),
        out.display().to_string(),
    );
    let mut args = vec!["check", &m, "--golden", &g, "-o", &o];
    args.extend_from_slice(extra);
    texstage(&args)
}

const NAMES: [&str; 3] = [
    "dot3/none-fast-specialised-48x48",
    "dot3/none-quantized-specialised-48x48",
    "dot3/none-fast-specialised-40x40",
];

fn png(golden: &Path, name: &str) -> PathBuf {
    golden.join(name).with_extension("png")
}

/// Adds one 8-bit step to the red of one pixel of a golden and fixes its hash tag.
fn nudge(golden: &Path, name: &str) {
    let path = png(golden, name);
    let mut img = image::open(&path).unwrap().to_rgba8();
    let p = img.get_pixel_mut(20, 20);
    p[0] = if p[0] == 255 { 254 } else { p[0] + 1 };
    img.save(&path).unwrap();
    nudge_hash_only(golden, name);
}

#[test]
fn a_missing_golden_fails_and_is_not_written_then_bless_writes_it_and_check_passes() {
    let dir = scratch("check_bless");
    let (m, golden, out) = (
        manifest(dir.path()),
        dir.path().join("golden"),
        dir.path().join("out"),
    );
    let o = check(&m, &golden, &out, &[]);
    assert!(!o.status.success(), "{}", stdout(&o));
    assert!(
        stdout(&o).contains("no golden image") && stdout(&o).contains("--bless"),
        "{}",
        stdout(&o)
    );
    assert!(!golden.exists(), "a check without --bless wrote goldens");
    // The failure report shows the render beside an empty golden.
    assert!(out.join("report.html").is_file());
    let o = check(&m, &golden, &out, &["--bless"]);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stdout(&o).contains("before: no golden; after: identical"),
        "{}",
        stdout(&o)
    );
    for name in NAMES {
        assert!(png(&golden, name).is_file(), "{name}");
    }
    let tags = std::fs::read_to_string(golden.join(NAMES[0]).with_extension("toml")).unwrap();
    assert!(
        tags.contains("device = ") && tags.contains("driver_independent = false"),
        "{tags}"
    );
    let o = check(&m, &golden, &out, &[]);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("3 passed, 0 failed"), "{}", stdout(&o));
}

#[test]
fn one_step_in_one_pixel_passes_fast_and_quantized_and_fails_exact_and_bless_touches_only_it() {
    let dir = scratch("check_one_step");
    let (m, golden, out) = (
        manifest(dir.path()),
        dir.path().join("golden"),
        dir.path().join("out"),
    );
    assert!(check(&m, &golden, &out, &["--bless"]).status.success());
    for name in NAMES {
        nudge(&golden, name);
    }
    let o = check(&m, &golden, &out, &[]);
    let text = stdout(&o);
    assert!(!o.status.success(), "{text}");
    assert!(text.contains("2 passed, 1 failed"), "{text}");
    let failed: Vec<&str> = text.lines().filter(|l| l.contains("FAILED")).collect();
    assert_eq!(failed.len(), 1, "{text}");
    assert!(
        failed[0].contains(NAMES[2]) && failed[0].contains("exact"),
        "{text}"
    );
    // Blessing rewrites what differs (all three nudged goldens), and a
    // second bless rewrites nothing: the files keep their times.
    assert!(check(&m, &golden, &out, &["--bless"]).status.success());
    let times = |g: &Path| -> Vec<std::time::SystemTime> {
        NAMES
            .iter()
            .map(|n| std::fs::metadata(png(g, n)).unwrap().modified().unwrap())
            .collect()
    };
    let before = times(&golden);
    std::thread::sleep(std::time::Duration::from_millis(20));
    nudge(&golden, NAMES[1]);
    let nudged = times(&golden)[1];
    std::thread::sleep(std::time::Duration::from_millis(20));
    let o = check(&m, &golden, &out, &["--bless", "quantized"]);
    assert!(o.status.success(), "{}", stdout(&o));
    assert!(stdout(&o).contains("1 blessed"), "{}", stdout(&o));
    let after = times(&golden);
    assert_eq!(
        (after[0], after[2]),
        (before[0], before[2]),
        "an unchanged golden was rewritten"
    );
    assert!(after[1] > nudged, "the differing golden was not rewritten");
}

#[test]
fn a_visibly_broken_render_fails_every_metric_with_images_html_and_junit() {
    let dir = scratch("check_broken");
    let (m, golden, out) = (
        manifest(dir.path()),
        dir.path().join("golden"),
        dir.path().join("out"),
    );
    // The goldens of a "dot3" whose base texture stage is gone: N·L alone
    // (the first pass of dot3_two_pass).
    let broken_dir = dir.path().join("broken");
    std::fs::create_dir_all(&broken_dir).unwrap();
    let two_pass = std::fs::read_to_string(scene("dot3_two_pass.toml")).unwrap();
    let one_pass = two_pass.split("[[passes]]").next().unwrap().replace(
        "setup = \"dot3_pass1.tss\"",
        &format!("setup = {:?}", scene("dot3_pass1.tss")),
    );
    std::fs::write(broken_dir.join("dot3.toml"), one_pass).unwrap();
    let broken_manifest = dir.path().join("broken.toml");
    let b = broken_dir.join("dot3.toml").display().to_string();
    std::fs::write(
        &broken_manifest,
        format!(
            "size = [48, 48]\n[[check]]\nscenes = [{b:?}]\ntiers = [\"fast\", \"quantized\"]\n\
             [[check]]\nscenes = [{b:?}]\nsize = [40, 40]\nmetric = {{ kind = \"exact\" }}\n"
        ),
    )
    .unwrap();
    let o = check(&broken_manifest, &golden, &out, &["--bless"]);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    let junit = dir.path().join("junit.xml");
    let o = check(&m, &golden, &out, &["--junit", &junit.display().to_string()]);
    let text = stdout(&o);
    assert!(!o.status.success());
    assert!(text.contains("0 passed, 3 failed"), "{text}");
    assert!(
        stderr(&o).contains("3 of 3 render checks failed"),
        "{}",
        stderr(&o)
    );
    for name in NAMES {
        let flat = name.replace('/', "__");
        for suffix in ["actual", "golden", "diff"] {
            assert!(
                out.join(format!("{flat}-{suffix}.png")).is_file(),
                "{flat}-{suffix}"
            );
        }
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("dot3__none-fast-specialised-48x48-diff.png"),
        "{html}"
    );
    assert!(
        html.contains("worst pixel") && html.contains("stage 0"),
        "the worst pixel's trace is missing"
    );
    junit_follows_the_schema(&std::fs::read_to_string(&junit).unwrap(), 3, 3);
}

/// The rules of the JUnit XML schema (Jenkins' junit-10.xsd, which GitLab
/// and GitHub's test reporters read) the report must keep: `testsuites`
/// holding `testsuite`s whose `tests`, `failures`, `errors`, `skipped` are
/// integers matching their `testcase`s, `time` a decimal, each testcase a
/// `name`, `classname` and `time` and at most one of `failure`, `error`,
/// `skipped`, each with a `message`.
fn junit_follows_the_schema(xml: &str, tests: usize, failures: usize) {
    let doc = roxmltree::Document::parse(xml).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "testsuites");
    let suites: Vec<_> = root.children().filter(|n| n.is_element()).collect();
    assert!(!suites.is_empty());
    for suite in suites {
        assert_eq!(suite.tag_name().name(), "testsuite");
        let int = |n: &roxmltree::Node, a: &str| -> usize {
            n.attribute(a)
                .unwrap_or_else(|| panic!("{a}"))
                .parse()
                .unwrap_or_else(|_| panic!("{a}"))
        };
        suite.attribute("name").expect("name");
        suite.attribute("time").unwrap().parse::<f64>().expect("time");
        let cases: Vec<_> = suite.children().filter(|n| n.has_tag_name("testcase")).collect();
        assert_eq!(int(&suite, "tests"), cases.len());
        assert_eq!(cases.len(), tests);
        let count = |tag: &str| {
            cases
                .iter()
                .filter(|c| c.children().any(|k| k.has_tag_name(tag)))
                .count()
        };
        assert_eq!(int(&suite, "failures"), count("failure"));
        assert_eq!(int(&suite, "failures"), failures);
        assert_eq!(int(&suite, "errors"), count("error"));
        assert_eq!(int(&suite, "skipped"), count("skipped"));
        for c in &cases {
            c.attribute("name").expect("name");
            c.attribute("classname").expect("classname");
            c.attribute("time").unwrap().parse::<f64>().expect("time");
            let outcomes: Vec<_> = c.children().filter(|k| k.is_element()).collect();
            assert!(outcomes.len() <= 1);
            for k in outcomes {
                assert!(["failure", "error", "skipped"].contains(&k.tag_name().name()));
                k.attribute("message").expect("message");
            }
        }
    }
}

#[test]
fn a_corrupt_or_wrongly_sized_golden_is_a_clear_error() {
    let dir = scratch("check_corrupt");
    let (m, golden, out) = (
        manifest(dir.path()),
        dir.path().join("golden"),
        dir.path().join("out"),
    );
    assert!(check(&m, &golden, &out, &["--bless"]).status.success());
    let p = png(&golden, NAMES[0]);
    let bytes = std::fs::read(&p).unwrap();
    std::fs::write(&p, &bytes[..bytes.len() / 3]).unwrap();
    nudge_hash_only(&golden, NAMES[0]);
    // Wrong size: the 40x40 golden where a 48x48 one belongs.
    std::fs::copy(png(&golden, NAMES[2]), png(&golden, NAMES[1])).unwrap();
    nudge_hash_only(&golden, NAMES[1]);
    let o = check(&m, &golden, &out, &[]);
    let text = stdout(&o);
    assert!(!o.status.success());
    assert!(text.contains("the golden is unreadable"), "{text}");
    assert!(
        text.contains("the golden is 40x40, the check draws 48x48"),
        "{text}"
    );
    assert!(text.contains("0 failed, 2 errors"), "{text}");
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
}

fn nudge_hash_only(golden: &Path, name: &str) {
    let tags = golden.join(name).with_extension("toml");
    let text = std::fs::read_to_string(&tags).unwrap();
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("hash") {
                "hash = \"fnv1a64:0000000000000000\""
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&tags, text).unwrap();
}

#[test]
fn a_bad_manifest_names_its_line_and_a_bad_shard_is_refused() {
    let dir = scratch("check_bad_manifest");
    let m = dir.path().join("checks.toml");
    std::fs::write(&m, "[[check]]\nscenes = [\"x.toml\"]\ntiers = 3\n").unwrap();
    let o = texstage(&["check", &m.display().to_string()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("line 3"), "{}", stderr(&o));
    let o = texstage(&["check", &m.display().to_string(), "--shard", "3/2"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("use 1 <= I <= N"), "{}", stderr(&o));
}

/// The CI jobs docs/ci-integration.md offers are YAML their CI reads: each
/// installs lavapipe, runs `texstage check` with JUnit output and keeps the report.
#[test]
fn the_ci_job_files_users_copy_parse_and_run_the_checks() {
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/ci");
    let read = |name: &str| -> serde_yaml::Value {
        let text = std::fs::read_to_string(docs.join(name)).unwrap();
        serde_yaml::from_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"))
    };
    let gh = read("github-actions.yml");
    let steps = gh["jobs"]["check"]["steps"].as_sequence().expect("steps");
    let runs: Vec<&str> = steps.iter().filter_map(|s| s["run"].as_str()).collect();
    assert!(runs
        .iter()
        .any(|r| r.contains("apt-get install") && r.contains("mesa-vulkan-drivers")));
    assert!(runs
        .iter()
        .any(|r| r.contains("texstage check") && r.contains("--junit")));
    let upload = steps.iter().find(|s| {
        s["uses"]
            .as_str()
            .is_some_and(|u| u.starts_with("actions/upload-artifact"))
    });
    assert_eq!(
        upload.expect("artifact step")["with"]["path"].as_str(),
        Some("out/check/")
    );
    let gl = read("gitlab-ci.yml");
    let job = &gl["render-checks"];
    let script: Vec<&str> = job["script"]
        .as_sequence()
        .unwrap()
        .iter()
        .filter_map(|s| s.as_str())
        .collect();
    assert!(script
        .iter()
        .any(|s| s.contains("texstage check") && s.contains("--shard")));
    assert_eq!(
        job["artifacts"]["reports"]["junit"].as_str(),
        Some("out/check/junit.xml")
    );
    let before: Vec<&str> = job["before_script"]
        .as_sequence()
        .unwrap()
        .iter()
        .filter_map(|s| s.as_str())
        .collect();
    assert!(before.iter().any(|s| s.contains("mesa-vulkan-drivers")));
}
