//! One table of every entry point, for hosts that `dlopen` the library and look up a single
//! symbol, `aniso_plugin`.

use std::ffi::c_char;

use crate::bsdf::{AnisoBsdf, AnisoBsdfFlags, AnisoSampleOut, AnisoSampleSoa};
use crate::fresnel::{AnisoFresnelDesc, AnisoMetal};
use crate::material::{AnisoMaterial, AnisoMaterialDesc, AnisoSpecular};
use crate::models::{AnisoMicrofacetParams, AnisoOhiraParams};
use crate::registry::{AnisoModel, AnisoModelDesc, AnisoModelInfo};
use crate::soa::{AnisoShadingSoa, AnisoSoa3, AnisoSoa3Mut, AnisoVec3};
use crate::status::AnisoStatus;
use crate::tangent::{AnisoLinearField, AnisoSpiralField, AnisoSpunField};
use crate::version::ANISO_ABI_VERSION;

/// The plugin table. A host checks `abi_version` (equal to `ANISO_ABI_VERSION` of the header
/// it was built with) and `struct_size` (at least the size it knows) before using the rest.
/// Later versions only append fields, within ABI 1: 0.2 appended the `bsdf_*` entries up to
/// `bsdf_eval_pdf`, 0.3 the model registry's entries from `model_count` to `bsdf_new`, 0.4
/// `fresnel_metal_conductor` and `bsdf_new_with_flags`. A host
/// uses a field only when `struct_size` covers it.
#[repr(C)]
pub struct AnisoPlugin {
    /// `ANISO_ABI_VERSION` of the library.
    pub abi_version: u32,
    /// `sizeof(AnisoPlugin)` in the library.
    pub struct_size: u32,
    /// "aniso".
    pub name: *const c_char,
    /// The library version, as `aniso_version_string`.
    pub version: *const c_char,
    /// `aniso_status_message`.
    pub status_message: extern "C" fn(AnisoStatus) -> *const c_char,
    /// `aniso_microfacet_eval`.
    pub microfacet_eval:
        unsafe extern "C" fn(*const AnisoMicrofacetParams, *const AnisoShadingSoa, usize, *mut f32) -> AnisoStatus,
    /// `aniso_ohira_eval`.
    pub ohira_eval:
        unsafe extern "C" fn(*const AnisoOhiraParams, *const AnisoShadingSoa, usize, *mut f32) -> AnisoStatus,
    /// `aniso_microfacet_eval_one`.
    pub microfacet_eval_one: unsafe extern "C" fn(
        *const AnisoMicrofacetParams,
        AnisoVec3,
        AnisoVec3,
        AnisoVec3,
        AnisoVec3,
        *mut f32,
    ) -> AnisoStatus,
    /// `aniso_ohira_eval_one`.
    pub ohira_eval_one: unsafe extern "C" fn(
        *const AnisoOhiraParams,
        AnisoVec3,
        AnisoVec3,
        AnisoVec3,
        AnisoVec3,
        *mut f32,
    ) -> AnisoStatus,
    /// `aniso_material_new`.
    pub material_new: unsafe extern "C" fn(*const AnisoMaterialDesc, *mut *mut AnisoMaterial) -> AnisoStatus,
    /// `aniso_material_new_plastic`.
    pub material_new_plastic:
        unsafe extern "C" fn(*const AnisoSpecular, AnisoVec3, *mut *mut AnisoMaterial) -> AnisoStatus,
    /// `aniso_material_new_metal`.
    pub material_new_metal:
        unsafe extern "C" fn(*const AnisoSpecular, AnisoVec3, *mut *mut AnisoMaterial) -> AnisoStatus,
    /// `aniso_material_free`.
    pub material_free: unsafe extern "C" fn(*mut AnisoMaterial),
    /// `aniso_material_shade`.
    pub material_shade:
        unsafe extern "C" fn(*const AnisoMaterial, *const AnisoShadingSoa, usize, *const AnisoSoa3Mut) -> AnisoStatus,
    /// `aniso_material_shade_one`.
    pub material_shade_one: unsafe extern "C" fn(
        *const AnisoMaterial,
        AnisoVec3,
        AnisoVec3,
        AnisoVec3,
        AnisoVec3,
        *mut AnisoVec3,
    ) -> AnisoStatus,
    /// `aniso_tangents_spun`.
    pub tangents_spun: unsafe extern "C" fn(
        *const AnisoSpunField,
        *const AnisoSoa3,
        *const AnisoSoa3,
        usize,
        *const AnisoSoa3Mut,
    ) -> AnisoStatus,
    /// `aniso_tangents_spiral`.
    pub tangents_spiral: unsafe extern "C" fn(
        *const AnisoSpiralField,
        *const AnisoSoa3,
        *const AnisoSoa3,
        usize,
        *const AnisoSoa3Mut,
    ) -> AnisoStatus,
    /// `aniso_tangents_linear`.
    pub tangents_linear: unsafe extern "C" fn(
        *const AnisoLinearField,
        *const AnisoSoa3,
        *const AnisoSoa3,
        usize,
        *const AnisoSoa3Mut,
    ) -> AnisoStatus,
    /// `aniso_bsdf_new_conductor`.
    pub bsdf_new_conductor: unsafe extern "C" fn(*const AnisoSpecular, AnisoVec3, *mut *mut AnisoBsdf) -> AnisoStatus,
    /// `aniso_bsdf_new_metal`.
    pub bsdf_new_metal: unsafe extern "C" fn(*const AnisoSpecular, AnisoMetal, *mut *mut AnisoBsdf) -> AnisoStatus,
    /// `aniso_bsdf_free`.
    pub bsdf_free: unsafe extern "C" fn(*mut AnisoBsdf),
    /// `aniso_bsdf_eval`.
    pub bsdf_eval:
        unsafe extern "C" fn(*const AnisoBsdf, *const AnisoShadingSoa, usize, *const AnisoSoa3Mut) -> AnisoStatus,
    /// `aniso_bsdf_pdf`.
    pub bsdf_pdf: unsafe extern "C" fn(*const AnisoBsdf, *const AnisoShadingSoa, usize, *mut f32) -> AnisoStatus,
    /// `aniso_bsdf_sample`.
    pub bsdf_sample:
        unsafe extern "C" fn(*const AnisoBsdf, *const AnisoSampleSoa, usize, *const AnisoSampleOut) -> AnisoStatus,
    /// `aniso_bsdf_eval_pdf`.
    pub bsdf_eval_pdf: unsafe extern "C" fn(
        *const AnisoBsdf,
        *const AnisoShadingSoa,
        usize,
        *const AnisoSoa3Mut,
        *mut f32,
    ) -> AnisoStatus,
    /// `aniso_model_count`.
    pub model_count: extern "C" fn() -> u32,
    /// `aniso_model_info`.
    pub model_info: unsafe extern "C" fn(u32, *mut AnisoModelInfo) -> AnisoStatus,
    /// `aniso_model_find`.
    pub model_find: unsafe extern "C" fn(*const c_char, *mut AnisoModel) -> AnisoStatus,
    /// `aniso_model_default`.
    pub model_default: unsafe extern "C" fn(AnisoModel, *mut AnisoModelDesc) -> AnisoStatus,
    /// `aniso_model_eval`.
    pub model_eval: unsafe extern "C" fn(*const AnisoModelDesc, *const AnisoShadingSoa, usize, *mut f32) -> AnisoStatus,
    /// `aniso_model_eval_one`.
    pub model_eval_one: unsafe extern "C" fn(
        *const AnisoModelDesc,
        AnisoVec3,
        AnisoVec3,
        AnisoVec3,
        AnisoVec3,
        *mut f32,
    ) -> AnisoStatus,
    /// `aniso_fresnel_metal`.
    pub fresnel_metal: unsafe extern "C" fn(AnisoMetal, *mut AnisoFresnelDesc) -> AnisoStatus,
    /// `aniso_bsdf_new`.
    pub bsdf_new:
        unsafe extern "C" fn(*const AnisoModelDesc, *const AnisoFresnelDesc, *mut *mut AnisoBsdf) -> AnisoStatus,
    /// `aniso_fresnel_metal_conductor`.
    pub fresnel_metal_conductor: unsafe extern "C" fn(AnisoMetal, *mut AnisoFresnelDesc) -> AnisoStatus,
    /// `aniso_bsdf_new_with_flags`.
    pub bsdf_new_with_flags: unsafe extern "C" fn(
        *const AnisoModelDesc,
        *const AnisoFresnelDesc,
        AnisoBsdfFlags,
        *mut *mut AnisoBsdf,
    ) -> AnisoStatus,
}

