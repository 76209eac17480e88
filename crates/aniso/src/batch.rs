//! Structure-of-arrays batches: what renderers hand over per tile.
//!
//! Every batch function checks all slice lengths first and writes nothing when they differ.
//! Slices may have any alignment and any length.

use glam::Vec3;

use crate::error::BatchError;
use crate::simd::{self, Level};
use crate::tangent::TangentField;
use crate::{Material, Microfacet, Ohira};

/// Three slices holding the `x`, `y` and `z` components of a run of vectors.
#[derive(Debug, Clone, Copy)]
pub struct Soa3<'a> {
    /// The `x` components.
    pub x: &'a [f32],
    /// The `y` components.
    pub y: &'a [f32],
    /// The `z` components.
    pub z: &'a [f32],
}

impl<'a> Soa3<'a> {
    /// Borrows three component slices.
    pub fn new(x: &'a [f32], y: &'a [f32], z: &'a [f32]) -> Self {
        Self { x, y, z }
    }

    /// The vector at `index`.
    #[inline]
    pub fn get(&self, index: usize) -> Vec3 {
        Vec3::new(self.x[index], self.y[index], self.z[index])
    }

    fn check(&self, names: [&'static str; 3], expected: usize) -> Result<(), BatchError> {
        for (name, slice) in names.into_iter().zip([self.x, self.y, self.z]) {
            check_length(name, slice.len(), expected)?;
        }
        Ok(())
    }
}

/// Mutable `x`, `y`, `z` (or `r`, `g`, `b`) output slices.
#[derive(Debug)]
pub struct Soa3Mut<'a> {
    /// The `x` (red) components.
    pub x: &'a mut [f32],
    /// The `y` (green) components.
    pub y: &'a mut [f32],
    /// The `z` (blue) components.
    pub z: &'a mut [f32],
}

impl<'a> Soa3Mut<'a> {
    /// Borrows three mutable component slices.
    pub fn new(x: &'a mut [f32], y: &'a mut [f32], z: &'a mut [f32]) -> Self {
        Self { x, y, z }
    }

    /// Stores `value` at `index`.
    #[inline]
    pub fn set(&mut self, index: usize, value: Vec3) {
        self.x[index] = value.x;
        self.y[index] = value.y;
        self.z[index] = value.z;
    }

    fn check(&self, names: [&'static str; 3], expected: usize) -> Result<(), BatchError> {
        for (name, length) in names.into_iter().zip([self.x.len(), self.y.len(), self.z.len()]) {
            check_length(name, length, expected)?;
        }
        Ok(())
    }
}

fn check_length(name: &'static str, found: usize, expected: usize) -> Result<(), BatchError> {
    if found == expected { Ok(()) } else { Err(BatchError::LengthMismatch { name, expected, found }) }
}

/// The inputs of a batch of shading points: normal, brush tangent, direction to the light
/// and direction to the eye, none of them needing unit length.
#[derive(Debug, Clone, Copy)]
pub struct ShadingBatch<'a> {
    /// Surface normals `N`.
    pub normal: Soa3<'a>,
    /// Brush tangents (projected into the tangent plane by the models).
    pub tangent: Soa3<'a>,
    /// Directions to the light `L`.
    pub light: Soa3<'a>,
    /// Directions to the eye `E`.
    pub view: Soa3<'a>,
}

impl ShadingBatch<'_> {
    /// The batch length: that of `normal.x`, after checking every other slice against it.
    pub fn checked_len(&self) -> Result<usize, BatchError> {
        let n = self.normal.x.len();
        self.normal.check(["normal.x", "normal.y", "normal.z"], n)?;
        self.tangent.check(["tangent.x", "tangent.y", "tangent.z"], n)?;
        self.light.check(["light.x", "light.y", "light.z"], n)?;
        self.view.check(["view.x", "view.y", "view.z"], n)?;
        Ok(n)
    }
}

/// Checks the lengths, then runs a one-output kernel at `level`.
fn eval_checked<F: simd::Kernel<1>>(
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

/// The tangents of `field` at each position (with its normal), into `out`.
pub fn tangents_batch<F: TangentField + ?Sized>(
    field: &F,
    position: Soa3<'_>,
    normal: Soa3<'_>,
    mut out: Soa3Mut<'_>,
) -> Result<(), BatchError> {
    let n = position.x.len();
    position.check(["position.x", "position.y", "position.z"], n)?;
    normal.check(["normal.x", "normal.y", "normal.z"], n)?;
    out.check(["out.x", "out.y", "out.z"], n)?;
    for i in 0..n {
        out.set(i, field.tangent(position.get(i), normal.get(i)));
    }
    Ok(())
}
