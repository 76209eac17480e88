//! The models as the core's registry lists them (since 0.3): a model is a kind and a parameter
//! array ([`AnisoModelDesc`]), so that a new model adds a constant, never a field. Hosts read
//! each model's name, parameters, ranges, defaults and forms through [`aniso_model_info`],
//! and evaluate any of them through [`aniso_model_eval`] and `aniso_bsdf_new`.

use std::ffi::{CStr, CString, c_char};
use std::sync::OnceLock;

use aniso_core::model::{MAX_PARAMETERS, ModelInfo};
use aniso_core::{ModelKind, Specular};

use crate::guard;
use crate::models::write_one;
use crate::pointers::writable;
use crate::soa::{AnisoShadingSoa, AnisoVec3};
use crate::status::{self, ANISO_STATUS_INVALID_ARGUMENT, AnisoStatus};

/// Which model: `ANISO_MODEL_*`. Values are never reused.
pub type AnisoModel = u32;
/// The paper's microfacet model, eq. 9 (Takagi et al.).
pub const ANISO_MODEL_TAKAGI: AnisoModel = 1;
/// The paper's microfacet model: `ANISO_MODEL_TAKAGI` under its ABI 1 name.
pub const ANISO_MODEL_MICROFACET: AnisoModel = ANISO_MODEL_TAKAGI;
/// Ohira's model, eq. 5.
pub const ANISO_MODEL_OHIRA: AnisoModel = 2;
/// Anisotropic GGX (Trowbridge-Reitz); a BSDF only.
pub const ANISO_MODEL_GGX: AnisoModel = 3;

/// The most parameters a model has: the length of [`AnisoModelDesc::parameters`].
pub const ANISO_MAX_PARAMETERS: u32 = 8;

/// The forms a model has, as bits of [`AnisoModelInfo::forms`].
pub type AnisoForms = u32;
/// The local-shading factor of eq. 7: `aniso_model_eval`, materials.
pub const ANISO_FORM_LOCAL_SHADING: AnisoForms = 1;
/// A BSDF: `aniso_bsdf_new`.
pub const ANISO_FORM_BSDF: AnisoForms = 2;

/// A model and its parameters, in the order `aniso_model_info` lists them. Entries past
/// `parameter_count` are ignored. An unknown `kind` or a `parameter_count` other than the
/// model's is `ANISO_STATUS_INVALID_ARGUMENT`; a parameter outside its domain
/// `ANISO_STATUS_INVALID_PARAMETERS`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnisoModelDesc {
    /// `ANISO_MODEL_*`.
    pub kind: AnisoModel,
    /// How many of `parameters` are set.
    pub parameter_count: u32,
    /// The parameters.
    pub parameters: [f32; ANISO_MAX_PARAMETERS as usize],
}

/// One parameter of a model: its name, meaning and domain. Strings are static and
/// NUL-terminated.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoParameterInfo {
    /// Its name, such as `"a"` or `"alpha_u"`.
    pub name: *const c_char,
    /// What it controls.
    pub meaning: *const c_char,
    /// The domain the model accepts for this parameter alone (it may also refuse combinations
    /// whose ratios overflow float).
    pub min: f32,
    /// The domain's upper end.
    pub max: f32,
    /// The range worth exploring (sliders, fits): lower end.
    pub typical_min: f32,
    /// The range worth exploring: upper end.
    pub typical_max: f32,
    /// The default (the paper's value).
    pub default_value: f32,
}

/// A model's description. Strings and arrays are static and live as long as the library.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoModelInfo {
    /// Which model.
    pub kind: AnisoModel,
    /// Its name in options, scene files and the APIs, such as `"takagi"`.
    pub name: *const c_char,
    /// Its name in output file names and printed lines, such as `"microfacet"`.
    pub label: *const c_char,
    /// A one-line description.
    pub title: *const c_char,
    /// The equation it implements.
    pub equation: *const c_char,
    /// `ANISO_FORM_*` bits.
    pub forms: AnisoForms,
    /// How many parameters it takes (at most `ANISO_MAX_PARAMETERS`).
    pub parameter_count: u32,
    /// `parameter_count` parameter descriptions, in order.
    pub parameters: *const AnisoParameterInfo,
    /// How many other names it accepts.
    pub alias_count: u32,
    /// `alias_count` other names.
    pub aliases: *const *const c_char,
}

/// The C value of each model (one arm per model).
pub(crate) fn model_value(kind: ModelKind) -> AnisoModel {
    match kind {
        ModelKind::Takagi => ANISO_MODEL_TAKAGI,
        ModelKind::Ohira => ANISO_MODEL_OHIRA,
        ModelKind::Ggx => ANISO_MODEL_GGX,
    }
}

