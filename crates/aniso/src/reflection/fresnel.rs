//! A conductor's Fresnel reflectance `F(cos)`, `cos = E.h` (beyond the paper): the exact
//! unpolarized reflectance of a complex index of refraction `eta + i k` ([`ComplexIor`]),
//! Hoffman's F82-tint model ([`F82Tint`], as OpenPBR specifies it), Schlick's approximation
//! ([`Schlick`]), and presets from measured metals ([`Metal`]). Each in `f64` (the reference)
//! and in `f32` lanes (`FresnelLanes`).

use glam::{DVec3, Vec3};

use crate::error::ParamError;
use crate::lane_math::splat;
use crate::lanes::Lanes;
use crate::point::zero;

/// A conductor's Fresnel term of any kind. Every kind gives `F` per RGB channel in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fresnel {
    /// Schlick's approximation.
    Schlick(Schlick),
    /// The exact reflectance of a complex index of refraction.
    Conductor(ComplexIor),
    /// Hoffman's F82-tint model.
    F82Tint(F82Tint),
}

impl Fresnel {
    /// `F(cos)` per channel for the cosine between the eye and the facet normal (clamped to
    /// `[0, 1]`).
    pub fn eval(&self, cos: f64) -> DVec3 {
        match self {
            Self::Schlick(schlick) => schlick.eval(cos),
            Self::Conductor(ior) => ior.eval(cos),
            Self::F82Tint(f82) => f82.eval(cos),
        }
    }

    /// The reflectance at normal incidence, `F(1)`.
    pub fn normal_incidence(&self) -> Vec3 {
        self.eval(1.0).as_vec3()
    }

    /// Its kind.
    pub fn kind(&self) -> FresnelKind {
        match self {
            Self::Schlick(_) => FresnelKind::Schlick,
            Self::Conductor(_) => FresnelKind::Conductor,
            Self::F82Tint(_) => FresnelKind::F82Tint,
        }
    }

    /// The term of `kind` from its parameters in [`FresnelKind::parameter_names`]' order:
    /// the count first ([`ParamError::Count`]), then each value's domain.
    pub fn with_parameters(kind: FresnelKind, parameters: &[f32]) -> Result<Self, ParamError> {
        let expected = kind.parameter_names().len();
        if parameters.len() != expected {
            return Err(ParamError::Count { model: "Fresnel", expected, found: parameters.len() });
        }
        let colour = |start: usize| Vec3::from_slice(&parameters[start..start + 3]);
        Ok(match kind {
            FresnelKind::Schlick => Schlick::new(colour(0))?.into(),
            FresnelKind::Conductor => ComplexIor::new(colour(0), colour(3))?.into(),
            FresnelKind::F82Tint => F82Tint::new(colour(0), colour(3))?.into(),
        })
    }

    /// Its parameters, in [`FresnelKind::parameter_names`]' order.
    pub fn parameters(&self) -> Vec<f32> {
        let colours = match self {
            Self::Schlick(schlick) => vec![schlick.f0()],
            Self::Conductor(ior) => vec![ior.eta(), ior.k()],
            Self::F82Tint(f82) => vec![f82.f0(), f82.tint()],
        };
        colours.iter().flat_map(|c| c.to_array()).collect()
    }

    /// The same in `f32` lanes.
    pub(crate) fn lanes(&self) -> FresnelLanes {
        match self {
            Self::Schlick(schlick) => FresnelLanes::Schlick { f0: schlick.f0().to_array() },
            Self::Conductor(ior) => {
                let (eta, k) = (ior.eta, ior.k);
                let real = (eta * eta - k * k).as_vec3().to_array();
                let cross = (4.0 * eta * eta * k * k).as_vec3().to_array();
                FresnelLanes::Conductor { real, cross }
            }
            Self::F82Tint(f82) => {
                FresnelLanes::F82Tint { f0: f82.f0.as_vec3().to_array(), a: f82.a.as_vec3().to_array() }
            }
        }
    }
}

