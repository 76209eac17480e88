#![no_main]
//! Fuzz target `capi_models`: see `aniso_fuzz::capi_models`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| aniso_fuzz::capi_models(data));