/// The one mapping from the C model values to the core's models; an unknown value (C enums
/// are read as integers) is `ANISO_STATUS_INVALID_ARGUMENT`.
pub(crate) fn model_kind(model: AnisoModel) -> Result<ModelKind, AnisoStatus> {
    ModelKind::ALL.into_iter().find(|&kind| model_value(kind) == model).ok_or(ANISO_STATUS_INVALID_ARGUMENT)
}

impl AnisoModelDesc {
    /// The kind it names, with its parameter count checked (`INVALID_ARGUMENT` either way).
    pub(crate) fn kind(&self) -> Result<ModelKind, AnisoStatus> {
        let kind = model_kind(self.kind)?;
        if self.parameter_count as usize != kind.info().parameters.len() {
            return Err(ANISO_STATUS_INVALID_ARGUMENT);
        }
        Ok(kind)
    }

    /// The model it describes: the kind, then the count, then the parameters.
    pub(crate) fn model(&self) -> Result<Specular, AnisoStatus> {
        let kind = self.kind()?;
        kind.with_parameters(&self.parameters[..self.parameter_count as usize]).map_err(status::from_param)
    }

    /// The descriptor of a core model.
    pub(crate) fn of(model: &Specular) -> Self {
        let values = model.parameters();
        let mut parameters = [0.0; MAX_PARAMETERS];
        parameters[..values.len()].copy_from_slice(&values);
        Self { kind: model_value(model.kind()), parameter_count: values.len() as u32, parameters }
    }
}

/// The registry's strings and arrays made once for C, with the pointers into them.
struct CatalogueEntry {
    info: AnisoModelInfo,
    _strings: Vec<CString>,
    _parameters: Box<[AnisoParameterInfo]>,
    _aliases: Box<[*const c_char]>,
}

// SAFETY: the pointers point into the entry's own heap allocations, which are never mutated
// or freed while the library is loaded.
unsafe impl Send for CatalogueEntry {}
// SAFETY: as above; readers only read.
unsafe impl Sync for CatalogueEntry {}

fn entry(model: &ModelInfo) -> CatalogueEntry {
    let mut strings = Vec::new();
    let mut keep = |text: &str| {
        let owned = CString::new(text).expect("registry strings have no NUL");
        let pointer = owned.as_ptr();
        strings.push(owned);
        pointer
    };
    let parameters: Box<[AnisoParameterInfo]> = model
        .parameters
        .iter()
        .map(|p| AnisoParameterInfo {
            name: keep(p.name),
            meaning: keep(p.meaning),
            min: p.min,
            max: p.max,
            typical_min: p.typical.0,
            typical_max: p.typical.1,
            default_value: p.default,
        })
        .collect();
    let aliases: Box<[*const c_char]> = model.aliases.iter().map(|alias| keep(alias)).collect();
    let forms =
        u32::from(model.forms.local_shading) * ANISO_FORM_LOCAL_SHADING + u32::from(model.forms.bsdf) * ANISO_FORM_BSDF;
    let info = AnisoModelInfo {
        kind: model_value(model.kind),
        name: keep(model.name),
        label: keep(model.label),
        title: keep(model.title),
        equation: keep(model.equation),
        forms,
        parameter_count: parameters.len() as u32,
        parameters: parameters.as_ptr(),
        alias_count: aliases.len() as u32,
        aliases: aliases.as_ptr(),
    };
    CatalogueEntry { info, _strings: strings, _parameters: parameters, _aliases: aliases }
}

fn catalogue() -> &'static [CatalogueEntry] {
    static CATALOGUE: OnceLock<Vec<CatalogueEntry>> = OnceLock::new();
    CATALOGUE.get_or_init(|| aniso_core::MODELS.iter().map(entry).collect())
}

/// How many models the library has; `aniso_model_info` takes indices below it. Thread-safe.
#[unsafe(no_mangle)]
pub extern "C" fn aniso_model_count() -> u32 {
    aniso_core::MODELS.len() as u32
}

/// The description of model number `index` (from 0, below `aniso_model_count()`) into
/// `*out`. Errors (nothing written), in this order: a NULL `out`: `NULL_POINTER`; an index out
/// of range: `INVALID_ARGUMENT`. Thread-safe.
///
/// # Safety
/// `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_model_info(index: u32, out: *mut AnisoModelInfo) -> AnisoStatus {
    guard::status(|| {
        writable(out)?;
        let entry = catalogue().get(index as usize).ok_or(ANISO_STATUS_INVALID_ARGUMENT)?;
        write_one(out, entry.info)
    })
}

