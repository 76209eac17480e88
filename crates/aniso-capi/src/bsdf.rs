//! Both models as physically based BSDFs (beyond the paper) behind an opaque, immutable
//! handle: `eval`, `pdf` and `sample` over SoA batches.
//!
//! `light` and `view` point away from the surface and need not be unit length; the tangent is
//! projected into the tangent plane as elsewhere. `f = 0` and `pdf = 0` whenever `L` or `E`
//! is below the surface (both models), so that the integral of `pdf` equals the share of
//! successful samples. Degenerate input gives `f = 0`, `pdf = 0` and a failed sample.

use aniso_core::{Bsdf, BsdfOptions, FacetSampling, Scattering};

use crate::fresnel::{self, AnisoFresnelDesc, AnisoMetal};
use crate::guard;
use crate::material::AnisoSpecular;
use crate::pointers::{self, components, components_mut, read, writable};
use crate::registry::AnisoModelDesc;
use crate::soa::{AnisoShadingSoa, AnisoSoa3, AnisoSoa3Mut, AnisoVec3};
use crate::status::{self, ANISO_STATUS_INVALID_ARGUMENT, AnisoStatus};

/// An immutable BSDF. Create with `aniso_bsdf_new_*`, release with `aniso_bsdf_free`; it may
/// be used from many threads at once.
pub struct AnisoBsdf {
    bsdf: Bsdf,
}

/// The inputs of `aniso_bsdf_sample`: per point a normal, a tangent, a view direction and two
/// uniform numbers in `[0, 1)`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoSampleSoa {
    /// Surface normals.
    pub normal: AnisoSoa3,
    /// Brush tangents.
    pub tangent: AnisoSoa3,
    /// Directions to the eye `E`.
    pub view: AnisoSoa3,
    /// First uniform numbers.
    pub u1: *const f32,
    /// Second uniform numbers.
    pub u2: *const f32,
}

/// The outputs of `aniso_bsdf_sample`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoSampleOut {
    /// Unit directions to the light, `(0, 0, 0)` for a failed sample.
    pub light: AnisoSoa3Mut,
    /// Solid-angle densities (as `aniso_bsdf_pdf`), 0 for a failed sample.
    pub pdf: *mut f32,
    /// `f |n.L| / pdf`, RGB, `(0, 0, 0)` for a failed sample.
    pub weight: AnisoSoa3Mut,
}

/// Hands a new BSDF to C through `out`, written only here, on success.
fn publish(out: *mut *mut AnisoBsdf, bsdf: Bsdf) -> Result<(), AnisoStatus> {
    pointers::publish(out, AnisoBsdf { bsdf })
}

/// The body of both constructors: NULL pointers first, then the model kind and parameters,
/// then what `make` checks; `*out` is written only on success.
///
/// # Safety
/// As for [`aniso_bsdf_new_conductor`].
unsafe fn construct(
    model: *const AnisoSpecular,
    out: *mut *mut AnisoBsdf,
    make: impl FnOnce(aniso_core::Specular) -> Result<Bsdf, AnisoStatus> + std::panic::UnwindSafe,
) -> AnisoStatus {
    guard::status(|| {
        // SAFETY: the caller's contract.
        let model = unsafe { read(model)? };
        writable(out)?;
        publish(out, make(model.model()?)?)
    })
}

/// # Safety
/// `bsdf` must be NULL or live.
unsafe fn bsdf_ref<'a>(bsdf: *const AnisoBsdf) -> Result<&'a Bsdf, AnisoStatus> {
    // SAFETY: the caller's contract.
    Ok(unsafe { &pointers::handle(bsdf)?.bsdf })
}

