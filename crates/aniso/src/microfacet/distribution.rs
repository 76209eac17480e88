//! Eq. 9's normalized NDF as the conductor's [`Distribution`]: [`TakagiNdf`] in `f64` and its
//! tables in `f32` for the lanes (Smith's `T` as 16-bit records, the azimuth CDF, the CDF
//! inversion's starts). `h` is drawn with density `D cos(theta_h)`.

use glam::DVec3;

use super::inversion::{StartTable, invert_microfacet_cdf};
use super::smith_table::SmithLanes;
use super::{Microfacet, TakagiNdf};
use crate::lane_math::splat;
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
}

impl TakagiDistribution {
    /// The distribution of `model` and every table it samples or evaluates from.
    pub(crate) fn new(model: &Microfacet) -> Self {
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

    fn sample_h(&self, _e: DVec3, u1: f64, u2: f64) -> DVec3 {
        self.ndf.sample(u1, u2)
    }

    fn h_density(&self, _e: DVec3, h: DVec3) -> f64 {
        self.ndf.sample_density(h)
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
    fn light_density_lanes<S: Lanes>(&self, h: V3<S>, _e: V3<S>, eh: S, quarter_d: (S, S), _: S) -> S {
        let k2 = self.azimuth.k_squared(h.x, h.y);
        let i = i_integral(k2, k2.fast_recip());
        let q = quarter_d.1;
        self.azimuth.density(h.x, h.y, k2) * h.z * h.z * (splat::<S>(4.0) * q * i * eh).fast_recip()
    }

    #[inline(always)]
    fn sample_h_lanes<S: Lanes>(&self, _e: V3<S>, u1: S, u2: S, ok: S::Mask) -> V3<S> {
        let (cos_az, sin_az, k2) = self.azimuth.sample_with_k2(u1);
        let u = u2.max(zero()).min(splat(1.0));
        let (y, x, _) = invert_microfacet_cdf(k2, u, ok, Some(&self.starts));
        let sin = y.sqrt();
        V3 { x: sin * cos_az, y: sin * sin_az, z: x }
    }
}
