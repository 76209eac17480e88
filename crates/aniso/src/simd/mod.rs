//! SIMD batch evaluation with runtime CPU dispatch.
//!
//! The models' production form is written once, generically over a lane type, in each
//! model's own module (`Microfacet::lanes`, `Ohira::lanes`, over the shared point of
//! `crate::point`). At one `f32` lane it is the scalar reference ([`Level::Scalar`], and the
//! single-point functions such as [`crate::Microfacet::eval`]); side by side, backends run it
//! on SSE2, AVX2 and AVX-512F vectors on x86-64 and on NEON vectors on aarch64. This module
//! only dispatches and feeds batches to it. The textbook forms ([`crate::Microfacet::phi`])
//! are kept separately and tested against it.
//!
//! Mechanism: `std::arch` intrinsics inside `#[target_feature]` entry functions, chosen at
//! run time with `is_x86_feature_detected!`. It needs no extra dependency, reaches AVX-512 on
//! stable Rust, and keeps every instruction visible. The generic kernel is `#[inline(always)]`
//! so that it is compiled into each entry function with that function's features.
//!
//! Accuracy: every backend performs the scalar reference's IEEE operations in the same order
//! (correctly rounded `sqrt` and division, no fused multiply-add), so its results are
//! bit-identical to the scalar reference. The stated contract is looser, [`TOLERANCE`]
//! relative or `TOLERANCE` of the lobe's peak (`2c`, or `2r` for Ohira) near zero, so that
//! faster approximations stay possible. Why not `rsqrt`/`rcp` estimates: near a sharp highlight
//! (`c/a` = 400 at `a = 0.1, c = 40`) `phi` turns a rotation of 5e-8 in `H` into an error of
//! 1e-5 of `2c`, below one rounding of `f32`. Two different roundings of the frame cannot
//! meet the bound there, so the backends round exactly as the reference does. On AVX-512
//! hardware the exact `sqrt`/`div` cost little (measured in `benches/`).
//! Degenerate points give exactly 0, as in the scalar reference.
//!
//! The BSDF's lanes (`crate::bsdf`) are held to a looser tolerance and use fused multiply-adds
//! where a level has them, so the AVX2 and AVX-512 levels also require FMA (every CPU with
//! AVX2 has had it since 2013).
//!
//! `ANISO_SIMD=scalar|sse2|avx2|avx512|neon|auto` picks the level of the dispatching batch
//! functions (read once per process). Asking for a level the CPU lacks is an error.

use std::str::FromStr;
use std::sync::OnceLock;

use crate::error::{BatchError, SimdError};
use crate::lanes::{Lanes, Pair, V3};
use crate::point::Kernel;
use crate::soa::{ShadingBatch, Soa3};

#[cfg(target_arch = "aarch64")]
mod neon;
#[cfg(target_arch = "x86_64")]
mod x86;

/// The stated agreement of every SIMD level with the scalar reference (see the module docs).
pub const TOLERANCE: f32 = 1e-5;

/// An instruction-set level a batch can run at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Level {
    /// The scalar reference, one point at a time.
    Scalar,
    /// SSE2, 4 lanes (the x86-64 baseline).
    Sse2,
    /// AVX2, 8 lanes.
    Avx2,
    /// AVX-512F, 16 lanes.
    Avx512,
    /// NEON, 4 lanes (the aarch64 baseline).
    Neon,
}

impl Level {
    /// Every level, supported here or not.
    pub const ALL: [Level; 5] = [Level::Scalar, Level::Sse2, Level::Avx2, Level::Avx512, Level::Neon];

