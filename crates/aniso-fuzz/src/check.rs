//! What the harnesses assert about outputs: documented statuses, untouched slots, values.

use capi::soa::AnisoSoa3Mut;
use capi::status::*;

/// The statuses a call may return.
pub(crate) const DOCUMENTED: [AnisoStatus; 4] =
    [ANISO_STATUS_OK, ANISO_STATUS_NULL_POINTER, ANISO_STATUS_INVALID_PARAMETERS, ANISO_STATUS_INVALID_ARGUMENT];
/// A NaN bit pattern no computation produces: a slot still holding it was not written.
pub(crate) const UNWRITTEN: u32 = 0x7fc0_1234;

/// Three columns of `n` slots holding [`UNWRITTEN`].
pub(crate) fn unwritten3(n: usize) -> [Vec<u32>; 3] {
    [vec![UNWRITTEN; n], vec![UNWRITTEN; n], vec![UNWRITTEN; n]]
}

/// The C output for three columns of slots, written as floats.
pub(crate) fn slots_out(slots: &mut [Vec<u32>; 3]) -> AnisoSoa3Mut {
    let [x, y, z] = slots;
    AnisoSoa3Mut { x: x.as_mut_ptr() as *mut f32, y: y.as_mut_ptr() as *mut f32, z: z.as_mut_ptr() as *mut f32 }
}

pub(crate) fn bits(values: &[f32]) -> Vec<u32> {
    values.iter().map(|v| v.to_bits()).collect()
}

pub(crate) fn check_value(got: f32, want: f32) {
    assert!(got.is_finite() && got >= 0.0, "output {got} is not finite and >= 0");
    assert_eq!(got.to_bits(), want.to_bits(), "output {got} differs from the scalar reference {want}");
}
