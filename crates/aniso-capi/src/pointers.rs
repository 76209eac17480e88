//! Every check on what C hands over, and the only place slices are made from C pointers.

use std::mem::size_of;

use aniso_core::{ShadingBatch, Soa3};

use crate::soa::{AnisoShadingSoa, AnisoSoa3, AnisoSoa3Mut};
use crate::status::{ANISO_STATUS_INVALID_ARGUMENT, ANISO_STATUS_NULL_POINTER, AnisoStatus};

/// Reads `*ptr` after checking it is non-null and aligned.
///
/// # Safety
/// A non-null, aligned `ptr` must point to a readable `T` of any bit pattern.
pub(crate) unsafe fn read<T: Copy>(ptr: *const T) -> Result<T, AnisoStatus> {
    if ptr.is_null() {
        return Err(ANISO_STATUS_NULL_POINTER);
    }
    if !ptr.is_aligned() {
        return Err(ANISO_STATUS_INVALID_ARGUMENT);
    }
    // SAFETY: non-null and aligned, readable by the caller's contract.
    Ok(unsafe { ptr.read() })
}

/// The object behind an opaque handle; NULL is `NULL_POINTER`.
///
/// # Safety
/// A non-null `ptr` must point to a live `T` that nobody mutates for `'a`.
pub(crate) unsafe fn handle<'a, T>(ptr: *const T) -> Result<&'a T, AnisoStatus> {
    // SAFETY: non-null and live by the caller's contract; handles are never mutated.
    unsafe { ptr.as_ref() }.ok_or(ANISO_STATUS_NULL_POINTER)
}

/// Checks an output pointer is non-null and aligned, without writing.
pub(crate) fn writable<T>(ptr: *mut T) -> Result<*mut T, AnisoStatus> {
    if ptr.is_null() {
        Err(ANISO_STATUS_NULL_POINTER)
    } else if !ptr.is_aligned() {
        Err(ANISO_STATUS_INVALID_ARGUMENT)
    } else {
        Ok(ptr)
    }
}

/// The component pointers of a read-only SoA.
pub(crate) fn components(soa: &AnisoSoa3) -> [*const f32; 3] {
    [soa.x, soa.y, soa.z]
}

/// The component pointers of a writable SoA.
pub(crate) fn components_mut(soa: &AnisoSoa3Mut) -> [*mut f32; 3] {
    [soa.x, soa.y, soa.z]
}

/// `I` input and `O` output slices.
pub(crate) type Arrays<'a, const I: usize, const O: usize> = ([&'a [f32]; I], [&'a mut [f32]; O]);

/// Turns `I` input and `O` output float arrays of length `n` into slices, after checking, in
/// this order: nulls (`NULL_POINTER`); then the byte length, alignment, and overlap of any
/// output with any other array (`INVALID_ARGUMENT`).
///
/// # Safety
/// Each pointer that passes the checks must point to `n` floats, readable (inputs) or
/// writable (outputs), for `'a`, and not be written by anyone else meanwhile.
pub(crate) unsafe fn arrays<'a, const I: usize, const O: usize>(
    inputs: [*const f32; I],
    outputs: [*mut f32; O],
    n: usize,
) -> Result<Arrays<'a, I, O>, AnisoStatus> {
    if inputs.iter().any(|p| p.is_null()) || outputs.iter().any(|p| p.is_null()) {
        return Err(ANISO_STATUS_NULL_POINTER);
    }
    let bytes =
        n.checked_mul(size_of::<f32>()).filter(|&b| b <= isize::MAX as usize).ok_or(ANISO_STATUS_INVALID_ARGUMENT)?;
    if !inputs.iter().all(|p| p.is_aligned()) || !outputs.iter().all(|p| p.is_aligned()) {
        return Err(ANISO_STATUS_INVALID_ARGUMENT);
    }
    let range = |p: usize| (p, p.checked_add(bytes));
    let overlaps = |a: usize, b: usize| match (range(a), range(b)) {
        ((start_a, Some(end_a)), (start_b, Some(end_b))) => bytes > 0 && start_a < end_b && start_b < end_a,
        _ => true,
    };
    for (k, &out) in outputs.iter().enumerate() {
        let out = out as usize;
        if range(out).1.is_none()
            || inputs.iter().any(|&p| overlaps(out, p as usize))
            || outputs[k + 1..].iter().any(|&p| overlaps(out, p as usize))
        {
            return Err(ANISO_STATUS_INVALID_ARGUMENT);
        }
    }
    // SAFETY: non-null, aligned, `bytes` fits isize, valid for `n` floats by the caller's
    // contract; no output overlaps any other array, so the `&mut` slices alias nothing.
    let inputs = inputs.map(|p| unsafe { std::slice::from_raw_parts(p, n) });
    // SAFETY: as above.
    let outputs = outputs.map(|p| unsafe { std::slice::from_raw_parts_mut(p, n) });
    Ok((inputs, outputs))
}

