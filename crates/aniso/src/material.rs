//! The colour equation, eq. 7, and the paper's plastic and metal presets.

use glam::Vec3;

use crate::error::ParamError;
use crate::lanes::{Lanes, V3};
use crate::model::Specular;
use crate::point::{Kernel, guarded_quotient, point, zero};

/// A surface under eq. 7: `C = (d + k_d cos(theta)) (C_d + k phi(H) C_s)`.
///
/// - `d` the ambient share, `k_d` the diffuse coefficient (the paper reuses `a` for it),
///   `theta` the angle between `L` and `N`, `C_d` the object colour, `k` the specular
///   constant, `C_s` the specular colour, `phi` the [`Specular`] model.
///
/// Hemisphere masking, where the paper is silent: `cos(theta)` is clamped at 0, and the
/// specular term counts only where both the light and the eye are above the surface
/// (`N.L > 0` and `N.E > 0`). A light below the surface therefore leaves the ambient colour
/// `d C_d` (black for metal); so does a degenerate normal, light or eye. A degenerate tangent
/// removes only the specular term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    ambient: f32,
    diffuse: f32,
    specular: f32,
    colour: Vec3,
    specular_colour: Vec3,
    model: Specular,
}

fn non_negative(name: &'static str, value: f32) -> Result<f32, ParamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ParamError::Negative { model: "material", name, value })
    }
}

fn colour(name: &'static str, value: Vec3) -> Result<Vec3, ParamError> {
    for component in value.to_array() {
        non_negative(name, component)?;
    }
    Ok(value)
}

impl Material {
    /// Ambient share `d` of the plastic preset (`d << k_d`).
    pub const PLASTIC_AMBIENT: f32 = 0.05;
    /// Diffuse coefficient `k_d` of both presets.
    pub const DIFFUSE: f32 = 0.9;
    /// Specular constant `k` of both presets, taken per unit of the lobe's peak: the
    /// highlight's brightest specular value is `k * peak = 0.9`.
    pub const SPECULAR_PER_PEAK: f32 = 0.9;

    /// A material from eq. 7's coefficients; each must be finite and `>= 0`, colours too, and
    /// the model one with the local-shading form ([`crate::ModelKind::has_local_shading`]);
    /// together they must keep eq. 7 finite: `(d + k_d) (max C_d + k bound max C_s)` within
    /// `f32` (see [`Specular::bound`]).
    pub fn new(
        ambient: f32,
        diffuse: f32,
        specular: f32,
        colour_value: Vec3,
        specular_colour: Vec3,
        model: Specular,
    ) -> Result<Self, ParamError> {
        if !model.kind().has_local_shading() {
            return Err(ParamError::NoLocalShading { model: model.kind().name() });
        }
        let material = Self {
            ambient: non_negative("d", ambient)?,
            diffuse: non_negative("k_d", diffuse)?,
            specular: non_negative("k", specular)?,
            colour: colour("C_d", colour_value)?,
            specular_colour: colour("C_s", specular_colour)?,
            model,
        };
        // Every intermediate of the kernel's eq. 7 at its largest: the lit factor, the specular
        // term, the sum, and the product. Half of f32::MAX leaves room for rounding.
        let lit = f64::from(material.ambient) + f64::from(material.diffuse);
        let specular_term = f64::from(material.specular) * model.bound();
        let sum = f64::from(material.colour.max_element())
            + specular_term * f64::from(material.specular_colour.max_element());
        let brightest = [lit, specular_term, sum, lit * sum].into_iter().fold(0.0, f64::max);
        if brightest > f64::from(f32::MAX) / 2.0 {
            return Err(ParamError::Overflow { value: brightest });
        }
        Ok(material)
    }

    /// Plastic (section 3): `C_d` the object's colour, `C_s` white.
    pub fn plastic(colour_value: Vec3, model: Specular) -> Result<Self, ParamError> {
        let k = Self::SPECULAR_PER_PEAK / model.peak();
        Self::new(Self::PLASTIC_AMBIENT, Self::DIFFUSE, k, colour_value, Vec3::ONE, model)
    }

    /// Metal (section 3): no diffuse colour (`C_d = 0`), only the specular term, coloured by
    /// the metal's `C_s`. A small ambient share keeps eq. 7's first factor.
    pub fn metal(specular_colour: Vec3, model: Specular) -> Result<Self, ParamError> {
        let k = Self::SPECULAR_PER_PEAK / model.peak();
        Self::new(Self::PLASTIC_AMBIENT, Self::DIFFUSE, k, Vec3::ZERO, specular_colour, model)
    }

    /// The same material with another specular model (checked as [`Self::new`]).
    pub fn with_model(self, model: Specular) -> Result<Self, ParamError> {
        Self::new(self.ambient, self.diffuse, self.specular, self.colour, self.specular_colour, model)
    }

    /// The same material with `k` rescaled so that the new model's peak gives the same
    /// brightest highlight as before (for side-by-side comparisons); checked as [`Self::new`].
    pub fn with_model_matched_peak(self, model: Specular) -> Result<Self, ParamError> {
        let specular = self.specular * self.model.peak() / model.peak();
        Self::new(self.ambient, self.diffuse, specular, self.colour, self.specular_colour, model)
    }