/// The kinds of [`Fresnel`], with their names and parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FresnelKind {
    /// [`Schlick`].
    Schlick,
    /// [`ComplexIor`].
    Conductor,
    /// [`F82Tint`].
    F82Tint,
}

impl FresnelKind {
    /// Every kind.
    pub const ALL: [FresnelKind; 3] = [FresnelKind::Schlick, FresnelKind::Conductor, FresnelKind::F82Tint];

    /// The name, as options and scene files spell it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Schlick => "schlick",
            Self::Conductor => "conductor",
            Self::F82Tint => "f82-tint",
        }
    }

    /// The kind named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|kind| kind.name() == name)
    }

    /// The parameters' names, one per RGB channel.
    pub fn parameter_names(self) -> &'static [&'static str] {
        match self {
            Self::Schlick => &["F0.r", "F0.g", "F0.b"],
            Self::Conductor => &["eta.r", "eta.g", "eta.b", "k.r", "k.g", "k.b"],
            Self::F82Tint => &["F0.r", "F0.g", "F0.b", "tint.r", "tint.g", "tint.b"],
        }
    }
}

impl From<Schlick> for Fresnel {
    fn from(schlick: Schlick) -> Self {
        Self::Schlick(schlick)
    }
}

impl From<ComplexIor> for Fresnel {
    fn from(ior: ComplexIor) -> Self {
        Self::Conductor(ior)
    }
}

impl From<F82Tint> for Fresnel {
    fn from(f82: F82Tint) -> Self {
        Self::F82Tint(f82)
    }
}

/// Checks that every component of a colour parameter is finite and in `[0, 1]`.
fn unit_colour(name: &'static str, colour: Vec3) -> Result<DVec3, ParamError> {
    for value in colour.to_array() {
        if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
            return Err(ParamError::OutOfRange { model: "Fresnel", name, value, low: 0.0, high: 1.0 });
        }
    }
    Ok(colour.as_dvec3())
}

/// Schlick's `F = F0 + (1 - F0) (1 - cos)^5`; `F0 = (1, 1, 1)` gives `F = 1` exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schlick {
    f0: DVec3,
}

impl Schlick {
    /// `F0`, each component finite and in `[0, 1]`.
    pub fn new(f0: Vec3) -> Result<Self, ParamError> {
        Ok(Self { f0: unit_colour("F0", f0)? })
    }

    /// `F0`.
    pub fn f0(&self) -> Vec3 {
        self.f0.as_vec3()
    }

    /// `F(cos)`, `cos` clamped to `[0, 1]`.
    #[inline]
    pub fn eval(&self, cos: f64) -> DVec3 {
        schlick_f64(self.f0, cos.clamp(0.0, 1.0))
    }
}

/// Schlick's `F0 + (1 - F0)(1 - cos)^5` in `f64`, for `cos` in `[0, 1]` (the lanes: `schlick`).
#[inline]
fn schlick_f64(f0: DVec3, cos: f64) -> DVec3 {
    f0 + (DVec3::ONE - f0) * (1.0 - cos).powi(5)
}

/// The unpolarized Fresnel reflectance of a conductor with the complex index of refraction
/// `eta + i k` per channel (relative to the outside medium): the mean of `|r_s|^2` and
/// `|r_p|^2`, written in real arithmetic. With `a^2 + b^2 = sqrt((eta^2 - k^2 - sin^2)^2 +
/// 4 eta^2 k^2)` and `a^2 = (a^2 + b^2 + eta^2 - k^2 - sin^2) / 2`:
/// `R_s = (a^2 + b^2 + cos^2 - 2 a cos) / (a^2 + b^2 + cos^2 + 2 a cos)`,
/// `R_p = R_s ((a^2 + b^2) cos^2 + sin^4 - 2 a cos sin^2) / ((a^2 + b^2) cos^2 + sin^4 + 2 a cos sin^2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplexIor {
    eta: DVec3,
    k: DVec3,
}

