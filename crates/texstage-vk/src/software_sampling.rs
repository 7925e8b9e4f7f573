//! llvmpipe's 8-bit texture-sampling shortcut, and how texstage turns it off.
//!
//! For textures whose texels fit 8-bit UNORM and simple wrap modes,
//! llvmpipe (and so lavapipe) filters on an "AoS" path with 8-bit
//! fixed-point weights and 8-bit results (Mesa
//! `gallivm/lp_bld_sample_aos.c`: coordinates scaled by 256, fraction
//! `& 0xff`). That is not what the Vulkan spec's filtering formula gives,
//! nor what the CPU reference computes, and DOT3's ×4 turns it into
//! errors of up to 2.4/255. `GALLIVM_PERF=no_aos_sampling` (Mesa
//! `gallivm/lp_bld_init.c`, which parses the `GALLIVM_PERF` flags;
//! docs/sources.md l.1) sends every sample down the float path;
//! with it, every scene matches the reference within 0.51/255.
//!
//! The variable is read when the driver initialises, so it must be in the
//! environment before the loader is first opened. A library cannot change
//! the process environment soundly (another thread may be reading it), so
//! this one only says what to set ([`exact_sampling_env`]): the `texstage`
//! binary sets it first thing in `main`, and the GPU test harnesses before
//! their first context, unless the user already set `GALLIVM_PERF` or asked
//! for the shortcut with [`KEEP_FAST_ENV`] (to measure it).

/// The Mesa variable.
pub const GALLIVM_PERF: &str = "GALLIVM_PERF";
/// The `GALLIVM_PERF` flag that disables the AoS path.
pub const NO_AOS_SAMPLING: &str = "no_aos_sampling";
/// Set (to anything) to keep llvmpipe's 8-bit sampling shortcut.
pub const KEEP_FAST_ENV: &str = "TEXSTAGE_LAVAPIPE_FAST_SAMPLING";

/// Which sampling path a software (llvmpipe) device uses in this process.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SoftwareSampling {
    /// `GALLIVM_PERF` contains `no_aos_sampling`: float filtering.
    Exact,
    /// The 8-bit AoS shortcut is allowed; the string says why.
    Fast(String),
}

impl std::fmt::Display for SoftwareSampling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SoftwareSampling::Exact => write!(f, "float filtering ({GALLIVM_PERF}={NO_AOS_SAMPLING})"),
            SoftwareSampling::Fast(why) => write!(f, "8-bit AoS shortcut allowed ({why})"),
        }
    }
}

/// What this process's environment gives llvmpipe.
pub fn software_sampling() -> SoftwareSampling {
    match std::env::var(GALLIVM_PERF) {
        Ok(v) if v.split([',', ' ', ':']).any(|f| f == NO_AOS_SAMPLING) => SoftwareSampling::Exact,
        Ok(v) => SoftwareSampling::Fast(format!("{GALLIVM_PERF}={v}")),
        Err(_) if std::env::var_os(KEEP_FAST_ENV).is_some() => {
            SoftwareSampling::Fast(format!("{KEEP_FAST_ENV} is set"))
        }
        Err(_) => SoftwareSampling::Fast(format!("{GALLIVM_PERF} unset")),
    }
}

/// The variable and value to put in the environment, before the Vulkan
/// loader is first opened, for llvmpipe to filter on its float path:
/// `GALLIVM_PERF=no_aos_sampling`, or `None` when `GALLIVM_PERF` or
/// [`KEEP_FAST_ENV`] is already set (the user's choice stands). Set it
/// while no other thread can read the environment (the start of `main`).
pub fn exact_sampling_env() -> Option<(&'static str, &'static str)> {
    let chosen = std::env::var_os(GALLIVM_PERF).is_some() || std::env::var_os(KEEP_FAST_ENV).is_some();
    (!chosen).then_some((GALLIVM_PERF, NO_AOS_SAMPLING))
}
