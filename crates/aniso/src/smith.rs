//! Smith masking for any normal distribution (beyond the paper), in `f64`.
//!
//! Under Smith's assumption, for any NDF `D` normalized as `int D(h) cos(theta_h) dw_h = 1`,
//! `1 + Lambda(w) = (1 / cos(theta_w)) int <w, h>+ D(h) dw_h`. Since `int h D dw_h` is the
//! normal (the tangent parts cancel for a centrally symmetric `D`), only the facets facing
//! away from `w` add anything: `cos(theta_w) Lambda(w) = int_{w.h < 0} |w.h| D(h) dw_h`.
//!
//! That integral is taken in coordinates that flatten an ellipsoid-like lobe: a stretched
//! azimuth `psi` (see `crate::lobe`) and `beta = atan(k tan(theta_h))`, over exactly the
//! region `w.h < 0`, whose edge is known in closed form, so the integrand is smooth.
//! [`SmithTable`] tabulates `cos(theta_w) Lambda(w)` over `cos(theta_w)` and `sin^2` of the
//! azimuth (a quadrant: `D` is symmetric in all four) and interpolates bilinearly.

use std::f64::consts::{FRAC_PI_2, PI};

use glam::DVec3;

use crate::lobe::{gauss_legendre, k_squared};

/// A normal distribution the Smith integral can be taken of: `D(h)` for a unit `h` in the
/// local frame (`z` the normal), and the stretch `(A, B)` that makes its azimuth and its
/// slopes nearly uniform (`1/alpha` of each axis for GGX; `c/a`, `c/b` for eq. 9).
pub trait Ndf {
    /// `D(h)`, per steradian, with `int D cos(theta_h) dw_h = 1`.
    fn d(&self, h: DVec3) -> f64;
    /// `(A, B)`.
    fn stretch(&self) -> (f64, f64);
}

/// Quadrature nodes of the Smith integral: azimuth (`psi`, over half a turn) and `beta`.
const PSI_NODES: usize = 40;
const BETA_NODES: usize = 20;

/// `cos(theta_w) Lambda(w)` for the unit direction `w` (`w.z >= 0`) by quadrature.
pub fn cos_lambda<N: Ndf + ?Sized>(ndf: &N, w: DVec3) -> f64 {
    cos_lambda_with(ndf, w, &gauss_legendre(PSI_NODES), &gauss_legendre(BETA_NODES))
}

fn cos_lambda_with<N: Ndf + ?Sized>(ndf: &N, w: DVec3, psi_nodes: &[(f64, f64)], beta_nodes: &[(f64, f64)]) -> f64 {
    let (a, b) = ndf.stretch();
    let sin_w = (w.x * w.x + w.y * w.y).sqrt();
    if sin_w <= 0.0 {
        return 0.0;
    }
    let (cos_w, az_w) = (w.z, w.y.atan2(w.x));
    // The azimuth is integrated in a half-stretched angle, tan(psi) = sqrt(B/A) tan(az): the
    // full stretch would flatten the lobe but squeeze the facets facing away from a w along
    // the scratches into a sliver; half of it resolves both.
    let (sa, sb) = (a.sqrt(), b.sqrt());
    // The half-turn of azimuths facing away from w, (az_w + pi/2, az_w + 3 pi/2), maps onto
    // an interval of length pi in psi.
    let start = az_w + FRAC_PI_2;
    let psi_start = (sb * start.sin()).atan2(sa * start.cos());
    let mut sum = 0.0;
    for &(t, psi_weight) in psi_nodes {
        let psi = psi_start + FRAC_PI_2 * (1.0 + t);
        let az = (sa * psi.sin()).atan2(sb * psi.cos());
        let (sin_az, cos_az) = az.sin_cos();
        let away = -(cos_az * w.x + sin_az * w.y) / sin_w; // -cos(az - az_w) >= 0
        if away <= 0.0 {
            continue;
        }
        let daz_dpsi = (a * cos_az * cos_az + b * sin_az * sin_az) / (sa * sb);
        let k2 = k_squared(a * a, b * b, cos_az, sin_az);
        let k = k2.sqrt();
        // w.h < 0 where tan(theta_h) > cos_w / (sin_w away): beta > beta_edge.
        let beta_edge = (k * cos_w).atan2(sin_w * away);
        let half = 0.5 * (FRAC_PI_2 - beta_edge);
        let mut inner = 0.0;
        for &(s, beta_weight) in beta_nodes {
            let beta = beta_edge + half * (1.0 + s);
            let (sin_b, cos_b) = beta.sin_cos();
            let (sin_t, cos_t) = {
                let norm = (sin_b * sin_b + k2 * cos_b * cos_b).sqrt();
                (sin_b / norm, k * cos_b / norm)
            };
            let h = DVec3::new(sin_t * cos_az, sin_t * sin_az, cos_t);
            let facing = -w.dot(h);
            if facing <= 0.0 {
                continue;
            }
            // dw = sin(theta) dtheta daz, dtheta = sec^2(beta) cos^2(theta) / k dbeta.
            let jacobian = sin_t * k2 / (sin_b * sin_b + k2 * cos_b * cos_b) / k * daz_dpsi;
            inner += half * beta_weight * facing * ndf.d(h) * jacobian;
        }
        sum += FRAC_PI_2 * psi_weight * inner;
    }
    sum
}