impl ComplexIor {
    /// `eta` finite and `> 0`, the extinction `k` finite and `>= 0`, per channel.
    pub fn new(eta: Vec3, k: Vec3) -> Result<Self, ParamError> {
        for (eta, k) in eta.to_array().into_iter().zip(k.to_array()) {
            if !(eta.is_finite() && eta > 0.0) {
                return Err(ParamError::NotPositive { model: "Fresnel", name: "eta", value: eta });
            }
            if !(k.is_finite() && k >= 0.0) {
                return Err(ParamError::Negative { model: "Fresnel", name: "k", value: k });
            }
        }
        Ok(Self { eta: eta.as_dvec3(), k: k.as_dvec3() })
    }

    /// The real part `eta` per channel.
    pub fn eta(&self) -> Vec3 {
        self.eta.as_vec3()
    }

    /// The extinction coefficient `k` per channel.
    pub fn k(&self) -> Vec3 {
        self.k.as_vec3()
    }

    /// `F(cos)`, `cos` clamped to `[0, 1]`.
    pub fn eval(&self, cos: f64) -> DVec3 {
        let cos = cos.clamp(0.0, 1.0);
        let channel = |eta: f64, k: f64| {
            let real = eta * eta - k * k;
            conductor_reflectance(cos, real, 4.0 * eta * eta * k * k)
        };
        DVec3::new(channel(self.eta.x, self.k.x), channel(self.eta.y, self.k.y), channel(self.eta.z, self.k.z))
    }

    /// The reflectance at normal incidence, `((eta - 1)^2 + k^2) / ((eta + 1)^2 + k^2)`.
    pub fn f0(&self) -> Vec3 {
        let f0 = |eta: f64, k: f64| ((eta - 1.0).powi(2) + k * k) / ((eta + 1.0).powi(2) + k * k);
        DVec3::new(f0(self.eta.x, self.k.x), f0(self.eta.y, self.k.y), f0(self.eta.z, self.k.z)).as_vec3()
    }
}

/// One channel of [`ComplexIor::eval`] from `real = eta^2 - k^2` and `cross = 4 eta^2 k^2`.
fn conductor_reflectance(cos: f64, real: f64, cross: f64) -> f64 {
    let cos2 = cos * cos;
    let sin2 = 1.0 - cos2;
    let t = real - sin2;
    let a2b2 = (t * t + cross).sqrt();
    let a = (0.5 * (a2b2 + t)).max(0.0).sqrt();
    let (t1, t2) = (a2b2 + cos2, 2.0 * cos * a);
    // `t1 + t2 = 0` only at grazing incidence on a medium matching the outside: F = 1 there.
    if !(t1 + t2 > 0.0) {
        return 1.0;
    }
    let rs = (t1 - t2) / (t1 + t2);
    let (t3, t4) = (a2b2 * cos2 + sin2 * sin2, t2 * sin2);
    let rp = rs * (t3 - t4) / (t3 + t4);
    (0.5 * (rs + rp)).clamp(0.0, 1.0)
}

/// The cosine at which F82-tint sets its tint: `1/7`, `theta = 81.79°` (OpenPBR).
pub const F82_COS: f64 = 1.0 / 7.0;

/// Hoffman's F82-tint model ("Generalization of Adobe's Fresnel model", 2023, as OpenPBR's
/// metal specifies it): Schlick's term less a correction that peaks at `cos = 1/7`,
/// `F(cos) = F0 + (1 - F0) (1 - cos)^5 - a cos (1 - cos)^6`, `a` chosen so that
/// `F(1/7) = tint F_Schlick(1/7)`: `a = F_Schlick(1/7) (1 - tint) / (1/7 (6/7)^6)`. Clamped
/// to `[0, 1]` (a dark `F0` with a dark tint would go below 0 between 10° and 80°).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct F82Tint {
    f0: DVec3,
    tint: DVec3,
    a: DVec3,
}

