//! The check manifest (`ci/checks.toml`): groups of scenes (globs allowed)
//! drawn on profiles at tiers, shader kinds and a size, each group with an
//! optional metric override, expanded into one [`CheckEntry`] per
//! combination.
//!
//! ```toml
//! size = [128, 128]                 # the default for every group
//!
//! [[check]]
//! scenes = ["../scenes/*.toml"]     # relative to the manifest's folder
//! profiles = ["none", "geforce256"] # "none": the scene as written; "all"
//! tiers = ["fast", "quantized"]     # or "all"
//! shaders = ["specialised"]         # the default
//! size = [64, 64]                   # overrides the default
//! metric = { kind = "threshold", channel = 2, pixels = 10 }   # optional
//! ```

use std::path::{Path, PathBuf};

use serde::Deserialize;
use texstage_shadergen::{ShaderKind, TierKind};

use super::metric::Metric;

/// One render check: a scene on a card (or as written) at a tier, with a
/// shader kind and a size, compared by `metric`.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckEntry {
    /// The scene file.
    pub scene: PathBuf,
    /// The profile's name, `None` for the scene as written.
    pub profile: Option<String>,
    /// The precision tier.
    pub tier: TierKind,
    /// The shader kind (docs/shaders.md).
    pub shaders: ShaderKind,
    /// Width and height.
    pub size: [u32; 2],
    /// How the render is compared with its golden.
    pub metric: Metric,
}

impl CheckEntry {
    /// `dot3/geforce256-quantized-specialised-128x128`: the golden's path
    /// under the golden folder (without extension) and the entry's name in
    /// every report.
    pub fn name(&self) -> String {
        let stem = self
            .scene
            .file_stem()
            .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        format!(
            "{stem}/{}-{}-{}-{}x{}",
            self.profile.as_deref().unwrap_or("none"),
            self.tier.name(),
            self.shaders.name(),
            self.size[0],
            self.size[1]
        )
    }
}

