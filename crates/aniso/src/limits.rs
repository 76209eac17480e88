//! Every threshold that decides when an input is degenerate, and the exact power-of-two
//! prescale that lets any finite non-zero vector be evaluated. One place, shared by the
//! textbook forms and the lane kernels.

use glam::Vec3;

use crate::lanes::V3;

/// A vector is degenerate, with no direction, when it is zero or has a NaN or infinite
/// component. Any other vector, however long or short (subnormal included), has a direction:
/// it is first scaled by an exact power of two that brings its largest component into
/// `[1, 2)` ([`prescaled`]), and these bounds on the squared length of the scaled vector then
/// reject only zero and non-finite vectors.
pub(crate) const MIN_LENGTH_SQUARED: f32 = f32::MIN_POSITIVE;
/// See [`MIN_LENGTH_SQUARED`].
pub(crate) const MAX_LENGTH_SQUARED: f32 = f32::MAX;

/// A tangent whose component across the normal has a squared sine of its angle to the
/// normal at or below this is taken as parallel to the normal (angle below about 1e-5 rad).
pub const PARALLEL_SINE_SQUARED: f32 = 1e-10;

/// Smallest squared length of `L + E` (unit `L`, `E`) that still has a direction: below it
/// the light and the eye are opposite and no half vector exists (eq. 14).
pub const MIN_HALF_VECTOR_LENGTH_SQUARED: f32 = 1e-10;

/// Where `|W x M|^2` is at or below this (eq. 3), Ohira's `R` is taken as parallel to the
/// scratches and `V = W x N` is used instead (any `V` perpendicular to `R` is valid there).
pub const PARALLEL_MIRROR_SINE_SQUARED: f32 = 1e-10;

/// Squared lengths in `[2^-8, 2^8]` keep every product of the lane kernels in range as they
/// are; a vector outside it is prescaled. The rule is per vector and per lane, so the scalar
/// reference and every backend agree bit for bit; a chunk whose vectors are all in range (the
/// usual unit-length input) skips the prescale altogether.
pub(crate) const IN_RANGE_MIN: f32 = 1.0 / 256.0;
/// See [`IN_RANGE_MIN`].
pub(crate) const IN_RANGE_MAX: f32 = 256.0;

/// Whether a squared length belongs to a vector with a direction (NaN fails).
#[inline]
pub(crate) fn is_usable_length_squared(length_squared: f32) -> bool {
    (MIN_LENGTH_SQUARED..=MAX_LENGTH_SQUARED).contains(&length_squared)
}

/// `v` scaled by the exact power of two that brings its largest component into `[1, 2)`
/// ([`V3::prescaled`] at one lane).
#[inline]
pub(crate) fn prescaled(v: Vec3) -> Vec3 {
    let v = V3 { x: v.x, y: v.y, z: v.z }.prescaled();
    Vec3::new(v.x, v.y, v.z)
}
