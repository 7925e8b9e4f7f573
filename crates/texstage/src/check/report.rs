//! What `texstage check` reports: a table on stdout, JSON (`--json`),
//! JUnit XML (`--junit`, the schema Jenkins, GitLab and GitHub's test
//! reporters read: `testsuites/testsuite/testcase` with `failure`, `error`
//! and `skipped`), and an HTML page of the failures with the actual,
//! golden and difference images side by side.

use std::fmt::Write as _;

use serde::Serialize;

use super::metric::MetricOutcome;

/// How one entry ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Within the metric.
    Passed,
    /// Outside it (or no golden).
    Failed,
    /// The entry could not be drawn or compared (bad scene, corrupt golden).
    Error,
    /// The card refuses the scene (ValidateDevice): nothing to compare.
    Skipped,
    /// `--bless` wrote its golden.
    Blessed,
}

impl Status {
    /// The word in the table.
    pub fn word(self) -> &'static str {
        match self {
            Status::Passed => "ok",
            Status::Failed => "FAILED",
            Status::Error => "ERROR",
            Status::Skipped => "skipped",
            Status::Blessed => "blessed",
        }
    }
}

/// One entry's result.
#[derive(Debug, Clone, Serialize)]
pub struct CheckRow {
    /// The entry's name (its golden's path under the golden folder).
    pub name: String,
    /// The scene file.
    pub scene: String,
    /// The profile, `none` as written.
    pub profile: String,
    /// The tier.
    pub tier: String,
    /// The shader kind.
    pub shaders: String,
    /// The metric, described.
    pub metric: String,
    /// How it ended.
    pub status: Status,
    /// The numbers or the error, one line.
    pub message: String,
    /// The comparison, when there was one.
    pub outcome: Option<MetricOutcome>,
    /// Milliseconds to draw and compare.
    pub ms: f64,
    /// The device and driver the golden was made with (`any conformant
    /// driver` for an exact-tier golden).
    pub golden_made_with: Option<String>,
    /// Files written for a failure: actual, golden, difference (relative to the report).
    pub images: Option<[String; 3]>,
    /// `texstage trace` of the worst pixel.
    pub trace: Option<String>,
}

/// The run as a whole.
#[derive(Debug, Clone, Serialize)]
pub struct CheckRun {
    /// The manifest.
    pub manifest: String,
    /// The device and driver this run drew with.
    pub device: String,
    /// Every entry.
    pub rows: Vec<CheckRow>,
    /// Wall-clock seconds of the whole run.
    pub seconds: f64,
}

impl CheckRun {
    /// Entries with `status`.
    pub fn count(&self, status: Status) -> usize {
        self.rows.iter().filter(|r| r.status == status).count()
    }

    /// True when nothing failed or errored.
    pub fn ok(&self) -> bool {
        self.count(Status::Failed) == 0 && self.count(Status::Error) == 0
    }