/// A conductor BSDF of the model `*model` selects (the other member is ignored) with
/// Schlick's Fresnel of `f0` (each component in `[0, 1]`); it builds the model's tables.
/// On success `*out` receives the handle; on any error `*out` is untouched. Errors, checked
/// in this order: a NULL `model` or `out`: `NULL_POINTER`; an unknown model kind:
/// `INVALID_ARGUMENT`; bad parameters or `f0`: `INVALID_PARAMETERS`. Thread-safe.
///
/// # Safety
/// `model` and `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_bsdf_new_conductor(
    model: *const AnisoSpecular,
    f0: AnisoVec3,
    out: *mut *mut AnisoBsdf,
) -> AnisoStatus {
    let make = |specular| Bsdf::conductor(specular, f0.into()).map_err(status::from_param);
    // SAFETY: the caller's contract.
    unsafe { construct(model, out, make) }
}

/// A conductor BSDF of a measured metal (`ANISO_METAL_*`) with Schlick's Fresnel of its `F0`
/// (`aniso_bsdf_new` with `aniso_fresnel_metal_conductor` gives the exact conductor); as
/// `aniso_bsdf_new_conductor`, an unknown metal being `INVALID_ARGUMENT`.
///
/// # Safety
/// `model` and `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_bsdf_new_metal(
    model: *const AnisoSpecular,
    metal: AnisoMetal,
    out: *mut *mut AnisoBsdf,
) -> AnisoStatus {
    let make = |specular| Bsdf::conductor(specular, fresnel::metal(metal)?.f0()).map_err(status::from_param);
    // SAFETY: the caller's contract.
    unsafe { construct(model, out, make) }
}

/// Options of `aniso_bsdf_new_with_flags`: `ANISO_BSDF_FLAG_*` or-ed together, 0 for the
/// defaults. Values are never reused.
pub type AnisoBsdfFlags = u32;
/// Draw Takagi's facet normals with density `D cos(theta_h)`, the paper-exact sampler (no
/// tables, unbounded weights at grazing views), instead of its visible normals. GGX keeps its
/// visible normals and Ohira's lobe has no facets: for them the flag changes nothing.
pub const ANISO_BSDF_FLAG_SAMPLE_DISTRIBUTION: AnisoBsdfFlags = 1 << 0;
/// Add the energy-compensation lobe of multiple scattering between facets to Takagi's and
/// GGX's single scattering (`Scattering::Compensated`, Kulla and Conty's form with a
/// per-BSDF anisotropic albedo table; with `F = 1` the albedo is 1). Building its tables
/// takes tens of milliseconds. Ohira's lobe has no facets and is unchanged. Without the flag
/// the BSDF is Smith's single scattering, the paper's model.
pub const ANISO_BSDF_FLAG_ENERGY_COMPENSATION: AnisoBsdfFlags = 1 << 1;
/// Every flag this library knows.
const KNOWN_FLAGS: AnisoBsdfFlags = ANISO_BSDF_FLAG_SAMPLE_DISTRIBUTION | ANISO_BSDF_FLAG_ENERGY_COMPENSATION;

/// A conductor BSDF of the model `*model` (any model with the BSDF form) with the Fresnel
/// term `*fresnel` and the default options (`aniso_bsdf_new_with_flags` with 0); it builds
/// the model's tables. On success `*out` receives the handle; on any error `*out` is
/// untouched. Errors, checked in this order: a NULL `model`, `fresnel` or `out`:
/// `NULL_POINTER`; an unknown model or Fresnel kind, or a parameter count other than the
/// kind's: `INVALID_ARGUMENT`; parameters out of their domain: `INVALID_PARAMETERS`.
/// Thread-safe.
///
/// # Safety
/// `model`, `fresnel` and `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_bsdf_new(
    model: *const AnisoModelDesc,
    fresnel: *const AnisoFresnelDesc,
    out: *mut *mut AnisoBsdf,
) -> AnisoStatus {
    // SAFETY: the caller's contract.
    unsafe { aniso_bsdf_new_with_flags(model, fresnel, 0, out) }
}

