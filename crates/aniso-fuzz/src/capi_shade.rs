//! The `capi_shade` harness.

use arbitrary::{Result, Unstructured};

use aniso::Material;
use aniso::glam::Vec3;
use capi::material::{AnisoMaterial, AnisoMaterialDesc, aniso_material_free, aniso_material_new, aniso_material_shade};
use capi::registry::{ANISO_MODEL_MICROFACET, ANISO_MODEL_OHIRA};
use capi::status::*;

use crate::check::{check_value, slots_out, unwritten3};
use crate::decode::{c_batch, c_specular, c_vec3, columns, point, specular};

/// `aniso_material_new` from raw coefficients and model kinds, then `aniso_material_shade`.
pub fn capi_shade(data: &[u8]) {
    let _ = capi_shade_inner(&mut Unstructured::new(data));
}

fn capi_shade_inner(u: &mut Unstructured<'_>) -> Result<()> {
    let [ambient, diffuse, specular_k]: [f32; 3] = u.arbitrary()?;
    let (colour, specular_colour): ([f32; 3], [f32; 3]) = (u.arbitrary()?, u.arbitrary()?);
    let kind = match u.int_in_range(0..=4u8)? {
        0 => u.arbitrary()?,
        1 | 2 => ANISO_MODEL_MICROFACET,
        _ => ANISO_MODEL_OHIRA,
    };
    let params: [f32; 3] = u.arbitrary()?;
    let desc = AnisoMaterialDesc {
        ambient,
        diffuse,
        specular: specular_k,
        colour: c_vec3(colour),
        specular_colour: c_vec3(specular_colour),
        model: c_specular(kind, params),
    };
    let untouched = std::ptr::NonNull::<AnisoMaterial>::dangling().as_ptr();
    let mut handle = untouched;
    // SAFETY: valid pointers to a descriptor and a handle slot.
    let status = unsafe { aniso_material_new(&desc, &mut handle) };
    let model = match kind {
        ANISO_MODEL_MICROFACET => Some(specular(false, params)),
        ANISO_MODEL_OHIRA => Some(specular(true, params)),
        _ => None,
    };
    let rust = model.map(|m| {
        m.and_then(|m| Material::new(ambient, diffuse, specular_k, Vec3::from(colour), Vec3::from(specular_colour), m))
    });
    let expected = match &rust {
        None => ANISO_STATUS_INVALID_ARGUMENT,
        Some(Err(_)) => ANISO_STATUS_INVALID_PARAMETERS,
        Some(Ok(_)) => ANISO_STATUS_OK,
    };
    assert_eq!(status, expected, "material_new");
    let Some(Ok(material)) = rust else {
        assert_eq!(handle, untouched, "the out-parameter is written only on success");
        return Ok(());
    };
    let n = u.int_in_range(0..=24usize)?;
    let columns = columns(u, n)?;
    let mut rgb = unwritten3(n);
    let out = slots_out(&mut rgb);
    let c_in = c_batch(&columns);
    // SAFETY: a live material and arrays of n floats.
    let shaded = unsafe { aniso_material_shade(handle, &c_in, n, &out) };
    // SAFETY: made above, freed once.
    unsafe { aniso_material_free(handle) };
    assert_eq!(shaded, ANISO_STATUS_OK);
    for i in 0..n {
        let [nn, t, l, v] = point(&columns, i);
        let want = material.shade(nn, t, l, v);
        for (channel, values) in rgb.iter().enumerate() {
            check_value(f32::from_bits(values[i]), want[channel]);
        }
    }
    Ok(())
}
