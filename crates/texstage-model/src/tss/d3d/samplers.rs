//! Sampler state in pasted code: Direct3D 9's `SetSamplerState(sampler,
//! D3DSAMP_*, value)` and the DX7/DX8 sampler states of
//! `SetTextureStageState` (`D3DTSS_ADDRESS`, `MAGFILTER`, ...), after the
//! state has been read. Values are decoded by `tss::sampler`.
//!
//! Sampler `n` (0 to 7) is what fixed-function stage `n` samples with.
//! Samplers 8 to 15 (pixel shaders only), `D3DDMAPSAMPLER` (256) and
//! `D3DVERTEXTEXTURESAMPLER0..3` (257 to 260) are accepted with a warning
//! and ignored; any other number is an error.

use super::calls::{skip_casts, Call};
use super::Parser;
use crate::tss::build::{Note, PResult, Pos};
use crate::tss::cursor::Cursor;
use crate::tss::expr::{value, Env, Want};
use crate::tss::lexer::{clip, Tok};
use crate::tss::sampler::{decode, sampler_state_names, SamplerSlot, SAMPLER_STATES};
use crate::tss::states::suggest;
use crate::tss::values::as_index;

const SAMP_CODES: &str = "D3DSAMP_* codes: ADDRESSU=1, ADDRESSV=2, ADDRESSW=3, BORDERCOLOR=4, MAGFILTER=5, \
     MINFILTER=6, MIPFILTER=7, MIPMAPLODBIAS=8, MAXMIPLEVEL=9, MAXANISOTROPY=10, SRGBTEXTURE=11, \
     ELEMENTINDEX=12, DMAPOFFSET=13";

impl Parser<'_> {
    /// `SetSamplerState(`, read up to and including its `)`.
    pub(super) fn sampler_state(&mut self, c: &mut Cursor<'_>, call: &Call<'_>) -> PResult<()> {
        let env = Env {
            vars: &self.vars,
            native: false,
        };
        let sv = value(c, &env, Want::Index)?;
        let n = as_index(&sv)?;
        call.comma(c, "the sampler")?;
        let (name, slot, spos) = sampler_state_type(c)?;
        call.comma(c, "the state")?;
        let ignored = match n {
            0..=7 => None,
            8..=15 => Some(format!("sampler {n} is read by pixel shaders only")),
            256 => Some("the displacement-map sampler (D3DDMAPSAMPLER) is not modelled".to_string()),
            257..=260 => Some(format!("vertex texture sampler {} is not modelled", n - 257)),
            _ => {
                return Err(Note::new(sv.pos, format!("sampler {n} is out of range")).help(
                    "fixed-function stage n samples with sampler n, 0 to 7 (pixel shaders add 8 to 15)",
                ))
            }
        };
        let (Some(slot), None) = (slot, &ignored) else {
            c.skip_arg();
            let why = ignored.unwrap_or_else(|| format!("sampler state D3DSAMP_{name} is not modelled yet"));
            self.b.warn(Note::new(spos, format!("{why}; ignored")));
            return call.close(c);
        };
        self.sampler_value(c, call, n as usize, slot)
    }

    /// The value of sampler state `slot` of `stage`, then the call's `)`.
    pub(super) fn sampler_value(
        &mut self,
        c: &mut Cursor<'_>,
        call: &Call<'_>,
        stage: usize,
        slot: SamplerSlot,
    ) -> PResult<()> {
        let env = Env {
            vars: &self.vars,
            native: false,
        };
        let v = value(c, &env, Want::Sampler)?;
        let mut notes = Vec::new();
        let decoded = decode(slot, &v, true, &mut notes)?;
        call.close(c)?;
        self.b.warn_all(notes);
        self.b.set_sampler(stage, slot, decoded, v.pos);
        Ok(())
    }
}

/// A `D3DSAMP_*` name or code: its name, its slot (`None`: not modelled) and position.
fn sampler_state_type(c: &mut Cursor<'_>) -> PResult<(&'static str, Option<SamplerSlot>, Pos)> {
    skip_casts(c);
    let Some(t) = c.peek() else {
        return Err(c.error_expected("a sampler state (D3DSAMP_*)"));
    };
    let found = match &t.tok {
        Tok::Ident(s) => {
            let Some(rest) = s.strip_prefix("D3DSAMP_") else {
                let help = match s.strip_prefix("D3DTSS_") {
                    Some(r) if SAMPLER_STATES.iter().any(|(n, ..)| *n == r) => {
                        format!("SetSamplerState takes D3DSAMP_{r}")
                    }
                    _ => suggest(s, &sampler_state_names()),
                };
                return Err(Note::new(
                    t.pos,
                    format!("expected a sampler state (D3DSAMP_*), found `{}`", clip(s)),
                )
                .help(help));
            };
            SAMPLER_STATES.iter().find(|(n, ..)| *n == rest).ok_or_else(|| {
                Note::new(t.pos, format!("unknown sampler state `{}`", clip(s)))
                    .help(suggest(s, &sampler_state_names()))
            })?
        }
        Tok::Int(n) => SAMPLER_STATES
            .iter()
            .find(|(_, code, _)| code == n)
            .ok_or_else(|| Note::new(t.pos, format!("unknown sampler state {n}")).help(SAMP_CODES))?,
        _ => return Err(c.error_expected("a sampler state (D3DSAMP_*)")),
    };
    c.bump();
    Ok((found.0, found.2, t.pos))
}
