//! The `capi_models` harness.

use arbitrary::{Result, Unstructured};

use capi::models::{AnisoMicrofacetParams, AnisoOhiraParams, aniso_microfacet_eval, aniso_ohira_eval};
use capi::soa::AnisoShadingSoa;
use capi::status::*;

use crate::check::{DOCUMENTED, UNWRITTEN, bits, check_value};
use crate::decode::{c_batch, columns, point, specular};

/// `aniso_microfacet_eval` and `aniso_ohira_eval`, with null, misaligned and aliased pointers.
pub fn capi_models(data: &[u8]) {
    let _ = capi_models_inner(&mut Unstructured::new(data));
}

fn capi_models_inner(u: &mut Unstructured<'_>) -> Result<()> {
    let ohira: bool = u.arbitrary()?;
    let params: [f32; 3] = u.arbitrary()?;
    let n = u.int_in_range(0..=40usize)?;
    let faults: u8 = u.arbitrary()?;
    let (null_component, alias_column) = (u.int_in_range(0..=11usize)?, u.int_in_range(0..=11usize)?);
    let mut columns = columns(u, n)?;
    let before: Vec<Vec<u32>> = columns.columns().iter().map(|c| bits(c)).collect();
    let mut c_in = c_batch(&columns);
    if faults & 8 != 0 {
        let soa = match null_component / 3 {
            0 => &mut c_in.normal,
            1 => &mut c_in.tangent,
            2 => &mut c_in.light,
            _ => &mut c_in.view,
        };
        match null_component % 3 {
            0 => soa.x = std::ptr::null(),
            1 => soa.y = std::ptr::null(),
            _ => soa.z = std::ptr::null(),
        }
    }
    let mut out = vec![UNWRITTEN; n + 1];
    let out_ptr: *mut f32 = if faults & 32 != 0 {
        columns.columns_mut()[alias_column].as_mut_ptr()
    } else if faults & 16 != 0 {
        // SAFETY: one byte into a buffer of n + 1 words still leaves n floats of room.
        unsafe { (out.as_mut_ptr() as *mut u8).add(1) as *mut f32 }
    } else {
        out.as_mut_ptr() as *mut f32
    };
    let out_ptr = if faults & 4 != 0 { std::ptr::null_mut() } else { out_ptr };
    let input: *const AnisoShadingSoa = if faults & 2 != 0 { std::ptr::null() } else { &c_in };
    let [a, b, c] = params;
    let (micro, oh) = (AnisoMicrofacetParams { a, b, c }, AnisoOhiraParams { p: a, q: b, r: c });
    // SAFETY: every non-null pointer refers to at least n floats (or the parameter structs).
    let status = unsafe {
        if ohira {
            aniso_ohira_eval(if faults & 1 != 0 { std::ptr::null() } else { &oh }, input, n, out_ptr)
        } else {
            aniso_microfacet_eval(if faults & 1 != 0 { std::ptr::null() } else { &micro }, input, n, out_ptr)
        }
    };
    let model = specular(ohira, params);
    let expected = if n == 0 {
        ANISO_STATUS_OK
    } else if faults & (1 | 2 | 4 | 8) != 0 {
        ANISO_STATUS_NULL_POINTER
    } else if faults & (16 | 32) != 0 {
        ANISO_STATUS_INVALID_ARGUMENT
    } else if model.is_err() {
        ANISO_STATUS_INVALID_PARAMETERS
    } else {
        ANISO_STATUS_OK
    };
    assert!(DOCUMENTED.contains(&status), "undocumented status {status}");
    assert_eq!(status, expected, "faults {faults:#x}, n {n}");
    assert!(columns.columns().iter().map(|c| bits(c)).eq(before.iter().cloned()), "inputs are never written");
    if status != ANISO_STATUS_OK || n == 0 {
        assert!(out.iter().all(|&w| w == UNWRITTEN), "nothing is written on failure");
        return Ok(());
    }
    let model = model.expect("checked");
    let got: Vec<f32> = out[..n].iter().map(|&w| f32::from_bits(w)).collect();
    for (i, &value) in got.iter().enumerate() {
        let [nn, t, l, v] = point(&columns, i);
        check_value(value, model.eval(nn, t, l, v));
    }
    assert_eq!(out[n], UNWRITTEN, "nothing past n is written");
    Ok(())
}
