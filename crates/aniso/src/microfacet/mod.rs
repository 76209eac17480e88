//! The proposed microfacet model (section 3, eq. 6-9).

//!
//! Both forms live here: the textbook one ([`Microfacet::phi`], in a built [`Frame`]) and the
//! lane one that every batch and SIMD level runs ([`Microfacet::eval`]).

use glam::Vec3;

use crate::error::{ParamError, positive, squared_ratio};
use crate::frame::Frame;
#[cfg(doc)]
use crate::frame::direction;
use crate::lanes::{Lanes, V3};
use crate::limits::{MIN_HALF_VECTOR_LENGTH_SQUARED, is_usable_length_squared};
use crate::point::{Kernel, Point, ellipsoid_chord, guarded_quotient, point, zero};

pub(crate) mod distribution;
mod inversion;
pub mod ndf;
mod smith_table;
mod visible;

pub use ndf::TakagiNdf;

/// The ellipsoid of facet normals of eq. 6: `u^2/a^2 + v^2/b^2 + (w-c)^2/c^2 = 1`,
/// tangent to the surface at the shading point.
///
/// `a` is the semi-axis along the scratches, `b` across them, `c` along the normal.
/// Every parameter must be finite and positive; `c/a` and `c/b` must be finite.
///
/// The paper's regime is `0 < a <= b <= c` (facets tilted across the scratches outnumber
/// those tilted along them). It is documented, not enforced. The proofs of section 4.2 need:
/// - top face (eq. 18, appendix eq. 26-29): `a <= b`; the maximum at `theta = alpha` does not
///   depend on `a`;
/// - side face (eq. 22, appendix eq. 30-31): any `a`, `b`;
/// - `phi <= 2c` everywhere needs `a <= c` and `b <= c`.
///
/// In slope form (unit `H`, `s_u = h_u/h_w`, `s_v = h_v/h_w`):
/// `phi = 2c cos(theta_h) / (1 + (c s_u / a)^2 + (c s_v / b)^2)`, a lobe of width `a/c`
/// along the scratches and `b/c` across them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Microfacet {
    a: f32,
    b: f32,
    c: f32,
    /// `(c/a)^2`, `(c/b)^2` and `2c`: eq. 9 multiplied through by `c^2`.
    pub(crate) along_squared: f32,
    pub(crate) across_squared: f32,
    pub(crate) two_c: f32,
}

impl Microfacet {
    /// Creates the model; fails when a parameter is not finite and > 0, or `c/a`, `c/b`
    /// or `2c` overflow.
    pub fn new(a: f32, b: f32, c: f32) -> Result<Self, ParamError> {
        const MODEL: &str = "microfacet";
        let a = positive(MODEL, "a", a)?;
        let b = positive(MODEL, "b", b)?;
        let c = positive(MODEL, "c", c)?;
        Ok(Self {
            a,
            b,
            c,
            along_squared: squared_ratio(MODEL, "c/a", c, a)?,
            across_squared: squared_ratio(MODEL, "c/b", c, b)?,
            two_c: 2.0 * c,
        })
    }

    /// The semi-axis along the scratches.
    pub fn a(&self) -> f32 {
        self.a
    }
    /// The semi-axis across the scratches.
    pub fn b(&self) -> f32 {
        self.b
    }
    /// The semi-axis along the normal.
    pub fn c(&self) -> f32 {
        self.c
    }

    /// `phi(H)`, eq. 9: the length of the chord of the facet ellipsoid along `h`, the share of
    /// facets that face `h`. `h` need not be unit length (eq. 9 is unchanged by scaling `h`).
    ///
    /// Computed as `2c h_w |h| / ((c/a)^2 h_u^2 + (c/b)^2 h_v^2 + h_w^2)`, eq. 9 times
    /// `c^2/c^2`. No facet faces a direction with `h_w <= 0` (appendix eq. 32-33): `phi = 0`
    /// there. Non-finite `h` gives 0.
    #[inline]
    pub fn phi(&self, h: Vec3, frame: &Frame) -> f32 {
        let length_squared = h.length_squared();
        if !is_usable_length_squared(length_squared) {
            return 0.0;
        }
        let local = frame.to_local(h);
        ellipsoid_chord(local, self.along_squared, self.across_squared, self.two_c * length_squared.sqrt())
    }