impl F82Tint {
    /// `F0` and the tint, each component finite and in `[0, 1]`.
    pub fn new(f0: Vec3, tint: Vec3) -> Result<Self, ParamError> {
        let (f0, tint) = (unit_colour("F0", f0)?, unit_colour("tint", tint)?);
        let a = schlick_f64(f0, F82_COS) * (DVec3::ONE - tint) / (F82_COS * (1.0 - F82_COS).powi(6));
        Ok(Self { f0, tint, a })
    }

    /// `F0`.
    pub fn f0(&self) -> Vec3 {
        self.f0.as_vec3()
    }

    /// The tint at `cos = 1/7`.
    pub fn tint(&self) -> Vec3 {
        self.tint.as_vec3()
    }

    /// The F82-tint term that equals the conductor `ior` at normal incidence and at
    /// `cos = 1/7`: `F0 = F(1)`, `tint = F(1/7) / F_Schlick(1/7)` (clamped to `[0, 1]`; a
    /// conductor above Schlick's curve there keeps tint 1).
    pub fn matching(ior: &ComplexIor) -> Self {
        let f0 = ior.eval(1.0);
        let tint = (ior.eval(F82_COS) / schlick_f64(f0, F82_COS)).clamp(DVec3::ZERO, DVec3::ONE);
        Self::new(f0.as_vec3(), tint.as_vec3()).expect("F0 and tint of a conductor lie in [0, 1]")
    }

    /// `F(cos)`, `cos` clamped to `[0, 1]`.
    pub fn eval(&self, cos: f64) -> DVec3 {
        let cos = cos.clamp(0.0, 1.0);
        let m = 1.0 - cos;
        let value = self.f0 + (DVec3::ONE - self.f0) * m.powi(5) - self.a * (cos * m.powi(6));
        value.clamp(DVec3::ZERO, DVec3::ONE)
    }
}

/// [`Fresnel`] in lanes, with what each kind can precompute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FresnelLanes {
    Schlick { f0: [f32; 3] },
    Conductor { real: [f32; 3], cross: [f32; 3] },
    F82Tint { f0: [f32; 3], a: [f32; 3] },
}

impl FresnelLanes {
    /// `F(cos)` per channel, `cos = E.h`.
    #[inline(always)]
    pub(crate) fn eval<S: Lanes>(&self, cos: S) -> [S; 3] {
        // cos = E.h lies in [0, 1] up to rounding wherever the result is used.
        let cos = cos.max(zero()).min(splat(1.0));
        let m = splat::<S>(1.0) - cos;
        let m2 = m * m;
        let m5 = m2 * m2 * m;
        // Written out, channel by channel: array `map` is a function of its own, compiled
        // without the SIMD features, so the lane operations inside it would not inline.
        match *self {
            Self::Schlick { f0: [r, g, b] } => [schlick(r, m5), schlick(g, m5), schlick(b, m5)],
            Self::Conductor { real, cross } => {
                let cos2 = cos * cos;
                let sin2 = splat::<S>(1.0) - cos2;
                [
                    conductor_lanes(cos, cos2, sin2, real[0], cross[0]),
                    conductor_lanes(cos, cos2, sin2, real[1], cross[1]),
                    conductor_lanes(cos, cos2, sin2, real[2], cross[2]),
                ]
            }
            Self::F82Tint { f0, a } => {
                let cos_m6 = cos * m5 * m;
                [
                    f82_lanes(f0[0], a[0], m5, cos_m6),
                    f82_lanes(f0[1], a[1], m5, cos_m6),
                    f82_lanes(f0[2], a[2], m5, cos_m6),
                ]
            }
        }
    }
}

