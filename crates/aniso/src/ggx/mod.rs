//! Anisotropic GGX (Trowbridge-Reitz) for comparison with the paper's models (beyond the
//! paper): the microfacet distribution that pbrt-v4's `TrowbridgeReitzDistribution` and
//! Mitsuba 3's `roughconductor` (`distribution: ggx`) use, with roughness `alpha_u` along the
//! scratches (the frame's `u`) and `alpha_v` across them:
//!
//! - `D(h) = 1 / (pi alpha_u alpha_v (h_u^2 / alpha_u^2 + h_v^2 / alpha_v^2 + h_w^2)^2)`;
//! - Smith's `Lambda(w) = (sqrt(1 + (alpha_u^2 w_u^2 + alpha_v^2 w_v^2) / w_w^2) - 1) / 2`,
//!   in closed form, and `G1 = 1 / (1 + Lambda)`;
//! - visible-normal sampling, `p(h) = G1(E) max(0, E.h) D(h) / E.w`, by the spherical caps of
//!   Dupuy and Benyoub (2023).
//!
//! It has a BSDF and no local-shading form of eq. 7 (see [`crate::model::ModelInfo`]).

mod distribution;

pub(crate) use distribution::GgxDistribution;

use std::f64::consts::{PI, TAU};

use glam::DVec3;

use crate::error::ParamError;

/// The GGX parameters `alpha_u` (along the scratches) and `alpha_v` (across them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ggx {
    alpha_u: f32,
    alpha_v: f32,
}

impl Ggx {
    /// The smallest roughness accepted: sharper lobes are closer to a mirror than `f32` lanes
    /// resolve.
    pub const MIN_ALPHA: f32 = 1e-3;
    /// The largest roughness accepted.
    pub const MAX_ALPHA: f32 = 2.0;

