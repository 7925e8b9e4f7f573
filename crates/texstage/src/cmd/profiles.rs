//! `texstage profiles`: the hardware profiles as a table, one with its
//! sources (`show`), or where two differ (`diff`).

use anyhow::Result;
use texstage_model::profile::{self, sources, Profile, Provenance};

/// One line per profile: what `compare` and the README's table show.
pub(crate) fn list() -> Result<()> {
    say!(
        "{:<13} {:<36} {:>4}  {:>6}  {:<4} {:<4} {:<5} {:<25} {}",
        "name",
        "card",
        "year",
        "st/tex",
        "DOT3",
        "EMBM",
        "cube",
        "combiner",
        "sourced"
    );
    for p in profile::builtin() {
        let c = &p.combiner.value;
        let fields = p.fields();
        let sourced = fields
            .iter()
            .filter(|f| matches!(f.provenance, Provenance::Sources(_)))
            .count();
        say!(
            "{:<13} {:<36} {:>4}  {:>6}  {:<4} {:<4} {:<5} {:<25} {sourced}/{}",
            p.name,
            p.card,
            p.year,
            format!(
                "{}/{}",
                p.max_blend_stages.value, p.max_simultaneous_textures.value
            ),
            yes(p.has_dot3()),
            yes(p.has_embm()),
            p.cube_maps.value.map_or("no".to_string(), |n| n.to_string()),
            format!("{} bits [{}, {}]", c.bits, c.range_min, c.range_max),
            fields.len()
        );
    }
    say!("");
    say!("`texstage profiles show NAME` prints a profile with its sources; `--profile-file PATH` loads your own.");
    Ok(())
}

fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// Every field with its value and provenance, then the sources cited.
pub(crate) fn show(p: &Profile) -> Result<()> {
    say!("{} — {} ({}, {})", p.name, p.card, p.year, p.api);
    say!("file: {}", p.file.display());
    for f in p.fields() {
        say!("  {:<28} {}", f.name, f.value);
        let provenance = match &f.provenance {
            Provenance::Sources(keys) => format!("source: {}", keys.join(", ")),
            Provenance::Assumed(why) => format!("ASSUMED: {why}"),
        };
        say!("  {:<28}   {provenance}", "");
        if let Some(note) = &f.note {
            say!("  {:<28}   note: {note}", "");
        }
    }
    let registry = sources::registry();
    say!("sources:");
    for key in p.cited_sources() {
        if let Some(e) = registry.get(&key) {
            say!("  [{key}] {} ({})", e.cite, e.class);
        }
    }
    Ok(())
}

/// The fields whose values differ.
pub(crate) fn diff(a: &Profile, b: &Profile) -> Result<()> {
    let fa = a.fields();
    let fb = b.fields();
    say!("{:<28} {:<40} {}", "field", a.name, b.name);
    let mut names: Vec<&str> = fa.iter().map(|f| f.name.as_str()).collect();
    for f in &fb {
        if !names.contains(&f.name.as_str()) {
            names.push(&f.name);
        }
    }
    let value = |fields: &[profile::FieldView], name: &str| {
        fields
            .iter()
            .find(|f| f.name == name)
            .map_or("-".to_string(), |f| f.value.clone())
    };
    let mut differing = 0;
    for name in names {
        let (va, vb) = (value(&fa, name), value(&fb, name));
        if va != vb {
            differing += 1;
            say!("{name:<28} {:<40} {vb}", va);
        }
    }
    say!("{differing} fields differ");
    Ok(())
}
