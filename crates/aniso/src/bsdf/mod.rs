//! Both models as physically based BSDFs (beyond the paper; `PAPER.md`, "Towards a BSDF"):
//! normalized, importance-sampled, with the exact density of the sampling.
//!
//! Conventions: `light` (`L`) and `view` (`E`) point away from the surface and need not be
//! unit length; the tangent is projected into the tangent plane (the frame of section 3, `u`
//! along the scratches, `w` the normal). `f` is per steradian, without the cosine. Where `L`
//! or `E` is below the surface, or any input is degenerate, `f = 0` and `pdf = 0`, and a
//! sample fails, so that `int pdf dw` is the share of successful samples.
//!
//! - **microfacet models** (Takagi's eq. 9 as an NDF, GGX): the conductor of
//!   `crate::reflection::conductor`, `f = F(E.h) D(h) G2(L, E) / (4 |n.L| |n.E|)`, Smith's
//!   height-correlated `G2`. Reciprocal. `h` is drawn from the visible normals (density close to
//!   `<E,h>+ D(h) G1(E) / E.z`, weights close to `G2 / G1(E) <= 1`: GGX's in closed form,
//!   Takagi's from per-BSDF tables), or for Takagi with the paper-exact density `D cos(theta_h)`
//!   ([`FacetSampling`]); `pdf = p(h) / (4 |E.h|)`.
//! - **lobe models** (Ohira's eq. 5): a normalized lobe about the mirror direction of the eye
//!   (`crate::reflection::mirror`), `f = F(E.h) psi(L) / Z_psi`. Not reciprocal.
//! - `F` is a conductor's Fresnel term ([`Fresnel`]: the exact reflectance of a complex
//!   index of refraction, F82-tint or Schlick; [`Metal`] presets).
//!
//! Which model a BSDF holds is the registry's business ([`crate::model`]); this module runs
//! any of them through `crate::reflection::Reflection`.
//!
//! The azimuth of Takagi's and Ohira's lobes is sampled from a table (piecewise constant in a stretched
//! angle), so the sampling density differs slightly from `D cos` or `psi / Z`: `pdf` returns
//! exactly the density sampled (the estimator stays unbiased), while `f` keeps the exact
//! lobe.
//!
//! Two forms: the single-point functions ([`Bsdf::eval`], [`Bsdf::pdf`], [`Bsdf::sample`])
//! run in `f64` and are the reference; the batches ([`Bsdf::eval_batch`], ...) run the same
//! formulas in `f32` over SIMD lanes at every level (`lanes`), within [`TOLERANCE`] of the
//! reference. Each form's `sample` draws exactly the density its own `pdf` returns.

use glam::{DVec3, Vec3};

use crate::error::ParamError;
use crate::frame::{Frame, direction};
use crate::model::{Reflector, Specular};
use crate::reflection::compensation::Compensation;
use crate::reflection::{FresnelLanes, Reflection, Visit};

mod batch;
mod kernels;

pub use crate::reflection::fresnel;
pub use batch::{SampleBatch, SampleOut};

/// The agreement of the batches (every SIMD level) with the `f64` reference, for `f` and
/// `pdf` alike, wherever `|L + E| >= 0.05` for the unit directions (nearly opposite
/// directions have a half vector that `f32` cannot resolve; there the batches only promise
/// finite values `>= 0`): `|batch - reference| <= TOLERANCE (|reference| + 1e-4 peak)`, `peak`
/// the largest value over the lobe; for `pdf`, where the half vector lies at an edge of the
/// piecewise-constant azimuth density, against the reference at a direction within 1e-4 (the
/// two roundings may pick neighbouring bins, whose densities differ by up to 2% for the
/// sharpest lobe). Measured worst cases away from bin edges: `f` 2.5e-4 relative (the sharpest
/// lobe, `(0.1, 4, 40)`, where `f32` rounding moves the half vector), `pdf` 1.8e-3 (a half
/// vector next to the normal, or from `L` nearly opposite `E` at grazing).
pub const TOLERANCE: f32 = 5e-3;
pub use fresnel::{ComplexIor, F82Tint, Fresnel, FresnelKind, Metal, Schlick};

