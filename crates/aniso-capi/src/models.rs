//! The microfacet model (eq. 6-9) and Ohira's model (eq. 1-5) over batches and single points.
//!
//! `out[i]` is `phi(H)` of eq. 9 for point `i` with `H = L/|L| + E/|E|` normalized,
//! `w = normalize(N)`, `u` the tangent projected into the tangent plane and normalized,
//! `v = w x u`; for Ohira, the chord of eq. 5 along `E` with the scratch direction `M = u`.
//! No hemisphere masking (that is the material's job). A point with a zero or non-finite
//! vector, or a tangent parallel to the normal, gets 0. Values are finite and `>= 0`.

use aniso_core::{ModelKind, ShadingBatch, Specular};

use crate::guard;
use crate::pointers::{self, read, writable};
use crate::soa::{AnisoShadingSoa, AnisoVec3};
use crate::status::{self, ANISO_STATUS_NO_SUCH_FORM, AnisoStatus};

/// The ellipsoid of facet normals, eq. 6: semi-axes `a` along the scratches, `b` across them,
/// `c` along the normal. Each finite and > 0; the paper's regime is `a <= b <= c`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnisoMicrofacetParams {
    /// Semi-axis along the scratches.
    pub a: f32,
    /// Semi-axis across the scratches.
    pub b: f32,
    /// Semi-axis along the normal.
    pub c: f32,
}

/// Ohira's intensity ellipsoid around the mirror direction, eq. 5. Each finite and > 0.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnisoOhiraParams {
    /// Semi-axis along U.
    pub p: f32,
    /// Semi-axis along V (across the scratches).
    pub q: f32,
    /// Semi-axis along R.
    pub r: f32,
}

/// Parameters from C that build a model of the core's registry: the ABI 1 structs of the
/// paper's two models, and `crate::registry::AnisoModelDesc` for any model.
pub(crate) trait ModelParams: Copy + std::panic::RefUnwindSafe {
    /// The model, or the status of its first error (kind, count, parameters).
    fn model(&self) -> Result<Specular, AnisoStatus>;
}

/// The model of `kind` with the three parameters of an ABI 1 struct.
fn three(kind: ModelKind, parameters: [f32; 3]) -> Result<Specular, AnisoStatus> {
    kind.with_parameters(&parameters).map_err(status::from_param)
}

impl ModelParams for AnisoMicrofacetParams {
    fn model(&self) -> Result<Specular, AnisoStatus> {
        three(ModelKind::Takagi, [self.a, self.b, self.c])
    }
}

impl ModelParams for AnisoOhiraParams {
    fn model(&self) -> Result<Specular, AnisoStatus> {
        three(ModelKind::Ohira, [self.p, self.q, self.r])
    }
}

/// The body of every local-shading batch entry point.
///
/// # Safety
/// As for [`aniso_microfacet_eval`].
pub(crate) unsafe fn eval_batch<P: ModelParams>(
    params: *const P,
    input: *const AnisoShadingSoa,
    n: usize,
    out: *mut f32,
) -> AnisoStatus {
    guard::batch(n, || {
        // Null pointers first, then the arrays' layout, then the parameters.
        // SAFETY: the caller's contract.
        let params = unsafe { read(params)? };
        // SAFETY: the caller's contract (a NULL `input` or `out` is `NULL_POINTER` there,
        // before any layout check).
        let (batch, [out]) = unsafe { pointers::shading_batch(input, [out], n)? };
        shade_batch(params.model()?, &batch, out)
    })
}

/// The local-shading factor of `model` over `batch`; `ANISO_STATUS_NO_SUCH_FORM` for a model
/// without it.
fn shade_batch(model: Specular, batch: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), AnisoStatus> {
    local_shading(model)?.eval_batch(batch, out).map_err(status::from_batch)
}

