//! Ohira's lobe normalized (beyond the paper): the ellipsoid chord of eq. 5 as a density of
//! directions about its axis, `psi / Z_psi`, and its importance sampling, in `f64`, in the
//! lobe frame (`x` along `U`, `y` along `V`, `z` along `W`, the axis); and the same in lanes
//! (`OhiraMirrorLobe`).

use glam::DVec3;

use super::Ohira;
use crate::lane_math::{exp_m1, negate, quotient, splat};
use crate::lanes::{Lanes, V3};
use crate::lobe::lanes::{AzimuthLanes, j_integral as j_integral_lanes, ln_k2};
use crate::lobe::{AzimuthTable, j_integral, k_squared};
use crate::point::zero;
use crate::reflection::MirrorLobe;

/// `psi(d) = 2r x / (x^2 + k^2 (1 - x^2))`, `x = d.W`, normalized over the hemisphere about
/// `W`: `Z_psi = 2r int_0^{2 pi} J(k(az)) daz`, `J(k) = ln(k) / (k^2 - 1)`.
#[derive(Debug, Clone, PartialEq)]
pub struct OhiraLobe {
    a2: f64,
    b2: f64,
    two_r: f64,
    z: f64,
    azimuth: AzimuthTable,
}

impl OhiraLobe {
    /// The normalized lobe of `model`, with its azimuth table (`J(k(az))`).
    pub fn new(model: &Ohira) -> Self {
        let r = f64::from(model.r());
        let (a, b) = (r / f64::from(model.p()), r / f64::from(model.q()));
        let azimuth = AzimuthTable::new(a, b, j_integral);
        let two_r = 2.0 * r;
        Self { a2: a * a, b2: b * b, two_r, z: two_r * azimuth.full_turn_integral(), azimuth }
    }

    /// `Z_psi`.
    pub fn normalization(&self) -> f64 {
        self.z
    }

    /// `2r`, the peak of `psi`.
    pub(crate) fn two_r(&self) -> f64 {
        self.two_r
    }

    /// The azimuth table the sampler draws from.
    pub(crate) fn azimuth(&self) -> &AzimuthTable {
        &self.azimuth
    }

    /// `psi(d)` of eq. 5 for a unit `d` in the lobe frame: `2r d_z / (d_z^2 + A^2 d_x^2 + B^2 d_y^2)`,
    /// 0 where `d_z <= 0`.
    #[inline]
    pub fn psi(&self, d: DVec3) -> f64 {
        if d.z <= 0.0 { 0.0 } else { self.two_r * d.z / (d.z * d.z + self.a2 * d.x * d.x + self.b2 * d.y * d.y) }
    }

    /// A direction drawn with density `psi / Z_psi` (up to the azimuth table's piecewise
    /// marginal): the azimuth from the table with `u1`, then `x` from the exact conditional
    /// `x / (k^2 - m x^2) / J(k)`, whose CDF `ln(1 - w x^2) / ln(1 - w)` (`w = m / k^2`)
    /// inverts in closed form.
    pub fn sample(&self, u1: f64, u2: f64) -> DVec3 {
        let (cos_az, sin_az) = self.azimuth.sample(u1);
        let k2 = k_squared(self.a2, self.b2, cos_az, sin_az);
        let w = (k2 - 1.0) / k2;
        let u = u2.clamp(0.0, 1.0);
        let x2 = if w.abs() < 1e-12 { u } else { (-(u * (-w).ln_1p()).exp_m1() / w).clamp(0.0, 1.0) };
        let (x, sin) = (x2.sqrt(), (1.0 - x2).sqrt());
        DVec3::new(sin * cos_az, sin * sin_az, x)
    }

    /// The density (per steradian) with which [`Self::sample`] draws the unit `d`.
    pub fn sample_density(&self, d: DVec3) -> f64 {
        if d.z <= 0.0 {
            return 0.0;
        }
        let k2 = k_squared(self.a2, self.b2, d.x, d.y);
        let q = d.z * d.z + self.a2 * d.x * d.x + self.b2 * d.y * d.y;
        self.azimuth.density(d.x, d.y, k2) * d.z / (q * j_integral(k2))
    }
}

/// Ohira's lobe with its tables, in `f64` and in `f32`, as the mirror lobe of its BSDF.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct OhiraMirrorLobe {
    lobe: OhiraLobe,
    /// `A^2`, `B^2` in `f32`.
    a2: f32,
    b2: f32,
    /// `psi / Z_psi = psi_scale d_z / q`, `psi_scale = 2r / Z_psi`.
    psi_scale: f32,
    azimuth: AzimuthLanes,
}