/// A manifest that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    /// The file could not be read.
    #[error("{path}: cannot read the check manifest: {source}")]
    Read {
        /// The manifest.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// TOML or a field is malformed (the message has the line and column).
    #[error("{path}: {message}")]
    Syntax {
        /// The manifest.
        path: PathBuf,
        /// toml's message, with line, column and the offending text.
        message: String,
    },
    /// A value is not one texstage knows.
    #[error("{path}: check group {group}: {message}")]
    Value {
        /// The manifest.
        path: PathBuf,
        /// 1-based group number.
        group: usize,
        /// What is wrong and what to write instead.
        message: String,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawManifest {
    size: Option<[u32; 2]>,
    #[serde(default)]
    check: Vec<RawGroup>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGroup {
    scenes: Vec<String>,
    #[serde(default)]
    profiles: Option<Vec<String>>,
    #[serde(default)]
    tiers: Option<Vec<String>>,
    #[serde(default)]
    shaders: Option<Vec<String>>,
    size: Option<[u32; 2]>,
    metric: Option<Metric>,
}

/// A parsed manifest: its entries in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Manifest {
    /// The manifest file.
    pub path: PathBuf,
    /// Every combination, in the manifest's order (groups, then scenes
    /// sorted by path, then profiles, tiers, kinds).
    pub entries: Vec<CheckEntry>,
}

impl Manifest {
    /// Reads and expands the manifest at `path`.
    pub fn load(path: &Path) -> Result<Self, ManifestError> {
        let text = texstage_model::text_file::read(path).map_err(|source| ManifestError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses `text`, the manifest at `path` (scene globs are relative to
    /// its folder).
    pub fn parse(text: &str, path: &Path) -> Result<Self, ManifestError> {
        let raw: RawManifest = toml::from_str(text).map_err(|e| ManifestError::Syntax {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        let mut entries = Vec::new();
        for (g, group) in raw.check.iter().enumerate() {
            let value = |message: String| ManifestError::Value {
                path: path.to_path_buf(),
                group: g + 1,
                message,
            };
            let size = group.size.or(raw.size).unwrap_or([128, 128]);
            let max = texstage_model::texture::MAX_TEXTURE_DIMENSION;
            if size.iter().any(|&v| v == 0 || v > max) {
                return Err(value(format!(
                    "size {}x{} is out of range: use 1..={max} per side",
                    size[0], size[1]
                )));
            }
            let mut scenes = Vec::new();
            for pattern in &group.scenes {
                let found = expand_glob(base, pattern).map_err(&value)?;
                if found.is_empty() {
                    return Err(value(format!("scenes \"{pattern}\" matches no file")));
                }
                scenes.extend(found);
            }
            let profiles = profiles(group.profiles.as_deref()).map_err(&value)?;
            let tiers = tiers(group.tiers.as_deref()).map_err(&value)?;
            let names = group
                .shaders
                .clone()
                .unwrap_or_else(|| vec!["specialised".into()]);
            let mut kinds = Vec::new();
            for k in &names {
                let kind = ShaderKind::from_name(k).ok_or_else(|| {
                    let known: Vec<&str> = ShaderKind::ALL.iter().map(|k| k.name()).collect();
                    value(format!(
                        "shaders \"{k}\" is not a shader kind: use one of {}",
                        known.join(", ")
                    ))
                })?;
                kinds.push(kind);
            }
            for scene in &scenes {
                for profile in &profiles {
                    for &tier in &tiers {
                        for &k in &kinds {
                            entries.push(CheckEntry {
                                scene: scene.clone(),
                                profile: profile.clone(),
                                tier,
                                shaders: k,
                                size,
                                metric: group.metric.unwrap_or_else(|| Metric::for_tier(tier)),
                            });
                        }
                    }
                }
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            entries,
        })
    }

    /// The entries of shard `index` of `count` (1-based: `--shard 2/3`):
    /// every `count`-th entry from the `index`-th, so shards stay balanced
    /// when a manifest groups slow entries together.
    pub fn shard(&self, index: usize, count: usize) -> Vec<CheckEntry> {
        self.entries
            .iter()
            .enumerate()
            .filter(|(i, _)| count > 0 && i % count == index.saturating_sub(1))
            .map(|(_, e)| e.clone())
            .collect()
    }
}

/// `none` for the scene as written, `all` for every shipped profile.
fn profiles(names: Option<&[String]>) -> Result<Vec<Option<String>>, String> {
    let names = names.unwrap_or(&[]);
    if names.is_empty() {
        return Ok(vec![None]);
    }
    let mut out = Vec::new();
    for n in names {
        match n.as_str() {
            "none" => out.push(None),
            "all" => out.extend(
                texstage_model::profile::builtin()
                    .iter()
                    .map(|p| Some(p.name.clone())),
            ),
            name => {
                texstage_model::profile::find(name).map_err(|e| format!("profiles: {e}"))?;
                out.push(Some(name.to_string()));
            }
        }
    }
    Ok(out)
}

fn tiers(names: Option<&[String]>) -> Result<Vec<TierKind>, String> {
    let names = names.unwrap_or(&[]);
    if names.is_empty() {
        return Ok(vec![TierKind::Fast]);
    }
    let mut out = Vec::new();
    for n in names {
        if n == "all" {
            out.extend(TierKind::ALL);
            continue;
        }
        let t = TierKind::from_name(n).ok_or_else(|| {
            let known: Vec<&str> = TierKind::ALL.iter().map(|t| t.name()).collect();
            format!(
                "tiers: \"{n}\" is not a tier: use one of {} or all",
                known.join(", ")
            )
        })?;
        out.push(t);
    }
    Ok(out)
}

/// The files `pattern` names relative to `base`: a path whose last
/// component may hold `*` (any run of characters) and `?` (one); the
/// folders before it are literal. Sorted.
pub fn expand_glob(base: &Path, pattern: &str) -> Result<Vec<PathBuf>, String> {
    let full = base.join(pattern);
    let name = full
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| format!("scenes \"{pattern}\" names no file"))?;
    let dir = full.parent().unwrap_or(Path::new("."));
    if dir.to_string_lossy().contains(['*', '?']) {
        return Err(format!(
            "scenes \"{pattern}\": wildcards are allowed in the file name only, not in folders"
        ));
    }
    if !name.contains(['*', '?']) {
        return Ok(if full.is_file() { vec![full] } else { Vec::new() });
    }
    let read = std::fs::read_dir(dir).map_err(|e| format!("scenes \"{pattern}\": {}: {e}", dir.display()))?;
    let mut out: Vec<PathBuf> = read
        .filter_map(Result::ok)
        .filter(|e| e.path().is_file())
        .filter(|e| wildcard_match(&name, &e.file_name().to_string_lossy()))
        .map(|e| e.path())
        .collect();
    out.sort();
    Ok(out)
}

/// `*` and `?` matching of a whole name.
fn wildcard_match(pattern: &str, name: &str) -> bool {
    let (p, n): (Vec<char>, Vec<char>) = (pattern.chars().collect(), name.chars().collect());
    // dp[j]: pattern[..i] matches name[..j].
    let mut dp = vec![false; n.len() + 1];
    dp[0] = true;
    for &pc in &p {
        let mut next = vec![false; n.len() + 1];
        if pc == '*' {
            let mut any = false;
            for j in 0..=n.len() {
                any |= dp[j];
                next[j] = any;
            }
        } else {
            for j in 1..=n.len() {
                next[j] = dp[j - 1] && (pc == '?' || pc == n[j - 1]);
            }
        }
        dp = next;
    }
    dp[n.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenes_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../ci/checks.toml")
    }

    #[test]
    fn wildcards_match_whole_names() {
        assert!(wildcard_match("*.toml", "dot3.toml"));
        assert!(wildcard_match("dot3*.toml", "dot3_sdk.toml"));
        assert!(!wildcard_match("dot3*.toml", "emboss.toml"));
        assert!(wildcard_match("d?t3.toml", "dot3.toml"));
        assert!(!wildcard_match("*.toml", "dot3.tss"));
    }

    #[test]
    fn groups_expand_into_every_combination_in_order() {
        let m = Manifest::parse(
            "size = [32, 32]\n[[check]]\nscenes = [\"../scenes/dot3.toml\", \"../scenes/emboss*.toml\"]\nprofiles = [\"none\", \"geforce256\"]\ntiers = [\"fast\", \"quantized\"]\n",
            &scenes_dir(),
        )
        .unwrap();
        // dot3 + emboss, emboss_add, emboss_add_passes, emboss_bump_add,
        // emboss_bump_addsigned, emboss_scale_0002, emboss_sphere_coarse,
        // emboss_sphere_fine, emboss_torus, emboss_under_light.
        assert_eq!(m.entries.len(), 11 * 2 * 2);
        let first = &m.entries[0];
        assert_eq!(first.name(), "dot3/none-fast-specialised-32x32");
        assert_eq!(first.metric, Metric::for_tier(TierKind::Fast));
        assert_eq!(m.entries[3].name(), "dot3/geforce256-quantized-specialised-32x32");
        let shard: Vec<String> = m.shard(2, 3).iter().map(CheckEntry::name).collect();
        // Entries 1, 4, …, 43 of the 44.
        assert_eq!(shard.len(), 15);
        assert_eq!(shard[0], m.entries[1].name());
    }

    #[test]
    fn bad_values_name_the_group_and_what_to_write() {
        let bad = |body: &str| Manifest::parse(body, &scenes_dir()).unwrap_err().to_string();
        let e = bad("[[check]]\nscenes = [\"../scenes/dot3.toml\"]\ntiers = [\"fastest\"]\n");
        assert!(
            e.contains("check group 1") && e.contains("\"fastest\" is not a tier"),
            "{e}"
        );
        let e = bad("[[check]]\nscenes = [\"../scenes/nothing*.toml\"]\n");
        assert!(e.contains("matches no file"), "{e}");
        let e = bad("[[check]]\nscenes = [\"../scenes/dot3.toml\"]\nprofiles = [\"voodoo9\"]\n");
        assert!(e.contains("voodoo9"), "{e}");
        let e = bad("[[check]]\nscenes = [\"../scenes/dot3.toml\"]\nshaders = [\"mega\"]\n");
        assert!(e.contains("not a shader kind"), "{e}");
        let e = bad("[[check]]\nscenes = [\"../scenes/dot3.toml\"]\nsize = [0, 4]\n");
        assert!(e.contains("out of range"), "{e}");
        let e = bad("[[check]]\nscene = [\"x\"]\n");
        assert!(e.contains("line 2"), "{e}");
    }
}
