//! `texstage sweep`: the numerical extremes ([`texstage::extremes`]) drawn
//! and measured, written as a Markdown report with one plot per case.

use std::path::Path;

use anyhow::Result;
use texstage::extremes::{self, report};

use crate::DeviceArgs;

pub(crate) fn sweep(output: &Path, device: &DeviceArgs) -> Result<()> {
    let mut renderer = device.renderer()?;
    let cases = extremes::cases::all();
    let rows = extremes::run(&mut renderer, &cases)?;
    report::write(output, &cases, &rows)?;
    say!(
        "{}: {} cases, {} draws",
        output.display(),
        cases.len(),
        rows.len()
    );
    Ok(())
}
