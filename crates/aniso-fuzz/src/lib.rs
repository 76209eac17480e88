//! The fuzz harnesses of aniso. Each decodes raw bytes (every bit pattern is a fair float:
//! NaN payloads, infinities, subnormals, signed zeros) into parameters, lengths, vectors and
//! pointer faults, calls the code under test, and asserts:
//! - the status is a documented code, and exactly the one the documented checks give;
//! - on failure nothing was written;
//! - on success every output is finite and `>= 0` and equals the scalar reference.
//!
//! `fuzz/` runs them under libFuzzer (cargo-fuzz); `tests/replay.rs` replays the checked-in
//! corpora and regressions through the same functions in `cargo test`.

mod check;
mod decode;

mod capi_bsdf;
mod capi_models;
mod capi_registry;
mod capi_shade;
mod capi_tangents;
mod cli_args;
mod core_levels;
mod scene_file;

pub use capi_bsdf::capi_bsdf;
pub use capi_models::capi_models;
pub use capi_registry::capi_registry;
pub use capi_shade::capi_shade;
pub use capi_tangents::capi_tangents;
pub use cli_args::cli_args;
pub use core_levels::core_levels;
pub use scene_file::scene_file;

/// The names of the harnesses, as the fuzz targets and the corpus folders are named.
pub const TARGETS: [&str; 8] = [
    "capi_models",
    "capi_shade",
    "capi_tangents",
    "capi_bsdf",
    "capi_registry",
    "core_levels",
    "scene_file",
    "cli_args",
];

/// Runs the harness called `name` on `data`.
pub fn run(name: &str, data: &[u8]) {
    match name {
        "capi_models" => capi_models(data),
        "capi_shade" => capi_shade(data),
        "capi_tangents" => capi_tangents(data),
        "capi_bsdf" => capi_bsdf(data),
        "capi_registry" => capi_registry(data),
        "core_levels" => core_levels(data),
        "scene_file" => scene_file(data),
        "cli_args" => cli_args(data),
        _ => panic!("unknown harness {name}"),
    }
}
