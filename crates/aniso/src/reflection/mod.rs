//! What every model's BSDF shares, written once over two traits (beyond the paper; see
//! `PAPER.md`, "Towards a BSDF"):
//!
//! - a microfacet [`Distribution`] (`D`, Smith's `Lambda`, a sampler of the facet normal `h`)
//!   makes the conductor of [`conductor`]: `f = F(E.h) D(h) G2(L, E) / (4 |n.L| |n.E|)`,
//!   `h = normalize(L + E)`, height-correlated `G2 = 1 / (1 + Lambda(L) + Lambda(E))`,
//!   `L` sampled by reflecting `E` about a drawn `h`: `pdf = p(h) / (4 E.h)`;
//! - a [`MirrorLobe`] (a normalized lobe in the frame about the eye's mirror direction) makes
//!   the lobe of [`mirror`]: `f = F(E.h) lobe(L)`, `L` drawn from the lobe;
//! - a conductor's Fresnel term ([`fresnel`]).
//!
//! Each form exists twice, side by side: in `f64` (the reference) and in `f32` lanes (run by the
//! batches at every SIMD level). Vectors are in the frame of section 3 (`u` along the
//! scratches, `w` the normal), unit length, `L` and `E` above the surface where used.

use glam::DVec3;

use crate::lane_math::{finite_non_negative, splat};
use crate::lanes::{Lanes, V3};
use crate::point::zero;
use compensation::Compensation;
use fresnel::Fresnel;

pub mod compensation;
pub mod conductor;
pub mod fresnel;
pub mod mirror;
pub(crate) mod view_grid;

pub(crate) use fresnel::FresnelLanes;

/// A microfacet normal distribution, in `f64` and in lanes.
pub(crate) trait Distribution {
    /// `D(h)` per steradian of `h`, normalized so that `int D(h) h.z dw_h = 1`.
    fn d(&self, h: DVec3) -> f64;
    /// Smith's `Lambda(w)` for `w.z > 0`.
    fn lambda(&self, w: DVec3) -> f64;
    /// A facet normal drawn for `u1`, `u2` in `[0, 1)`, seen from the eye `e`.
    fn sample_h(&self, e: DVec3, u1: f64, u2: f64) -> DVec3;
    /// The density per steradian with which [`Self::sample_h`] draws `h` seen from `e`.
    fn h_density(&self, e: DVec3, h: DVec3) -> f64;

    /// `D(h) / 4` as a numerator and a denominator, so that one reciprocal serves `D` and
    /// `G2` together.
    fn quarter_d_lanes<S: Lanes>(&self, h: V3<S>) -> (S, S);
    /// `cos(theta_w) Lambda(w)` for `w.z > 0`: finite up to the horizon.
    fn cos_lambda_lanes<S: Lanes>(&self, w: V3<S>) -> S;
    /// The density of `L = 2 (E.h) h - E`, `p(h) / (4 E.h)`, from what the evaluation has
    /// already computed: `eh = E.h`, `D / 4` ([`Self::quarter_d_lanes`]) and `cos_lambda_e`.
    fn light_density_lanes<S: Lanes>(&self, h: V3<S>, e: V3<S>, eh: S, quarter_d: (S, S), cos_lambda_e: S) -> S;
    /// [`Self::sample_h`] in lanes, for the lanes `ok`.
    fn sample_h_lanes<S: Lanes>(&self, e: V3<S>, u1: S, u2: S, ok: S::Mask) -> V3<S>;

    /// Facet normals `h` and weights `w` with `sum w g(h) ~ int g(h) D(h) dw_h` for `g`
    /// continuous (the energy compensation's albedo integrals): nodes of a quadrature over a
    /// map that resolves the peak.
    fn facet_quadrature(&self) -> Vec<(DVec3, f64)>;
}

/// A normalized lobe about the mirror direction of the eye, in its own frame
/// ([`mirror::frame`]): `d.z` along the mirror direction.
pub(crate) trait MirrorLobe {
    /// The lobe per steradian at the unit direction `d`, `d.z > 0`.
    fn value(&self, d: DVec3) -> f64;
    /// The density per steradian with which [`Self::sample`] draws `d`.
    fn density(&self, d: DVec3) -> f64;
    /// A direction drawn for `u1`, `u2` in `[0, 1)`.
    fn sample(&self, u1: f64, u2: f64) -> DVec3;