    /// The specular factor at a shading point: `phi(H)` with `H = normalize(L + E)` (eq. 14)
    /// in the frame of `normal` and `tangent`.
    ///
    /// `light` and `view` point away from the surface and need not be unit length: each is
    /// normalized before forming `H`. No hemisphere masking is done here (a light or eye below
    /// the surface still gives eq. 9; see [`crate::Material`]). Degenerate input (see
    /// [`Frame::new`] and [`crate::frame::direction`]) or opposite `L` and `E` give 0.
    ///
    /// This is the production form that the batch functions run (`Self::lanes`, see
    /// [`crate::simd`]): eq. 9 multiplied through by squared lengths. [`Self::eval_in_frame`]
    /// is the textbook form.
    #[inline]
    pub fn eval(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> f32 {
        Kernel::point(self, normal, tangent, light, view)[0]
    }

    /// The textbook form of [`Self::eval`]: `phi(L + E)` in a built [`Frame`], with `light`
    /// and `view` unit length (see [`direction`]).
    #[inline]
    pub fn eval_in_frame(&self, frame: &Frame, light: Vec3, view: Vec3) -> f32 {
        let h = light + view;
        if !(h.length_squared() > MIN_HALF_VECTOR_LENGTH_SQUARED) {
            return 0.0;
        }
        self.phi(h, frame)
    }
}

impl Microfacet {
    /// Eq. 9 for `H = L/|L| + E/|E|`, multiplied through by `|N|^2 |across|^2`.
    ///
    /// With `h = L|E| + E|L|` (`H` times `|L||E|`), `h_w = h.N / |N|`, `h_u = h.across / |across|`,
    /// `h_v = h.(N x across) / (|N| |across|)`:
    /// `phi = 2c (h.N) |N| |h| |across|^2 / ((c/a)^2 (h.across)^2 |N|^2 + (c/b)^2 (h.(N x across))^2 + (h.N)^2 |across|^2)`.
    #[inline(always)]
    pub(crate) fn lanes<S: Lanes>(&self, p: &Point<S>) -> S {
        let h = p.light.scale(p.view_squared.sqrt()) + p.view.scale(p.light_squared.sqrt());
        let h_squared = h.dot(h);
        // |h|^2 = |L|^2 |E|^2 |H|^2: the light and the eye must not be opposite.
        let half_ok = h_squared.gt(S::splat(MIN_HALF_VECTOR_LENGTH_SQUARED) * (p.light_squared * p.view_squared));
        let h_w = h.dot(p.normal);
        let h_u = h.dot(p.across);
        let h_v = h.dot(p.normal.cross(p.across));
        let denominator = S::splat(self.along_squared) * (h_u * h_u) * p.normal_squared
            + S::splat(self.across_squared) * (h_v * h_v)
            + (h_w * h_w) * p.across_squared;
        let numerator = S::splat(self.two_c) * h_w * (p.normal_squared * h_squared).sqrt() * p.across_squared;
        guarded_quotient(p.directions_ok & p.frame_ok & half_ok & h_w.gt(zero()), numerator, denominator)
    }
}

impl Kernel<1> for Microfacet {
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 1] {
        [self.lanes(&point(normal, tangent, light, view))]
    }
}

/// The paper's figure 26 and cylinder parameters: `a = 1, b = 4, c = 40`.
impl Default for Microfacet {
    fn default() -> Self {
        Self::new(1.0, 4.0, 40.0).expect("the paper's parameters are valid")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_parameters_naming_them() {
        for (a, b, c, name) in
            [(0.0, 1.0, 1.0, "a"), (1.0, -1.0, 1.0, "b"), (1.0, 1.0, f32::NAN, "c"), (f32::INFINITY, 1.0, 1.0, "a")]
        {
            match Microfacet::new(a, b, c) {
                Err(ParamError::NotPositive { name: got, .. }) => assert_eq!(got, name),
                other => panic!("expected an error for {name}, got {other:?}"),
            }
        }
        assert!(matches!(Microfacet::new(1e-30, 1.0, 1e30), Err(ParamError::RatioOverflow { ratio: "c/a", .. })));
        let message = Microfacet::new(1.0, 0.0, 1.0).unwrap_err().to_string();
        assert!(message.contains("`b`") && message.contains('0'), "{message}");
    }

    #[test]
    fn accepts_parameters_outside_the_papers_regime() {
        // a > b, b > c and Ohira's p = q are valid inputs: documented, not refused.
        let frame = Frame::new(Vec3::Z, Vec3::X).unwrap();
        for (a, b, c) in [(5.0, 1.0, 40.0), (1.0, 60.0, 40.0), (80.0, 90.0, 1.0)] {
            let model = Microfacet::new(a, b, c).unwrap();
            for h in [Vec3::Z, Vec3::new(1.0, 0.2, 0.05), Vec3::new(-0.3, 0.9, 0.01)] {
                let phi = model.phi(h, &frame);
                assert!(phi.is_finite() && phi >= 0.0 && f64::from(phi) <= 2.0 * f64::from(a.max(b).max(c)));
            }
        }
        let isotropic = crate::Ohira::new(2.0, 2.0, 20.0).unwrap();
        assert!(isotropic.eval(Vec3::Z, Vec3::X, Vec3::new(1.0, 0.0, 1.0), Vec3::new(-1.0, 0.1, 1.0)) > 0.0);
    }

    #[test]
    fn phi_along_normal_is_two_c() {
        let model = Microfacet::new(1.0, 4.0, 40.0).unwrap();
        let frame = Frame::new(Vec3::Z, Vec3::X).unwrap();
        assert_eq!(model.phi(Vec3::Z, &frame), 80.0);
        assert_eq!(model.phi(Vec3::Z * 7.5, &frame), 80.0);
        assert_eq!(model.phi(-Vec3::Z, &frame), 0.0);
        assert_eq!(model.phi(Vec3::X, &frame), 0.0);
    }
}
