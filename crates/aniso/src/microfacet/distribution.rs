//! Eq. 9's normalized NDF as the conductor's [`Distribution`]: [`TakagiNdf`] in `f64` and its
//! tables in `f32` for the lanes (Smith's `T` as 16-bit records, the azimuth CDF, the CDF
//! inversion's starts, and the visible-normal tables when it samples visible normals). `h` is
//! drawn from the visible normals ([`VisibleNormals`]) or with density `D cos(theta_h)`.

use glam::DVec3;

use super::inversion::{StartTable, invert_microfacet_cdf};
use super::smith_table::SmithLanes;
use super::visible::{self, VisibleNormals};
use super::{Microfacet, TakagiNdf};
use crate::lane_math::{negate, splat};
use crate::lanes::{Lanes, V3};
use crate::lobe::lanes::{AzimuthLanes, i_integral};
use crate::point::zero;
use crate::reflection::Distribution;
use crate::simd::Level;
use crate::smith::Ndf;

/// Eq. 9's NDF with its tables, in `f64` and in `f32`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TakagiDistribution {
    ndf: TakagiNdf,
    /// `A^2`, `B^2` in `f32`.
    a2: f32,
    b2: f32,
    /// `D = 4 quarter_d_scale h_z / q`, `quarter_d_scale = 2c / (4 Z)`.
    quarter_d_scale: f32,
    azimuth: AzimuthLanes,
    smith: SmithLanes,
    starts: StartTable,
    /// The visible-normal tables, or none when `h` is drawn with density `D cos`.
    visible: Option<Box<VisibleNormals>>,
}

impl TakagiDistribution {
    /// The distribution of `model` and every table it samples or evaluates from; `visible`
    /// draws `h` from the visible normals, else with density `D cos`.
    pub(crate) fn new(model: &Microfacet, visible: bool) -> Self {
        let ndf = TakagiNdf::new(model);
        let (a, b) = ndf.azimuth().stretch();
        let (a2, b2) = ((a * a) as f32, (b * b) as f32);
        Self {
            a2,
            b2,
            quarter_d_scale: (0.25 * ndf.two_c() / ndf.normalization()) as f32,
            azimuth: AzimuthLanes::new(ndf.azimuth()),
            smith: SmithLanes::new(ndf.smith_table()),
            starts: StartTable::new(a2, b2, Level::best()),
            visible: visible.then(|| Box::new(VisibleNormals::new(&ndf))),
            ndf,
        }
    }
}

impl Distribution for TakagiDistribution {
    fn d(&self, h: DVec3) -> f64 {
        Ndf::d(&self.ndf, h)
    }

    fn lambda(&self, w: DVec3) -> f64 {
        self.ndf.lambda(w)
    }

    fn sample_h(&self, e: DVec3, u1: f64, u2: f64) -> DVec3 {
        match &self.visible {
            Some(visible) => visible.sample(&self.ndf, e, u1, u2),
            None => self.ndf.sample(u1, u2),
        }
    }

    fn h_density(&self, e: DVec3, h: DVec3) -> f64 {
        match &self.visible {
            Some(visible) => visible.density(&self.ndf, e, h),
            None => self.ndf.sample_density(h),
        }
    }

    fn facet_quadrature(&self) -> Vec<(DVec3, f64)> {
        visible::facet_quadrature(&self.ndf)
    }

    #[inline(always)]
    fn quarter_d_lanes<S: Lanes>(&self, h: V3<S>) -> (S, S) {
        let tangential = (splat::<S>(self.a2) * h.x).mul_add(h.x, splat::<S>(self.b2) * h.y * h.y);
        (splat::<S>(self.quarter_d_scale) * h.z, h.z.mul_add(h.z, tangential))
    }

    #[inline(always)]
    fn cos_lambda_lanes<S: Lanes>(&self, w: V3<S>) -> S {
        self.smith.cos_lambda(w)
    }

    #[inline(always)]
    fn light_density_lanes<S: Lanes>(&self, h: V3<S>, e: V3<S>, eh: S, quarter_d: (S, S), _: S) -> S {
        let k2 = self.azimuth.k_squared(h.x, h.y);
        let inverse_k2 = k2.fast_recip();
        let i = i_integral(k2, inverse_k2);
        let scale = (splat::<S>(4.0) * quarter_d.1 * i * eh).fast_recip();
        match &self.visible {
            None => self.azimuth.density(h.x, h.y, k2) * h.z * h.z * scale,
            Some(visible) => {
                let h = reflected(h, e);
                let (density, fraction) = self.azimuth.density_and_fraction(h.x, h.y, k2);
                let eye = (e.x.abs(), e.y.abs(), e.z);
                density * visible.square_density_lanes(eye, h, k2, inverse_k2, i, fraction) * scale
            }
        }
    }

    #[inline(always)]
    fn sample_h_lanes<S: Lanes>(&self, e: V3<S>, u1: S, u2: S, ok: S::Mask) -> V3<S> {
        match &self.visible {
            None => self.base_sample_lanes(u1, u2, ok),
            Some(visible) => {
                let (s, t) = visible.sample_lanes(e.x.abs(), e.y.abs(), e.z, u1, u2);
                reflected(self.base_sample_lanes(s, t * t * t, ok), e)
            }
        }
    }
}

impl TakagiDistribution {
    /// `h` drawn with density `D cos` (the base map of the visible-normal tables).
    #[inline(always)]
    fn base_sample_lanes<S: Lanes>(&self, u1: S, u2: S, ok: S::Mask) -> V3<S> {
        let (cos_az, sin_az, k2) = self.azimuth.sample_with_k2(u1);
        let u = u2.max(zero()).min(splat(1.0));
        let (y, x, _) = invert_microfacet_cdf(k2, u, ok, Some(&self.starts));
        let sin = y.sqrt();
        V3 { x: sin * cos_az, y: sin * sin_az, z: x }
    }
}

/// `h` with its tangent components reflected where the eye's are negative: into the eye's
/// first quadrant and back.
#[inline(always)]
fn reflected<S: Lanes>(h: V3<S>, e: V3<S>) -> V3<S> {
    V3 { x: S::select(e.x.lt(zero()), negate(h.x), h.x), y: S::select(e.y.lt(zero()), negate(h.y), h.y), z: h.z }
}