/// `aniso_bsdf_new` with the options `flags` (`ANISO_BSDF_FLAG_*`); a flag this library does
/// not know is `INVALID_ARGUMENT`, checked after the NULL pointers.
///
/// # Safety
/// `model`, `fresnel` and `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_bsdf_new_with_flags(
    model: *const AnisoModelDesc,
    fresnel: *const AnisoFresnelDesc,
    flags: AnisoBsdfFlags,
    out: *mut *mut AnisoBsdf,
) -> AnisoStatus {
    guard::status(|| {
        // SAFETY: the caller's contract.
        let (model, fresnel) = unsafe { (read(model)?, read(fresnel)?) };
        writable(out)?;
        if flags & !KNOWN_FLAGS != 0 {
            return Err(ANISO_STATUS_INVALID_ARGUMENT);
        }
        // Both kinds and counts before either's parameters.
        model.kind()?;
        fresnel.check_kind()?;
        let (model, fresnel) = (model.model()?, fresnel.fresnel()?);
        publish(out, Bsdf::with_options(model, fresnel, options(flags)))
    })
}

/// The options that known `flags` ask for.
fn options(flags: AnisoBsdfFlags) -> BsdfOptions {
    let sampling = if flags & ANISO_BSDF_FLAG_SAMPLE_DISTRIBUTION != 0 {
        FacetSampling::Distribution
    } else {
        FacetSampling::VisibleNormals
    };
    let scattering =
        if flags & ANISO_BSDF_FLAG_ENERGY_COMPENSATION != 0 { Scattering::Compensated } else { Scattering::Single };
    BsdfOptions::default().with_sampling(sampling).with_scattering(scattering)
}

/// Releases a BSDF. NULL is accepted and ignored. Not concurrently with its use.
///
/// # Safety
/// `bsdf` must be NULL or a handle from `aniso_bsdf_new_*` not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_bsdf_free(bsdf: *mut AnisoBsdf) {
    // SAFETY: NULL or made by `publish`, freed once by the caller's contract.
    unsafe { pointers::release(bsdf) }
}

/// `value[i] = f(L_i, E_i)`, RGB (`value->x` red), per steradian, without the cosine.
/// `n = 0` returns OK and touches nothing. Errors (nothing written), in this order: a NULL
/// `bsdf`, `in`, `value` or array: `NULL_POINTER`; misaligned, overlapping or overflowing
/// arrays: `INVALID_ARGUMENT`. Thread-safe.
///
/// # Safety
/// `bsdf` must be NULL or live; `in` and `value` NULL or valid, their arrays `n` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_bsdf_eval(
    bsdf: *const AnisoBsdf,
    input: *const AnisoShadingSoa,
    n: usize,
    value: *const AnisoSoa3Mut,
) -> AnisoStatus {
    guard::batch(n, || {
        // SAFETY: the caller's contract.
        let bsdf = unsafe { bsdf_ref(bsdf)? };
        // SAFETY: the caller's contract.
        let value = unsafe { read(value)? };
        // SAFETY: the caller's contract.
        let (batch, [r, g, b]) = unsafe { pointers::shading_batch(input, components_mut(&value), n)? };
        bsdf.eval_batch(&batch, aniso_core::Soa3Mut::new(r, g, b)).map_err(status::from_batch)
    })
}

/// `pdf[i]` = the solid-angle density with which `aniso_bsdf_sample` draws `L_i` given
/// `E_i`. Errors as `aniso_bsdf_eval`. Thread-safe.
///
/// # Safety
/// As for `aniso_bsdf_eval`; `pdf` NULL or `n` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_bsdf_pdf(
    bsdf: *const AnisoBsdf,
    input: *const AnisoShadingSoa,
    n: usize,
    pdf: *mut f32,
) -> AnisoStatus {
    guard::batch(n, || {
        // SAFETY: the caller's contract.
        let bsdf = unsafe { bsdf_ref(bsdf)? };
        // SAFETY: the caller's contract (a NULL `input` or `pdf` is `NULL_POINTER` there).
        let (batch, [pdf]) = unsafe { pointers::shading_batch(input, [pdf], n)? };
        bsdf.pdf_batch(&batch, pdf).map_err(status::from_batch)
    })
}

