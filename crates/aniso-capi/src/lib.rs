//! The C ABI of aniso: `libaniso.so` / `libaniso.a` and the header `include/aniso.h`.
//!
//! A thin layer over the core crate: it validates what C hands over, converts it, and calls
//! the core's batch functions (which dispatch to SIMD). No model mathematics lives here.
//!
//! - [`status`]: the result codes, never renumbered;
//! - [`version`]: version macros and string;
//! - [`soa`]: the structure-of-arrays layouts;
//! - [`registry`]: every model as a kind and a parameter array (ABI 2): names, parameters,
//!   ranges, defaults and forms, and the local shading of any model;
//! - [`models`]: eq. 9 and eq. 5 over batches and single points (ABI 1);
//! - [`fresnel`]: the Fresnel term as a kind and parameters (ABI 2), the metal presets;
//! - [`material`]: eq. 7 behind an opaque handle;
//! - [`tangent`]: the brush tangent fields;
//! - [`bsdf`]: both models as physically based BSDFs (eval, pdf, sample);
//! - [`plugin`]: one table of every entry point, for hosts that `dlopen` the library.
//!
//! Private: `guard` (the panic boundary) and `pointers` (every pointer check).

pub mod bsdf;
pub mod fresnel;
mod guard;
pub mod material;
pub mod models;
pub mod plugin;
mod pointers;
pub mod registry;
pub mod soa;
pub mod status;
pub mod tangent;
pub mod version;
