//! The colour equation, eq. 7, behind an opaque, immutable handle.

use aniso_core::{Material, ModelKind, Specular};

use crate::guard;
use crate::models::{AnisoMicrofacetParams, AnisoOhiraParams, ModelParams, write_one};
use crate::pointers::{self, read, writable};
use crate::registry::{AnisoModel, model_kind};
use crate::soa::{AnisoShadingSoa, AnisoSoa3Mut, AnisoVec3};
use crate::status::{self, ANISO_STATUS_INVALID_ARGUMENT, AnisoStatus};

/// A specular model and its parameters: `microfacet` is read when `model` is
/// `ANISO_MODEL_MICROFACET`, `ohira` when it is `ANISO_MODEL_OHIRA`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoSpecular {
    /// `ANISO_MODEL_MICROFACET` or `ANISO_MODEL_OHIRA`; anything else (`ANISO_MODEL_GGX`
    /// included: describe it with an `AnisoModelDesc`) is `INVALID_ARGUMENT`.
    pub model: AnisoModel,
    /// Parameters of the microfacet model.
    pub microfacet: AnisoMicrofacetParams,
    /// Parameters of Ohira's model.
    pub ohira: AnisoOhiraParams,
}

/// Eq. 7, `C = (d + k_d cos(theta)) (C_d + k phi(H) C_s)`: every coefficient and colour
/// component finite and `>= 0`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoMaterialDesc {
    /// Ambient share `d`.
    pub ambient: f32,
    /// Diffuse coefficient `k_d`.
    pub diffuse: f32,
    /// Specular constant `k`.
    pub specular: f32,
    /// Object colour `C_d` (linear RGB).
    pub colour: AnisoVec3,
    /// Specular colour `C_s` (linear RGB).
    pub specular_colour: AnisoVec3,
    /// The specular model.
    pub model: AnisoSpecular,
}

/// An immutable material. Create with `aniso_material_new*`, release with
/// `aniso_material_free`; it may be used from many threads at once.
pub struct AnisoMaterial {
    material: Material,
}

impl AnisoSpecular {
    /// The model the `model` field selects, from the member for it (the other is ignored).
    pub(crate) fn model(&self) -> Result<Specular, AnisoStatus> {
        match model_kind(self.model)? {
            ModelKind::Takagi => self.microfacet.model(),
            ModelKind::Ohira => self.ohira.model(),
            // This ABI 1 struct holds the paper's two models only: others come as an
            // `AnisoModelDesc`.
            _ => Err(ANISO_STATUS_INVALID_ARGUMENT),
        }
    }
}

/// The body of the preset constructors.
///
/// # Safety
/// As for [`aniso_material_new_plastic`].
unsafe fn preset(
    specular: *const AnisoSpecular,
    colour: AnisoVec3,
    out: *mut *mut AnisoMaterial,
    make: fn(aniso_core::glam::Vec3, Specular) -> Result<Material, aniso_core::ParamError>,
) -> AnisoStatus {
    guard::status(|| {
        // Null pointers first, then the model kind, then the parameters.
        // SAFETY: the caller's contract.
        let specular = unsafe { read(specular)? };
        writable(out)?;
        publish(out, make(colour.into(), specular.model()?).map_err(status::from_param)?)
    })
}

/// Hands a new material to C through `out`, written only here, on success.
fn publish(out: *mut *mut AnisoMaterial, material: Material) -> Result<(), AnisoStatus> {
    pointers::publish(out, AnisoMaterial { material })
}

/// Creates a material from eq. 7's coefficients. On success `*out` receives the handle;
/// on any error `*out` is untouched. Thread-safe.
///
/// # Safety
/// `desc` and `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_material_new(
    desc: *const AnisoMaterialDesc,
    out: *mut *mut AnisoMaterial,
) -> AnisoStatus {
    guard::status(|| {
        // Null pointers first, then the model kind, then the parameters.
        // SAFETY: the caller's contract.
        let desc = unsafe { read(desc)? };
        writable(out)?;
        let model = desc.model.model()?;
        let material = Material::new(
            desc.ambient,
            desc.diffuse,
            desc.specular,
            desc.colour.into(),
            desc.specular_colour.into(),
            model,
        )
        .map_err(status::from_param)?;
        publish(out, material)
    })
}

/// The paper's plastic: `C_d = colour`, `C_s` white, `k` scaled so that the brightest
/// specular value is 0.9. As [`aniso_material_new`].
///
/// # Safety
/// `specular` and `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_material_new_plastic(
    specular: *const AnisoSpecular,
    colour: AnisoVec3,
    out: *mut *mut AnisoMaterial,
) -> AnisoStatus {
    // SAFETY: the caller's contract.
    unsafe { preset(specular, colour, out, Material::plastic) }
}

/// The paper's metal: no diffuse colour, `C_s = colour`. As [`aniso_material_new`].
///
/// # Safety
/// `specular` and `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_material_new_metal(
    specular: *const AnisoSpecular,
    colour: AnisoVec3,
    out: *mut *mut AnisoMaterial,
) -> AnisoStatus {
    // SAFETY: the caller's contract.
    unsafe { preset(specular, colour, out, Material::metal) }
}

/// Releases a material. NULL is accepted and ignored. Not concurrently with its use.
///
/// # Safety
/// `material` must be NULL or a handle from `aniso_material_new*` not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_material_free(material: *mut AnisoMaterial) {
    // SAFETY: NULL or made by `publish`, freed once by the caller's contract.
    unsafe { pointers::release(material) }
}

/// Eq. 7 for `n` points into linear RGB (`out->x` red, `->y` green, `->z` blue). The
/// specular term counts only where the light and the eye are above the surface; a light
/// below leaves the ambient colour `d C_d`. Errors as `aniso_microfacet_eval` (a NULL
/// `material` or `out` is `NULL_POINTER`). Thread-safe.
///
/// # Safety
/// `material` must be NULL or live; the arrays must hold `n` floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_material_shade(
    material: *const AnisoMaterial,
    input: *const AnisoShadingSoa,
    n: usize,
    out: *const AnisoSoa3Mut,
) -> AnisoStatus {
    guard::batch(n, || {
        // SAFETY: the caller's contract.
        let material = unsafe { material_ref(material)? };
        // SAFETY: the caller's contract.
        let out = unsafe { read(out)? };
        // SAFETY: the caller's contract.
        let (batch, [r, g, b]) = unsafe { pointers::shading_batch(input, pointers::components_mut(&out), n)? };
        material.shade_batch(&batch, aniso_core::Soa3Mut::new(r, g, b)).map_err(status::from_batch)
    })
}

/// Eq. 7 at one point into `*out` (linear RGB), written only on success. Thread-safe.
///
/// # Safety
/// `material` must be NULL or live; `out` NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_material_shade_one(
    material: *const AnisoMaterial,
    normal: AnisoVec3,
    tangent: AnisoVec3,
    light: AnisoVec3,
    view: AnisoVec3,
    out: *mut AnisoVec3,
) -> AnisoStatus {
    guard::status(|| {
        // SAFETY: the caller's contract.
        let material = unsafe { material_ref(material)? };
        writable(out)?;
        write_one(out, material.shade(normal.into(), tangent.into(), light.into(), view.into()).into())
    })
}

/// # Safety
/// `material` must be NULL or live.
unsafe fn material_ref<'a>(material: *const AnisoMaterial) -> Result<&'a Material, AnisoStatus> {
    // SAFETY: the caller's contract.
    Ok(unsafe { &pointers::handle(material)?.material })
}