impl OhiraMirrorLobe {
    /// The normalized lobe of `model` and its tables.
    pub(crate) fn new(model: &Ohira) -> Self {
        let lobe = OhiraLobe::new(model);
        let (a, b) = lobe.azimuth().stretch();
        Self {
            a2: (a * a) as f32,
            b2: (b * b) as f32,
            psi_scale: (lobe.two_r() / lobe.normalization()) as f32,
            azimuth: AzimuthLanes::new(lobe.azimuth()),
            lobe,
        }
    }
}

impl MirrorLobe for OhiraMirrorLobe {
    fn value(&self, d: DVec3) -> f64 {
        self.lobe.psi(d) / self.lobe.normalization()
    }

    fn density(&self, d: DVec3) -> f64 {
        self.lobe.sample_density(d)
    }

    fn sample(&self, u1: f64, u2: f64) -> DVec3 {
        self.lobe.sample(u1, u2)
    }

    #[inline(always)]
    fn value_density_lanes<S: Lanes, const PDF: bool>(&self, d: V3<S>) -> (S, S) {
        let q = d.z.mul_add(d.z, (splat::<S>(self.a2) * d.x).mul_add(d.x, splat::<S>(self.b2) * d.y * d.y));
        let value = splat::<S>(self.psi_scale) * d.z * q.fast_recip();
        let density = if PDF {
            let k2 = self.azimuth.k_squared(d.x, d.y);
            quotient(self.azimuth.density(d.x, d.y, k2) * d.z, q * j_integral_lanes(k2))
        } else {
            zero()
        };
        (value, density)
    }

    #[inline(always)]
    fn sample_lanes<S: Lanes>(&self, u1: S, u2: S) -> V3<S> {
        let (cos_az, sin_az, k2) = self.azimuth.sample_with_k2(u1);
        let u = u2.max(zero()).min(splat(1.0));
        // The conditional CDF inverted for x^2 and for 1 - x^2 (each accurate where it is
        // small).
        let m = k2 - splat(1.0);
        let log_k2 = ln_k2(k2, m);
        let x2 = inverse_log_cdf(k2, m, log_k2, u);
        let y2 =
            S::select(m.abs().gt(zero()), quotient(exp_m1((splat::<S>(1.0) - u) * log_k2), m), splat::<S>(1.0) - u);
        let (x, sin) = (x2.max(zero()).min(splat(1.0)).sqrt(), y2.max(zero()).min(splat(1.0)).sqrt());
        V3 { x: sin * cos_az, y: sin * sin_az, z: x }
    }
}

/// `x^2` with `ln(1 - w x^2) / ln(1 - w) = u`, `w = m / k^2`: the inverse CDF of the density
/// `x / (k^2 - m x^2)` (Ohira's conditional).
#[inline(always)]
fn inverse_log_cdf<S: Lanes>(k2: S, m: S, log_k2: S, u: S) -> S {
    S::select(m.abs().gt(zero()), quotient(negate(exp_m1(negate(u) * log_k2)) * k2, m), u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_isotropic_lobe_normalizes_in_closed_form() {
        // p = q = r: psi = 2r x over the hemisphere, Z = 2 pi r.
        let lobe = OhiraLobe::new(&Ohira::new(3.0, 3.0, 3.0).unwrap());
        assert!((lobe.normalization() - 6.0 * std::f64::consts::PI).abs() < 1e-9);
        // p = q: J(k) constant, Z = 4 pi r ln(k) / (k^2 - 1) with k = r/p.
        let lobe = OhiraLobe::new(&Ohira::new(1.0, 1.0, 20.0).unwrap());
        let want = 4.0 * std::f64::consts::PI * 20.0 * 20f64.ln() / 399.0;
        assert!((lobe.normalization() - want).abs() < 1e-9 * want);
    }

    #[test]
    fn the_conditional_inverse_is_exact() {
        let lobe = OhiraLobe::new(&Ohira::new(1.0, 4.0, 20.0).unwrap());
        for u2 in [1e-6, 0.3, 0.7, 0.99999] {
            let d = lobe.sample(0.1, u2);
            let k2 = k_squared(lobe.a2, lobe.b2, d.x, d.y);
            let w = (k2 - 1.0) / k2;
            let cdf = (-w * d.z * d.z).ln_1p() / (-w).ln_1p();
            assert!((cdf - u2).abs() < 1e-12 && (d.length() - 1.0).abs() < 1e-12, "{u2}: {cdf}");
        }
    }
}
