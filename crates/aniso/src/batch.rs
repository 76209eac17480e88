//! The batch functions: every model and the colour equation over SoA batches at a SIMD
//! level (the dispatched one by default).
//!
//! Every batch function checks all slice lengths first and writes nothing when they differ.

use crate::error::BatchError;
use crate::point::Kernel;
use crate::simd::{self, Level};
use crate::soa::{ShadingBatch, Soa3, Soa3Mut, check_length};
use crate::tangent::{Brush, TangentField, UnitTangentKernel};
use crate::{Material, Microfacet, Ohira};

/// Checks the lengths, then runs a one-output kernel at `level`.
fn eval_checked<F: Kernel<1>>(
    kernel: &F,
    level: Level,
    input: &ShadingBatch<'_>,
    out: &mut [f32],
) -> Result<(), BatchError> {
    let n = input.checked_len()?;
    check_length("out", out.len(), n)?;
    simd::run(level, kernel, input, [out])
}

impl Microfacet {
    /// `out[i] = self.eval(...)` of point `i`, at the dispatched SIMD level
    /// ([`simd::active_level`]).
    pub fn eval_batch(&self, input: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), BatchError> {
        self.eval_batch_at(simd::active_level()?, input, out)
    }

    /// [`Self::eval_batch`] at a chosen level; an unsupported level is an error.
    pub fn eval_batch_at(&self, level: Level, input: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), BatchError> {
        eval_checked(self, level, input, out)
    }
}

impl Ohira {
    /// `out[i] = self.eval(...)` of point `i`, at the dispatched SIMD level.
    pub fn eval_batch(&self, input: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), BatchError> {
        self.eval_batch_at(simd::active_level()?, input, out)
    }

    /// [`Self::eval_batch`] at a chosen level; an unsupported level is an error.
    pub fn eval_batch_at(&self, level: Level, input: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), BatchError> {
        eval_checked(self, level, input, out)
    }
}

impl crate::Specular {
    /// `out[i] = self.eval(...)` of point `i`, at the dispatched SIMD level.
    pub fn eval_batch(&self, input: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), BatchError> {
        self.eval_batch_at(simd::active_level()?, input, out)
    }

    /// [`Self::eval_batch`] at a chosen level; an unsupported level is an error.
    pub fn eval_batch_at(&self, level: Level, input: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), BatchError> {
        eval_checked(self, level, input, out)
    }
}

impl Material {
    /// Eq. 7 of every point into linear RGB (`out.x` red, `out.y` green, `out.z` blue), at
    /// the dispatched SIMD level.
    pub fn shade_batch(&self, input: &ShadingBatch<'_>, out: Soa3Mut<'_>) -> Result<(), BatchError> {
        self.shade_batch_at(simd::active_level()?, input, out)
    }

    /// [`Self::shade_batch`] at a chosen level; an unsupported level is an error.
    pub fn shade_batch_at(&self, level: Level, input: &ShadingBatch<'_>, out: Soa3Mut<'_>) -> Result<(), BatchError> {
        let n = input.checked_len()?;
        out.check(["out.r", "out.g", "out.b"], n)?;
        simd::run(level, self, input, [out.x, out.y, out.z])
    }
}

/// The length of a tangent-field batch, after checking every column against `position.x`.
fn checked_field_len(position: Soa3<'_>, normal: Soa3<'_>, out: &Soa3Mut<'_>) -> Result<usize, BatchError> {
    let n = position.x.len();
    position.check(["position.x", "position.y", "position.z"], n)?;
    normal.check(["normal.x", "normal.y", "normal.z"], n)?;
    out.check(["out.x", "out.y", "out.z"], n)?;
    Ok(n)
}

/// The tangents of `field` at each position (with its normal), into `out`.
pub fn tangents_batch<F: TangentField + ?Sized>(
    field: &F,
    position: Soa3<'_>,
    normal: Soa3<'_>,
    mut out: Soa3Mut<'_>,
) -> Result<(), BatchError> {
    let n = checked_field_len(position, normal, &out)?;
    for i in 0..n {
        out.set(i, field.tangent(position.get(i), normal.get(i)));
    }
    Ok(())
}

/// The unit tangents of `field` at each position, projected into the tangent plane of its
/// normal (`Frame::new(normal, field.tangent(position, normal)).u`, and zero where that frame
/// does not exist), into `out`, at [`simd::active_level`].
pub fn unit_tangents_batch(
    field: &Brush,
    position: Soa3<'_>,
    normal: Soa3<'_>,
    out: Soa3Mut<'_>,
) -> Result<(), BatchError> {
    unit_tangents_batch_at(simd::active_level()?, field, position, normal, out)
}

/// [`unit_tangents_batch`] at a chosen level. Levels agree with the scalar one, and it with
/// `Frame::new`, within the `1/sqrt` estimate's error (about 1e-6).
pub fn unit_tangents_batch_at(
    level: Level,
    field: &Brush,
    position: Soa3<'_>,
    normal: Soa3<'_>,
    out: Soa3Mut<'_>,
) -> Result<(), BatchError> {
    checked_field_len(position, normal, &out)?;
    let driven = ShadingBatch { normal, tangent: position, light: position, view: position };
    simd::run(level, &UnitTangentKernel(field), &driven, [out.x, out.y, out.z])
}