    /// The level's name, as `ANISO_SIMD` spells it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Scalar => "scalar",
            Self::Sse2 => "sse2",
            Self::Avx2 => "avx2",
            Self::Avx512 => "avx512",
            Self::Neon => "neon",
        }
    }

    /// How many points one instruction handles.
    pub fn lanes(self) -> usize {
        match self {
            Self::Scalar => 1,
            Self::Sse2 | Self::Neon => 4,
            Self::Avx2 => 8,
            Self::Avx512 => 16,
        }
    }

    /// Whether this CPU and this build can run the level.
    pub fn is_supported(self) -> bool {
        match self {
            Self::Scalar => true,
            #[cfg(target_arch = "x86_64")]
            Self::Sse2 => true,
            #[cfg(target_arch = "x86_64")]
            Self::Avx2 => is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            #[cfg(target_arch = "x86_64")]
            Self::Avx512 => {
                is_x86_feature_detected!("avx512f")
                    && is_x86_feature_detected!("avx2")
                    && is_x86_feature_detected!("fma")
            }
            #[cfg(target_arch = "aarch64")]
            Self::Neon => true,
            #[allow(unreachable_patterns)]
            _ => false,
        }
    }

    /// `Ok(self)` when supported, else [`SimdError::Unsupported`].
    pub fn checked(self) -> Result<Self, SimdError> {
        if self.is_supported() { Ok(self) } else { Err(SimdError::Unsupported(self.name())) }
    }

    /// The levels this CPU supports, scalar first.
    pub fn supported() -> impl Iterator<Item = Level> {
        Self::ALL.into_iter().filter(|level| level.is_supported())
    }

    /// The fastest supported level, detected once and cached.
    pub fn best() -> Level {
        static BEST: OnceLock<Level> = OnceLock::new();
        *BEST.get_or_init(|| Self::supported().max_by_key(|level| level.lanes()).unwrap_or(Level::Scalar))
    }

    /// Parses a choice: a level name, or `auto` (`None`: the best level).
    pub fn parse_choice(text: &str) -> Result<Option<Level>, SimdError> {
        match text.trim().to_ascii_lowercase().as_str() {
            "auto" | "" => Ok(None),
            name => Self::ALL
                .into_iter()
                .find(|level| level.name() == name)
                .map(Some)
                .ok_or_else(|| SimdError::UnknownName(text.to_owned())),
        }
    }
}

impl FromStr for Level {
    type Err = SimdError;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        Ok(Self::parse_choice(text)?.unwrap_or_else(Level::best))
    }
}