/// Schlick's `F0 + (1 - F0) m5` for one channel, `m5 = (1 - cos)^5`.
#[inline(always)]
fn schlick<S: Lanes>(f0: f32, m5: S) -> S {
    splat::<S>(1.0 - f0).mul_add(m5, splat(f0))
}

/// [`conductor_reflectance`] in lanes.
#[inline(always)]
fn conductor_lanes<S: Lanes>(cos: S, cos2: S, sin2: S, real: f32, cross: f32) -> S {
    let t = splat::<S>(real) - sin2;
    let a2b2 = t.mul_add(t, splat(cross)).sqrt();
    let a = (splat::<S>(0.5) * (a2b2 + t)).max(zero()).sqrt();
    let (t1, t2) = (a2b2 + cos2, (cos + cos) * a);
    let rs = (t1 - t2) / (t1 + t2);
    let (t3, t4) = (a2b2.mul_add(cos2, sin2 * sin2), t2 * sin2);
    let rp = rs * (t3 - t4) / (t3 + t4);
    let f = splat::<S>(0.5) * (rs + rp);
    // 0/0 only at grazing incidence on a medium matching the outside (F = 1); `max` and
    // `min` take the number over the NaN.
    S::select((t1 + t2).gt(zero()), f.max(zero()).min(splat(1.0)), splat(1.0))
}

/// One channel of F82-tint, `F0 + (1 - F0) m5 - a cos m^6`, clamped to `[0, 1]`.
#[inline(always)]
fn f82_lanes<S: Lanes>(f0: f32, a: f32, m5: S, cos_m6: S) -> S {
    let value = schlick(f0, m5) - splat::<S>(a) * cos_m6;
    value.max(zero()).min(splat(1.0))
}

/// Metals with measured complex indices of refraction `eta + i k` near the RGB primaries: each
/// channel is the tabulated point nearest 650, 550 and 450 nm (no spectral averaging).
///
/// Sources, as tabulated in the refractiveindex.info database (public domain):
/// - aluminium at 652, 564 and 443 nm: A. D. Rakić, Appl. Opt. 34, 4755 (1995);
/// - iron (for steel), chromium, titanium and nickel at 659, 549 and 451 nm: P. B. Johnson and
///   R. W. Christy, Phys. Rev. B 9, 5056 (1974);
/// - gold, copper and silver at 660, 549 and 451 nm: P. B. Johnson and R. W. Christy, Phys.
///   Rev. B 6, 4370 (1972);
/// - brass (Cu70Zn30) at 650, 550 and 450 nm: M. R. Querry, *Optical constants*, report
///   CRDC-CR-85034 (1985), the table pbrt-v4 ships as `CuZn`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Metal {
    /// Aluminium (Rakić 1995).
    Aluminium,
    /// Steel, as iron (Johnson and Christy 1974).
    Steel,
    /// Chromium (Johnson and Christy 1974).
    Chrome,
    /// Gold (Johnson and Christy 1972).
    Gold,
    /// Copper (Johnson and Christy 1972).
    Copper,
    /// Silver (Johnson and Christy 1972).
    Silver,
    /// Titanium (Johnson and Christy 1974).
    Titanium,
    /// Nickel (Johnson and Christy 1974).
    Nickel,
    /// Brass, Cu70Zn30 (Querry 1985).
    Brass,
}

impl Metal {
    /// Every preset.
    pub const ALL: [Metal; 9] = [
        Metal::Aluminium,
        Metal::Steel,
        Metal::Chrome,
        Metal::Gold,
        Metal::Copper,
        Metal::Silver,
        Metal::Titanium,
        Metal::Nickel,
        Metal::Brass,
    ];

