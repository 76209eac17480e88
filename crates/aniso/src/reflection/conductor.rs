//! The microfacet conductor over any [`Distribution`]:
//! `f / F = D(h) G2(L, E) / (4 L.z E.z)`, `G2 = 1 / (1 + Lambda(L) + Lambda(E))`, and `L`
//! drawn by reflecting `E` about a sampled `h`, `pdf = p(h) / (4 E.h)`. Reciprocal.

use glam::DVec3;

use super::compensation::Compensation;
use super::fresnel::Fresnel;
use super::{Distribution, Reflection, half_vector};
use crate::lanes::{Lanes, V3};
use crate::point::zero;

/// A conductor made of facets distributed as `N`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Conductor<N>(pub(crate) N);

impl<N: Distribution> Reflection for Conductor<N> {
    fn value_pdf(&self, l: DVec3, e: DVec3, h: DVec3, with_pdf: bool) -> (f64, f64) {
        let ndf = &self.0;
        let g2 = 1.0 / (1.0 + ndf.lambda(l) + ndf.lambda(e));
        let value = ndf.d(h) * g2 / (4.0 * l.z * e.z);
        (value, if with_pdf { ndf.h_density(e, h) / (4.0 * e.dot(h)) } else { 0.0 })
    }

    fn sample(&self, e: DVec3, u1: f64, u2: f64) -> Option<DVec3> {
        let h = self.0.sample_h(e, u1, u2);
        let eh = e.dot(h);
        (eh > 0.0).then(|| h * (2.0 * eh) - e)
    }

    #[inline(always)]
    fn value_pdf_lanes<S: Lanes, const PDF: bool>(&self, l: V3<S>, e: V3<S>) -> (S, S, S) {
        let ndf = &self.0;
        // Smith's terms first: table lookups, where a model has them, overlap the rest.
        let (cos_lambda_l, cos_lambda_e) = (ndf.cos_lambda_lanes(l), ndf.cos_lambda_lanes(e));
        let (h, eh) = half_vector(l, e);
        let quarter_d = ndf.quarter_d_lanes(h);
        // 4 L.z E.z (1 + Lambda(L) + Lambda(E)) / 4, without a division.
        let masking = l.z.mul_add(e.z, e.z.mul_add(cos_lambda_l, l.z * cos_lambda_e));
        let value = quarter_d.0 * (quarter_d.1 * masking).fast_recip();
        let pdf = if PDF { ndf.light_density_lanes(h, e, eh, quarter_d, cos_lambda_e) } else { zero() };
        (value, pdf, eh)
    }

    #[inline(always)]
    fn sample_lanes<S: Lanes>(&self, e: V3<S>, u1: S, u2: S, ok: S::Mask) -> (V3<S>, S::Mask) {
        let h = self.0.sample_h_lanes(e, u1, u2, ok);
        let eh = e.dot(h);
        let l = h.scale(eh + eh) - e;
        (l, ok & eh.gt(zero()) & l.z.gt(zero()))
    }

    fn compensation(&self, fresnel: &Fresnel) -> Option<Compensation> {
        Compensation::new(&self.0, fresnel)
    }
}
