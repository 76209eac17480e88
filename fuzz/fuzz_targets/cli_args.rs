#![no_main]
//! Fuzz target `cli_args`: see `aniso_fuzz::cli_args`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| aniso_fuzz::cli_args(data));