/// How a microfacet BSDF draws its facet normal `h`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum FacetSampling {
    /// From the visible normals, density `<E,h>+ D(h) G1(E) / E.z` (Heitz and d'Eon 2014): a
    /// sample's weight is `F G2 / G1(E) <= 1`. GGX's in closed form; Takagi's from per-BSDF
    /// tables over the exact `D cos` sampler, within their resolution (weights up to about
    /// 1.1, see `docs/bsdf.md`).
    #[default]
    VisibleNormals,
    /// With density `D(h) cos(theta_h)`: the paper-exact sampler of Takagi's NDF, no tables,
    /// unbounded weights at grazing views. GGX keeps its visible normals; Ohira's lobe has
    /// no facets.
    Distribution,
}

/// Whether a microfacet BSDF keeps the energy of light scattered more than once between
/// its facets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Scattering {
    /// Smith's single scattering, the paper's model: light that a facet sends into another
    /// facet is lost (`G2`), which darkens rough lobes and grazing views.
    #[default]
    Single,
    /// Single scattering plus an energy-compensation lobe (Kulla and Conty 2017) from a
    /// per-BSDF table of the anisotropic single-scattering albedo: with `F = 1` the albedo is
    /// 1 wherever the table is exact (`crate::reflection::compensation`, `docs/bsdf.md`).
    /// Ohira's lobe is not made of facets and stays as it is.
    Compensated,
}

/// A BSDF's options beyond its model and Fresnel term; [`Default`] is what
/// [`Bsdf::conductor`] and [`Bsdf::with_fresnel`] use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[non_exhaustive]
pub struct BsdfOptions {
    /// How the facet normal is drawn.
    pub sampling: FacetSampling,
    /// Whether multiple scattering is compensated.
    pub scattering: Scattering,
}

impl BsdfOptions {
    /// These options with `sampling`.
    pub fn with_sampling(self, sampling: FacetSampling) -> Self {
        Self { sampling, ..self }
    }

    /// These options with `scattering`.
    pub fn with_scattering(self, scattering: Scattering) -> Self {
        Self { scattering, ..self }
    }
}

/// A conductor BSDF of any model with the BSDF form. Immutable; share it between threads
/// freely.
#[derive(Debug, Clone, PartialEq)]
pub struct Bsdf {
    model: Specular,
    fresnel: Fresnel,
    options: BsdfOptions,
    /// The model's shape with its tables, in `f64` and in `f32`.
    reflector: Reflector,
    fresnel_lanes: FresnelLanes,
    /// The energy-compensation lobe, where the options ask for it and the model has facets.
    compensation: Option<Compensation>,
}

/// A drawn direction: `light` unit, `pdf` as [`Bsdf::pdf`] gives it, `weight = f |n.L| / pdf`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BsdfSample {
    /// The unit direction to the light.
    pub light: Vec3,
    /// Its solid-angle density.
    pub pdf: f32,
    /// `f |n.L| / pdf`, RGB.
    pub weight: Vec3,
}

/// A shading point in `f64`: the frame of section 3 and the unit eye direction in it.
struct Local {
    u: DVec3,
    v: DVec3,
    w: DVec3,
    view: DVec3,
}

impl Local {
    fn new(normal: Vec3, tangent: Vec3, view: Vec3) -> Option<Self> {
        let frame = Frame::new(normal, tangent)?;
        let (u, v, w) = (frame.u.as_dvec3(), frame.v.as_dvec3(), frame.w.as_dvec3());
        let e = direction(view)?.as_dvec3();
        Some(Self { u, v, w, view: DVec3::new(e.dot(u), e.dot(v), e.dot(w)) })
    }

    fn to_local(&self, d: DVec3) -> DVec3 {
        DVec3::new(d.dot(self.u), d.dot(self.v), d.dot(self.w))
    }

    fn to_world(&self, d: DVec3) -> DVec3 {
        self.u * d.x + self.v * d.y + self.w * d.z
    }
}

impl Bsdf {
    /// A conductor with Schlick's Fresnel of `f0` (each component in `[0, 1]`); builds the
    /// model's tables (for Takagi: the azimuth, Smith's `Lambda` and the sampler's starts).
    pub fn conductor(model: Specular, f0: Vec3) -> Result<Self, ParamError> {
        Ok(Self::with_fresnel(model, Schlick::new(f0)?))
    }

