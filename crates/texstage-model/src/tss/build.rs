//! Positions, located messages, and the [`Builder`] that writes parsed
//! values into a [`StageSetup`], recording where each was written.

use std::path::{Path, PathBuf};

use crate::diag::{Diagnostic, Severity, SourceLocation};
use crate::setup::{StageSetup, StateRef, TextureBinding};
use crate::stage::{Arg, ResultTarget, TextureOp, MAX_STAGES};

use super::states::{Channel, FloatSlot, StateDef, StateKind};

/// A 1-based line and column (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Pos {
    pub line: u32,
    pub col: u32,
}

/// A message at a position, not yet tied to a file: an error or a warning.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Note {
    pub pos: Pos,
    pub message: String,
    pub help: Option<String>,
}

impl Note {
    pub fn new(pos: Pos, message: impl Into<String>) -> Self {
        Self {
            pos,
            message: message.into(),
            help: None,
        }
    }

    pub fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    pub fn into_diagnostic(self, file: &Path, severity: Severity) -> Diagnostic {
        Diagnostic {
            severity,
            location: SourceLocation::new(file, self.pos.line, self.pos.col),
            message: self.message,
            help: self.help,
        }
    }
}

/// A parse result: a value or the located error.
pub(crate) type PResult<T> = Result<T, Note>;

/// A value for one stage state, already checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Written {
    Op(TextureOp),
    Arg(Arg),
    Result(ResultTarget),
    TexCoord(u32, crate::texgen::TexGen),
    Float(f32),
    Color(u32),
    /// `D3DTSS_TEXTURETRANSFORMFLAGS`, already checked.
    Transform(u32),
}

/// Collects the setup as statements are read.
pub(crate) struct Builder {
    pub setup: StageSetup,
    /// The file, for locations.
    file: PathBuf,
    /// The directory textures are resolved against.
    dir: PathBuf,
    warnings: Vec<Note>,
}

impl Builder {
    pub fn new(file: &Path) -> Self {
        Self {
            setup: StageSetup::default(),
            file: file.to_path_buf(),
            dir: file.parent().map(Path::to_path_buf).unwrap_or_default(),
            warnings: Vec::new(),
        }
    }

    pub fn warn(&mut self, note: Note) {
        self.warnings.push(note);
    }

    /// Writes one stage state (`stage` already checked against [`MAX_STAGES`]).
    pub fn write(&mut self, stage: usize, def: &'static StateDef, value: Written, pos: Pos) {
        let Some(s) = self.setup.stages.get_mut(stage) else {
            return;
        };
        fn chan(s: &mut crate::stage::Stage, c: Channel) -> &mut crate::stage::Combiner {
            match c {
                Channel::Color => &mut s.color,
                Channel::Alpha => &mut s.alpha,
            }
        }
        match (def.kind, value) {
            (StateKind::Op(c), Written::Op(op)) => chan(s, c).op = op,
            (StateKind::Arg(c, n), Written::Arg(a)) => {
                if let Some(slot) = chan(s, c).args.get_mut(n) {
                    *slot = a;
                }
            }
            (StateKind::Result, Written::Result(r)) => s.result = r,
            (StateKind::TexCoord, Written::TexCoord(i, g)) => {
                s.texcoord_index = i;
                s.texgen = g;
            }
            (StateKind::Float(slot), Written::Float(f)) => match slot {
                FloatSlot::Mat(i) => {
                    if let Some(m) = s.bump_env_mat.get_mut(i) {
                        *m = f;
                    }
                }
                FloatSlot::LScale => s.bump_env_lscale = f,
                FloatSlot::LOffset => s.bump_env_loffset = f,
            },
            (StateKind::Constant, Written::Color(c)) => s.constant = c,
            (StateKind::Transform, Written::Transform(f)) => s.transform.flags = f,
            _ => return,
        }
        self.record(StateRef::stage(stage, def.name), pos);
    }

    /// Sets stage `stage`'s texture matrix (`SetTransform(D3DTS_TEXTUREn)`).
    pub fn set_texture_matrix(&mut self, stage: usize, m: [f32; 16], pos: Pos) {
        if let Some(s) = self.setup.stages.get_mut(stage) {
            s.transform.matrix = m;
            self.record(StateRef::stage(stage, "TEXTURETRANSFORM"), pos);
        }
    }

    /// Writes `D3DRS_TEXTUREFACTOR`.
    pub fn set_tfactor(&mut self, color: u32, pos: Pos) {
        self.setup.render.texture_factor = color;
        self.record(StateRef::render("TEXTUREFACTOR"), pos);
    }

    /// Binds `file` (relative to the setup file's directory) to `stage`, or unbinds it.
    pub fn set_texture(&mut self, stage: usize, file: Option<&str>, pos: Pos) {
        if let Some(slot) = self.setup.textures.get_mut(stage) {
            *slot = file.map(|f| TextureBinding {
                path: self.dir.join(f),
            });
            self.record(StateRef::stage(stage, "TEXTURE"), pos);
        }
    }

    pub(crate) fn record(&mut self, state: StateRef, pos: Pos) {
        self.setup
            .origins
            .insert(state, SourceLocation::new(&self.file, pos.line, pos.col));
    }

    /// The finished setup, warnings included.
    pub fn finish(mut self) -> StageSetup {
        let file = self.file;
        self.setup.warnings = self
            .warnings
            .into_iter()
            .map(|w| w.into_diagnostic(&file, Severity::Warning))
            .collect();
        self.setup
    }
}

/// Checks a stage index.
pub(crate) fn stage_index(n: u32, pos: Pos) -> PResult<usize> {
    match usize::try_from(n) {
        Ok(i) if i < MAX_STAGES => Ok(i),
        _ => Err(Note::new(pos, format!("stage {n} is out of range")).help(format!(
            "Direct3D 7-9 have texture stages 0 to {}",
            MAX_STAGES - 1
        ))),
    }
}
