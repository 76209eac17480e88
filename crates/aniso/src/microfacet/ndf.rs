//! The paper's facet distribution normalized (beyond the paper; `PAPER.md`, "Towards a
//! BSDF"): `D(h) = phi(h) / Z` with `phi` of eq. 9, its importance sampling and its Smith
//! masking, in `f64`, in the local frame (`x` along the scratches, `z` the normal).

use glam::DVec3;

use super::Microfacet;
use super::{inversion, smith_table};
use crate::lobe::{AzimuthTable, i_integral, k_squared, microfacet_partial, s_series};
use crate::simd::Level;
use crate::smith::{Ndf, SmithTable};

/// `D(h) = phi(h) / Z`, `Z = int phi(h) cos(theta_h) dw_h = 2c int_0^{2 pi} I(k(az)) daz`, so
/// that `int D(h) cos(theta_h) dw_h = 1`; 0 where `h_z <= 0` (appendix eq. 32-33).
#[derive(Debug, Clone, PartialEq)]
pub struct TakagiNdf {
    /// `A = c/a` and `B = c/b`, and their squares.
    a: f64,
    b: f64,
    a2: f64,
    b2: f64,
    two_c: f64,
    z: f64,
    azimuth: AzimuthTable,
    smith: SmithTable,
}

impl TakagiNdf {
    /// The normalized distribution of `model`, with its tables: the azimuth marginal
    /// (`I(k(az))`) and Smith's `Lambda`.
    pub fn new(model: &Microfacet) -> Self {
        let (a, b) = (f64::from(model.c()) / f64::from(model.a()), f64::from(model.c()) / f64::from(model.b()));
        let azimuth = AzimuthTable::new(a, b, i_integral);
        let two_c = 2.0 * f64::from(model.c());
        let z = two_c * azimuth.full_turn_integral();
        let mut ndf = Self { a, b, a2: a * a, b2: b * b, two_c, z, azimuth, smith: SmithTable::empty() };
        ndf.smith = smith_table::build(&ndf, Level::best());
        ndf
    }

    /// `Z`.
    pub fn normalization(&self) -> f64 {
        self.z
    }

    /// `phi(h)` of eq. 9 for a unit local `h`: `2c h_z / (h_z^2 + A^2 h_x^2 + B^2 h_y^2)`.
    #[inline]
    pub fn phi(&self, h: DVec3) -> f64 {
        if h.z <= 0.0 { 0.0 } else { self.two_c * h.z / (h.z * h.z + self.a2 * h.x * h.x + self.b2 * h.y * h.y) }
    }

    /// `k^2` of the azimuth of a direction with tangent components `(along, across)`.
    pub(crate) fn k_squared(&self, cos_az: f64, sin_az: f64) -> f64 {
        k_squared(self.a2, self.b2, cos_az, sin_az)
    }

    /// `2c`, the peak of `phi`.
    pub(crate) fn two_c(&self) -> f64 {
        self.two_c
    }

    /// The azimuth table the sampler draws from.
    pub(crate) fn azimuth(&self) -> &AzimuthTable {
        &self.azimuth
    }

    /// Smith's `Lambda` table.
    pub fn smith_table(&self) -> &SmithTable {
        &self.smith
    }

    /// Smith's `Lambda(w)` from the table, for a unit local `w` above the surface.
    #[inline]
    pub fn lambda(&self, w: DVec3) -> f64 {
        self.smith.lambda(w)
    }

    /// A facet normal drawn with density `D(h) cos(theta_h)` (up to the azimuth table's
    /// piecewise-constant marginal): the azimuth from the table with `u1`, then
    /// `x = cos(theta_h)` from the exact conditional `x^2 / (k^2 - m x^2) / I(k)` by inverting
    /// its closed-form CDF with `u2` (safeguarded Newton).
    pub fn sample(&self, u1: f64, u2: f64) -> DVec3 {
        let (cos_az, sin_az) = self.azimuth.sample(u1);
        let k2 = self.k_squared(cos_az, sin_az);
        let x = inversion::invert_cdf(k2, u2.clamp(0.0, 1.0));
        let sin = ((1.0 - x) * (1.0 + x)).max(0.0).sqrt();
        DVec3::new(sin * cos_az, sin * sin_az, x)
    }

    /// The density (per steradian) with which [`Self::sample`] draws the unit local `h`.
    pub fn sample_density(&self, h: DVec3) -> f64 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let k2 = self.k_squared(h.x, h.y);
        let q = h.z * h.z + self.a2 * h.x * h.x + self.b2 * h.y * h.y;
        self.azimuth.density(h.x, h.y, k2) * h.z * h.z / (q * i_integral(k2))
    }
}

impl Ndf for TakagiNdf {
    fn d(&self, h: DVec3) -> f64 {
        self.phi(h) / self.z
    }
    fn stretch(&self) -> (f64, f64) {
        (self.a, self.b)
    }
    /// In closed form: `D dx = (2c / Z) x dx / (k^2 - m x^2)`, so with `t = sqrt(1 - x^2)`
    /// (`k^2 - m x^2 = 1 + m t^2`) the two parts are `int_{t0}^1 t^2 / (1 + m t^2) dt` and
    /// `G(x0) = int_0^x0 x^2 / (k^2 - m x^2) dx`, `t0 = cos_w / hypot(g, cos_w)`.
    fn facing_away(&self, cos_az: f64, sin_az: f64, g: f64, cos_w: f64) -> f64 {
        let k2 = self.k_squared(cos_az, sin_az);
        let m = k2 - 1.0;
        let r = g.hypot(cos_w);
        let (x0, t0) = (g / r, cos_w / r);
        // int_0^t s^2 / (1 + m s^2) ds = t^3 S(-m t^2).
        let partial = |t: f64| t * t * t * s_series(-m * t * t, 1.0 + m * t * t);
        let sine_part = partial(1.0) - partial(t0);
        self.two_c / self.z * (g * sine_part - cos_w * microfacet_partial(k2, x0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ndf(a: f32, b: f32, c: f32) -> TakagiNdf {
        TakagiNdf::new(&Microfacet::new(a, b, c).unwrap())
    }

    #[test]
    fn normalization_matches_the_values_worked_out_in_paper_md() {
        // PAPER.md, "Towards a BSDF": Z for five parameter sets (four and five digits).
        for ((a, b, c), z) in [
            ((1.0, 4.0, 40.0), 3.1225),
            ((1.0, 1.0, 40.0), 1.0635),
            ((1.0, 1.0, 1.0), 4.1888),
            ((0.1, 4.0, 40.0), 0.33703),
            ((4.0, 4.0, 40.0), 10.197),
        ] {
            let got = ndf(a, b, c).normalization();
            assert!((got - z).abs() <= 6e-5 * z, "({a}, {b}, {c}): Z = {got}, PAPER.md {z}");
        }
        // The sphere a = b = c: phi = 2c cos, Z = 4 pi c / 3 exactly.
        assert!((ndf(2.0, 2.0, 2.0).normalization() - 8.0 * std::f64::consts::PI / 3.0).abs() < 1e-9);
    }
}