    /// A conductor with the Fresnel term `fresnel` (any kind, or a [`Schlick`],
    /// [`ComplexIor`] or [`F82Tint`]); builds the model's tables.
    pub fn with_fresnel(model: Specular, fresnel: impl Into<Fresnel>) -> Self {
        Self::with_options(model, fresnel, BsdfOptions::default())
    }

    /// A conductor with the Fresnel term `fresnel` and `options`; builds the model's tables
    /// (for Takagi's visible normals, 45 tables of 64 x 32 cells, about 0.4 MB).
    pub fn with_options(model: Specular, fresnel: impl Into<Fresnel>, options: BsdfOptions) -> Self {
        let fresnel = fresnel.into();
        let reflector = model.reflector(options.sampling);
        let compensation = match options.scattering {
            Scattering::Single => None,
            Scattering::Compensated => reflector.visit(Compensate(&fresnel)),
        };
        Self { model, fresnel, options, reflector, fresnel_lanes: fresnel.lanes(), compensation }
    }

    /// A conductor of a measured metal: the exact Fresnel reflectance of its complex index
    /// of refraction ([`Metal::conductor`]).
    pub fn metal(model: Specular, metal: Metal) -> Self {
        Self::with_fresnel(model, metal.conductor())
    }

    /// The model.
    pub fn model(&self) -> &Specular {
        &self.model
    }

    /// The Fresnel term.
    pub fn fresnel(&self) -> &Fresnel {
        &self.fresnel
    }

    /// The options.
    pub fn options(&self) -> BsdfOptions {
        self.options
    }

    /// `f(L, E)` and, when `with_pdf`, `pdf(L | E)`, for unit local `light` and `view`.
    fn eval_local(&self, light: DVec3, view: DVec3, with_pdf: bool) -> (DVec3, f64) {
        if !(light.z > 0.0 && view.z > 0.0) {
            return (DVec3::ZERO, 0.0);
        }
        let h = (light + view).normalize();
        let fresnel = self.fresnel.eval(view.dot(h));
        let (value, pdf) = self.reflector.visit(ValuePdf { light, view, h, with_pdf });
        let single = (fresnel * value, pdf);
        match &self.compensation {
            Some(compensation) => compensation.add(single, light, view),
            None => single,
        }
    }

    /// The shared body of the public evaluations.
    fn eval_world(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3, with_pdf: bool) -> (Vec3, f32) {
        let Some((local, l)) = Local::new(normal, tangent, view).zip(direction(light)) else {
            return (Vec3::ZERO, 0.0);
        };
        let (f, pdf) = self.eval_local(local.to_local(l.as_dvec3()), local.view, with_pdf);
        finite(f, pdf)
    }

