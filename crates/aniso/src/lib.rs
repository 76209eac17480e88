//! # aniso: anisotropic reflection of brushed surfaces
//!
//! The two models of Takagi et al., "A study on anisotropic reflection models", and GGX beside them:
//!
//! - [`Microfacet`], the proposed model (section 3, eq. 6-9): the share of facets facing the
//!   half vector `H` is `phi(H)`, the chord of an ellipsoid tangent to the surface;
//! - [`Ohira`], the earlier model it corrects (section 2, eq. 1-5): an ellipsoid lobe around
//!   the mirror direction `R`;
//! - [`Ggx`], anisotropic Trowbridge-Reitz, for comparison (a BSDF only);
//!
//! with the colour equation (eq. 7, [`Material`]), brush tangent fields ([`tangent`]) and
//! batch evaluation over structure-of-arrays slices with SIMD dispatch ([`simd`]).
//!
//! ```
//! use aniso::{Microfacet, Ohira, glam::Vec3};
//!
//! // The paper's cylinder, a point on its top at theta = 30 degrees (eq. 15).
//! let theta = 30f32.to_radians();
//! let normal = Vec3::Y;
//! let tangent = Vec3::new(-theta.sin(), 0.0, theta.cos()); // along the concentric scratches
//! let light = Vec3::new(1.0, 1.0, 0.6);
//! let eye = Vec3::new(0.3, 1.0, 1.0);
//!
//! let microfacet = Microfacet::new(1.0, 4.0, 40.0)?;
//! let phi = microfacet.eval(normal, tangent, light, eye);
//! assert!(phi > 0.0 && phi <= 80.0); // 0 < phi(H) <= 2c
//!
//! // Ohira's lobe with the same angular widths: (p, q, r) = (a, b, c/2).
//! let ohira = Ohira::matched_to(&microfacet)?;
//! assert!(ohira.eval(normal, tangent, light, eye) >= 0.0);
//! # Ok::<(), aniso::ParamError>(())
//! ```
//!
//! Inputs never need unit length. Degenerate input (a zero, tiny, huge or non-finite vector,
//! a tangent along the normal) gives 0, never NaN, and never panics.
//!
//! The crate has no I/O. `unsafe` appears only in the SIMD backends ([`simd`]).

//!
//! Layers, each using only those above it (see `ARCHITECTURE.md`): `error`; `lanes` (the
//! vector abstraction); `limits` (every threshold, the prescale); `soa` (the columns);
//! `point` (the shared shading point) and `frame`; `simd` (dispatch and backends); `lobe` and
//! `smith` (the shared integrals and tables); `reflection` (what every BSDF shares); the models
//! `microfacet`, `ohira` and `ggx`, each with its textbook and lane forms; `model` (the
//! registry of models); `material` (eq. 7); `tangent`, `cylinder`; `batch` (the batch
//! functions); `bsdf` (the BSDF of any model); `fit` (a fit between the models' BSDFs);
//! `shader` (the BSDF's parameters for `include/aniso.glsl`).

#![deny(unsafe_code)]

pub mod batch;
pub mod bsdf;
pub mod cylinder;
pub mod error;
pub mod fit;
pub mod frame;
pub mod ggx;
mod lane_math;
mod lanes;
pub mod limits;
mod lobe;
pub mod material;
pub mod microfacet;
pub mod model;
pub mod ohira;
mod point;
pub mod quadrature;
mod reflection;
pub mod shader;
#[allow(unsafe_code)]
pub mod simd;
pub mod smith;
pub mod soa;
pub mod tangent;

pub use batch::{tangents_batch, unit_tangents_batch, unit_tangents_batch_at};
pub use bsdf::{Bsdf, BsdfOptions, BsdfSample, FacetSampling, Fresnel, Metal, Scattering};
pub use error::{BatchError, ParamError, SimdError};
pub use fit::Fit;
pub use frame::Frame;
pub use ggx::Ggx;
pub use glam;
pub use material::Material;
pub use microfacet::Microfacet;
pub use model::{MODELS, ModelInfo, ModelKind, ModelSet, ParameterInfo, Specular};
pub use ohira::Ohira;
pub use simd::Level;
pub use soa::{ShadingBatch, ShadingBuf, Soa3, Soa3Buf, Soa3Mut};
pub use tangent::{Brush, Explicit, Linear, Rotation, Spiral, Spun, TangentField};