    /// The preset's name, as options spell it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Aluminium => "aluminium",
            Self::Steel => "steel",
            Self::Chrome => "chrome",
            Self::Gold => "gold",
            Self::Copper => "copper",
            Self::Silver => "silver",
            Self::Titanium => "titanium",
            Self::Nickel => "nickel",
            Self::Brass => "brass",
        }
    }

    /// The preset named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|metal| metal.name() == name)
    }

    /// `(eta, k)` near 650, 550 and 450 nm.
    #[allow(clippy::approx_constant)] // measured data: chromium's k = 3.14 at 451 nm
    pub fn index_of_refraction(self) -> [(f32, f32); 3] {
        match self {
            Self::Aluminium => [(1.572, 7.735), (1.073, 6.784), (0.608, 5.368)],
            Self::Steel => [(2.92, 3.10), (2.95, 2.93), (2.59, 2.77)],
            Self::Chrome => [(3.09, 3.34), (3.18, 3.33), (2.33, 3.14)],
            Self::Gold => [(0.14, 3.697), (0.43, 2.455), (1.38, 1.914)],
            Self::Copper => [(0.22, 3.747), (1.02, 2.577), (1.24, 2.397)],
            Self::Silver => [(0.05, 4.483), (0.06, 3.586), (0.04, 2.657)],
            Self::Titanium => [(2.76, 3.84), (2.54, 3.43), (2.27, 3.04)],
            Self::Nickel => [(1.99, 4.26), (1.92, 3.61), (1.73, 2.95)],
            Self::Brass => [(0.444, 3.695), (0.527, 2.765), (1.094, 1.829)],
        }
    }

    /// The measured conductor: [`ComplexIor`] of [`Self::index_of_refraction`].
    pub fn conductor(self) -> ComplexIor {
        let [r, g, b] = self.index_of_refraction();
        let ior = ComplexIor::new(Vec3::new(r.0, g.0, b.0), Vec3::new(r.1, g.1, b.1));
        ior.expect("measured indices are finite, eta > 0 and k >= 0")
    }

    /// `F0` per RGB channel, the normal-incidence reflectance of [`Self::conductor`]: the
    /// Schlick preset, equal to the exact conductor at normal incidence.
    pub fn f0(self) -> Vec3 {
        self.conductor().f0()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_agree_with_published_f0_values() {
        // Linear F0 from N. Hoffman, "Physics and Math of Shading" (SIGGRAPH 2013 course), an
        // independent tabulation from other measurements and spectral averaging: within 0.1
        // per channel (titanium, gold's blue and iron differ most between data sets). Brass
        // is not in that table.
        for (metal, published) in [
            (Metal::Aluminium, [0.913, 0.922, 0.924]),
            (Metal::Gold, [1.0, 0.766, 0.336]),
            (Metal::Copper, [0.955, 0.638, 0.538]),
            (Metal::Steel, [0.562, 0.565, 0.578]),
            (Metal::Chrome, [0.549, 0.556, 0.554]),
            (Metal::Silver, [0.972, 0.960, 0.915]),
            (Metal::Titanium, [0.542, 0.497, 0.449]),
            (Metal::Nickel, [0.660, 0.609, 0.526]),
        ] {
            let f0 = metal.f0().to_array();
            for (got, want) in f0.iter().zip(published) {
                assert!((got - want).abs() <= 0.1, "{metal:?}: {f0:?} vs {published:?}");
            }
            assert_eq!(Metal::from_name(metal.name()), Some(metal));
        }
    }

    #[test]
    fn schlick_is_exact_at_the_ends_and_refuses_bad_f0() {
        let f = Schlick::new(Vec3::new(0.9, 0.5, 0.1)).unwrap();
        assert_eq!(f.eval(1.0), DVec3::new(0.9, 0.5, 0.1).as_vec3().as_dvec3());
        assert_eq!(f.eval(0.0), DVec3::ONE);
        assert_eq!(Schlick::new(Vec3::ONE).unwrap().eval(0.37), DVec3::ONE);
        for bad in [Vec3::new(1.2, 0.5, 0.5), Vec3::new(0.5, f32::NAN, 0.5), Vec3::new(-0.1, 0.5, 0.5)] {
            assert!(Schlick::new(bad).is_err());
        }
    }
}
