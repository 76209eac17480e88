//! The `capi_registry` harness.

use std::mem::MaybeUninit;

use arbitrary::{Result, Unstructured};

use aniso::bsdf::{Fresnel, FresnelKind};
use aniso::glam::Vec3;
use aniso::{Bsdf, ModelKind, Soa3Buf, Soa3Mut, Specular};
use capi::bsdf::{AnisoBsdf, aniso_bsdf_eval, aniso_bsdf_free, aniso_bsdf_new};
use capi::fresnel::{
    ANISO_FRESNEL_CONDUCTOR, ANISO_FRESNEL_F82_TINT, ANISO_FRESNEL_SCHLICK, ANISO_MAX_FRESNEL_PARAMETERS,
    AnisoFresnelDesc,
};
use capi::registry::*;
use capi::soa::AnisoVec3;
use capi::status::*;

use crate::check::{UNWRITTEN, bits, check_value, slots_out, unwritten3};
use crate::decode::{c_batch, c_vec3, columns, point};

/// The statuses the registry's calls may return.
const STATUSES: [AnisoStatus; 5] = [
    ANISO_STATUS_OK,
    ANISO_STATUS_NULL_POINTER,
    ANISO_STATUS_INVALID_PARAMETERS,
    ANISO_STATUS_INVALID_ARGUMENT,
    ANISO_STATUS_NO_SUCH_FORM,
];

/// `aniso_model_eval`, `aniso_model_eval_one` and `aniso_bsdf_new` with an arbitrary model
/// descriptor (a listed kind or any `u32`, 0 to 9 parameters, any floats) and Fresnel
/// descriptor, and NULL pointers: the documented status (computed here from the core's
/// registry), nothing written on failure, and on success finite values `>= 0` equal bit for
/// bit to the core's.
pub fn capi_registry(data: &[u8]) {
    let _ = capi_registry_inner(&mut Unstructured::new(data));
}

/// The core's model of a C value, from the header's constants (not the library's mapping).
fn core_kind(value: AnisoModel) -> Option<ModelKind> {
    match value {
        ANISO_MODEL_TAKAGI => Some(ModelKind::Takagi),
        ANISO_MODEL_OHIRA => Some(ModelKind::Ohira),
        ANISO_MODEL_GGX => Some(ModelKind::Ggx),
        _ => None,
    }
}

/// A model kind: one `aniso_model_info` lists (checked against the core's registry), or any
/// value.
fn kind(u: &mut Unstructured<'_>) -> Result<AnisoModel> {
    if !u.arbitrary::<bool>()? {
        return u.arbitrary();
    }
    let count = aniso_model_count();
    assert_eq!(count as usize, ModelKind::ALL.len());
    let index = u.int_in_range(0..=count)?;
    let mut info = MaybeUninit::<AnisoModelInfo>::uninit();
    // SAFETY: a valid out-pointer.
    let status = unsafe { aniso_model_info(index, info.as_mut_ptr()) };
    if index == count {
        assert_eq!(status, ANISO_STATUS_INVALID_ARGUMENT, "index {index} is out of range");
        return u.arbitrary();
    }
    assert_eq!(status, ANISO_STATUS_OK);
    // SAFETY: written on success.
    let info = unsafe { info.assume_init() };
    // SAFETY: the listing's static NUL-terminated name.
    let name = unsafe { std::ffi::CStr::from_ptr(info.name) }.to_str().expect("UTF-8 names");
    let listed = core_kind(info.kind).expect("every listed kind is known");
    assert_eq!(ModelKind::from_name(name), Some(listed), "the listing's name {name} and kind agree");
    assert_eq!(info.parameter_count as usize, listed.info().parameters.len());
    Ok(info.kind)
}

/// A float that is in `[0, 1]` half of the time, any bit pattern otherwise.
fn unit_or_any(u: &mut Unstructured<'_>) -> Result<f32> {
    if u.arbitrary()? { Ok(f32::from(u.arbitrary::<u8>()?) / 255.0) } else { u.arbitrary() }
}