    /// Each `alpha` finite and within `[MIN_ALPHA, MAX_ALPHA]`.
    pub fn new(alpha_u: f32, alpha_v: f32) -> Result<Self, ParamError> {
        let check = |name: &'static str, value: f32| {
            if value.is_finite() && (Self::MIN_ALPHA..=Self::MAX_ALPHA).contains(&value) {
                Ok(value)
            } else {
                Err(ParamError::OutOfRange { model: "ggx", name, value, low: Self::MIN_ALPHA, high: Self::MAX_ALPHA })
            }
        };
        Ok(Self { alpha_u: check("alpha_u", alpha_u)?, alpha_v: check("alpha_v", alpha_v)? })
    }

    /// The lobe of OpenPBR's `specular_roughness` `r` and `specular_roughness_anisotropy` `a`
    /// (each in `[0, 1]`), by OpenPBR's mapping `alpha_t = r^2 sqrt(2 / (1 + (1 - a)^2))`,
    /// `alpha_b = (1 - a) alpha_t` (so that `(alpha_t^2 + alpha_b^2) / 2 = r^4`), each raised to
    /// at least [`Self::MIN_ALPHA`]. OpenPBR's tangent is its rougher direction, across the
    /// scratches; aniso's tangent runs along them: `alpha_u = alpha_b`, `alpha_v = alpha_t`.
    pub fn from_openpbr(roughness: f32, anisotropy: f32) -> Result<Self, ParamError> {
        for (name, value) in [("roughness", roughness), ("anisotropy", anisotropy)] {
            if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
                return Err(ParamError::OutOfRange { model: "OpenPBR", name, value, low: 0.0, high: 1.0 });
            }
        }
        let (r, a) = (f64::from(roughness), f64::from(anisotropy));
        let alpha_t = r * r * (2.0 / (1.0 + (1.0 - a).powi(2))).sqrt();
        let alpha_b = (1.0 - a) * alpha_t;
        let clamp = |alpha: f64| (alpha as f32).max(Self::MIN_ALPHA);
        Self::new(clamp(alpha_b), clamp(alpha_t))
    }

    /// The GGX lobe as wide as the microfacet model's, by the half-width at half maximum of
    /// `D` in facet slope along each axis. Eq. 9 in slope form (`h = (x, y, 1)` scaled) falls to
    /// half its peak at `x = a/c` along the scratches and `y = b/c` across them; GGX's `D`,
    /// `1 / (1 + (x/alpha_u)^2 + (y/alpha_v)^2)^2`, at `x = alpha_u sqrt(sqrt 2 - 1)`. So
    /// `alpha_u = (a/c) / sqrt(sqrt 2 - 1)`, `alpha_v = (b/c) / sqrt(sqrt 2 - 1)` (neglecting
    /// the factors of `cos(theta_h)`: exact as the widths go to 0), raised to at least
    /// [`Self::MIN_ALPHA`]. The lobes then differ in their tails: eq. 9 falls as the slope to
    /// the power -2, GGX as -4.
    pub fn matched_to(microfacet: &crate::Microfacet) -> Result<Self, ParamError> {
        let scale = (std::f64::consts::SQRT_2 - 1.0).sqrt();
        let alpha = |width: f32| {
            let alpha = f64::from(width) / f64::from(microfacet.c()) / scale;
            (alpha as f32).clamp(Self::MIN_ALPHA, Self::MAX_ALPHA)
        };
        Self::new(alpha(microfacet.a()), alpha(microfacet.b()))
    }

    /// The roughness along the scratches.
    pub fn alpha_u(&self) -> f32 {
        self.alpha_u
    }

    /// The roughness across the scratches.
    pub fn alpha_v(&self) -> f32 {
        self.alpha_v
    }

    /// `D` at the normal, `1 / (pi alpha_u alpha_v)`: the distribution's peak.
    pub fn peak(&self) -> f32 {
        (1.0 / (PI * f64::from(self.alpha_u) * f64::from(self.alpha_v))) as f32
    }

    /// The alphas in `f64`.
    fn alphas(&self) -> (f64, f64) {
        (f64::from(self.alpha_u), f64::from(self.alpha_v))
    }

    /// `D(h)` for a unit local `h` (`u` along the scratches, `w` the normal); 0 where
    /// `h_w <= 0`.
    pub fn d(&self, h: DVec3) -> f64 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let (au, av) = self.alphas();
        let (x, y) = (h.x / au, h.y / av);
        let q = x * x + y * y + h.z * h.z;
        1.0 / (PI * au * av * q * q)
    }

    /// Smith's `Lambda(w)` for a unit local `w` above the surface.
    pub fn lambda(&self, w: DVec3) -> f64 {
        let (au, av) = self.alphas();
        let (x, y) = (au * w.x, av * w.y);
        // (sqrt(1 + t) - 1) / 2 = t / (2 (sqrt(1 + t) + 1)), t = alpha^2 tan^2: no cancellation.
        let t = (x * x + y * y) / (w.z * w.z);
        t / (2.0 * ((1.0 + t).sqrt() + 1.0))
    }

    /// Smith's `G1(w) = 1 / (1 + Lambda(w))`.
    pub fn g1(&self, w: DVec3) -> f64 {
        1.0 / (1.0 + self.lambda(w))
    }

    /// A facet normal drawn from the normals visible from the unit local eye `e` (above the
    /// surface) for `u1`, `u2` in `[0, 1)`: in the stretched space where the distribution is
    /// a hemisphere's, the visible normals are uniform over a spherical cap about the eye
    /// (Dupuy and Benyoub 2023).
    pub fn sample_visible(&self, e: DVec3, u1: f64, u2: f64) -> DVec3 {
        let (au, av) = self.alphas();
        let stretched = DVec3::new(au * e.x, av * e.y, e.z).normalize();
        let (sin_phi, cos_phi) = (TAU * u1).sin_cos();
        let z = (1.0 - u2).mul_add(1.0 + stretched.z, -stretched.z);
        let sin = (1.0 - z * z).clamp(0.0, 1.0).sqrt();
        let h = DVec3::new(sin * cos_phi, sin * sin_phi, z) + stretched;
        DVec3::new(au * h.x, av * h.y, h.z.max(0.0)).normalize()
    }

    /// The density per steradian of [`Self::sample_visible`]:
    /// `G1(e) max(0, e.h) D(h) / e_w`.
    pub fn visible_density(&self, e: DVec3, h: DVec3) -> f64 {
        self.g1(e) * e.dot(h).max(0.0) * self.d(h) / e.z
    }
}

impl Default for Ggx {
    /// `alpha_u = 0.05` along the scratches, `alpha_v = 0.3` across them: a brushed metal.
    fn default() -> Self {
        Self { alpha_u: 0.05, alpha_v: 0.3 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_roughness_naming_it() {
        for (u, v, name) in
            [(0.0, 0.3, "alpha_u"), (0.1, f32::NAN, "alpha_v"), (3.0, 0.3, "alpha_u"), (0.1, -1.0, "alpha_v")]
        {
            let error = Ggx::new(u, v).unwrap_err().to_string();
            assert!(error.contains(&format!("`{name}`")), "{error}");
        }
        assert_eq!(Ggx::new(0.1, 0.2).map(|g| (g.alpha_u(), g.alpha_v())), Ok((0.1, 0.2)));
    }
}
