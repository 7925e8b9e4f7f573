//! What [`crate::evaluate_pixel`] did, stage by stage: enough for a
//! `texstage trace` command to print every value that went into the pixel.
//!
//! Values are unit floats `[r, g, b, a]` whatever the tier's register type
//! (converted with [`crate::CombinerArith::to_unit`]).

use std::fmt;

use texstage_model::{Arg, ResultTarget, TextureOp};

/// The whole evaluation of one pixel.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// The tier that computed it ([`crate::CombinerArith::NAME`]).
    pub tier: &'static str,
    /// The stages evaluated, in order (those before the first COLOROP=DISABLE).
    pub stages: Vec<StageTrace>,
    /// CURRENT after the last active stage, before anything after the cascade.
    pub cascade_output: [f32; 4],
    /// The specular add, fog and alpha test after the cascade.
    pub post: crate::post::PostTrace,
    /// Stage 0's sampled colour lay in its texture's source colour key: the
    /// pixel is discarded.
    pub color_keyed: bool,
}

/// One evaluated stage.
#[derive(Debug, Clone, PartialEq)]
pub struct StageTrace {
    /// The stage index (0–7).
    pub stage: usize,
    /// The texture coordinate sampled (after any bump perturbation).
    pub texcoord: [f32; 2],
    /// The (du, dv) offset a preceding bump stage added to `texcoord`.
    pub bump_offset: Option<[f32; 2]>,
    /// Whether a texture was bound; if not, `texture` is
    /// [`crate::UNBOUND_TEXTURE`].
    pub texture_bound: bool,
    /// The TEXTURE register as the stage's arguments read it (after a
    /// preceding BUMPENVMAPLUMINANCE's scale).
    pub texture: [f32; 4],
    /// The CURRENT register as the stage's arguments read it (after a
    /// preceding PREMODULATE).
    pub current_in: [f32; 4],
    /// The register the stage writes (`D3DTSS_RESULTARG`).
    pub result_target: ResultTarget,
    /// The colour combiner (its result's rgb lanes are kept).
    pub color: CombinerTrace,
    /// The alpha combiner (its result's alpha lane is kept).
    pub alpha: CombinerTrace,
    /// TEMP after the stage.
    pub temp_after: [f32; 4],
    /// CURRENT after the stage.
    pub current_after: [f32; 4],
}

/// How a combiner's result came about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CombinerOutcome {
    /// The op was evaluated on its arguments.
    Evaluated,
    /// ALPHAOP=DISABLE: the destination keeps its previous alpha.
    KeptPrevious,
    /// A bump op: the destination is passed through unchanged.
    BumpPassThrough,
    /// The colour op is DOTPRODUCT3, which also writes alpha; ALPHAOP is ignored.
    OverriddenByDotProduct3,
}

/// One combiner (colour or alpha) of one stage.
#[derive(Debug, Clone, PartialEq)]
pub struct CombinerTrace {
    /// The op set for the combiner.
    pub op: TextureOp,
    /// How the result came about.
    pub outcome: CombinerOutcome,
    /// The arguments the op read (empty unless `outcome` is `Evaluated`).
    pub args: Vec<ArgTrace>,
    /// The combiner's four-lane result.
    pub result: [f32; 4],
}

/// One argument read by a combiner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArgTrace {
    /// 0, 1 or 2 for ARG0, ARG1, ARG2.
    pub slot: u8,
    /// The argument word, decoded.
    pub arg: Arg,
    /// The source register's value.
    pub source: [f32; 4],
    /// The value after COMPLEMENT and ALPHAREPLICATE.
    pub modified: [f32; 4],
}

struct Rgba([f32; 4]);

impl fmt::Display for Rgba {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [r, g, b, a] = self.0;
        write!(f, "({r:.4}, {g:.4}, {b:.4}, {a:.4})")
    }
}

fn arg_name(arg: &Arg) -> String {
    let mut s = arg.source.d3d_name().to_string();
    if arg.complement {
        s.push_str("|COMPLEMENT");
    }
    if arg.alpha_replicate {
        s.push_str("|ALPHAREPLICATE");
    }
    s
}

impl fmt::Display for CombinerTrace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let note = match self.outcome {
            CombinerOutcome::Evaluated => "",
            CombinerOutcome::KeptPrevious => " (disabled: previous alpha kept)",
            CombinerOutcome::BumpPassThrough => " (bump: destination unchanged)",
            CombinerOutcome::OverriddenByDotProduct3 => " (ignored: COLOROP DOTPRODUCT3 writes alpha)",
        };
        writeln!(f, "{} = {}{note}", self.op.d3d_name(), Rgba(self.result))?;
        for a in &self.args {
            writeln!(
                f,
                "      ARG{} {} = {} -> {}",
                a.slot,
                arg_name(&a.arg),
                Rgba(a.source),
                Rgba(a.modified)
            )?;
        }
        Ok(())
    }
}

impl fmt::Display for Trace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "tier {}, {} active stage(s)", self.tier, self.stages.len())?;
        for s in &self.stages {
            write!(
                f,
                "stage {}: texcoord ({:.4}, {:.4})",
                s.stage, s.texcoord[0], s.texcoord[1]
            )?;
            if let Some([du, dv]) = s.bump_offset {
                write!(f, " [bump offset ({du:.4}, {dv:.4})]")?;
            }
            let bound = if s.texture_bound { "" } else { " (unbound)" };
            writeln!(
                f,
                ", TEXTURE {}{bound}, CURRENT in {}",
                Rgba(s.texture),
                Rgba(s.current_in)
            )?;
            write!(f, "  colour {}", s.color)?;
            write!(f, "  alpha  {}", s.alpha)?;
            writeln!(
                f,
                "  -> {:?}; CURRENT {} TEMP {}",
                s.result_target,
                Rgba(s.current_after),
                Rgba(s.temp_after)
            )?;
        }
        writeln!(f, "output {}", Rgba(self.cascade_output))?;
        let p = &self.post;
        if let Some([r, g, b]) = p.specular_added {
            writeln!(f, "specular add: rgb += ({r:.4}, {g:.4}, {b:.4}) (unclamped)")?;
        }
        if let Some(fog) = &p.fog {
            let [r, g, b] = fog.color;
            let read = match fog.formula {
                texstage_model::post_cascade::FogFormula::SpecularAlpha => "specular alpha",
                _ => "depth z",
            };
            writeln!(
                f,
                "fog {:?}: {read} {:.4} -> factor {:.4}, colour ({r:.4}, {g:.4}, {b:.4})",
                fog.formula, fog.input, fog.factor
            )?;
        }
        if let Some(t) = &p.alpha_test {
            let verdict = if t.passed { "passed" } else { "failed: discarded" };
            writeln!(
                f,
                "alpha test: round(a*255) = {} {:?} ALPHAREF {}: {verdict}",
                t.alpha8, t.func, t.reference
            )?;
        }
        if p.specular_added.is_some() || p.fog.is_some() || p.alpha_test.is_some() {
            writeln!(f, "shader output {}", Rgba(p.output))?;
        }
        if self.color_keyed {
            writeln!(f, "stage 0's texel is in its source colour key: discarded")?;
        }
        Ok(())
    }
}