    /// Ambient share `d`.
    pub fn ambient(&self) -> f32 {
        self.ambient
    }
    /// Diffuse coefficient `k_d`.
    pub fn diffuse(&self) -> f32 {
        self.diffuse
    }
    /// Specular constant `k`.
    pub fn specular(&self) -> f32 {
        self.specular
    }
    /// Object colour `C_d`.
    pub fn colour(&self) -> Vec3 {
        self.colour
    }
    /// Specular colour `C_s`.
    pub fn specular_colour(&self) -> Vec3 {
        self.specular_colour
    }
    /// The specular model.
    pub fn model(&self) -> &Specular {
        &self.model
    }

    /// Eq. 7 at a shading point, linear RGB. Inputs need not be unit length.
    #[inline]
    pub fn shade(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> Vec3 {
        Vec3::from_array(Kernel::point(self, normal, tangent, light, view))
    }
}

/// Eq. 7 with its hemisphere masking (see [`Material`]).
impl Kernel<3> for Material {
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 3] {
        let p = point(normal, tangent, light, view);
        let cos_light = p.normal.dot(p.light);
        let above = p.directions_ok & cos_light.gt(zero()) & p.normal.dot(p.view).gt(zero());
        let specular = S::select(above, self.model().lanes(&p), zero());
        // cos(theta) = N.L / (|N||L|), clamped at 0.
        let lit_ok = p.directions_ok & cos_light.gt(zero());
        let cos_light = guarded_quotient(lit_ok, cos_light, (p.normal_squared * p.light_squared).sqrt());
        let lit = S::splat(self.ambient()) + S::splat(self.diffuse()) * cos_light;
        let specular = S::splat(self.specular()) * specular;
        let (colour, specular_colour) = (self.colour(), self.specular_colour());
        [
            lit * (S::splat(colour.x) + specular * S::splat(specular_colour.x)),
            lit * (S::splat(colour.y) + specular * S::splat(specular_colour.y)),
            lit * (S::splat(colour.z) + specular * S::splat(specular_colour.z)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Microfacet, Ohira};

    fn plastic() -> Material {
        Material::plastic(Vec3::new(0.8, 0.2, 0.1), Specular::Takagi(Microfacet::default())).unwrap()
    }

    #[test]
    fn light_below_surface_leaves_ambient_only() {
        let m = plastic();
        let c = m.shade(Vec3::Y, Vec3::X, Vec3::new(0.0, -1.0, 0.2), Vec3::Y);
        assert_eq!(c, m.ambient() * m.colour());
        let metal = Material::metal(Vec3::ONE, Specular::Takagi(Microfacet::default())).unwrap();
        assert_eq!(metal.shade(Vec3::Y, Vec3::X, -Vec3::Y, Vec3::Y), Vec3::ZERO);
    }

    #[test]
    fn eye_below_surface_removes_the_specular_term_only() {
        let m = plastic();
        let light = Vec3::new(0.3, 1.0, 0.0).normalize();
        let c = m.shade(Vec3::Y, Vec3::X, light, Vec3::new(0.0, -1.0, 1.0));
        let expected = (m.ambient() + m.diffuse() * light.y) * m.colour();
        assert!((c - expected).length() < 1e-6);
    }

    #[test]
    fn mirror_configuration_peaks_at_the_preset_brightness() {
        let m = Material::metal(Vec3::ONE, Specular::Takagi(Microfacet::default())).unwrap();
        let c = m.shade(Vec3::Y, Vec3::X, Vec3::Y, Vec3::Y);
        let expected = (m.ambient() + m.diffuse()) * Material::SPECULAR_PER_PEAK;
        assert!((c.x - expected).abs() < 1e-5, "{c}");
    }

    #[test]
    fn rejects_coefficients_that_overflow_eq_7() {
        let model = Specular::Takagi(Microfacet::default());
        let err = Material::new(3e38, 3e38, 1.0, Vec3::ONE, Vec3::ONE, model).unwrap_err();
        assert!(matches!(err, ParamError::Overflow { .. }));
        assert!(Material::new(0.1, 0.9, 1e37, Vec3::ONE, Vec3::ONE, model).is_err());
        assert!(Material::new(0.1, 0.9, 1e30, Vec3::ONE, Vec3::ONE, model).is_ok());
    }

    #[test]
    fn rejects_negative_coefficients() {
        let model = Specular::Takagi(Microfacet::default());
        assert!(Material::new(-0.1, 1.0, 1.0, Vec3::ONE, Vec3::ONE, model).is_err());
        assert!(Material::new(0.1, f32::NAN, 1.0, Vec3::ONE, Vec3::ONE, model).is_err());
        assert!(Material::new(0.1, 1.0, 1.0, Vec3::new(0.0, -1.0, 0.0), Vec3::ONE, model).is_err());
        let err = Material::new(0.1, 1.0, f32::INFINITY, Vec3::ONE, Vec3::ONE, model).unwrap_err();
        assert!(err.to_string().contains("`k`"));
    }

    #[test]
    fn matched_peak_keeps_the_brightest_highlight() {
        let m = plastic();
        let o = m.with_model_matched_peak(Specular::Ohira(Ohira::default())).unwrap();
        assert!((o.specular() * o.model().peak() - m.specular() * m.model().peak()).abs() < 1e-6);
    }
}
