//! What the viewer can be told: the keys and the script commands
//! (`--script FILE`, `-` for standard input), parsed into [`Command`]s
//! that the window and the script share, so a script drives exactly
//! what a key press does (docs/viewer.md lists both).

use std::path::PathBuf;

use texstage_shadergen::TierKind;

/// What a key (or `key NAME` in a script) does.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Action {
    /// The next card (profile) in the list; "as written" comes first.
    NextProfile,
    /// The previous card.
    PreviousProfile,
    /// The next precision tier (fast, quantized, exact).
    NextTier,
    /// The previous tier.
    PreviousTier,
    /// Pause or resume the animation.
    TogglePause,
    /// One animation frame on (pauses).
    StepForward,
    /// One animation frame back (pauses).
    StepBack,
    /// Show the difference from the `reference` profile, or the image again.
    ToggleDifference,
    /// Save what the window shows as a PNG in the current directory.
    Screenshot,
    /// Re-read the scene and its files now.
    Reload,
    /// Close the viewer.
    Quit,
}

/// The keys, by the names a script's `key NAME` uses, with what each does.
pub(crate) const KEYS: &[(&str, Action, &str)] = &[
    (
        "p",
        Action::NextProfile,
        "next card (profile); the first is the scene as written",
    ),
    ("shift+p", Action::PreviousProfile, "previous card"),
    (
        "t",
        Action::NextTier,
        "next precision tier: fast, quantized, exact",
    ),
    ("shift+t", Action::PreviousTier, "previous tier"),
    ("space", Action::TogglePause, "pause or resume the animation"),
    ("right", Action::StepForward, "one animation frame on (pauses)"),
    ("left", Action::StepBack, "one animation frame back (pauses)"),
    (
        "d",
        Action::ToggleDifference,
        "difference from the reference profile, as a heat map",
    ),
    (
        "s",
        Action::Screenshot,
        "save a screenshot (SCENE-CARD-TIER-fFRAME.png)",
    ),
    (
        "r",
        Action::Reload,
        "re-read the scene, setup and texture files now",
    ),
    ("q", Action::Quit, "quit (also Escape, or closing the window)"),
];

/// The action of the key named `name` (`p`, `shift+p`, `space`, ...).
pub(crate) fn key_action(name: &str) -> Option<Action> {
    let name = name.to_ascii_lowercase();
    let name = match name.as_str() {
        "escape" | "esc" => "q",
        "." => "right",
        "," => "left",
        other => other,
    };
    KEYS.iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, a, _)| a.clone())
}

/// One line of a script.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Command {
    /// `key NAME`: what the key does.
    Key(Action),
    /// `profile NAME` (`none`: the scene as written).
    Profile(Option<String>),
    /// `tier fast|quantized|exact`.
    Tier(TierKind),
    /// `frame K`: show animation frame K (pauses).
    Frame(u32),
    /// `click X Y`: trace the pixel, as a mouse click on it does.
    Click([u32; 2]),
    /// `screenshot PATH`: save what the window shows, read back from the
    /// swapchain image, as `render` writes its PNG (replacing PATH).
    Screenshot(PathBuf),
    /// `wait-reload`: wait until the files changed since the last
    /// `wait-reload` (or the start) have been re-read and drawn.
    WaitReload,
    /// `title`: print the window's title (drawing first what changed).
    Title,
    /// `quit`: close the viewer, as closing the window does.
    Quit,
}

/// The script commands with their arguments, for `--help` and errors.
pub(crate) const COMMANDS: &str =
    "key NAME, profile NAME|none, tier fast|quantized|exact, frame K, click X Y, screenshot PATH, \
     wait-reload, title, quit";

