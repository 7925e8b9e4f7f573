//! `texstage validate`: what `IDirect3DDevice7/9::ValidateDevice` answers
//! for a scene's own setup on a hardware profile, and what texstage would
//! draw there instead (a fallback technique, a split into passes).

use std::path::Path;

use anyhow::{bail, Result};
use texstage::card::{CardDraw, CardError, Techniques};
use texstage_model::profile::Profile;
use texstage_model::scene::Scene;
use texstage_model::validate_device::{validate_device, Refusal};

/// One profile's answer.
pub(crate) struct Answer {
    pub profile: Profile,
    /// ValidateDevice on every pass of the scene's own technique: the pass count, or the first refusal.
    pub device: Result<u32, Refusal>,
    /// What texstage draws on the card.
    pub draws: Result<CardDraw, String>,
}

/// ValidateDevice and texstage's plan at `tier` for a scene (its
/// `techniques`, prepared once however many cards are asked) on `profile`.
pub(crate) fn answer_at(
    techniques: &mut Techniques,
    profile: &Profile,
    tier: texstage_shadergen::TierKind,
) -> Result<Answer> {
    let passes = techniques.own_passes()?;
    let mut device = Ok(passes.len() as u32);
    for p in passes {
        if let Err(r) = validate_device(&p.setup, &p.stage_textures(), profile) {
            device = Err(r);
            break;
        }
    }
    let draws = match techniques.plan_at(profile, tier) {
        Ok(d) => Ok(d),
        Err(CardError::Refused { .. }) => Err("nothing: no technique validates".to_string()),
        Err(CardError::Exact(r)) => Err(format!("nothing at the exact tier ({}: {})", r.state, r.what)),
        Err(CardError::Render(e)) => return Err(e.into()),
    };
    Ok(Answer {
        profile: profile.clone(),
        device,
        draws,
    })
}

/// "emboss (fallback), 2 passes".
pub(crate) fn draws_text(d: &CardDraw) -> String {
    format!(
        "{}{}, {} pass{}",
        d.technique,
        if d.fallback > 0 { " (fallback)" } else { "" },
        d.pass_count(),
        if d.pass_count() == 1 { "" } else { "es" }
    )
}

pub(crate) fn validate(scene_path: &Path, profiles: &[Profile], json: bool) -> Result<()> {
    let scene = Scene::load(scene_path)?;
    let mut techniques = Techniques::new(&scene);
    let answers = profiles
        .iter()
        .map(|p| answer_at(&mut techniques, p, texstage_shadergen::TierKind::Fast))
        .collect::<Result<Vec<_>>>()?;
    if json {
        say!("{}", to_json(scene_path, &answers));
    } else if answers.len() == 1 {
        print_one(&answers[0])?;
    } else {
        print_matrix(&answers)?;
    }
    let failed: Vec<&str> = answers
        .iter()
        .filter(|a| a.device.is_err())
        .map(|a| a.profile.name.as_str())
        .collect();
    if !failed.is_empty() {
        bail!(
            "{} does not validate on {}",
            scene_path.display(),
            failed.join(", ")
        );
    }
    Ok(())
}

fn print_one(a: &Answer) -> Result<()> {
    let p = &a.profile;
    match &a.device {
        Ok(n) => say!(
            "{} ({}): D3D_OK, {n} pass{}",
            p.name,
            p.card,
            if *n == 1 { "" } else { "es" }
        ),
        Err(r) => {
            say!(
                "{} ({}): {} (0x{:08X})",
                p.name,
                p.card,
                r.error.name(),
                r.error.hresult()
            );
            let at = r.at.as_ref().map_or(String::new(), |l| format!("{l}: "));
            let state = r.state.map_or(String::new(), |s| format!("{s}: "));
            say!("  {at}{state}the card lacks {}", r.missing);
            say!("  instead: {}", r.instead);
        }
    }
    match &a.draws {
        Ok(d) => {
            say!("  texstage draws: {}", draws_text(d));
            for (technique, r) in &d.refused {
                let why = r
                    .instead
                    .split_once("texstage cannot split it into passes: ")
                    .map_or(String::new(), |(_, why)| {
                        format!("; not split into passes: {why}")
                    });
                say!("    technique {technique:?} refused: {}{why}", r.error.name());
            }
            for note in d.pass_notes.iter().chain(&d.adapted) {
                say!("    {note}");
            }
        }
        Err(e) => say!("  texstage draws: {e}"),
    }
    Ok(())
}

fn print_matrix(answers: &[Answer]) -> Result<()> {
    say!("{:<13} {:<40} {}", "profile", "ValidateDevice", "texstage draws");
    for a in answers {
        let device = match &a.device {
            Ok(n) => format!("D3D_OK, {n} pass{}", if *n == 1 { "" } else { "es" }),
            Err(r) => format!(
                "{}{}",
                r.error.name().trim_start_matches("D3DERR_"),
                r.stage.map_or(String::new(), |s| format!(" (stage {s})"))
            ),
        };
        let draws = match &a.draws {
            Ok(d) => draws_text(d),
            Err(e) => e.clone(),
        };
        say!("{:<13} {:<40} {draws}", a.profile.name, device);
    }
    Ok(())
}

/// A JSON string literal.
fn js(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn to_json(scene: &Path, answers: &[Answer]) -> String {
    let results: Vec<String> = answers
        .iter()
        .map(|a| {
            let device = match &a.device {
                Ok(n) => format!("\"ok\": true, \"passes\": {n}"),
                Err(r) => format!(
                    "\"ok\": false, \"error\": {}, \"hresult\": \"0x{:08X}\", \"stage\": {}, \"state\": {}, \"at\": {}, \"missing\": {}, \"instead\": {}",
                    js(r.error.name()),
                    r.error.hresult(),
                    r.stage.map_or("null".to_string(), |s| s.to_string()),
                    r.state.map_or("null".to_string(), |s| js(s.name)),
                    r.at.as_ref().map_or("null".to_string(), |l| js(&l.to_string())),
                    js(&r.missing),
                    js(&r.instead)
                ),
            };
            let draws = match &a.draws {
                Ok(d) => format!(
                    "{{\"technique\": {}, \"fallback\": {}, \"passes\": {}}}",
                    js(&d.technique),
                    d.fallback,
                    d.pass_count()
                ),
                Err(_) => "null".to_string(),
            };
            format!(
                "{{\"profile\": {}, \"card\": {}, {device}, \"draws\": {draws}}}",
                js(&a.profile.name),
                js(&a.profile.card)
            )
        })
        .collect();
    format!(
        "{{\"scene\": {}, \"results\": [{}]}}",
        js(&scene.display().to_string()),
        results.join(", ")
    )
}