/// The model named `name` (its name or an alias, such as `"takagi"` or `"microfacet"`) into
/// `*out`. Errors (nothing written), in this order: a NULL `name` or `out`: `NULL_POINTER`;
/// a name no model has (or not UTF-8): `INVALID_ARGUMENT`. Thread-safe.
///
/// # Safety
/// `name` must be NULL or a NUL-terminated string; `out` NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_model_find(name: *const c_char, out: *mut AnisoModel) -> AnisoStatus {
    guard::status(|| {
        if name.is_null() {
            return Err(crate::status::ANISO_STATUS_NULL_POINTER);
        }
        writable(out)?;
        // SAFETY: non-null and NUL-terminated by the caller's contract.
        let text = unsafe { CStr::from_ptr(name) }.to_str().map_err(|_| ANISO_STATUS_INVALID_ARGUMENT)?;
        let kind = ModelKind::from_name(text).ok_or(ANISO_STATUS_INVALID_ARGUMENT)?;
        write_one(out, model_value(kind))
    })
}

/// The descriptor of model `kind` with its default parameters into `*out`. Errors (nothing
/// written), in this order: a NULL `out`: `NULL_POINTER`; an unknown kind:
/// `INVALID_ARGUMENT`. Thread-safe.
///
/// # Safety
/// `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_model_default(kind: AnisoModel, out: *mut AnisoModelDesc) -> AnisoStatus {
    guard::status(|| {
        writable(out)?;
        write_one(out, AnisoModelDesc::of(&model_kind(kind)?.paper_model()))
    })
}

impl crate::models::ModelParams for AnisoModelDesc {
    fn model(&self) -> Result<Specular, AnisoStatus> {
        AnisoModelDesc::model(self)
    }
}

/// The local-shading factor of eq. 7 (`phi(H)` of eq. 9, Ohira's chord of eq. 5) of the model
/// `*desc` for `n` points into `out`. `n = 0` returns OK and touches nothing. Errors (nothing
/// written), in this order: a NULL `desc`, `in`, `out` or component pointer (with `n > 0`):
/// `NULL_POINTER`; misaligned, overlapping or overflowing arrays: `INVALID_ARGUMENT`; an
/// unknown kind or a wrong `parameter_count`: `INVALID_ARGUMENT`; parameters out of their
/// domain: `INVALID_PARAMETERS`; a model without that form (GGX): `NO_SUCH_FORM`.
/// Thread-safe. Runs at the best SIMD level the CPU has (or `ANISO_SIMD`).
///
/// # Safety
/// Each non-NULL array must hold `n` floats; `desc` and `in` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_model_eval(
    desc: *const AnisoModelDesc,
    input: *const AnisoShadingSoa,
    n: usize,
    out: *mut f32,
) -> AnisoStatus {
    // SAFETY: the caller's contract.
    unsafe { crate::models::eval_batch(desc, input, n, out) }
}

/// [`aniso_model_eval`] at one point into `*out`, written only on success. Errors as there.
/// Thread-safe.
///
/// # Safety
/// `desc` and `out` must be NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_model_eval_one(
    desc: *const AnisoModelDesc,
    normal: AnisoVec3,
    tangent: AnisoVec3,
    light: AnisoVec3,
    view: AnisoVec3,
    out: *mut f32,
) -> AnisoStatus {
    // SAFETY: the caller's contract.
    unsafe { crate::models::eval_one(desc, [normal, tangent, light, view], out) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_core_model_has_a_distinct_value_that_maps_back() {
        for kind in ModelKind::ALL {
            assert_eq!(model_kind(model_value(kind)), Ok(kind));
        }
        let mut values: Vec<_> = ModelKind::ALL.into_iter().map(model_value).collect();
        values.dedup();
        assert_eq!(values.len(), ModelKind::ALL.len());
        assert_eq!(model_kind(0), Err(ANISO_STATUS_INVALID_ARGUMENT));
    }

    #[test]
    fn the_catalogue_repeats_the_registry_in_c_strings() {
        assert_eq!(aniso_model_count() as usize, ModelKind::ALL.len());
        for (index, kind) in ModelKind::ALL.into_iter().enumerate() {
            let mut info = std::mem::MaybeUninit::<AnisoModelInfo>::uninit();
            // SAFETY: a valid out-pointer.
            assert_eq!(unsafe { aniso_model_info(index as u32, info.as_mut_ptr()) }, 0);
            // SAFETY: written on success.
            let info = unsafe { info.assume_init() };
            // SAFETY: static NUL-terminated strings of the catalogue.
            let name = unsafe { CStr::from_ptr(info.name) }.to_str().unwrap();
            assert_eq!((info.kind, name), (model_value(kind), kind.name()));
            assert_eq!(info.parameter_count as usize, kind.info().parameters.len());
        }
    }
}