/// `Lambda(w)` for a unit local `w` above the surface, by quadrature (`+inf` at grazing).
pub fn lambda<N: Ndf + ?Sized>(ndf: &N, w: DVec3) -> f64 {
    cos_lambda(ndf, w) / w.z
}

/// Smith's `Lambda` tabulated as `V = cos^2(theta_w) 4 Lambda (1 + Lambda)` over
/// `cos(theta_w)` (uniform, grazing included) and the sine of the azimuth (uniform over a
/// quadrant, so denser near the scratch direction, where a sharp lobe changes fastest),
/// interpolated bilinearly; `Lambda = (sqrt(1 + V / cos^2) - 1) / 2`. For GGX,
/// `V = alpha^2(az) sin^2(theta)`, quadratic in both, so the interpolation is nearly exact;
/// eq. 9's lobe behaves alike.
#[derive(Debug, Clone, PartialEq)]
pub struct SmithTable {
    values: Vec<f64>,
}

pub(crate) const COS_STEPS: usize = 40;
pub(crate) const SIN_STEPS: usize = 16;

impl SmithTable {
    /// A table with no entries, to be replaced by [`Self::new`] (for an NDF that holds its
    /// own table).
    pub(crate) fn empty() -> Self {
        Self { values: Vec::new() }
    }

    /// Tabulates `ndf`.
    pub fn new<N: Ndf + ?Sized>(ndf: &N) -> Self {
        let (psi_nodes, beta_nodes) = (gauss_legendre(PSI_NODES), gauss_legendre(BETA_NODES));
        let mut values = Vec::with_capacity((COS_STEPS + 1) * (SIN_STEPS + 1));
        for i in 0..=COS_STEPS {
            let cos = i as f64 / COS_STEPS as f64;
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            for j in 0..=SIN_STEPS {
                let s = j as f64 / SIN_STEPS as f64;
                let c = (1.0 - s * s).max(0.0).sqrt();
                let cos_lambda = cos_lambda_with(ndf, DVec3::new(sin * c, sin * s, cos), &psi_nodes, &beta_nodes);
                values.push(4.0 * cos_lambda * (cos_lambda + cos));
            }
        }
        Self { values }
    }

    /// The tabulated `V`, row by row of `cos(theta_w)`, `SIN_STEPS + 1` per row.
    pub(crate) fn values(&self) -> &[f64] {
        &self.values
    }

