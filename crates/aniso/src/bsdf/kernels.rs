//! The BSDF's batch kernels, written once over any [`Reflection`] and run by the batch
//! functions at every SIMD level (the scalar level is this code at one lane). `f` and `pdf` in
//! `f32` lanes, within [`super::TOLERANCE`] of the `f64` reference; the sampler returns `f` and
//! `pdf` of the very light direction it stores, by the same operations as the `eval` and `pdf`
//! batches, so `pdf` from the sample equals the `pdf` batch at that direction bit for bit at
//! the same level.

use crate::frame::{LaneFrame, unit};
use crate::lane_math::{finite, finite_non_negative, quotient};
use crate::lanes::{Lanes, V3};
use crate::point::{Kernel, zero};
use crate::reflection::compensation::Compensation;
use crate::reflection::{Evaluated, FresnelLanes, Reflection, evaluate};

/// A reflection with its Fresnel term, as every kernel evaluates it.
pub(crate) struct Shape<'a, R> {
    pub(crate) reflection: &'a R,
    pub(crate) fresnel: &'a FresnelLanes,
    /// The energy-compensation lobe, if the BSDF has one.
    pub(crate) compensation: Option<&'a Compensation>,
}

impl<R: Reflection> Shape<'_, R> {
    /// The evaluation of world-space inputs, as every batch performs it.
    #[inline(always)]
    fn evaluate<S: Lanes, const PDF: bool>(
        &self,
        normal: V3<S>,
        tangent: V3<S>,
        light: V3<S>,
        view: V3<S>,
    ) -> Evaluated<S> {
        let frame = LaneFrame::new(normal, tangent);
        let (e, view_ok) = unit(view);
        self.evaluate_in::<S, PDF>(&frame, frame.to_local(e), view_ok, light)
    }

    /// [`Self::evaluate`] with the frame, the local unit eye and its validity already made.
    #[inline(always)]
    fn evaluate_in<S: Lanes, const PDF: bool>(
        &self,
        frame: &LaneFrame<S>,
        e: V3<S>,
        view_ok: S::Mask,
        light: V3<S>,
    ) -> Evaluated<S> {
        let (l, light_ok) = unit(light);
        let (l, ok) = (frame.to_local(l), frame.ok & light_ok & view_ok);
        let single = evaluate::<R, S, PDF>(self.reflection, self.fresnel, l, e, ok);
        match self.compensation {
            Some(compensation) => compensation.add_lanes::<S, PDF>(single, l, e, ok),
            None => single,
        }
    }
}

/// `f` (RGB) per point.
pub(crate) struct EvalKernel<'a, R>(pub(crate) Shape<'a, R>);

impl<R: Reflection> Kernel<3> for EvalKernel<'_, R> {
    const VECTORS: usize = 4;

    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 3] {
        self.0.evaluate::<S, false>(normal, tangent, light, view).f
    }
}

/// `pdf` per point.
pub(crate) struct PdfKernel<'a, R>(pub(crate) Shape<'a, R>);

impl<R: Reflection> Kernel<1> for PdfKernel<'_, R> {
    const VECTORS: usize = 4;

    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 1] {
        [self.0.evaluate::<S, true>(normal, tangent, light, view).pdf]
    }
}

/// `f` (RGB) and `pdf` per point, from one evaluation.
pub(crate) struct EvalPdfKernel<'a, R>(pub(crate) Shape<'a, R>);

impl<R: Reflection> Kernel<4> for EvalPdfKernel<'_, R> {
    const VECTORS: usize = 4;

    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 4] {
        let Evaluated { f, pdf, .. } = self.0.evaluate::<S, true>(normal, tangent, light, view);
        [f[0], f[1], f[2], pdf]
    }
}

/// One sample per point: `(light, pdf, weight)` as seven outputs. The batch driver's light
/// slot carries the uniform numbers: `light.x = u1`, `light.y = u2`.
pub(crate) struct SampleKernel<'a, R>(pub(crate) Shape<'a, R>);

impl<R: Reflection> Kernel<7> for SampleKernel<'_, R> {
    const VECTORS: usize = 4;

    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, uniforms: V3<S>, view: V3<S>) -> [S; 7] {
        let shape = &self.0;
        let frame = LaneFrame::new(normal, tangent);
        let (e_world, view_ok) = unit(view);
        let e = frame.to_local(e_world);
        let ok = frame.ok & view_ok & e.z.gt(zero());
        // One call site of the lobe's sampler, whichever lobe is picked: it is the largest
        // code here, and every copy of it multiplies the optimizer's time.
        let (compensating, u1) = match shape.compensation {
            Some(compensation) => {
                let (compensating, u1) = compensation.pick_lanes(e, uniforms.x);
                (Some(compensating), u1)
            }
            None => (None, uniforms.x),
        };
        let single = shape.reflection.sample_lanes(e, u1, uniforms.y, ok);
        let (l, drawn) = match compensating {
            Some(compensating) => Compensation::sample_lanes(compensating, u1, uniforms.y, ok, single),
            None => single,
        };
        let (light, light_ok) = unit(frame.to_world(l));
        // f and pdf of the stored direction, exactly as the eval and pdf batches compute them
        // (the same frame and eye, made once).
        let value = shape.evaluate_in::<S, true>(&frame, e, view_ok, light);
        let scale = quotient(value.cos_light, value.pdf);
        let weight = [value.f[0] * scale, value.f[1] * scale, value.f[2] * scale];
        // Uniform numbers that are not finite fail, as in the reference.
        let success = drawn
            & finite(uniforms.x)
            & finite(uniforms.y)
            & light_ok
            & value.pdf.gt(zero())
            & value.cos_light.gt(zero())
            & finite_non_negative(weight[0])
            & finite_non_negative(weight[1])
            & finite_non_negative(weight[2]);
        [
            S::select(success, light.x, zero()),
            S::select(success, light.y, zero()),
            S::select(success, light.z, zero()),
            S::select(success, value.pdf, zero()),
            S::select(success, weight[0], zero()),
            S::select(success, weight[1], zero()),
            S::select(success, weight[2], zero()),
        ]
    }
}
