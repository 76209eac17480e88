//! Ohira's model (section 2, eq. 1-5): an ellipsoid lobe around the mirror direction.
//!
//! Both forms live here: the textbook one ([`Ohira::chord`] in the lobe frame of eq. 3-4) and
//! the lane one that every batch and SIMD level runs ([`Ohira::eval`]).

use glam::Vec3;

use crate::error::{ParamError, positive, squared_ratio};
use crate::frame::{Frame, direction};
use crate::lanes::{Lanes, V3};
use crate::limits::{PARALLEL_MIRROR_SINE_SQUARED, is_usable_length_squared};
use crate::microfacet::Microfacet;
use crate::point::{Kernel, Point, ellipsoid_chord, guarded_quotient, point, usable, zero};

pub mod lobe;

pub use lobe::OhiraLobe;

/// Ohira's intensity ellipsoid of eq. 5: `u^2/p^2 + v^2/q^2 + (w-r)^2/r^2 = 1` in the frame
/// `W = R`, `V = W x M`, `U = V x W` (eq. 3-4), touching the shading point.
///
/// Every parameter must be finite and positive; `r/p` and `r/q` must be finite. Ohira asks for
/// `p != q` and `p, q < r` (eq. 5); neither is enforced. `p = q` gives an isotropic lobe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ohira {
    p: f32,
    q: f32,
    r: f32,
    /// `(r/p)^2`, `(r/q)^2` and `2r`: eq. 5 multiplied through by `r^2`.
    pub(crate) along_squared: f32,
    pub(crate) across_squared: f32,
    pub(crate) two_r: f32,
}

impl Ohira {
    /// Creates the model; fails when a parameter is not finite and > 0, or `r/p`, `r/q` or
    /// `2r` overflow.
    pub fn new(p: f32, q: f32, r: f32) -> Result<Self, ParamError> {
        const MODEL: &str = "Ohira";
        let p = positive(MODEL, "p", p)?;
        let q = positive(MODEL, "q", q)?;
        let r = positive(MODEL, "r", r)?;
        Ok(Self {
            p,
            q,
            r,
            along_squared: squared_ratio(MODEL, "r/p", r, p)?,
            across_squared: squared_ratio(MODEL, "r/q", r, q)?,
            two_r: 2.0 * r,
        })
    }

    /// The Ohira lobe whose angular widths match a microfacet model: `(p, q, r) = (a, b, c/2)`.
    ///
    /// The microfacet lobe's half-width in facet slope is `a/c` along the scratches and `b/c`
    /// across them (eq. 9 in slope form). A mirror direction turns by twice its facet's tilt,
    /// so seen from the eye the lobe is `2a/c` and `2b/c` wide. Ohira's lobe around `R` is
    /// `p/r` and `q/r` wide (eq. 5 for a small angle to `R`). Equal widths give `p = a`,
    /// `q = b`, `r = c/2`. The peaks then differ: `2r = c` here against `2c` for eq. 9.
    ///
    /// Fails only where `c/2` underflows to 0 (the smallest subnormal `c`) or a ratio overflows.
    pub fn matched_to(microfacet: &Microfacet) -> Result<Self, ParamError> {
        Self::new(microfacet.a(), microfacet.b(), microfacet.c() * 0.5)
    }

    /// The semi-axis along `U`.
    pub fn p(&self) -> f32 {
        self.p
    }
    /// The semi-axis along `V` (across the scratches).
    pub fn q(&self) -> f32 {
        self.q
    }
    /// The semi-axis along `R`.
    pub fn r(&self) -> f32 {
        self.r
    }

    /// The mirror direction `R = 2(N.L)N - L` (eq. 1) for unit `normal` and `light`.
    #[inline]
    pub fn mirror(normal: Vec3, light: Vec3) -> Vec3 {
        normal * (2.0 * normal.dot(light)) - light
    }

    /// Ohira's frame around `R` (eq. 3-4): `W = normalize(R)`, `V = normalize(W x M)`,
    /// `U = V x W`, returned as `Frame { u: U, v: V, w: W }`.
    ///
    /// Where `R` is parallel to the scratch direction `M`, `W x M` vanishes and
    /// `V = normalize(W x N)` is used: `R` then lies in the tangent plane, so `W x N` is a
    /// unit vector perpendicular to `R`. `None` for a degenerate `R`.
    #[inline]
    pub fn lobe_frame(surface: &Frame, mirror: Vec3) -> Option<Frame> {
        let w = direction(mirror)?;
        let mut across = w.cross(surface.u);
        if !(across.length_squared() > PARALLEL_MIRROR_SINE_SQUARED) {
            across = w.cross(surface.w);
        }
        let across_length_squared = across.length_squared();
        if !is_usable_length_squared(across_length_squared) {
            return None;
        }
        let v = across * across_length_squared.sqrt().recip();
        Some(Frame { u: v.cross(w), v, w })
    }

