//! `texstage sweep`: the numerical extremes ([`texstage::extremes`]) drawn
//! and measured, written as a Markdown report with one plot per case.

use std::path::Path;

use anyhow::{bail, Result};
use texstage::extremes::{self, report, Case};

use crate::DeviceArgs;

/// Where the whole sweep's report lives (the drift test compares it).
const DEFAULT_REPORT: &str = "docs/extremes.md";

pub(crate) fn sweep(output: Option<&Path>, only: &[String], list: bool, device: &DeviceArgs) -> Result<()> {
    let all = extremes::cases::all();
    if list {
        for c in &all {
            say!("{:<22} {}", c.name, c.title);
        }
        return Ok(());
    }
    let cases = chosen(all, only)?;
    let output = match (output, only.is_empty()) {
        (Some(o), _) => o.to_path_buf(),
        (None, true) => Path::new(DEFAULT_REPORT).to_path_buf(),
        (None, false) => bail!(
            "--only draws a partial report: give it a file with -o (the default, {DEFAULT_REPORT}, is the whole \
             sweep's, which tests/gpu/extremes.rs compares)"
        ),
    };
    let mut renderer = device.renderer()?;
    let mut rows = Vec::new();
    for case in &cases {
        let started = std::time::Instant::now();
        let case_rows = extremes::run(&mut renderer, std::slice::from_ref(case))?;
        eprintln!(
            "sweep: {:<22} {:>4} draws, {:.1} s",
            case.name,
            case_rows.len(),
            started.elapsed().as_secs_f64()
        );
        rows.extend(case_rows);
    }
    report::write(&output, &cases, &rows)?;
    say!(
        "{}: {} cases, {} draws",
        output.display(),
        cases.len(),
        rows.len()
    );
    Ok(())
}

/// The cases named by `only` (all of them when it is empty), in the
/// report's order; an unknown name is an error listing the names.
fn chosen(all: Vec<Case>, only: &[String]) -> Result<Vec<Case>> {
    if only.is_empty() {
        return Ok(all);
    }
    if let Some(unknown) = only.iter().find(|n| !all.iter().any(|c| c.name == n.as_str())) {
        let names: Vec<&str> = all.iter().map(|c| c.name).collect();
        bail!(
            "sweep: no case named {unknown:?}\n  help: the cases are {} (`texstage sweep --list`)",
            names.join(", ")
        );
    }
    Ok(all
        .into_iter()
        .filter(|c| only.iter().any(|n| n == c.name))
        .collect())
}
