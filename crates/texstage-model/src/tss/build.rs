//! Positions, located messages, and the [`Builder`] that writes parsed
//! values into a [`StageSetup`], recording where each was written.

use std::path::{Path, PathBuf};

use crate::diag::{Diagnostic, Severity, SourceLocation};
use crate::setup::{StageSetup, StateRef, TextureBinding};
use crate::stage::{Arg, ResultTarget, TextureOp, MAX_STAGES};

use crate::legacy::{ColorKey, LegacyBlend, StageValue, TextureMapBlend};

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
            source_line: None,
        }
    }
}

/// A parse's outcome: the errors recorded on the way, and the one that
/// ended it early (`run`), if any; `Ok` when there are none.
pub(crate) fn all_errors(mut errors: Vec<Note>, run: PResult<()>) -> Result<(), Vec<Note>> {
    if let Err(fatal) = run {
        errors.push(fatal);
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

/// The note that ends a parse at [`crate::diag::MAX_ERRORS_PER_FILE`] errors.
pub(crate) fn stopped_note(pos: Pos) -> Note {
    Note::new(
        pos,
        format!(
            "stopped after {} errors; the rest of the file was not read",
            crate::diag::MAX_ERRORS_PER_FILE
        ),
    )
    .help("fix these first")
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

/// The most warnings kept for one file; past it they are counted and
/// summed up in one more.
pub const MAX_WARNINGS_PER_FILE: usize = 50;

/// Collects the setup as statements are read.
pub(crate) struct Builder {
    pub setup: StageSetup,
    /// The file, for locations.
    file: PathBuf,
    /// The directory textures are resolved against.
    dir: PathBuf,
    warnings: Vec<Note>,
    /// Warnings past [`MAX_WARNINGS_PER_FILE`], counted, not kept, and
    /// where the first of them was.
    suppressed: usize,
    first_suppressed: Option<Pos>,
    /// Where a stage-0 blend state (COLOROP, ALPHAOP, their ARG1/ARG2) was
    /// first written explicitly, and whether TEXTUREMAPBLEND and such a
    /// state have been mixed already (warned once).
    stage0_blend_at: Option<Pos>,
    mixing_warned: bool,
}

/// The stage-0 states `D3DRENDERSTATE_TEXTUREMAPBLEND` writes.
const LEGACY_BLEND_STATES: &[&str] = &[
    "COLOROP",
    "COLORARG1",
    "COLORARG2",
    "ALPHAOP",
    "ALPHAARG1",
    "ALPHAARG2",
];

impl Builder {
    pub fn new(file: &Path) -> Self {
        Self {
            setup: StageSetup::default(),
            file: file.to_path_buf(),
            dir: file.parent().map(Path::to_path_buf).unwrap_or_default(),
            warnings: Vec::new(),
            suppressed: 0,
            first_suppressed: None,
            stage0_blend_at: None,
            mixing_warned: false,
        }
    }

    /// Records a warning: the first [`MAX_WARNINGS_PER_FILE`] are kept,
    /// the rest only counted (10 MB of unknown calls once printed 903 274
    /// warnings), and [`Builder::finish`] adds one that says how many.
    pub fn warn(&mut self, note: Note) {
        if self.warnings.len() < MAX_WARNINGS_PER_FILE {
            self.warnings.push(note);
        } else {
            self.suppressed += 1;
            self.first_suppressed.get_or_insert(note.pos);
        }
    }

    /// Warns that the file holds nothing at all: an empty setup renders
    /// the default cascade (texture times diffuse, nothing bound) over
    /// the clear colour, which is rarely what was meant.
    pub fn warn_empty(&mut self) {
        self.warn(
            Note::new(Pos { line: 1, col: 1 }, "the file is empty: it sets no state, texture or vertex format")
                .help("a setup holds SetTextureStageState / SetRenderState calls or `stage N { ... }` blocks (docs/tss-format.md)"),
        );
    }

    /// Writes one stage state (`stage` already checked against [`MAX_STAGES`]).
    pub fn write(&mut self, stage: usize, def: &'static StateDef, value: Written, pos: Pos) {
        if stage == 0 && LEGACY_BLEND_STATES.contains(&def.name) {
            self.stage0_blend_at.get_or_insert(pos);
            if let Some(legacy) = &mut self.setup.texture_map_blend {
                if def.name == "ALPHAOP" {
                    legacy.alpha_op_pending = false;
                }
                self.warn_mixing(pos);
            }
        }
        self.write_state(stage, def, value, pos);
    }

    /// Writes `D3DRENDERSTATE_TEXTUREMAPBLEND`: the stage-0 states of `mode`
    /// ([`TextureMapBlend::stage_writes`], MODULATE's alpha op as for a
    /// texture with alpha until [`crate::legacy::resolve_texture_map_blend`]
    /// sees the texture), each recorded at `pos`. Later lines win, as in
    /// Wine, where the render state just sets stage states.
    pub fn set_texture_map_blend(&mut self, mode: TextureMapBlend, pos: Pos) {
        let writes = mode.stage_writes(true);
        self.setup.texture_map_blend = Some(LegacyBlend {
            mode,
            alpha_op_pending: writes.is_some() && mode == TextureMapBlend::Modulate,
        });
        self.record(StateRef::render("TEXTUREMAPBLEND"), pos);
        if self.stage0_blend_at.is_some() {
            self.warn_mixing(pos);
        }
        for (name, value) in writes.unwrap_or_default() {
            let Some(def) = super::states::state_by_name(name) else {
                continue;
            };
            let written = match value {
                StageValue::Op(op) => Written::Op(op),
                StageValue::Arg(arg) => Written::Arg(arg),
            };
            self.write_state(0, def, written, pos);
        }
    }

    fn warn_mixing(&mut self, pos: Pos) {
        if std::mem::replace(&mut self.mixing_warned, true) {
            return;
        }
        self.warn(
            Note::new(
                pos,
                "D3DRENDERSTATE_TEXTUREMAPBLEND and stage-0 COLOROP/ALPHAOP/ARG states are mixed: \
                 Direct3D 6 calls the result unpredictable; texstage applies them in file order \
                 (TEXTUREMAPBLEND writes stage 0's states, as Wine's ddraw does), so the later line wins",
            )
            .help("use either TEXTUREMAPBLEND or SetTextureStageState for stage 0, not both"),
        );
    }

    fn write_state(&mut self, stage: usize, def: &'static StateDef, value: Written, pos: Pos) {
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

    /// Sets the source colour key of the texture at `stage` (`SetColorKey`).
    pub fn set_color_key(&mut self, stage: usize, key: ColorKey, pos: Pos) {
        if let Some(slot) = self.setup.color_keys.get_mut(stage) {
            *slot = Some(key);
            self.record(StateRef::stage(stage, "COLORKEY"), pos);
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

    /// The finished setup, warnings included, with a summary of those past
    /// [`MAX_WARNINGS_PER_FILE`].
    pub fn finish(mut self) -> StageSetup {
        if let Some(pos) = self.first_suppressed {
            let n = self.suppressed;
            self.warnings.push(
                Note::new(
                    pos,
                    format!(
                        "{n} more warning{} from here on not shown",
                        if n == 1 { "" } else { "s" }
                    ),
                )
                .help(format!(
                    "texstage shows the first {MAX_WARNINGS_PER_FILE} warnings of a file"
                )),
            );
        }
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
