//! The summary table of each case in docs/extremes.md: per tier and
//! profile, the worst numbers over the sweep and where the behaviour
//! changes along it: the first value at which the GPU leaves the ideal by
//! more than one step, and the value from which the reference's centre
//! colour stops changing (a saturation, a clamp, a fallback).

use std::fmt::Write as _;

use super::report::{hex, value_text};
use super::{Case, Measured, Outcome, Row};

/// One step, and half the report's printed precision on top so that an
/// error printed as 1.00 does not count: beyond it a draw has left its
/// ideal (the store rounds by half a step, an 8-bit input by half a step
/// more, so roundings alone stay within it).
const OFF_IDEAL: f64 = 1.005;

/// The summary table of `case` from its `rows`, in the rows' order of
/// tiers and profiles.
pub(super) fn table(case: &Case, rows: &[Row]) -> String {
    let mut groups: Vec<(String, Vec<&Row>)> = Vec::new();
    for r in rows.iter().filter(|r| r.case == case.name) {
        let key = format!("{} | {}", r.tier.name(), r.profile);
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, g)) => g.push(r),
            None => groups.push((key, vec![r])),
        }
    }
    let mut out = String::from(
        "| tier | profile | GPU − ref (worst) | GPU − ideal (worst, at) | off the ideal by > 1 step from | \
         ref centre constant from |\n|---|---|---|---|---|---|\n",
    );
    for (key, group) in &groups {
        let measured: Vec<(f64, &Measured)> = group
            .iter()
            .filter_map(|r| match &r.outcome {
                Outcome::Measured(m) => Some((r.value, m)),
                Outcome::Refused(_) => None,
            })
            .collect();
        if measured.is_empty() {
            let _ = writeln!(out, "| {key} | refused | | | |");
            continue;
        }
        let worst_ref = measured
            .iter()
            .map(|(_, m)| m.gpu_vs_reference)
            .max()
            .unwrap_or(0);
        let worst_ideal = measured
            .iter()
            .filter_map(|(v, m)| m.gpu_vs_ideal.map(|e| (e, *v)))
            .fold(None, |best: Option<(f64, f64)>, (e, v)| match best {
                Some((b, _)) if b >= e => best,
                _ => Some((e, v)),
            });
        let ideal = worst_ideal.map_or("–".into(), |(e, v)| format!("{e:.2} at {}", value_text(v)));
        let off = match worst_ideal {
            None => "–".to_string(),
            Some(_) => measured
                .iter()
                .find(|(_, m)| m.gpu_vs_ideal.is_some_and(|e| e > OFF_IDEAL))
                .map_or("never".into(), |(v, _)| value_text(*v)),
        };
        let refused = group.len() - measured.len();
        let refused = if refused > 0 {
            format!(" ({refused} refused)")
        } else {
            String::new()
        };
        let _ = writeln!(
            out,
            "| {key} | {worst_ref}{refused} | {ideal} | {off} | {} |",
            constant_from(&measured)
        );
    }
    out
}

/// The first swept value from which the reference's centre colour stays
/// the same to the end of the sweep, with that colour; "every value"
/// when it never changes, "–" when the last two values differ.
fn constant_from(measured: &[(f64, &Measured)]) -> String {
    let Some((_, last)) = measured.last() else {
        return "–".into();
    };
    let from = measured
        .iter()
        .rposition(|(_, m)| m.centre != last.centre)
        .map_or(0, |i| i + 1);
    match from {
        0 if measured.len() > 1 => format!("every value (#{})", hex(last.centre)),
        i if i + 1 < measured.len() => format!("{} (#{})", value_text(measured[i].0), hex(last.centre)),
        _ => "–".into(),
    }
}