    /// [`Self::value`] and, when `PDF`, [`Self::density`], in lanes (any value where
    /// `d.z <= 0`: the caller masks those lanes).
    fn value_density_lanes<S: Lanes, const PDF: bool>(&self, d: V3<S>) -> (S, S);
    /// [`Self::sample`] in lanes.
    fn sample_lanes<S: Lanes>(&self, u1: S, u2: S) -> V3<S>;
}

/// A BSDF's shape without its Fresnel factor, as the BSDF type evaluates and samples it.
pub(crate) trait Reflection {
    /// `f / F(E.h)` and, when `with_pdf`, `pdf(L | E)`, for unit `l`, `e` above the surface
    /// and `h = normalize(l + e)`.
    fn value_pdf(&self, l: DVec3, e: DVec3, h: DVec3, with_pdf: bool) -> (f64, f64);
    /// A light direction drawn for the unit eye `e` above the surface, or `None`; not yet
    /// checked to be above the surface.
    fn sample(&self, e: DVec3, u1: f64, u2: f64) -> Option<DVec3>;

    /// `f / F(E.h)`, `pdf` when `PDF`, and `E.h`, in lanes, for unit `l`, `e`.
    fn value_pdf_lanes<S: Lanes, const PDF: bool>(&self, l: V3<S>, e: V3<S>) -> (S, S, S);
    /// A light direction for the lanes `ok` and whether it is above the surface.
    fn sample_lanes<S: Lanes>(&self, e: V3<S>, u1: S, u2: S, ok: S::Mask) -> (V3<S>, S::Mask);

    /// The lobe that compensates the energy this shape loses to multiple scattering, with
    /// `fresnel`'s colour; `None` for shapes that are not made of facets.
    fn compensation(&self, _fresnel: &Fresnel) -> Option<Compensation> {
        None
    }
}

/// Something done with a [`Reflection`] of any type: how code that names no model runs the
/// one a BSDF holds (`crate::model::Reflector::visit`).
pub(crate) trait Visit {
    /// What the visit returns.
    type Output;
    /// Runs on the reflection.
    fn visit<R: Reflection>(self, reflection: &R) -> Self::Output;
}

/// What one lane evaluation gives: `f` (RGB), `pdf`, and `cos(theta_L)`, all 0 where invalid.
pub(crate) struct Evaluated<S: Lanes> {
    pub(crate) f: [S; 3],
    pub(crate) pdf: S,
    pub(crate) cos_light: S,
}

/// `f` and, when `PDF`, `pdf` for unit local `l`, `e` in the lanes `ok`: the reflection's
/// value times Fresnel, with every lane that is below the surface, not finite or negative
/// set to 0.
#[inline(always)]
pub(crate) fn evaluate<R: Reflection, S: Lanes, const PDF: bool>(
    reflection: &R,
    fresnel: &FresnelLanes,
    l: V3<S>,
    e: V3<S>,
    ok: S::Mask,
) -> Evaluated<S> {
    let ok = ok & l.z.gt(zero()) & e.z.gt(zero());
    let (value, pdf, eh) = reflection.value_pdf_lanes::<S, PDF>(l, e);
    let fresnel = fresnel.eval(eh);
    let f = [fresnel[0] * value, fresnel[1] * value, fresnel[2] * value];
    // F lies in [0, 1] (up to one rounding), so f is finite and >= 0 where `value` is at
    // most half the largest float and >= 0 (false for NaN).
    let valid = ok & value.ge(zero()) & value.le(splat(f32::MAX / 2.0)) & finite_non_negative(pdf);
    Evaluated {
        f: [S::select(valid, f[0], zero()), S::select(valid, f[1], zero()), S::select(valid, f[2], zero())],
        pdf: S::select(valid, pdf, zero()),
        cos_light: S::select(valid, l.z, zero()),
    }
}

/// The half vector of unit `l`, `e` and `E.h`, in lanes.
#[inline(always)]
pub(crate) fn half_vector<S: Lanes>(l: V3<S>, e: V3<S>) -> (V3<S>, S) {
    let sum = l + e;
    let h = sum.scale(sum.fused_dot(sum).fast_rsqrt());
    (h, e.fused_dot(h))
}
