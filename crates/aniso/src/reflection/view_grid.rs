//! Grids over a quadrant of view directions, for the per-BSDF tables that depend on the eye
//! (Takagi's visible-normal tables, the albedo of the energy compensation). The NDFs are
//! symmetric in `h_x` and in `h_y`, so an eye `(x, y, z)` is looked up as `(|x|, |y|, z)`.
//!
//! Nodes: polar angles uniform in `p = 1 - sqrt(1 - 2 theta / pi)` (finer towards grazing,
//! where what an eye sees changes fastest) by azimuths uniform in
//! `r = |E_y| / (|E_x| + |E_y|)`; between them, bilinear in `(p, r)`.

use glam::DVec3;

use crate::lane_math::{atan2_positive, quotient, splat};
use crate::lanes::Lanes;
use crate::point::zero;

/// A grid of `polar` by `azimuth` nodes (each at least 2); node `(i, j)` is entry
/// `i * azimuth + j` of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct ViewGrid {
    pub(crate) polar: usize,
    pub(crate) azimuth: usize,
}

impl ViewGrid {
    /// The number of nodes.
    pub(crate) const fn views(&self) -> usize {
        self.polar * self.azimuth
    }

    /// The unit eye of node `(i, j)`.
    pub(crate) fn node(&self, i: usize, j: usize) -> DVec3 {
        let rest = 1.0 - i as f64 / (self.polar - 1) as f64;
        let theta = std::f64::consts::FRAC_PI_2 * (1.0 - rest * rest);
        let r = j as f64 / (self.azimuth - 1) as f64;
        let (sin, z) = theta.sin_cos();
        let (x, y) = (1.0 - r, r);
        let length = x.hypot(y);
        DVec3::new(sin * x / length, sin * y / length, z)
    }

    /// The four nodes around the eye `(|E_x|, |E_y|, E_z)` and their bilinear weights, in the
    /// order `(i, j)`, `(i, j + 1)`, `(i + 1, j)`, `(i + 1, j + 1)`.
    pub(crate) fn bilinear(&self, e: DVec3) -> [(usize, f64); 4] {
        let theta = (e.x.hypot(e.y)).atan2(e.z.max(0.0)) / std::f64::consts::FRAC_PI_2;
        let p = (1.0 - (1.0 - theta).max(0.0).sqrt()).clamp(0.0, 1.0) * (self.polar - 1) as f64;
        let tangential = e.x + e.y;
        let r = if tangential > 0.0 { e.y / tangential } else { 0.0 } * (self.azimuth - 1) as f64;
        let (i, j) = ((p as usize).min(self.polar - 2), (r as usize).min(self.azimuth - 2));
        let (a, b) = (p - i as f64, r - j as f64);
        let first = i * self.azimuth + j;
        [
            (first, (1.0 - a) * (1.0 - b)),
            (first + 1, (1.0 - a) * b),
            (first + self.azimuth, a * (1.0 - b)),
            (first + self.azimuth + 1, a * b),
        ]
    }

    /// [`Self::bilinear`] in lanes: the first node (as an index) and the fractions `a`
    /// (polar) and `b` (azimuth) of the eye `(|E_x|, |E_y|, E_z)`.
    #[inline(always)]
    pub(crate) fn bilinear_lanes<S: Lanes>(&self, ex: S, ey: S, ez: S) -> (S, S, S) {
        let one = splat::<S>(1.0);
        let tangential = ex + ey;
        let sin = ex.mul_add(ex, ey * ey).sqrt();
        let theta = atan2_positive(sin, ez.max(zero())) * splat(std::f32::consts::FRAC_2_PI);
        let p = (one - (one - theta).max(zero()).sqrt()).max(zero()).min(one) * splat((self.polar - 1) as f32);
        let r = S::select(tangential.gt(zero()), quotient(ey, tangential), zero()).min(one)
            * splat((self.azimuth - 1) as f32);
        let i = p.truncate().min(splat((self.polar - 2) as f32));
        let j = r.truncate().min(splat((self.azimuth - 2) as f32));
        (i.mul_add(splat(self.azimuth as f32), j), p - i, r - j)
    }
}
