//! Version of the library and of its ABI.

use std::ffi::c_char;

/// Major version (checked against Cargo.toml by a test).
pub const ANISO_VERSION_MAJOR: u32 = 0;
/// Minor version.
pub const ANISO_VERSION_MINOR: u32 = 4;
/// Patch version.
pub const ANISO_VERSION_PATCH: u32 = 0;
/// ABI version: the soname is `libaniso.so.<ABI>`, and [`crate::plugin::AnisoPlugin`] carries it.
pub const ANISO_ABI_VERSION: u32 = 1;

/// The package version, NUL-terminated.
pub(crate) const VERSION: &std::ffi::CStr =
    match std::ffi::CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
        Ok(text) => text,
        Err(_) => c"unknown",
    };

/// The library version as static text, such as "0.1.0". Thread-safe; never NULL.
#[unsafe(no_mangle)]
pub extern "C" fn aniso_version_string() -> *const c_char {
    VERSION.as_ptr()
}
