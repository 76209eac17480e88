//! Result codes, and the one mapping from each Rust error type to them. Their numbers are
//! never reused or renumbered.

use std::ffi::c_char;

use aniso_core::{BatchError, ParamError, SimdError};

/// The result of every fallible entry point. Grouped: 0 success; 1-99 caller errors;
/// 255 an internal fault. On a caller error (1-99) no output was written; on
/// `ANISO_STATUS_PANIC` see there.
pub type AnisoStatus = u32;

/// Success: every output was written.
pub const ANISO_STATUS_OK: AnisoStatus = 0;
/// A required pointer was NULL. Nothing was written.
pub const ANISO_STATUS_NULL_POINTER: AnisoStatus = 1;
/// Model or material parameters out of their domain (not finite, not > 0, or a ratio such as
/// c/a overflowing float). Nothing was written.
pub const ANISO_STATUS_INVALID_PARAMETERS: AnisoStatus = 2;
/// An argument is unusable: a pointer not aligned for its type, outputs overlapping inputs,
/// a length whose byte size overflows, an unknown model kind or name, a parameter count other
/// than the model's, an index out of range, a degenerate axis. Nothing was written.
pub const ANISO_STATUS_INVALID_ARGUMENT: AnisoStatus = 3;
/// The environment variable `ANISO_SIMD` names a SIMD level that is unknown or that this CPU
/// cannot run (accepted: `auto`, `scalar`, and the levels the CPU has). Nothing was written.
pub const ANISO_STATUS_UNSUPPORTED: AnisoStatus = 4;
/// The model has no such form: the local shading of eq. 7 asked of a BSDF-only model (GGX).
/// Nothing was written.
pub const ANISO_STATUS_NO_SUCH_FORM: AnisoStatus = 5;
/// A Rust panic was caught at the boundary (a bug in aniso). Out-parameters of single-point
/// functions and constructors were not written. A batch's output arrays may be partly
/// written (with finite values only) if the panic struck while the batch was computed;
/// treat them as unspecified.
pub const ANISO_STATUS_PANIC: AnisoStatus = 255;

/// The status of a parameter error: `ANISO_STATUS_INVALID_PARAMETERS`; a wrong parameter
/// count is `ANISO_STATUS_INVALID_ARGUMENT`, a missing form `ANISO_STATUS_NO_SUCH_FORM`.
pub(crate) fn from_param(error: ParamError) -> AnisoStatus {
    match error {
        ParamError::Count { .. } => ANISO_STATUS_INVALID_ARGUMENT,
        ParamError::NoLocalShading { .. } => ANISO_STATUS_NO_SUCH_FORM,
        _ => ANISO_STATUS_INVALID_PARAMETERS,
    }
}

/// The status of a field-construction error (a degenerate axis or direction): an argument.
pub(crate) fn from_field(_: ParamError) -> AnisoStatus {
    ANISO_STATUS_INVALID_ARGUMENT
}

/// The status of a SIMD error: `ANISO_STATUS_UNSUPPORTED`.
pub(crate) fn from_simd(_: SimdError) -> AnisoStatus {
    ANISO_STATUS_UNSUPPORTED
}

/// The status of a batch error. Lengths cannot mismatch behind the C ABI (every array has
/// `n` elements), so that arm is an argument error for completeness.
pub(crate) fn from_batch(error: BatchError) -> AnisoStatus {
    match error {
        BatchError::LengthMismatch { .. } => ANISO_STATUS_INVALID_ARGUMENT,
        BatchError::Simd(simd) => from_simd(simd),
    }
}

/// A static, NUL-terminated English description of `status`; also for unknown codes.
/// Thread-safe; never returns NULL.
#[unsafe(no_mangle)]
pub extern "C" fn aniso_status_message(status: AnisoStatus) -> *const c_char {
    let text: &'static std::ffi::CStr = match status {
        ANISO_STATUS_OK => c"ok",
        ANISO_STATUS_NULL_POINTER => c"a required pointer is NULL",
        ANISO_STATUS_INVALID_PARAMETERS => {
            c"invalid parameters: each must be finite and > 0 (colours >= 0), and their ratios finite"
        }
        ANISO_STATUS_INVALID_ARGUMENT => {
            c"invalid argument: misaligned pointer, overlapping output, overflowing length, unknown model kind or parameter count, out-of-range index or degenerate brush field"
        }
        ANISO_STATUS_UNSUPPORTED => {
            c"unsupported SIMD level: ANISO_SIMD names an unknown level or one this CPU lacks (use auto, scalar or a level the CPU has)"
        }
        ANISO_STATUS_NO_SUCH_FORM => {
            c"the model has no such form: it has no local shading of eq. 7 (a BSDF-only model such as GGX)"
        }
        ANISO_STATUS_PANIC => c"internal error: a Rust panic was caught",
        _ => c"unknown status code",
    };
    text.as_ptr()
}
