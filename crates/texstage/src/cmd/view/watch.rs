//! Live reload: the folders of a scene's files (the scene, every setup
//! its passes and fallbacks name, every texture file of its
//! `[textures]`), watched with `notify`; a change to any file in them
//! but the viewer's own screenshots (and texstage's temporary files)
//! wakes the window, which re-reads the
//! scene after a short quiet time (one reload for an editor's
//! write-rename-chmod burst).
//!
//! Folders rather than files: editors that save by writing a new file
//! and renaming it over the old one replace the watched inode, and a
//! setup's `SetTexture` files lie beside the setup. A change to an
//! unrelated file in those folders costs one redundant reload.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use anyhow::{Context as _, Result};
use notify::{EventKind, RecursiveMode, Watcher as _};
use texstage_model::scene::Scene;
use texstage_model::scene_texture::TextureSource;

/// The folders a scene's files lie in (absolute where they resolve).
pub(crate) fn folders(scene_file: &Path, scene: Option<&Scene>) -> BTreeSet<PathBuf> {
    let mut files = vec![scene_file.to_path_buf()];
    if let Some(s) = scene {
        files.push(s.setup_path());
        let textures = |sources: &[(usize, TextureSource)], out: &mut Vec<PathBuf>| {
            for (_, source) in sources {
                if let TextureSource::File { path, .. } = source {
                    out.push(s.base_dir.join(path));
                }
            }
        };
        textures(&s.texture_sources, &mut files);
        for p in &s.further_passes {
            files.push(s.base_dir.join(&p.setup));
            textures(&p.texture_sources, &mut files);
        }
        for f in &s.fallbacks {
            files.push(s.base_dir.join(&f.setup));
            textures(&f.texture_sources, &mut files);
            for p in &f.passes {
                files.push(s.base_dir.join(&p.setup));
                textures(&p.texture_sources, &mut files);
            }
        }
    }
    files
        .iter()
        .map(|f| {
            let dir = f
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf())
        })
        .collect()
}

/// A `notify` watcher over a growing set of folders.
pub(crate) struct FileWatch {
    watcher: notify::RecommendedWatcher,
    watched: BTreeSet<PathBuf>,
    /// Files the viewer wrote itself (screenshots): never a reason to reload.
    written: Arc<Mutex<BTreeSet<PathBuf>>>,
}

impl FileWatch {
    /// A watcher calling `changed` (from its own thread) for each change.
    pub(crate) fn new(changed: impl Fn() + Send + 'static) -> Result<FileWatch> {
        let written: Arc<Mutex<BTreeSet<PathBuf>>> = Arc::default();
        let shared = Arc::clone(&written);
        let watcher = notify::recommended_watcher(move |event: notify::Result<notify::Event>| {
            let Ok(event) = event else { return };
            // Reads (ours included) are not changes.
            if !matches!(
                event.kind,
                EventKind::Create(_) | EventKind::Modify(_) | EventKind::Remove(_) | EventKind::Any
            ) || matches!(
                event.kind,
                EventKind::Modify(notify::event::ModifyKind::Metadata(_))
            ) {
                return;
            }
            let written = shared.lock().unwrap_or_else(|p| p.into_inner());
            // texstage's own atomic writes go through `.texstage-*`
            // temporary files (texstage::output) before their rename.
            let ours = |p: &PathBuf| {
                written.contains(p)
                    || p.file_name()
                        .is_some_and(|n| n.to_string_lossy().starts_with(".texstage-"))
            };
            if !event.paths.is_empty() && event.paths.iter().all(ours) {
                return;
            }
            changed();
        })
        .context("cannot watch the scene's files for changes")?;
        Ok(FileWatch {
            watcher,
            watched: BTreeSet::new(),
            written,
        })
    }

    /// Also watches `folders` (those not watched yet); a folder that
    /// cannot be watched is reported, not fatal.
    pub(crate) fn watch(&mut self, folders: &BTreeSet<PathBuf>) {
        for dir in folders.difference(&self.watched.clone()) {
            match self.watcher.watch(dir, RecursiveMode::NonRecursive) {
                Ok(()) => {
                    self.watched.insert(dir.clone());
                }
                Err(e) => eprintln!("warning: cannot watch {} for changes: {e}", dir.display()),
            }
        }
    }

    /// Remembers a file the viewer wrote, so writing it reloads nothing.
    pub(crate) fn wrote(&self, file: &Path) {
        let absolute = match (file.parent(), file.file_name()) {
            (Some(dir), Some(name)) => {
                let dir = if dir.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    dir
                };
                dir.canonicalize().map(|d| d.join(name)).ok()
            }
            _ => None,
        };
        let mut written = self.written.lock().unwrap_or_else(|p| p.into_inner());
        written.insert(absolute.unwrap_or_else(|| file.to_path_buf()));
    }
}
