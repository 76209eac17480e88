//! GGX's `D`, `Lambda` and visible-normal sampler in `f64` and in lanes (formulas in
//! [`super`]).

use std::f64::consts::PI;

use glam::DVec3;

use super::Ggx;
use crate::lane_math::{cos_sin_turns, splat};
use crate::lanes::{Lanes, V3};
use crate::lobe::gauss_legendre;
use crate::point::zero;
use crate::reflection::Distribution;

/// GGX with its constants in `f64` and `f32`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GgxDistribution {
    model: Ggx,
    /// In `f32`: the alphas, their squares, their inverse squares and `1 / (4 pi alpha_u alpha_v)`.
    lanes_alpha: [f32; 2],
    lanes_alpha_squared: [f32; 2],
    lanes_inverse_alpha_squared: [f32; 2],
    quarter_d_scale: f32,
}

impl GgxDistribution {
    pub(crate) fn new(model: &Ggx) -> Self {
        let (u, v) = (f64::from(model.alpha_u()), f64::from(model.alpha_v()));
        Self {
            model: *model,
            lanes_alpha: [u as f32, v as f32],
            lanes_alpha_squared: [(u * u) as f32, (v * v) as f32],
            lanes_inverse_alpha_squared: [(1.0 / (u * u)) as f32, (1.0 / (v * v)) as f32],
            quarter_d_scale: (0.25 / (PI * u * v)) as f32,
        }
    }
}

impl Distribution for GgxDistribution {
    fn d(&self, h: DVec3) -> f64 {
        self.model.d(h)
    }

    fn lambda(&self, w: DVec3) -> f64 {
        self.model.lambda(w)
    }

    fn sample_h(&self, e: DVec3, u1: f64, u2: f64) -> DVec3 {
        self.model.sample_visible(e, u1, u2)
    }

    fn h_density(&self, e: DVec3, h: DVec3) -> f64 {
        self.model.visible_density(e, h)
    }

    fn facet_quadrature(&self) -> Vec<(DVec3, f64)> {
        // D cos is uniform in (u, phi) of the stretched slopes, r^2 = u / (1 - u); with
        // u = 1 - tau^2, D dw = 2 sqrt(tau^2 + (1 - tau^2) k^2) dtau dphi / (2 pi),
        // k^2 = alpha_u^2 cos^2 phi + alpha_v^2 sin^2 phi: smooth up to the horizon (tau = 0).
        let (au, av) = (f64::from(self.model.alpha_u()), f64::from(self.model.alpha_v()));
        let rule = gauss_legendre(8);
        let (azimuths, panels) = (128, 8);
        let mut nodes = Vec::with_capacity(azimuths * panels * rule.len());
        for i in 0..azimuths {
            let (sin, cos) = (2.0 * PI * (i as f64 + 0.5) / azimuths as f64).sin_cos();
            let k2 = au * au * cos * cos + av * av * sin * sin;
            for panel in 0..panels {
                for &(x, w) in &rule {
                    let tau = (panel as f64 + 0.5 * (x + 1.0)) / panels as f64;
                    let r = (1.0 - tau * tau).max(0.0).sqrt() / tau;
                    let h = DVec3::new(au * r * cos, av * r * sin, 1.0).normalize();
                    let weight = 2.0 * (tau * tau + (1.0 - tau * tau) * k2).sqrt() * 0.5 * w / panels as f64;
                    nodes.push((h, weight / azimuths as f64));
                }
            }
        }
        nodes
    }

    #[inline(always)]
    fn quarter_d_lanes<S: Lanes>(&self, h: V3<S>) -> (S, S) {
        let [iu, iv] = self.lanes_inverse_alpha_squared;
        let q = h.z.mul_add(h.z, (splat::<S>(iu) * h.x).mul_add(h.x, splat::<S>(iv) * h.y * h.y));
        (splat(self.quarter_d_scale), q * q)
    }

    #[inline(always)]
    fn cos_lambda_lanes<S: Lanes>(&self, w: V3<S>) -> S {
        // w.z Lambda = (sqrt(w.z^2 + t) - w.z) / 2 = t / (2 (sqrt(w.z^2 + t) + w.z)).
        let [au2, av2] = self.lanes_alpha_squared;
        let t = (splat::<S>(au2) * w.x).mul_add(w.x, splat::<S>(av2) * w.y * w.y);
        let root = w.z.mul_add(w.z, t).sqrt();
        t * (splat::<S>(2.0) * (root + w.z)).fast_recip()
    }

    #[inline(always)]
    fn light_density_lanes<S: Lanes>(&self, _h: V3<S>, e: V3<S>, _eh: S, quarter_d: (S, S), cos_lambda_e: S) -> S {
        // G1(E) D / (4 E.z) = D / (4 (E.z + E.z Lambda(E))).
        quarter_d.0 * (quarter_d.1 * (e.z + cos_lambda_e)).fast_recip()
    }

    #[inline(always)]
    fn sample_h_lanes<S: Lanes>(&self, e: V3<S>, u1: S, u2: S, _ok: S::Mask) -> V3<S> {
        let [au, av] = self.lanes_alpha;
        let one = splat::<S>(1.0);
        let stretched = V3 { x: splat::<S>(au) * e.x, y: splat::<S>(av) * e.y, z: e.z };
        let stretched = stretched.scale(stretched.fused_dot(stretched).fast_rsqrt());
        let (cos_phi, sin_phi) = cos_sin_turns(u1.max(zero()).min(one));
        let u2 = u2.max(zero()).min(one);
        let z = (one - u2).mul_add(one + stretched.z, zero::<S>() - stretched.z);
        let sin = z.neg_mul_add(z, one).max(zero()).sqrt();
        let h = V3 {
            x: sin.mul_add(cos_phi, stretched.x) * splat(au),
            y: sin.mul_add(sin_phi, stretched.y) * splat(av),
            z: (z + stretched.z).max(zero()),
        };
        h.scale(h.fused_dot(h).fast_rsqrt())
    }
}
