#![no_main]
//! Fuzz target `scene_file`: see `aniso_fuzz::scene_file`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| aniso_fuzz::scene_file(data));
