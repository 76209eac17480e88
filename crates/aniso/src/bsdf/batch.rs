//! The BSDF over structure-of-arrays batches, at every SIMD level (the lane form of
//! `super::kernels`). Every length is checked before anything is written.

use super::Bsdf;
use super::kernels::{EvalKernel, EvalPdfKernel, PdfKernel, SampleKernel, Shape};
use crate::error::BatchError;
use crate::reflection::compensation::Compensation;
use crate::reflection::{FresnelLanes, Reflection, Visit};
use crate::simd::{self, Level};
use crate::soa::{ShadingBatch, Soa3, Soa3Mut, check_length};

/// A batch of one kernel over the reflection a BSDF holds: `simd::run` at `level` with the
/// kernel made for the reflection's type.
struct Run<'a, 'b, const K: usize> {
    level: Level,
    input: &'a ShadingBatch<'b>,
    out: [&'a mut [f32]; K],
    fresnel: &'a FresnelLanes,
    compensation: Option<&'a Compensation>,
}

/// A [`Visit`] for each kernel: the reflection's type picks the monomorphized kernel.
macro_rules! kernel_runs {
    ($($visitor:ident: $kernel:ident, $outputs:literal;)*) => {$(
        struct $visitor<'a, 'b>(Run<'a, 'b, $outputs>);

        impl Visit for $visitor<'_, '_> {
            type Output = Result<(), BatchError>;

            fn visit<R: Reflection>(self, reflection: &R) -> Self::Output {
                let Run { level, input, out, fresnel, compensation } = self.0;
                simd::run(level, &$kernel(Shape { reflection, fresnel, compensation }), input, out)
            }
        }
    )*};
}

kernel_runs! {
    EvalRun: EvalKernel, 3;
    PdfRun: PdfKernel, 1;
    EvalPdfRun: EvalPdfKernel, 4;
    SampleRun: SampleKernel, 7;
}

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
    /// `out[i] = f(L_i, E_i)`, RGB (`out.x` red), at [`simd::active_level`].
    pub fn eval_batch(&self, input: &ShadingBatch<'_>, out: Soa3Mut<'_>) -> Result<(), BatchError> {
        self.eval_batch_at(simd::active_level()?, input, out)
    }

    /// [`Self::eval_batch`] at a chosen level; an unsupported level is an error.
    pub fn eval_batch_at(&self, level: Level, input: &ShadingBatch<'_>, out: Soa3Mut<'_>) -> Result<(), BatchError> {
        let n = input.checked_len()?;
        out.check(["out.r", "out.g", "out.b"], n)?;
        self.reflector.visit(EvalRun(self.run(level, input, [out.x, out.y, out.z])))
    }

    /// `out[i] = pdf(L_i | E_i)`, at [`simd::active_level`].
    pub fn pdf_batch(&self, input: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), BatchError> {
        self.pdf_batch_at(simd::active_level()?, input, out)
    }

    /// [`Self::pdf_batch`] at a chosen level.
    pub fn pdf_batch_at(&self, level: Level, input: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), BatchError> {
        let n = input.checked_len()?;
        check_length("pdf", out.len(), n)?;
        self.reflector.visit(PdfRun(self.run(level, input, [out])))
    }

    /// [`Self::eval_batch`] and [`Self::pdf_batch`] in one pass (what a path tracer's light
    /// samples need), at [`simd::active_level`]: the same values, except that where a `pdf`
    /// is not finite, `f` is 0 too.
    pub fn eval_pdf_batch(&self, input: &ShadingBatch<'_>, f: Soa3Mut<'_>, pdf: &mut [f32]) -> Result<(), BatchError> {
        self.eval_pdf_batch_at(simd::active_level()?, input, f, pdf)
    }

    /// [`Self::eval_pdf_batch`] at a chosen level.
    pub fn eval_pdf_batch_at(
        &self,
        level: Level,
        input: &ShadingBatch<'_>,
        f: Soa3Mut<'_>,
        pdf: &mut [f32],
    ) -> Result<(), BatchError> {
        let n = input.checked_len()?;
        f.check(["f.r", "f.g", "f.b"], n)?;
        check_length("pdf", pdf.len(), n)?;
        self.reflector.visit(EvalPdfRun(self.run(level, input, [f.x, f.y, f.z, pdf])))
    }

    /// One sample per point, at [`simd::active_level`].
    pub fn sample_batch(&self, input: &SampleBatch<'_>, out: SampleOut<'_>) -> Result<(), BatchError> {
        self.sample_batch_at(simd::active_level()?, input, out)
    }

    /// [`Self::sample_batch`] at a chosen level.
    pub fn sample_batch_at(&self, level: Level, input: &SampleBatch<'_>, out: SampleOut<'_>) -> Result<(), BatchError> {
        let n = input.checked_len()?;
        let SampleOut { light, pdf, weight } = out;
        light.check(["light.x", "light.y", "light.z"], n)?;
        check_length("pdf", pdf.len(), n)?;
        weight.check(["weight.r", "weight.g", "weight.b"], n)?;
        // The driver's light slot carries the uniform numbers (see `SampleKernel`).
        let driven = ShadingBatch {
            normal: input.normal,
            tangent: input.tangent,
            light: Soa3::new(input.u1, input.u2, input.u1),
            view: input.view,
        };
        let out = [light.x, light.y, light.z, pdf, weight.x, weight.y, weight.z];
        self.reflector.visit(SampleRun(self.run(level, &driven, out)))
    }

    /// The batch of `input` into `out` at `level`, with this BSDF's Fresnel term.
    fn run<'a, 'b, const K: usize>(
        &'a self,
        level: Level,
        input: &'a ShadingBatch<'b>,
        out: [&'a mut [f32]; K],
    ) -> Run<'a, 'b, K> {
        Run { level, input, out, fresnel: &self.fresnel_lanes, compensation: self.compensation.as_ref() }
    }
}
