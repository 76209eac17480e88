#![no_main]
//! Fuzz target `core_levels`: see `aniso_fuzz::core_levels`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| aniso_fuzz::core_levels(data));
