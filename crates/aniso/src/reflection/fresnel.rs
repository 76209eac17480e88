//! A conductor's Fresnel reflectance (beyond the paper): Schlick's approximation with an RGB
//! `F0`, and `F0` presets from measured complex indices of refraction.

use glam::{DVec3, Vec3};

use crate::error::ParamError;
use crate::lane_math::splat;
use crate::lanes::Lanes;
use crate::point::zero;

/// Schlick's `F = F0 + (1 - F0) (1 - cos)^5`; `F0 = (1, 1, 1)` gives `F = 1` exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schlick {
    f0: DVec3,
}

impl Schlick {
    /// `F0`, each component finite and in `[0, 1]`.
    pub fn new(f0: Vec3) -> Result<Self, ParamError> {
        for value in f0.to_array() {
            if !(value.is_finite() && (0.0..=1.0).contains(&value)) {
                return Err(ParamError::OutOfRange { model: "Fresnel", name: "F0", value, low: 0.0, high: 1.0 });
            }
        }
        Ok(Self { f0: f0.as_dvec3() })
    }

    /// `F0`.
    pub fn f0(&self) -> Vec3 {
        self.f0.as_vec3()
    }

    /// `F(cos)` for the cosine between the eye and the facet normal (clamped to `[0, 1]`).
    #[inline]
    pub fn eval(&self, cos: f64) -> DVec3 {
        let m = (1.0 - cos.clamp(0.0, 1.0)).powi(5);
        self.f0 + (DVec3::ONE - self.f0) * m
    }

    /// The same in `f32` lanes.
    pub(crate) fn lanes(&self) -> SchlickLanes {
        SchlickLanes { f0: self.f0().to_array() }
    }
}

/// [`Schlick`] in lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SchlickLanes {
    f0: [f32; 3],
}

impl SchlickLanes {
    /// `F(cos)` per channel, `cos = E.h`.
    #[inline(always)]
    pub(crate) fn eval<S: Lanes>(&self, cos: S) -> [S; 3] {
        // cos = E.h >= 0 up to rounding wherever the result is used.
        let m = (splat::<S>(1.0) - cos).max(zero());
        let m2 = m * m;
        let m5 = m2 * m2 * m;
        // Written out: array `map` is a function of its own, compiled without the SIMD
        // features, so the lane operations inside it would not inline.
        let [r, g, b] = self.f0;
        [schlick(r, m5), schlick(g, m5), schlick(b, m5)]
    }
}

/// Schlick's `F0 + (1 - F0) m5` for one channel, `m5 = (1 - cos)^5`.
#[inline(always)]
fn schlick<S: Lanes>(f0: f32, m5: S) -> S {
    splat::<S>(1.0 - f0).mul_add(m5, splat(f0))
}

/// Metals with measured complex indices of refraction `n + ik` near the RGB primaries,
/// `F0 = ((n-1)^2 + k^2) / ((n+1)^2 + k^2)` at normal incidence.
///
/// Values are the tabulated points nearest 650, 550 and 450 nm of the refractiveindex.info
/// database (public domain): aluminium at 652, 564 and 443 nm from A. D. Rakić, Appl. Opt.
/// 34, 4755 (1995); iron (for steel) and chromium at 659, 549 and 451 nm from P. B. Johnson
/// and R. W. Christy, Phys. Rev. B 9, 5056 (1974); gold and copper at 660, 549 and 451 nm
/// from P. B. Johnson and R. W. Christy, Phys. Rev. B 6, 4370 (1972).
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
}

impl Metal {
    /// Every preset.
    pub const ALL: [Metal; 5] = [Metal::Aluminium, Metal::Steel, Metal::Chrome, Metal::Gold, Metal::Copper];

    /// The preset's name, as options spell it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Aluminium => "aluminium",
            Self::Steel => "steel",
            Self::Chrome => "chrome",
            Self::Gold => "gold",
            Self::Copper => "copper",
        }
    }

    /// The preset named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|metal| metal.name() == name)
    }

    /// `(n, k)` at 650, 550 and 450 nm.
    #[allow(clippy::approx_constant)] // measured data: chromium's k = 3.14 at 451 nm
    pub fn index_of_refraction(self) -> [(f32, f32); 3] {
        match self {
            Self::Aluminium => [(1.572, 7.735), (1.073, 6.784), (0.608, 5.368)],
            Self::Steel => [(2.92, 3.10), (2.95, 2.93), (2.59, 2.77)],
            Self::Chrome => [(3.09, 3.34), (3.18, 3.33), (2.33, 3.14)],
            Self::Gold => [(0.14, 3.697), (0.43, 2.455), (1.38, 1.914)],
            Self::Copper => [(0.22, 3.747), (1.02, 2.577), (1.24, 2.397)],
        }
    }

    /// `F0` per RGB channel from [`Self::index_of_refraction`].
    pub fn f0(self) -> Vec3 {
        let f0 = |(n, k): (f32, f32)| ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
        let [r, g, b] = self.index_of_refraction();
        Vec3::new(f0(r), f0(g), f0(b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_agree_with_published_f0_values() {
        // Linear F0 from N. Hoffman, "Physics and Math of Shading" (SIGGRAPH 2013 course), an
        // independent tabulation from other measurements and spectral averaging: within 0.09
        // per channel (gold's blue and iron differ most between data sets).
        for (metal, published) in [
            (Metal::Aluminium, [0.913, 0.922, 0.924]),
            (Metal::Gold, [1.0, 0.766, 0.336]),
            (Metal::Copper, [0.955, 0.638, 0.538]),
            (Metal::Steel, [0.562, 0.565, 0.578]),
            (Metal::Chrome, [0.549, 0.556, 0.554]),
        ] {
            let f0 = metal.f0().to_array();
            for (got, want) in f0.iter().zip(published) {
                assert!((got - want).abs() <= 0.09, "{metal:?}: {f0:?} vs {published:?}");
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
