//! The BSDF over structure-of-arrays batches. Every length is checked before anything is
//! written; the points run one after another at the scalar level.

use super::Bsdf;
use crate::error::BatchError;
use crate::soa::{ShadingBatch, Soa3, Soa3Mut, check_length};

/// The inputs of a batch of samples: normal, tangent, view, and two uniform numbers in
/// `[0, 1)` per point.
#[derive(Debug, Clone, Copy)]
pub struct SampleBatch<'a> {
    /// Surface normals.
    pub normal: Soa3<'a>,
    /// Brush tangents.
    pub tangent: Soa3<'a>,
    /// Directions to the eye `E`.
    pub view: Soa3<'a>,
    /// First uniform numbers.
    pub u1: &'a [f32],
    /// Second uniform numbers.
    pub u2: &'a [f32],
}

/// The outputs of a batch of samples. A failed sample writes `light = 0`, `pdf = 0`,
/// `weight = 0`.
#[derive(Debug)]
pub struct SampleOut<'a> {
    /// Unit directions to the light.
    pub light: Soa3Mut<'a>,
    /// Solid-angle densities.
    pub pdf: &'a mut [f32],
    /// `f |n.L| / pdf`, RGB.
    pub weight: Soa3Mut<'a>,
}

impl SampleBatch<'_> {
    /// The batch length, after checking every slice against `normal.x`.
    pub fn checked_len(&self) -> Result<usize, BatchError> {
        let n = self.normal.x.len();
        self.normal.check(["normal.x", "normal.y", "normal.z"], n)?;
        self.tangent.check(["tangent.x", "tangent.y", "tangent.z"], n)?;
        self.view.check(["view.x", "view.y", "view.z"], n)?;
        check_length("u1", self.u1.len(), n)?;
        check_length("u2", self.u2.len(), n)?;
        Ok(n)
    }
}

impl Bsdf {
    /// `out[i] = f(L_i, E_i)`, RGB (`out.x` red).
    pub fn eval_batch(&self, input: &ShadingBatch<'_>, mut out: Soa3Mut<'_>) -> Result<(), BatchError> {
        let n = input.checked_len()?;
        out.check(["out.r", "out.g", "out.b"], n)?;
        crate::simd::clear_upper_state();
        for i in 0..n {
            let value = self.eval(input.normal.get(i), input.tangent.get(i), input.light.get(i), input.view.get(i));
            out.set(i, value);
        }
        Ok(())
    }

    /// `out[i] = pdf(L_i | E_i)`.
    pub fn pdf_batch(&self, input: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), BatchError> {
        let n = input.checked_len()?;
        check_length("pdf", out.len(), n)?;
        crate::simd::clear_upper_state();
        for (i, slot) in out.iter_mut().enumerate() {
            *slot = self.pdf(input.normal.get(i), input.tangent.get(i), input.light.get(i), input.view.get(i));
        }
        Ok(())
    }

    /// One sample per point.
    pub fn sample_batch(&self, input: &SampleBatch<'_>, out: SampleOut<'_>) -> Result<(), BatchError> {
        let n = input.checked_len()?;
        let SampleOut { mut light, pdf, mut weight } = out;
        light.check(["light.x", "light.y", "light.z"], n)?;
        check_length("pdf", pdf.len(), n)?;
        weight.check(["weight.r", "weight.g", "weight.b"], n)?;
        crate::simd::clear_upper_state();
        for (i, slot) in pdf.iter_mut().enumerate() {
            let drawn =
                self.sample(input.normal.get(i), input.tangent.get(i), input.view.get(i), input.u1[i], input.u2[i]);
            let (l, p, w) = drawn.map_or(Default::default(), |s| (s.light, s.pdf, s.weight));
            light.set(i, l);
            *slot = p;
            weight.set(i, w);
        }
        Ok(())
    }
}
