#![no_main]
//! Fuzz target `capi_tangents`: see `aniso_fuzz::capi_tangents`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| aniso_fuzz::capi_tangents(data));