fn capi_registry_inner(u: &mut Unstructured<'_>) -> Result<()> {
    let kind = kind(u)?;
    let parameter_count = u.int_in_range(0..=ANISO_MAX_PARAMETERS + 1)?;
    let parameters: [f32; ANISO_MAX_PARAMETERS as usize] = u.arbitrary()?;
    let desc = AnisoModelDesc { kind, parameter_count, parameters };
    let faults: u8 = u.arbitrary()?;
    let n = u.int_in_range(0..=16usize)?;
    let columns = columns(u, n)?;
    let one_point: [AnisoVec3; 4] = if n > 0 {
        point(&columns, 0).map(|v| c_vec3(v.to_array()))
    } else {
        [u.arbitrary()?, u.arbitrary()?, u.arbitrary()?, u.arbitrary()?].map(c_vec3)
    };

    // The model's status from the core: the kind, then the count, then the parameters.
    let model: std::result::Result<Specular, AnisoStatus> = match core_kind(kind) {
        None => Err(ANISO_STATUS_INVALID_ARGUMENT),
        Some(k) if parameter_count as usize != k.info().parameters.len() => Err(ANISO_STATUS_INVALID_ARGUMENT),
        Some(k) => {
            k.with_parameters(&parameters[..parameter_count as usize]).map_err(|_| ANISO_STATUS_INVALID_PARAMETERS)
        }
    };
    let local = model.and_then(|m| if m.kind().has_local_shading() { Ok(m) } else { Err(ANISO_STATUS_NO_SUCH_FORM) });
    let desc_ptr: *const AnisoModelDesc = if faults & 1 != 0 { std::ptr::null() } else { &desc };

    // The batch.
    let before: Vec<Vec<u32>> = columns.columns().iter().map(|c| bits(c)).collect();
    let c_in = c_batch(&columns);
    let mut out = vec![UNWRITTEN; n + 1];
    let out_ptr = if faults & 2 != 0 { std::ptr::null_mut() } else { out.as_mut_ptr() as *mut f32 };
    // SAFETY: every non-null pointer refers to the descriptor, the batch or n + 1 floats.
    let status = unsafe { aniso_model_eval(desc_ptr, &c_in, n, out_ptr) };
    let expected = if n == 0 {
        ANISO_STATUS_OK
    } else if faults & 3 != 0 {
        ANISO_STATUS_NULL_POINTER
    } else {
        local.err().unwrap_or(ANISO_STATUS_OK)
    };
    assert!(STATUSES.contains(&status), "undocumented status {status}");
    assert_eq!(status, expected, "aniso_model_eval of {desc:?}, faults {faults:#x}, n {n}");
    assert!(columns.columns().iter().map(|c| bits(c)).eq(before.iter().cloned()), "inputs are never written");
    if status == ANISO_STATUS_OK && n > 0 {
        let model = local.expect("checked");
        for (i, &slot) in out[..n].iter().enumerate() {
            let [nn, t, l, v] = point(&columns, i);
            check_value(f32::from_bits(slot), model.eval(nn, t, l, v));
        }
    } else {
        assert!(out[..n].iter().all(|&w| w == UNWRITTEN), "nothing is written on failure");
    }
    assert_eq!(out[n], UNWRITTEN, "nothing past n is written");

    // One point.
    let mut one = UNWRITTEN;
    let one_ptr = if faults & 4 != 0 { std::ptr::null_mut() } else { &mut one as *mut u32 as *mut f32 };
    let [nn, t, l, v] = one_point;
    // SAFETY: every non-null pointer refers to the descriptor or one float.
    let status = unsafe { aniso_model_eval_one(desc_ptr, nn, t, l, v, one_ptr) };
    let expected = if faults & 5 != 0 { ANISO_STATUS_NULL_POINTER } else { local.err().unwrap_or(ANISO_STATUS_OK) };
    assert!(STATUSES.contains(&status), "undocumented status {status}");
    assert_eq!(status, expected, "aniso_model_eval_one of {desc:?}, faults {faults:#x}");
    if status == ANISO_STATUS_OK {
        let vectors = one_point.map(|p| Vec3::new(p.x, p.y, p.z));
        check_value(f32::from_bits(one), local.expect("checked").eval(vectors[0], vectors[1], vectors[2], vectors[3]));
    } else {
        assert_eq!(one, UNWRITTEN, "nothing is written on failure");
    }

    // A BSDF of the model with an arbitrary Fresnel descriptor.
    let known = [ANISO_FRESNEL_SCHLICK, ANISO_FRESNEL_CONDUCTOR, ANISO_FRESNEL_F82_TINT];
    let fresnel_kind = if u.arbitrary()? { *u.choose(&known)? } else { u.arbitrary()? };
    // The kind as the header documents it: its parameter count, and the core's kind.
    let documented = match fresnel_kind {
        ANISO_FRESNEL_SCHLICK => Some((3, FresnelKind::Schlick)),
        ANISO_FRESNEL_CONDUCTOR => Some((6, FresnelKind::Conductor)),
        ANISO_FRESNEL_F82_TINT => Some((6, FresnelKind::F82Tint)),
        _ => None,
    };
    let fresnel_count = match documented {
        Some((count, _)) if u.arbitrary()? => count,
        _ => u.int_in_range(0..=ANISO_MAX_FRESNEL_PARAMETERS + 1)?,
    };
    let mut fresnel_parameters = [0.0f32; ANISO_MAX_FRESNEL_PARAMETERS as usize];
    for value in &mut fresnel_parameters {
        *value = unit_or_any(u)?;
    }
    let fresnel =
        AnisoFresnelDesc { kind: fresnel_kind, parameter_count: fresnel_count, parameters: fresnel_parameters };
    let fresnel_term = documented.filter(|&(count, _)| count == fresnel_count).map(|(count, kind)| {
        Fresnel::with_parameters(kind, &fresnel_parameters[..count as usize])
            .map_err(|_| ANISO_STATUS_INVALID_PARAMETERS)
    });
    let fresnel_ptr: *const AnisoFresnelDesc = if faults & 8 != 0 { std::ptr::null() } else { &fresnel };
    let sentinel = 0x10 as *mut AnisoBsdf;
    let mut handle = sentinel;
    let handle_ptr: *mut *mut AnisoBsdf = if faults & 16 != 0 { std::ptr::null_mut() } else { &mut handle };
    // SAFETY: every non-null pointer refers to a descriptor or the handle.
    let status = unsafe { aniso_bsdf_new(desc_ptr, fresnel_ptr, handle_ptr) };
    // NULL pointers, then both kinds and counts, then both parameters.
    let expected = if faults & (1 | 8 | 16) != 0 {
        Err(ANISO_STATUS_NULL_POINTER)
    } else if model == Err(ANISO_STATUS_INVALID_ARGUMENT) || fresnel_term.is_none() {
        Err(ANISO_STATUS_INVALID_ARGUMENT)
    } else {
        model.and_then(|m| Ok((m, fresnel_term.expect("checked")?)))
    };
    assert!(STATUSES.contains(&status), "undocumented status {status}");
    assert_eq!(status, expected.err().unwrap_or(ANISO_STATUS_OK), "aniso_bsdf_new of {desc:?}, {fresnel:?}");
    let Ok((model, fresnel_term)) = expected else {
        assert_eq!(handle, sentinel, "the out-parameter is written only on success");
        return Ok(());
    };
    assert!(!handle.is_null() && handle != sentinel);
    // Its values: the core's BSDF of the same model and Fresnel term, bit for bit.
    let mut f = unwritten3(n);
    let f_out = slots_out(&mut f);
    // SAFETY: a live handle and arrays of n floats each.
    let status = unsafe { aniso_bsdf_eval(handle, &c_in, n, &f_out) };
    // SAFETY: made above, freed once.
    unsafe { aniso_bsdf_free(handle) };
    assert_eq!(status, ANISO_STATUS_OK);
    let mut want = Soa3Buf::zeros(n);
    let Soa3Buf { x, y, z } = &mut want;
    Bsdf::with_fresnel(model, fresnel_term).eval_batch(&columns.batch(), Soa3Mut::new(x, y, z)).expect("equal lengths");
    for (k, channel) in f.iter().enumerate() {
        for (i, &slot) in channel.iter().enumerate() {
            check_value(f32::from_bits(slot), want.get(i).to_array()[k]);
        }
    }
    Ok(())
}