    /// `f(L, E)` and `pdf(L | E)` together (they share the frame and the half vector).
    pub fn eval_pdf(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> (Vec3, f32) {
        self.eval_world(normal, tangent, light, view, true)
    }

    /// `f(L, E)`, RGB, per steradian, without the cosine.
    pub fn eval(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> Vec3 {
        self.eval_world(normal, tangent, light, view, false).0
    }

    /// The solid-angle density with which [`Self::sample`] draws `light` given `view`.
    pub fn pdf(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> f32 {
        self.eval_pdf(normal, tangent, light, view).1
    }

    /// The directional albedo `E(E) = int f(L, E) |n.L| dw_L`, RGB, by adaptive cubature of the
    /// reference `f` over the hemisphere ([`crate::quadrature`], cells accepted at 1e-6 absolute
    /// or 1e-5 relative): independent of the sampler, for white-furnace tests. 0 for degenerate
    /// input.
    pub fn albedo(&self, normal: Vec3, tangent: Vec3, view: Vec3) -> DVec3 {
        let Some(frame) = Frame::new(normal, tangent) else { return DVec3::ZERO };
        let accept = |value: f64| 1e-6f64.max(1e-5 * value.abs());
        let channel = |k: usize| {
            let integrand = |cos: f64, az: f64| {
                let sin = (1.0 - cos * cos).max(0.0).sqrt();
                let local = DVec3::new(sin * az.cos(), sin * az.sin(), cos);
                let light = frame.u.as_dvec3() * local.x + frame.v.as_dvec3() * local.y + frame.w.as_dvec3() * local.z;
                f64::from(self.eval(normal, tangent, light.as_vec3(), view)[k]) * cos
            };
            crate::quadrature::over_cells(&integrand, 4, 8, &accept).iter().sum::<f64>()
        };
        DVec3::new(channel(0), channel(1), channel(2))
    }

    /// Draws a light direction for uniform `u1`, `u2` in `[0, 1)`; `None` when the sample
    /// fails (the direction would be below the surface, or the input is degenerate). The
    /// returned `pdf` and `f` are those of [`Self::eval_pdf`] at the returned `light` (rounded
    /// to `f32`), so `pdf` equals [`Self::pdf`] exactly.
    pub fn sample(&self, normal: Vec3, tangent: Vec3, view: Vec3, u1: f32, u2: f32) -> Option<BsdfSample> {
        if !(u1.is_finite() && u2.is_finite()) {
            return None;
        }
        let local = Local::new(normal, tangent, view)?;
        let e = local.view;
        if !(e.z > 0.0) {
            return None;
        }
        let (u1, u2) = (f64::from(u1), f64::from(u2));
        let single = |u1| self.reflector.visit(Sample { view: e, u1, u2 });
        let light = match &self.compensation {
            Some(compensation) => compensation.sample(e, u1, u2, single)?,
            None => single(u1)?,
        };
        if !(light.z > 0.0) {
            return None;
        }
        let world = local.to_world(light).normalize().as_vec3();
        let (f, pdf) = self.eval_pdf(normal, tangent, world, view);
        let cos = f64::from(direction(world)?.dot(direction(normal)?));
        if !(pdf > 0.0 && cos > 0.0) {
            return None;
        }
        let weight = (f.as_dvec3() * cos / f64::from(pdf)).as_vec3();
        weight.is_finite().then_some(BsdfSample { light: world, pdf, weight })
    }
}

/// The `f64` value and pdf of [`Reflection::value_pdf`] for the BSDF's model.
struct ValuePdf {
    light: DVec3,
    view: DVec3,
    h: DVec3,
    with_pdf: bool,
}

impl Visit for ValuePdf {
    type Output = (f64, f64);
    fn visit<R: Reflection>(self, reflection: &R) -> (f64, f64) {
        reflection.value_pdf(self.light, self.view, self.h, self.with_pdf)
    }
}

impl Reflector {
    /// `f / F(E.h)` in `f64` for unit local `light` and `view` above the surface: the shape the
    /// fit between models compares (`crate::fit`).
    pub(crate) fn value(&self, light: DVec3, view: DVec3) -> f64 {
        let h = (light + view).normalize();
        self.visit(ValuePdf { light, view, h, with_pdf: false }).0
    }
}

/// A light direction drawn by [`Reflection::sample`] for the BSDF's model.
struct Sample {
    view: DVec3,
    u1: f64,
    u2: f64,
}

impl Visit for Sample {
    type Output = Option<DVec3>;
    fn visit<R: Reflection>(self, reflection: &R) -> Option<DVec3> {
        reflection.sample(self.view, self.u1, self.u2)
    }
}

/// The compensation lobe of the BSDF's model for a Fresnel term.
struct Compensate<'a>(&'a Fresnel);

impl Visit for Compensate<'_> {
    type Output = Option<Compensation>;
    fn visit<R: Reflection>(self, reflection: &R) -> Option<Compensation> {
        reflection.compensation(self.0)
    }
}

/// `f` and `pdf` in `f32`, with anything not finite (an overflow) reported as 0.
fn finite(f: DVec3, pdf: f64) -> (Vec3, f32) {
    let (f, pdf) = (f.as_vec3(), pdf as f32);
    if f.is_finite() && pdf.is_finite() && f.min_element() >= 0.0 && pdf >= 0.0 { (f, pdf) } else { (Vec3::ZERO, 0.0) }
}
