#![no_main]
//! Fuzz target `capi_bsdf`: see `aniso_fuzz::capi_bsdf`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| aniso_fuzz::capi_bsdf(data));