/// `value[i]` as `aniso_bsdf_eval` and `pdf[i]` as `aniso_bsdf_pdf`, from one evaluation
/// (what a path tracer's light samples need): bit for bit those two calls' results, except
/// that where the `pdf` computation is not finite both are 0. Errors as `aniso_bsdf_eval`
/// (`value` and `pdf` must not overlap each other or the inputs). Thread-safe.
///
/// # Safety
/// As for `aniso_bsdf_eval`; `pdf` NULL or `n` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_bsdf_eval_pdf(
    bsdf: *const AnisoBsdf,
    input: *const AnisoShadingSoa,
    n: usize,
    value: *const AnisoSoa3Mut,
    pdf: *mut f32,
) -> AnisoStatus {
    guard::batch(n, || {
        // SAFETY: the caller's contract.
        let bsdf = unsafe { bsdf_ref(bsdf)? };
        // SAFETY: the caller's contract.
        let value = unsafe { read(value)? };
        let [r, g, b] = components_mut(&value);
        // SAFETY: the caller's contract.
        let (batch, [r, g, b, pdf]) = unsafe { pointers::shading_batch(input, [r, g, b, pdf], n)? };
        bsdf.eval_pdf_batch(&batch, aniso_core::Soa3Mut::new(r, g, b), pdf).map_err(status::from_batch)
    })
}

/// One sample per point: for uniform `u1`, `u2` in `[0, 1)`, `light[i]` unit, `pdf[i]` as
/// `aniso_bsdf_pdf`, `weight[i] = f |n.L| / pdf`. A failed sample (the direction would be
/// below the surface, degenerate input, `u` not finite) writes `light = (0, 0, 0)`, `pdf = 0`,
/// `weight = (0, 0, 0)`. Errors as `aniso_bsdf_eval` (a NULL `out` or array is
/// `NULL_POINTER`). Thread-safe.
///
/// # Safety
/// `bsdf` must be NULL or live; `in` and `out` NULL or valid, their arrays `n` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_bsdf_sample(
    bsdf: *const AnisoBsdf,
    input: *const AnisoSampleSoa,
    n: usize,
    out: *const AnisoSampleOut,
) -> AnisoStatus {
    guard::batch(n, || {
        // SAFETY: the caller's contract.
        let bsdf = unsafe { bsdf_ref(bsdf)? };
        // SAFETY: the caller's contract.
        let (input, out) = unsafe { (read(input)?, read(out)?) };
        let [n0, n1, n2] = components(&input.normal);
        let [t0, t1, t2] = components(&input.tangent);
        let [v0, v1, v2] = components(&input.view);
        let [l0, l1, l2] = components_mut(&out.light);
        let [w0, w1, w2] = components_mut(&out.weight);
        // SAFETY: the caller's contract.
        let (inputs, outputs) = unsafe {
            pointers::arrays(
                [n0, n1, n2, t0, t1, t2, v0, v1, v2, input.u1, input.u2],
                [l0, l1, l2, out.pdf, w0, w1, w2],
                n,
            )?
        };
        let soa3 = |i: usize| aniso_core::Soa3::new(inputs[i], inputs[i + 1], inputs[i + 2]);
        let batch = aniso_core::bsdf::SampleBatch {
            normal: soa3(0),
            tangent: soa3(3),
            view: soa3(6),
            u1: inputs[9],
            u2: inputs[10],
        };
        let [l0, l1, l2, pdf, w0, w1, w2] = outputs;
        let out = aniso_core::bsdf::SampleOut {
            light: aniso_core::Soa3Mut::new(l0, l1, l2),
            pdf,
            weight: aniso_core::Soa3Mut::new(w0, w1, w2),
        };
        bsdf.sample_batch(&batch, out).map_err(status::from_batch)
    })
}