impl std::fmt::Display for Level {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The level the dispatching batch functions use: `ANISO_SIMD` if set (it must name a
/// supported level, or `auto`), else [`Level::best`]. Read once per process; a bad value is
/// [`SimdError::Environment`], naming the variable, its value and the accepted values.
pub fn active_level() -> Result<Level, SimdError> {
    static ACTIVE: OnceLock<Result<Level, SimdError>> = OnceLock::new();
    ACTIVE
        .get_or_init(|| match std::env::var("ANISO_SIMD") {
            Ok(text) => level_from_variable(&text),
            Err(_) => Ok(Level::best()),
        })
        .clone()
}

/// Reads a value of `ANISO_SIMD` (see [`active_level`]).
pub fn level_from_variable(text: &str) -> Result<Level, SimdError> {
    Level::parse_choice(text).map(|choice| choice.unwrap_or_else(Level::best)).and_then(Level::checked).map_err(
        |cause| {
            let accepted = std::iter::once("auto").chain(Level::supported().map(Level::name)).collect::<Vec<_>>();
            SimdError::Environment { value: text.to_owned(), cause: Box::new(cause), accepted: accepted.join(", ") }
        },
    )
}

/// Clears the upper halves of the vector registers (`vzeroupper`) when the CPU has AVX.
///
/// A caller that just ran 256- or 512-bit code without clearing them (a JIT such as Dr.Jit,
/// hand-written assembly) leaves the "dirty upper" state, in which every SSE instruction of
/// the baseline (non-VEX) code that follows pays a merge penalty. The non-VEX paths (the
/// scalar and SSE2 levels, the BSDF batches) call this on entry, once per batch.
#[inline]
pub fn clear_upper_state() {
    #[cfg(target_arch = "x86_64")]
    if is_x86_feature_detected!("avx") {
        // SAFETY: AVX was detected at run time.
        unsafe { x86::zero_upper() }
    }
}

/// Runs a kernel over a length-checked batch at `level`, which is checked here.
pub(crate) fn run<const K: usize, F: Kernel<K>>(
    level: Level,
    kernel: &F,
    input: &ShadingBatch<'_>,
    out: [&mut [f32]; K],
) -> Result<(), BatchError> {
    let level = level.checked()?;
    if matches!(level, Level::Scalar | Level::Sse2) {
        clear_upper_state();
    }
    match level {
        Level::Scalar => run_scalar(kernel, input, out),
        #[cfg(target_arch = "x86_64")]
        Level::Sse2 => x86::run_sse2(kernel, input, out),
        #[cfg(target_arch = "x86_64")]
        Level::Avx2 => {
            // SAFETY: `checked` confirmed AVX2 at run time.
            unsafe { x86::run_avx2(kernel, input, out) }
        }
        #[cfg(target_arch = "x86_64")]
        Level::Avx512 => {
            // SAFETY: `checked` confirmed AVX-512F and AVX2 at run time.
            unsafe { x86::run_avx512(kernel, input, out) }
        }
        #[cfg(target_arch = "aarch64")]
        Level::Neon => neon::run_neon(kernel, input, out),
        #[allow(unreachable_patterns)]
        _ => return Err(SimdError::Unsupported(level.name()).into()),
    }
    Ok(())
}

/// Work that runs its own loop over lanes of any width (`S::WIDTH` at a time), such as
/// building a table: the counterpart of [`Kernel`] for work that is not a shading batch.
pub(crate) trait Sweep {
    /// Runs the whole work at the lane type `S`.
    fn sweep<S: Lanes>(&mut self);
}

/// Runs `task` at `level`, which is checked here.
pub(crate) fn sweep<T: Sweep>(level: Level, task: &mut T) -> Result<(), SimdError> {
    let level = level.checked()?;
    if matches!(level, Level::Scalar | Level::Sse2) {
        clear_upper_state();
    }
    match level {
        Level::Scalar => task.sweep::<f32>(),
        #[cfg(target_arch = "x86_64")]
        Level::Sse2 => x86::sweep_sse2(task),
        #[cfg(target_arch = "x86_64")]
        Level::Avx2 => {
            // SAFETY: `checked` confirmed AVX2 at run time.
            unsafe { x86::sweep_avx2(task) }
        }
        #[cfg(target_arch = "x86_64")]
        Level::Avx512 => {
            // SAFETY: `checked` confirmed AVX-512F and AVX2 at run time.
            unsafe { x86::sweep_avx512(task) }
        }
        #[cfg(target_arch = "aarch64")]
        Level::Neon => neon::sweep_neon(task),
        #[allow(unreachable_patterns)]
        _ => return Err(SimdError::Unsupported(level.name())),
    }
    Ok(())
}

/// The scalar level: the kernel at one `f32` lane, point after point, as a plain loop with no
/// hand-written SIMD. The compiler may vectorize it (SSE2 on x86-64); it rounds as the
/// reference does either way, since every lane performs the same IEEE operations.
fn run_scalar<const K: usize, F: Kernel<K>>(kernel: &F, input: &ShadingBatch<'_>, out: [&mut [f32]; K]) {
    let mut out = out;
    for i in 0..out[0].len() {
        let at = |soa: &Soa3<'_>| soa.get(i);
        let values = kernel.point(at(&input.normal), at(&input.tangent), at(&input.light), at(&input.view));
        for (slot, value) in out.iter_mut().zip(values) {
            slot[i] = value;
        }
    }
}

/// The widest lane count of any backend.
const MAX_WIDTH: usize = 16;

/// The most points left after the widest groups: fewer than four vectors of the widest lanes.
const MAX_PADDED: usize = 4 * MAX_WIDTH;

#[inline(always)]
fn load3<S: Lanes>(soa: &Soa3<'_>, start: usize) -> V3<S> {
    V3 { x: S::load(&soa.x[start..]), y: S::load(&soa.y[start..]), z: S::load(&soa.z[start..]) }
}

/// The kernel over a length-checked batch: in groups of [`Pair`]s of `S` (or pairs of those)
/// for a kernel that asks for them ([`Kernel::VECTORS`]), else of `S`; then the points left
/// over, padded to whole groups of `S` ([`drive_padded`]).
///
/// The kernel is inlined at two call sites per level, one per group width: LLVM's time on a
/// function grows faster than its length, and a call site per width plus one for the last
/// short group would copy a large kernel four times into the entry function.
#[inline(always)]
pub(super) fn drive_at<S: Lanes, const K: usize, F: Kernel<K>>(
    kernel: &F,
    input: &ShadingBatch<'_>,
    mut out: [&mut [f32]; K],
) {
    let start = match F::VECTORS {
        4 => drive_groups::<Pair<Pair<S>>, K, F>(kernel, input, &mut out, 0),
        2 => drive_groups::<Pair<S>, K, F>(kernel, input, &mut out, 0),
        _ => drive_groups::<S, K, F>(kernel, input, &mut out, 0),
    };
    drive_padded::<S, K, F>(kernel, input, &mut out, start);
}

/// Runs `kernel` over the full groups of `S::WIDTH` points from `start` on, in a batch whose
/// lengths were checked (`out[k].len()` = batch length); returns where it stopped.
#[inline(always)]
fn drive_groups<S: Lanes, const K: usize, F: Kernel<K>>(
    kernel: &F,
    input: &ShadingBatch<'_>,
    out: &mut [&mut [f32]; K],
    mut start: usize,
) -> usize {
    let n = out[0].len();
    while start + S::WIDTH <= n {
        let values = kernel.lanes(
            load3::<S>(&input.normal, start),
            load3::<S>(&input.tangent, start),
            load3::<S>(&input.light, start),
            load3::<S>(&input.view, start),
        );
        for (slot, value) in out.iter_mut().zip(values) {
            value.store(&mut slot[start..]);
        }
        start += S::WIDTH;
    }
    start
}

/// The points from `start` on, fewer than one group of the widest [`Kernel::VECTORS`]:
/// copied into zero-padded buffers of whole `S` groups (zero vectors are degenerate, so
/// padding lanes compute 0) and run by [`drive_groups`]; only the real points are stored.
#[inline(always)]
fn drive_padded<S: Lanes, const K: usize, F: Kernel<K>>(
    kernel: &F,
    input: &ShadingBatch<'_>,
    out: &mut [&mut [f32]; K],
    start: usize,
) {
    let count = out[0].len() - start;
    if count == 0 {
        return;
    }
    let padded_len = count.div_ceil(S::WIDTH) * S::WIDTH;
    let mut padded = [[0.0f32; MAX_PADDED]; 12];
    let sources =
        [input.normal, input.tangent, input.light, input.view].into_iter().flat_map(|soa| [soa.x, soa.y, soa.z]);
    for (buffer, source) in padded.iter_mut().zip(sources) {
        buffer[..count].copy_from_slice(&source[start..]);
    }
    let soa = |first: usize| {
        Soa3::new(&padded[first][..padded_len], &padded[first + 1][..padded_len], &padded[first + 2][..padded_len])
    };
    let padded_input = ShadingBatch { normal: soa(0), tangent: soa(3), light: soa(6), view: soa(9) };
    let mut values = [[0.0f32; MAX_PADDED]; K];
    let mut padded_out = values.each_mut().map(|buffer| &mut buffer[..padded_len]);
    drive_groups::<S, K, F>(kernel, &padded_input, &mut padded_out, 0);
    for (slot, value) in out.iter_mut().zip(&values) {
        slot[start..].copy_from_slice(&value[..count]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_simd_variable_names_the_variable_the_value_and_the_accepted_values() {
        let foreign = if cfg!(target_arch = "x86_64") { "neon" } else { "avx2" };
        for value in ["bogus", foreign] {
            let error = level_from_variable(value).unwrap_err();
            let text = error.to_string();
            assert!(matches!(error, SimdError::Environment { .. }), "{text}");
            assert!(text.starts_with(&format!("ANISO_SIMD=\"{value}\"")), "{text}");
            assert!(text.contains("accepted here: auto, scalar"), "{text}");
            let accepted = text.split("accepted here: ").nth(1).unwrap_or_default();
            assert!(!accepted.contains(foreign), "a level the CPU lacks is not offered: {text}");
        }
        assert_eq!(level_from_variable("scalar"), Ok(Level::Scalar));
        assert_eq!(level_from_variable(" AUTO "), Ok(Level::best()));
    }
}