    /// The summary table (Markdown).
    pub fn table(&self) -> String {
        let mut s = String::from("| entry | metric | result | details | ms |\n|---|---|---|---|---|\n");
        for r in &self.rows {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {:.1} |",
                r.name,
                r.metric,
                r.status.word(),
                r.message.replace('|', "\\|"),
                r.ms
            );
        }
        let _ = write!(
            s,
            "{} passed, {} failed, {} errors, {} skipped, {} blessed in {:.2} s on {}",
            self.count(Status::Passed),
            self.count(Status::Failed),
            self.count(Status::Error),
            self.count(Status::Skipped),
            self.count(Status::Blessed),
            self.seconds,
            self.device
        );
        s
    }

    /// JUnit XML: one `testsuite` per manifest, one `testcase` per entry
    /// (classname = scene, name = the rest of the entry's name).
    pub fn junit(&self) -> String {
        let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let failures = self.count(Status::Failed);
        let errors = self.count(Status::Error);
        let skipped = self.count(Status::Skipped);
        let _ = writeln!(
            s,
            "<testsuites name=\"texstage check\" tests=\"{}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"{skipped}\" time=\"{:.3}\">",
            self.rows.len(),
            self.seconds
        );
        let _ = writeln!(
            s,
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"{skipped}\" time=\"{:.3}\">",
            xml(&self.manifest),
            self.rows.len(),
            self.seconds
        );
        let _ = writeln!(
            s,
            "    <properties><property name=\"device\" value=\"{}\"/></properties>",
            xml(&self.device)
        );
        for r in &self.rows {
            let (class, name) = r.name.split_once('/').unwrap_or(("", &r.name));
            let _ = write!(
                s,
                "    <testcase classname=\"{}\" name=\"{}\" time=\"{:.3}\"",
                xml(class),
                xml(name),
                r.ms / 1000.0
            );
            match r.status {
                Status::Passed | Status::Blessed => s.push_str("/>\n"),
                Status::Skipped => {
                    let _ = writeln!(
                        s,
                        ">\n      <skipped message=\"{}\"/>\n    </testcase>",
                        xml(&r.message)
                    );
                }
                Status::Failed | Status::Error => {
                    let tag = if r.status == Status::Failed {
                        "failure"
                    } else {
                        "error"
                    };
                    let body = r.trace.as_deref().unwrap_or("");
                    let _ = writeln!(
                        s,
                        ">\n      <{tag} message=\"{}\" type=\"{}\">{}</{tag}>\n    </testcase>",
                        xml(&r.message),
                        xml(&r.metric),
                        xml(body)
                    );
                }
            }
        }
        s.push_str("  </testsuite>\n</testsuites>\n");
        s
    }

    /// An HTML page: the summary, then each failed entry with its actual,
    /// golden and difference images side by side (click one to see it at
    /// 4× with pixels unsmoothed), its numbers and the trace of its worst
    /// pixel.
    pub fn html(&self) -> String {
        let mut s = String::from(
            "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>texstage check</title>\n<style>\nbody{font-family:sans-serif;margin:1em}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px}\n.fail{color:#b00}.imgs{display:flex;gap:1em}.imgs figure{margin:0}\nimg{image-rendering:pixelated;width:256px;border:1px solid #888;cursor:zoom-in}img.zoom{width:1024px;cursor:zoom-out}\npre{background:#f4f4f4;padding:.5em;overflow:auto}\n</style>\n<script>function z(i){i.classList.toggle('zoom')}</script></head><body>\n",
        );
        let _ = writeln!(
            s,
            "<h1>texstage check</h1>\n<p>{} on {}: {} passed, {} failed, {} errors, {} skipped, {:.2} s.</p>",
            html(&self.manifest),
            html(&self.device),
            self.count(Status::Passed),
            self.count(Status::Failed),
            self.count(Status::Error),
            self.count(Status::Skipped),
            self.seconds
        );
        s.push_str("<table><tr><th>entry</th><th>metric</th><th>result</th><th>details</th><th>golden made with</th></tr>\n");
        for r in &self.rows {
            let class = if matches!(r.status, Status::Failed | Status::Error) {
                " class=\"fail\""
            } else {
                ""
            };
            let _ = writeln!(
                s,
                "<tr{class}><td><a href=\"#{}\">{}</a></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                html(&r.name),
                html(&r.name),
                html(&r.metric),
                r.status.word(),
                html(&r.message),
                html(r.golden_made_with.as_deref().unwrap_or("-"))
            );
        }
        s.push_str("</table>\n");
        for r in self
            .rows
            .iter()
            .filter(|r| matches!(r.status, Status::Failed | Status::Error))
        {
            let _ = writeln!(
                s,
                "<h2 id=\"{}\" class=\"fail\">{}</h2>\n<p>{}: {}</p>",
                html(&r.name),
                html(&r.name),
                html(&r.metric),
                html(&r.message)
            );
            if let Some([actual, golden, diff]) = &r.images {
                s.push_str("<div class=\"imgs\">\n");
                for (label, src) in [("actual", actual), ("golden", golden), ("difference", diff)] {
                    let _ = writeln!(
                        s,
                        "<figure><img src=\"{}\" alt=\"{label}\" onclick=\"z(this)\"><figcaption>{label}</figcaption></figure>",
                        html(src)
                    );
                }
                s.push_str("</div>\n");
            }
            if let Some(t) = &r.trace {
                let _ = writeln!(s, "<pre>{}</pre>", html(t));
            }
        }
        s.push_str("</body></html>\n");
        s
    }
}

/// Text escaped for an XML attribute or element: the HTML escapes, which
/// XML shares, with the control characters XML 1.0 forbids even escaped
/// replaced by `?`.
fn xml(text: &str) -> String {
    let allowed: String = text
        .chars()
        .map(|c| {
            if (c as u32) < 0x20 && !matches!(c, '\n' | '\r' | '\t') {
                '?'
            } else {
                c
            }
        })
        .collect();
    crate::sheet::html::escape(&allowed)
}

fn html(text: &str) -> String {
    crate::sheet::html::escape(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &str, status: Status) -> CheckRow {
        CheckRow {
            name: name.into(),
            scene: "scenes/dot3.toml".into(),
            profile: "none".into(),
            tier: "fast".into(),
            shaders: "specialised".into(),
            metric: "exact (bit-identical)".into(),
            status,
            message: "max 3 step(s) <b>".into(),
            outcome: None,
            ms: 12.5,
            golden_made_with: None,
            images: Some(["a.png".into(), "g.png".into(), "d.png".into()]),
            trace: Some("stage 0: <x> & y".into()),
        }
    }

    #[test]
    fn junit_counts_and_escapes() {
        let run = CheckRun {
            manifest: "ci/checks.toml".into(),
            device: "llvmpipe \"x\"".into(),
            rows: vec![
                row("dot3/none-fast-specialised-8x8", Status::Passed),
                row("dot3/geforce256-fast-specialised-8x8", Status::Failed),
                row("dot3/riva_tnt2-fast-specialised-8x8", Status::Skipped),
            ],
            seconds: 1.5,
        };
        let x = run.junit();
        assert!(
            x.contains("tests=\"3\" failures=\"1\" errors=\"0\" skipped=\"1\""),
            "{x}"
        );
        assert!(
            x.contains(
                "<testcase classname=\"dot3\" name=\"geforce256-fast-specialised-8x8\" time=\"0.013\">"
            ),
            "{x}"
        );
        assert!(
            x.contains("&lt;x&gt; &amp; y") && x.contains("llvmpipe &quot;x&quot;"),
            "{x}"
        );
        assert!(!run.ok());
        let h = run.html();
        assert!(h.contains("<img src=\"d.png\"") && h.contains("&lt;b&gt;"), "{h}");
        assert!(run.table().contains("1 passed, 1 failed, 0 errors, 1 skipped"));
    }
}
