#![no_main]
//! Fuzz target `capi_shade`: see `aniso_fuzz::capi_shade`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| aniso_fuzz::capi_shade(data));