    /// The chord of eq. 5 along the unit eye direction `eye`, in the lobe frame: with
    /// `e = (E.U, E.V, E.W)`, `rho = 2(e_w/r) / ((e_u/p)^2 + (e_v/q)^2 + (e_w/r)^2)`,
    /// computed as `2r e_w / ((r/p)^2 e_u^2 + (r/q)^2 e_v^2 + e_w^2)`; 0 where `e_w <= 0`.
    #[inline]
    pub fn chord(&self, eye: Vec3, lobe: &Frame) -> f32 {
        ellipsoid_chord(lobe.to_local(eye), self.along_squared, self.across_squared, self.two_r)
    }

    /// Ohira's specular factor at a shading point: the chord of the ellipsoid around `R`
    /// along the eye direction.
    ///
    /// The scratch direction `M` is the tangent projected into the tangent plane (as in
    /// [`Frame::new`]). `light` and `view` need not be unit length. No hemisphere masking.
    /// Degenerate input gives 0.
    ///
    /// This is the production form the batch functions run; [`Self::eval_in_frame`] is the
    /// textbook form.
    #[inline]
    pub fn eval(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> f32 {
        Kernel::point(self, normal, tangent, light, view)[0]
    }

    /// The textbook form of [`Self::eval`], in a built surface frame with unit `light` and
    /// `view`.
    #[inline]
    pub fn eval_in_frame(&self, frame: &Frame, light: Vec3, view: Vec3) -> f32 {
        match Self::lobe_frame(frame, Self::mirror(frame.w, light)) {
            Some(lobe) => self.chord(view, &lobe),
            None => 0.0,
        }
    }
}

impl Ohira {
    /// Eq. 1-5 multiplied through by the squared lengths.
    ///
    /// `R = 2(N.L)N - L|N|^2` (eq. 1, times `|N|^2 |L|`), `V = R x across` (eq. 3, unnormalized;
    /// `R x N` where `R` is parallel to the scratches), `U = V x R` (eq. 4, `|V||R|` long):
    /// `rho = 2r (E.R) |E| |R| |V|^2 / ((r/p)^2 (E.U)^2 + (r/q)^2 (E.V)^2 |R|^2 + (E.R)^2 |V|^2)`.
    #[inline(always)]
    pub(crate) fn lanes<S: Lanes>(&self, p: &Point<S>) -> S {
        let mirror = p.normal.scale(S::splat(2.0) * p.normal.dot(p.light)) - p.light.scale(p.normal_squared);
        let mirror_squared = mirror.dot(mirror);
        let across_scratches = mirror.cross(p.across);
        let not_parallel = across_scratches
            .dot(across_scratches)
            .gt(S::splat(PARALLEL_MIRROR_SINE_SQUARED) * mirror_squared * p.across_squared);
        let v = V3::select(not_parallel, across_scratches, mirror.cross(p.normal));
        let v_squared = v.dot(v);
        let u = v.cross(mirror);
        let (e_u, e_v, e_w) = (p.view.dot(u), p.view.dot(v), p.view.dot(mirror));
        let denominator = S::splat(self.along_squared) * (e_u * e_u)
            + S::splat(self.across_squared) * (e_v * e_v) * mirror_squared
            + (e_w * e_w) * v_squared;
        let numerator = S::splat(self.two_r) * e_w * (p.view_squared * mirror_squared).sqrt() * v_squared;
        let ok = p.directions_ok & p.frame_ok & usable(mirror_squared) & usable(v_squared) & e_w.gt(zero());
        guarded_quotient(ok, numerator, denominator)
    }
}

impl Kernel<1> for Ohira {
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 1] {
        [self.lanes(&point(normal, tangent, light, view))]
    }
}

/// Matched to the default microfacet model: `(p, q, r) = (1, 4, 20)`.
impl Default for Ohira {
    fn default() -> Self {
        Self::matched_to(&Microfacet::default()).expect("the default parameters match")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peak_along_mirror_is_two_r() {
        let model = Ohira::new(1.0, 4.0, 20.0).unwrap();
        let light = Vec3::new(1.0, 0.0, 1.0).normalize();
        let mirror = Vec3::new(-1.0, 0.0, 1.0).normalize();
        let value = model.eval(Vec3::Z, Vec3::Y, light, mirror);
        assert!((value - 40.0).abs() < 1e-4, "{value}");
        assert_eq!(model.eval(Vec3::Z, Vec3::Y, light, -mirror), 0.0);
    }

    #[test]
    fn mirror_parallel_to_scratches_uses_fallback_frame() {
        let model = Ohira::new(1.0, 4.0, 20.0).unwrap();
        // Grazing light along the scratches: R = -L lies along M.
        let value = model.eval(Vec3::Z, Vec3::X, Vec3::X, -Vec3::X);
        assert!(value.is_finite());
        assert!((value - 40.0).abs() < 1e-4, "{value}");
    }

    #[test]
    fn matching_a_tiny_c_is_an_error_not_a_panic() {
        let tiny = Microfacet::new(1e-45, 1e-45, 1e-45).unwrap();
        assert!(Ohira::matched_to(&tiny).is_err());
    }

    #[test]
    fn matched_parameters() {
        let m = Ohira::matched_to(&Microfacet::new(1.0, 4.0, 40.0).unwrap()).unwrap();
        assert_eq!((m.p(), m.q(), m.r()), (1.0, 4.0, 20.0));
    }
}
