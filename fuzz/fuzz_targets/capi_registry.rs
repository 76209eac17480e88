#![no_main]
//! Fuzz target `capi_registry`: see `aniso_fuzz::capi_registry`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| aniso_fuzz::capi_registry(data));