/// The local-shading factor of `model` at one point.
fn shade_one(model: Specular, vectors: [AnisoVec3; 4]) -> Result<f32, AnisoStatus> {
    let [normal, tangent, light, view] = vectors;
    Ok(local_shading(model)?.eval(normal.into(), tangent.into(), light.into(), view.into()))
}

/// `model`, when it has the local-shading form.
fn local_shading(model: Specular) -> Result<Specular, AnisoStatus> {
    if model.kind().has_local_shading() { Ok(model) } else { Err(ANISO_STATUS_NO_SUCH_FORM) }
}

/// The body of every local-shading single-point entry point.
///
/// # Safety
/// As for [`aniso_microfacet_eval_one`].
pub(crate) unsafe fn eval_one<P: ModelParams>(params: *const P, vectors: [AnisoVec3; 4], out: *mut f32) -> AnisoStatus {
    guard::status(|| {
        // Null pointers first, then the parameters.
        // SAFETY: the caller's contract.
        let params = unsafe { read(params)? };
        writable(out)?;
        write_one(out, shade_one(params.model()?, vectors)?)
    })
}

/// Writes `one` into `out` after checking it.
pub(crate) fn write_one<T>(out: *mut T, value: T) -> Result<(), AnisoStatus> {
    let out = writable(out)?;
    // SAFETY: non-null and aligned; writable by the caller's contract.
    unsafe { out.write(value) };
    Ok(())
}

/// Eq. 9 for `n` points: `out[i] = phi(H)`. `n = 0` returns OK and touches nothing.
///
/// Errors (nothing written), checked in this order: a NULL `params`, `in`, `out` or component
/// pointer (with `n > 0`): `ANISO_STATUS_NULL_POINTER`; misaligned, overlapping or overflowing
/// arrays: `ANISO_STATUS_INVALID_ARGUMENT`; bad parameters: `ANISO_STATUS_INVALID_PARAMETERS`.
/// Thread-safe. Runs at the best SIMD level the CPU has (or `ANISO_SIMD`).
///
/// # Safety
/// Each non-NULL array must hold `n` floats; `params` and `in` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_microfacet_eval(
    params: *const AnisoMicrofacetParams,
    input: *const AnisoShadingSoa,
    n: usize,
    out: *mut f32,
) -> AnisoStatus {
    // SAFETY: the caller's contract.
    unsafe { eval_batch(params, input, n, out) }
}

/// Ohira's chord (eq. 5) for `n` points. Errors and thread safety as [`aniso_microfacet_eval`].
///
/// # Safety
/// As for [`aniso_microfacet_eval`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_ohira_eval(
    params: *const AnisoOhiraParams,
    input: *const AnisoShadingSoa,
    n: usize,
    out: *mut f32,
) -> AnisoStatus {
    // SAFETY: the caller's contract.
    unsafe { eval_batch(params, input, n, out) }
}

/// Eq. 9 at one point into `*out`. Errors as [`aniso_microfacet_eval`]; `*out` is written
/// only on success. Thread-safe.
///
/// # Safety
/// `params` and `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_microfacet_eval_one(
    params: *const AnisoMicrofacetParams,
    normal: AnisoVec3,
    tangent: AnisoVec3,
    light: AnisoVec3,
    view: AnisoVec3,
    out: *mut f32,
) -> AnisoStatus {
    // SAFETY: the caller's contract.
    unsafe { eval_one(params, [normal, tangent, light, view], out) }
}

/// Ohira's chord at one point into `*out`; as [`aniso_microfacet_eval_one`]. Thread-safe.
///
/// # Safety
/// `params` and `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_ohira_eval_one(
    params: *const AnisoOhiraParams,
    normal: AnisoVec3,
    tangent: AnisoVec3,
    light: AnisoVec3,
    view: AnisoVec3,
    out: *mut f32,
) -> AnisoStatus {
    // SAFETY: the caller's contract.
    unsafe { eval_one(params, [normal, tangent, light, view], out) }
}
