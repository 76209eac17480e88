//! Result codes. Their numbers are never reused or renumbered.

use std::ffi::c_char;

/// The result of every fallible entry point. Grouped: 0 success; 1-99 caller errors;
/// 255 an internal fault.
pub type AnisoStatus = u32;

/// Success: every output was written.
pub const ANISO_STATUS_OK: AnisoStatus = 0;
/// A required pointer was NULL. Nothing was written.
pub const ANISO_STATUS_NULL_POINTER: AnisoStatus = 1;
/// Model or material parameters out of their domain (not finite, not > 0, or a ratio such as
/// c/a overflowing float). Nothing was written.
pub const ANISO_STATUS_INVALID_PARAMETERS: AnisoStatus = 2;
/// An argument is unusable: a pointer not aligned for its type, outputs overlapping inputs,
/// a length whose byte size overflows, an unknown model kind, a degenerate axis. Nothing was
/// written.
pub const ANISO_STATUS_INVALID_ARGUMENT: AnisoStatus = 3;
/// A Rust panic was caught at the boundary (a bug in aniso). Outputs are unspecified.
pub const ANISO_STATUS_PANIC: AnisoStatus = 255;

/// A static, NUL-terminated English description of `status`; also for unknown codes.
/// Thread-safe; never returns NULL.
#[unsafe(no_mangle)]
pub extern "C" fn aniso_status_message(status: AnisoStatus) -> *const c_char {
    let text: &'static std::ffi::CStr = match status {
        ANISO_STATUS_OK => c"ok",
        ANISO_STATUS_NULL_POINTER => c"a required pointer is NULL",
        ANISO_STATUS_INVALID_PARAMETERS => c"parameters must be finite and > 0 (and their ratios finite)",
        ANISO_STATUS_INVALID_ARGUMENT => {
            c"invalid argument: misaligned pointer, overlapping output, overflowing length or unknown kind"
        }
        ANISO_STATUS_PANIC => c"internal error: a Rust panic was caught",
        _ => c"unknown status code",
    };
    text.as_ptr()
}