/// A shading batch and its `O` output arrays; see [`arrays`].
///
/// # Safety
/// As for [`arrays`], for the twelve arrays of `*input` and the outputs; `input` must be NULL
/// or point to a readable `AnisoShadingSoa`.
pub(crate) unsafe fn shading_batch<'a, const O: usize>(
    input: *const AnisoShadingSoa,
    outputs: [*mut f32; O],
    n: usize,
) -> Result<(ShadingBatch<'a>, [&'a mut [f32]; O]), AnisoStatus> {
    // SAFETY: the caller's contract.
    let soa = unsafe { read(input)? };
    let pointers = [soa.normal, soa.tangent, soa.light, soa.view];
    let inputs: [*const f32; 12] = std::array::from_fn(|i| components(&pointers[i / 3])[i % 3]);
    // SAFETY: the caller's contract.
    let (slices, outputs) = unsafe { arrays(inputs, outputs, n)? };
    let soa3 = |i: usize| Soa3::new(slices[i], slices[i + 1], slices[i + 2]);
    Ok((ShadingBatch { normal: soa3(0), tangent: soa3(3), light: soa3(6), view: soa3(9) }, outputs))
}

/// Hands a new handle's object to C through `out` (checked non-null and aligned): boxed and
/// written only here, on success; [`release`] frees it.
pub(crate) fn publish<T>(out: *mut *mut T, value: T) -> Result<(), AnisoStatus> {
    writable(out)?;
    crate::models::write_one(out, Box::into_raw(Box::new(value)))
}

/// Frees a handle made by [`publish`]; NULL is ignored.
///
/// # Safety
/// `handle` must be NULL or from [`publish`] with the same `T`, not yet freed, and not in use.
pub(crate) unsafe fn release<T>(handle: *mut T) {
    if !handle.is_null() {
        // SAFETY: made by `Box::into_raw` in `publish`, freed once by the caller's contract.
        drop(unsafe { Box::from_raw(handle) });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_nulls_alignment_overlap_and_overflow() {
        let data = [0.0f32; 8];
        let mut out = [0.0f32; 8];
        let p = data.as_ptr();
        let o = out.as_mut_ptr();
        // SAFETY: every pointer below is valid for the lengths given, or rejected before use.
        unsafe {
            assert!(arrays([p], [o], 8).is_ok());
            assert_eq!(arrays([std::ptr::null()], [o], 8).unwrap_err(), ANISO_STATUS_NULL_POINTER);
            assert_eq!(arrays([p], [std::ptr::null_mut()], 8).unwrap_err(), ANISO_STATUS_NULL_POINTER);
            let misaligned = (p as *const u8).add(1) as *const f32;
            assert_eq!(arrays([misaligned], [o], 4).unwrap_err(), ANISO_STATUS_INVALID_ARGUMENT);
            assert_eq!(arrays([o as *const f32], [o.add(2)], 4).unwrap_err(), ANISO_STATUS_INVALID_ARGUMENT);
            assert_eq!(arrays::<0, 2>([], [o, o], 1).unwrap_err(), ANISO_STATUS_INVALID_ARGUMENT);
            assert!(arrays([o as *const f32], [o.add(4)], 4).is_ok(), "adjacent arrays do not overlap");
            assert_eq!(arrays([p], [o], usize::MAX / 2).unwrap_err(), ANISO_STATUS_INVALID_ARGUMENT);
        }
    }
}
