//! The `capi_bsdf` harness.

use arbitrary::{Result, Unstructured};

use aniso::glam::Vec3;
use aniso::{ShadingBuf, Soa3Buf};
use capi::bsdf::*;
use capi::registry::{ANISO_MODEL_MICROFACET, ANISO_MODEL_OHIRA};
use capi::status::*;

use crate::check::{slots_out, unwritten3};
use crate::decode::{c_batch, c_specular, c_vec3, columns, floats, point, soa3, soa3_mut, specular};

/// `aniso_bsdf_new_conductor`, `_eval`, `_pdf` and `_sample` with arbitrary parameters, F0,
/// vectors and uniform numbers: the documented status, finite outputs `>= 0`, unit lights,
/// `pdf` equal to `aniso_bsdf_pdf`'s, zeros for failed samples, nothing written on failure.
pub fn capi_bsdf(data: &[u8]) {
    let _ = capi_bsdf_inner(&mut Unstructured::new(data));
}

fn capi_bsdf_inner(u: &mut Unstructured<'_>) -> Result<()> {
    let ohira: bool = u.arbitrary()?;
    let params: [f32; 3] = u.arbitrary()?;
    let f0: [f32; 3] = u.arbitrary()?;
    let c_model = c_specular(if ohira { ANISO_MODEL_OHIRA } else { ANISO_MODEL_MICROFACET }, params);
    let valid = specular(ohira, params).is_ok() && f0.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v));
    let sentinel = 0x10 as *mut AnisoBsdf;
    let mut handle = sentinel;
    // SAFETY: valid pointers.
    let status = unsafe { aniso_bsdf_new_conductor(&c_model, c_vec3(f0), &mut handle) };
    if !valid {
        assert_eq!(status, ANISO_STATUS_INVALID_PARAMETERS);
        assert_eq!(handle, sentinel, "the out-parameter is written only on success");
        return Ok(());
    }
    assert_eq!(status, ANISO_STATUS_OK);
    let n = u.int_in_range(0..=16usize)?;
    let columns = columns(u, n)?;
    let (u1, u2) = (floats(u, n)?, floats(u, n)?);
    let c_in = c_batch(&columns);
    let mut f = unwritten3(n);
    let f_out = slots_out(&mut f);
    let mut pdf = vec![0.0f32; n];
    let (mut fused, mut fused_pdf) = (Soa3Buf::zeros(n), vec![0.0f32; n]);
    let mut light = Soa3Buf::zeros(n);
    let mut weight = Soa3Buf::zeros(n);
    let mut drawn_pdf = vec![0.0f32; n];
    let s_in = AnisoSampleSoa {
        normal: soa3(&columns.normal),
        tangent: soa3(&columns.tangent),
        view: soa3(&columns.view),
        u1: u1.as_ptr(),
        u2: u2.as_ptr(),
    };
    let s_out =
        AnisoSampleOut { light: soa3_mut(&mut light), pdf: drawn_pdf.as_mut_ptr(), weight: soa3_mut(&mut weight) };
    // SAFETY: a live handle and arrays of n floats each.
    let statuses = unsafe {
        [
            aniso_bsdf_eval(handle, &c_in, n, &f_out),
            aniso_bsdf_pdf(handle, &c_in, n, pdf.as_mut_ptr()),
            aniso_bsdf_sample(handle, &s_in, n, &s_out),
            aniso_bsdf_eval_pdf(handle, &c_in, n, &soa3_mut(&mut fused), fused_pdf.as_mut_ptr()),
        ]
    };
    assert_eq!(statuses, [ANISO_STATUS_OK; 4]);
    for i in 0..n {
        let value = [0, 1, 2].map(|k| f32::from_bits(f[k][i]));
        // The fused call: the two calls' values, or 0 for both where the pdf was not finite.
        let (g, q) = (fused.get(i), fused_pdf[i]);
        assert!(q.to_bits() == pdf[i].to_bits(), "fused pdf {q} vs {}", pdf[i]);
        assert!(
            g.to_array().map(f32::to_bits) == value.map(f32::to_bits) || (g == Vec3::ZERO && q == 0.0),
            "fused f {g} vs {value:?}"
        );
        assert!(value.iter().all(|v| v.is_finite() && *v >= 0.0), "f = {value:?}");
        assert!(pdf[i].is_finite() && pdf[i] >= 0.0);
        let (l, w, p) = (light.get(i), weight.get(i), drawn_pdf[i]);
        assert!(l.is_finite() && w.is_finite() && p.is_finite() && p >= 0.0 && w.min_element() >= 0.0);
        if p == 0.0 {
            assert_eq!((l, w), (Vec3::ZERO, Vec3::ZERO), "a failed sample writes zeros");
        } else {
            assert!((l.length() - 1.0).abs() < 1e-5, "light {l} is not unit");
            // SAFETY: the live handle and one point.
            let again = unsafe { pdf_at(handle, &columns, i, l) };
            assert!((again - p).abs() <= 1e-5 * p, "pdf {again} vs sampled {p}");
        }
    }
    // SAFETY: made above, freed once.
    unsafe { aniso_bsdf_free(handle) };
    Ok(())
}

/// `aniso_bsdf_pdf` of point `i` of `columns` with the light `light`, as a batch of one.
///
/// # Safety
/// `handle` is a live BSDF.
unsafe fn pdf_at(handle: *const AnisoBsdf, columns: &ShadingBuf, i: usize, light: Vec3) -> f32 {
    let [normal, tangent, _, view] = point(columns, i);
    let one = |v: Vec3| std::iter::once(v).collect::<Soa3Buf>();
    let single = ShadingBuf { normal: one(normal), tangent: one(tangent), light: one(light), view: one(view) };
    let mut again = [0.0f32];
    // SAFETY: the caller's live handle and arrays of one float each.
    assert_eq!(unsafe { aniso_bsdf_pdf(handle, &c_batch(&single), 1, again.as_mut_ptr()) }, ANISO_STATUS_OK);
    again[0]
}