/// Parses one script line; `None` for a blank line or a `#` comment.
pub(crate) fn parse_command(line: &str) -> Result<Option<Command>, String> {
    let line = line.trim();
    if line.is_empty() || line.starts_with('#') {
        return Ok(None);
    }
    let (word, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
    let rest = rest.trim();
    let number = |s: &str| {
        s.parse::<u32>()
            .map_err(|_| format!("{line:?}: {s:?} is not a whole number"))
    };
    let command = match word {
        "key" => Command::Key(key_action(rest).ok_or_else(|| {
            let names: Vec<&str> = KEYS.iter().map(|k| k.0).collect();
            format!("{line:?}: no key {rest:?}; keys: {}, escape", names.join(", "))
        })?),
        "profile" if rest.eq_ignore_ascii_case("none") => Command::Profile(None),
        "profile" if !rest.is_empty() => Command::Profile(Some(rest.to_owned())),
        "tier" => Command::Tier(
            TierKind::from_name(rest)
                .ok_or_else(|| format!("{line:?}: no tier {rest:?}; tiers: fast, quantized, exact"))?,
        ),
        "frame" => Command::Frame(number(rest)?),
        "click" => {
            let mut parts = rest.split([' ', ',']).filter(|s| !s.is_empty());
            match (parts.next(), parts.next(), parts.next()) {
                (Some(x), Some(y), None) => Command::Click([number(x)?, number(y)?]),
                _ => return Err(format!("{line:?}: click takes X Y")),
            }
        }
        "screenshot" if !rest.is_empty() => Command::Screenshot(PathBuf::from(rest)),
        "wait-reload" if rest.is_empty() => Command::WaitReload,
        "title" if rest.is_empty() => Command::Title,
        "quit" if rest.is_empty() => Command::Quit,
        _ => return Err(format!("{line:?}: not a viewer command; commands: {COMMANDS}")),
    };
    Ok(Some(command))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn script_lines_parse_to_commands() {
        assert_eq!(parse_command("  # a comment"), Ok(None));
        assert_eq!(parse_command(""), Ok(None));
        assert_eq!(
            parse_command("key p"),
            Ok(Some(Command::Key(Action::NextProfile)))
        );
        assert_eq!(
            parse_command("key Shift+P"),
            Ok(Some(Command::Key(Action::PreviousProfile)))
        );
        assert_eq!(parse_command("key escape"), Ok(Some(Command::Key(Action::Quit))));
        assert_eq!(parse_command("profile none"), Ok(Some(Command::Profile(None))));
        assert_eq!(
            parse_command("profile geforce2"),
            Ok(Some(Command::Profile(Some("geforce2".into()))))
        );
        assert_eq!(
            parse_command("tier exact"),
            Ok(Some(Command::Tier(TierKind::Exact)))
        );
        assert_eq!(parse_command("frame 12"), Ok(Some(Command::Frame(12))));
        assert_eq!(parse_command("click 3,4"), Ok(Some(Command::Click([3, 4]))));
        assert_eq!(parse_command("click 3 4"), Ok(Some(Command::Click([3, 4]))));
        assert_eq!(
            parse_command("screenshot out/a b.png"),
            Ok(Some(Command::Screenshot("out/a b.png".into())))
        );
        assert_eq!(parse_command("wait-reload"), Ok(Some(Command::WaitReload)));
        assert_eq!(parse_command("title"), Ok(Some(Command::Title)));
        assert_eq!(parse_command("quit"), Ok(Some(Command::Quit)));
    }

    #[test]
    fn docs_viewer_md_lists_every_key_and_command() {
        let doc = include_str!("../../../../../docs/viewer.md");
        for (name, _, _) in KEYS {
            assert!(
                doc.contains(&format!("`{name}`")),
                "docs/viewer.md lacks the key `{name}`"
            );
        }
        for command in COMMANDS.split(", ") {
            let word = command.split([' ', '|']).next().unwrap_or(command);
            assert!(
                doc.contains(&format!("| `{word}")),
                "docs/viewer.md lacks the command `{word}`"
            );
        }
    }

    #[test]
    fn bad_script_lines_say_what_is_accepted() {
        let e = parse_command("key z").unwrap_err();
        assert!(e.contains("no key \"z\"") && e.contains("shift+p"), "{e}");
        assert!(parse_command("tier slow")
            .unwrap_err()
            .contains("fast, quantized, exact"));
        assert!(parse_command("frame -1")
            .unwrap_err()
            .contains("not a whole number"));
        assert!(parse_command("click 3").unwrap_err().contains("click takes X Y"));
        assert!(parse_command("dance").unwrap_err().contains("wait-reload"));
        assert!(parse_command("quit now").is_err());
    }
}