// SAFETY: the table is immutable and its pointers refer to static text and functions.
unsafe impl Sync for AnisoPlugin {}

static PLUGIN: AnisoPlugin = AnisoPlugin {
    abi_version: ANISO_ABI_VERSION,
    struct_size: size_of::<AnisoPlugin>() as u32,
    name: c"aniso".as_ptr(),
    version: crate::version::VERSION.as_ptr(),
    status_message: crate::status::aniso_status_message,
    microfacet_eval: crate::models::aniso_microfacet_eval,
    ohira_eval: crate::models::aniso_ohira_eval,
    microfacet_eval_one: crate::models::aniso_microfacet_eval_one,
    ohira_eval_one: crate::models::aniso_ohira_eval_one,
    material_new: crate::material::aniso_material_new,
    material_new_plastic: crate::material::aniso_material_new_plastic,
    material_new_metal: crate::material::aniso_material_new_metal,
    material_free: crate::material::aniso_material_free,
    material_shade: crate::material::aniso_material_shade,
    material_shade_one: crate::material::aniso_material_shade_one,
    tangents_spun: crate::tangent::aniso_tangents_spun,
    tangents_spiral: crate::tangent::aniso_tangents_spiral,
    tangents_linear: crate::tangent::aniso_tangents_linear,
    bsdf_new_conductor: crate::bsdf::aniso_bsdf_new_conductor,
    bsdf_new_metal: crate::bsdf::aniso_bsdf_new_metal,
    bsdf_free: crate::bsdf::aniso_bsdf_free,
    bsdf_eval: crate::bsdf::aniso_bsdf_eval,
    bsdf_pdf: crate::bsdf::aniso_bsdf_pdf,
    bsdf_sample: crate::bsdf::aniso_bsdf_sample,
    bsdf_eval_pdf: crate::bsdf::aniso_bsdf_eval_pdf,
    model_count: crate::registry::aniso_model_count,
    model_info: crate::registry::aniso_model_info,
    model_find: crate::registry::aniso_model_find,
    model_default: crate::registry::aniso_model_default,
    model_eval: crate::registry::aniso_model_eval,
    model_eval_one: crate::registry::aniso_model_eval_one,
    fresnel_metal: crate::fresnel::aniso_fresnel_metal,
    bsdf_new: crate::bsdf::aniso_bsdf_new,
    fresnel_metal_conductor: crate::fresnel::aniso_fresnel_metal_conductor,
    bsdf_new_with_flags: crate::bsdf::aniso_bsdf_new_with_flags,
};

/// The plugin table: static, immutable, never NULL. Thread-safe.
#[unsafe(no_mangle)]
pub extern "C" fn aniso_plugin() -> *const AnisoPlugin {
    &PLUGIN
}