    /// `Lambda(w)` for a unit local `w` with `w.z > 0`.
    pub fn lambda(&self, w: DVec3) -> f64 {
        let tangent2 = w.x * w.x + w.y * w.y;
        let sin_az = if tangent2 > 0.0 { w.y.abs() / tangent2.sqrt() } else { 0.0 };
        let (x, y) = (w.z.clamp(0.0, 1.0) * COS_STEPS as f64, sin_az.clamp(0.0, 1.0) * SIN_STEPS as f64);
        let (i, j) = ((x as usize).min(COS_STEPS - 1), (y as usize).min(SIN_STEPS - 1));
        let (fx, fy) = (x - i as f64, y - j as f64);
        let at = |i: usize, j: usize| self.values[i * (SIN_STEPS + 1) + j];
        let value = (1.0 - fx) * ((1.0 - fy) * at(i, j) + fy * at(i, j + 1))
            + fx * ((1.0 - fy) * at(i + 1, j) + fy * at(i + 1, j + 1));
        let cos2 = w.z * w.z;
        if cos2 > 0.0 { 0.5 * ((1.0 + value / cos2).sqrt() - 1.0) } else { f64::INFINITY }
    }
}

/// GGX (Trowbridge-Reitz), for checking the Smith machinery against its closed form.
#[derive(Debug, Clone, Copy)]
pub struct Ggx {
    /// Roughness along `x` and `y`.
    pub alpha: (f64, f64),
}

impl Ndf for Ggx {
    fn d(&self, h: DVec3) -> f64 {
        let (ax, ay) = self.alpha;
        let t = (h.x / ax).powi(2) + (h.y / ay).powi(2) + h.z * h.z;
        1.0 / (PI * ax * ay * t * t)
    }
    fn stretch(&self) -> (f64, f64) {
        (1.0 / self.alpha.0, 1.0 / self.alpha.1)
    }
}

impl Ggx {
    /// GGX's closed-form `Lambda(w) = (-1 + sqrt(1 + alpha^2 tan^2)) / 2` with the projected
    /// roughness `alpha^2 = alpha_x^2 cos^2 + alpha_y^2 sin^2` of the azimuth.
    pub fn lambda_closed_form(&self, w: DVec3) -> f64 {
        let tangent2 = w.x * w.x + w.y * w.y;
        let alpha2 = (self.alpha.0.powi(2) * w.x * w.x + self.alpha.1.powi(2) * w.y * w.y) / tangent2.max(1e-300);
        0.5 * (-1.0 + (1.0 + alpha2 * tangent2 / (w.z * w.z)).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn direction(theta_deg: f64, az_deg: f64) -> DVec3 {
        let (t, a) = (theta_deg.to_radians(), az_deg.to_radians());
        DVec3::new(t.sin() * a.cos(), t.sin() * a.sin(), t.cos())
    }

    #[test]
    fn the_smith_integral_reproduces_ggx_closed_form() {
        for alpha in [(0.1, 0.1), (0.5, 0.5), (0.05, 0.4), (0.9, 0.3)] {
            let ggx = Ggx { alpha };
            for theta in [10.0, 45.0, 70.0, 85.0, 89.0] {
                for az in [0.0, 30.0, 90.0, 200.0] {
                    let w = direction(theta, az);
                    let (got, want) = (lambda(&ggx, w), ggx.lambda_closed_form(w));
                    assert!((got - want).abs() <= 1e-4 * want.max(1.0), "{alpha:?} {theta} {az}: {got} vs {want}");
                }
            }
        }
    }

    #[test]
    fn the_table_interpolates_ggx_within_1e_3_up_to_80_degrees() {
        let ggx = Ggx { alpha: (0.05, 0.4) };
        let table = SmithTable::new(&ggx);
        for theta in [0.0, 20.0, 50.0, 75.0, 80.0, 85.0, 88.0] {
            for az in [0.0, 17.0, 45.0, 71.0, 90.0, 133.0] {
                let w = direction(theta, az);
                let (got, want) = (table.lambda(w), ggx.lambda_closed_form(w));
                let bound = if theta <= 80.0 { 1e-3 } else { 1e-2 };
                assert!((got - want).abs() <= bound, "{theta} {az}: {got} vs {want}");
            }
        }
    }
}
