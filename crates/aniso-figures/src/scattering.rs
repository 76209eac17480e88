//! Beyond the paper: Takagi's BSDF with the paper-exact `D cos` facet sampler, with its visible
//! normals, and with the energy compensation of multiple scattering, path-traced on the
//! cylinder and the knob; below them the sample weights and albedos that explain the images.

use std::fmt::Write;
use std::path::Path;

use aniso::bsdf::Schlick;
use aniso::glam::Vec3;
use aniso::{Bsdf, BsdfOptions, FacetSampling, Scattering, Specular};
use aniso_render::environment::Environment;
use aniso_render::integrator::path::{PathOutput, PathSettings};
use aniso_render::output::tone_mapped;
use aniso_render::{ModelKind, Renderer, SceneDescription, SceneKind};

use crate::renders::{save_strip, settings};
use crate::{Figure, FigureError, Options};

/// The three BSDFs side by side (label, sampler, scattering): the sampler changes, then the
/// scattering.
pub const VARIANTS: [(&str, FacetSampling, Scattering); 3] = [
    ("(a) D cos sampler", FacetSampling::Distribution, Scattering::Single),
    ("(b) visible normals", FacetSampling::VisibleNormals, Scattering::Single),
    ("(c) visible + compensation", FacetSampling::VisibleNormals, Scattering::Compensated),
];

/// The view angles from the normal of the weight and albedo figures, in degrees.
pub const VIEWS: [f32; 3] = [0.0, 80.0, 89.0];

/// Samples per view for the weights: a stratified grid of this edge.
const GRID: usize = 256;

/// A BSDF's sampling at one view, with `F = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewFigures {
    /// The view's angle from the normal, in degrees.
    pub degrees: f32,
    /// The largest weight `f |n.L| / pdf` of `GRID^2` stratified samples.
    pub largest_weight: f32,
    /// Their mean weight, failed samples counting 0: the sampler's estimate of the albedo.
    pub mean_weight: f64,
    /// The albedo by cubature of `f` ([`Bsdf::albedo`]), independent of the sampler.
    pub albedo: f64,
}

/// [`ViewFigures`] at each of [`VIEWS`] of `model` with `F = 1`, the sampler `sampling` and
/// `scattering`; the tangent lies along the view's azimuth (the eye along the scratches).
pub fn view_figures(model: Specular, sampling: FacetSampling, scattering: Scattering) -> Vec<ViewFigures> {
    let white = Schlick::new(Vec3::ONE).expect("F0 = 1 is a valid Schlick term");
    let options = BsdfOptions::default().with_sampling(sampling).with_scattering(scattering);
    let bsdf = Bsdf::with_options(model, white, options);
    let figures = |degrees: f32| {
        let theta = degrees.to_radians();
        let view = Vec3::new(theta.sin(), 0.0, theta.cos());
        let (mut largest_weight, mut sum) = (0.0f32, 0.0f64);
        for i in 0..GRID {
            for j in 0..GRID {
                let (u1, u2) = ((i as f32 + 0.5) / GRID as f32, (j as f32 + 0.5) / GRID as f32);
                if let Some(sample) = bsdf.sample(Vec3::Z, Vec3::X, view, u1, u2) {
                    largest_weight = largest_weight.max(sample.weight.x);
                    sum += f64::from(sample.weight.x);
                }
            }
        }
        let mean_weight = sum / (GRID * GRID) as f64;
        ViewFigures { degrees, largest_weight, mean_weight, albedo: bsdf.albedo(Vec3::Z, Vec3::X, view).x }
    };
    VIEWS.into_iter().map(figures).collect()
}

/// The caption's sentences of each variant's [`view_figures`].
fn weight_lines(model: Specular) -> String {
    let mut text = String::new();
    for (label, sampling, scattering) in VARIANTS {
        let _ = write!(text, " {label}:");
        let rows = view_figures(model, sampling, scattering);
        for (k, row) in rows.iter().enumerate() {
            let separator = if k + 1 < rows.len() { ";" } else { "." };
            let _ = write!(
                text,
                " at {:.0}° largest weight {:.2}, mean {:.3}, albedo {:.3}{separator}",
                row.degrees, row.largest_weight, row.mean_weight, row.albedo
            );
        }
    }
    text
}

/// The mean over the pixels of a render's radiance and of its per-pixel variance of the mean
/// (sample variance / spp, all channels): the brightness and the noise of the estimate.
fn image_statistics(output: &PathOutput) -> (f64, f64) {
    let mean = |values: &[f32]| values.iter().map(|&v| f64::from(v)).sum::<f64>() / values.len().max(1) as f64;
    (mean(&output.image.rgb), mean(&output.variance.rgb))
}

/// The figure: the cylinder and the knob, three BSDFs each, aluminium's exact conductor.
pub fn figure(out: &Path, options: &Options) -> Result<Vec<Figure>, FigureError> {
    let environment = Environment::studio();
    let settings = settings(options);
    let metal = aniso::Metal::Aluminium;
    let mut files = Vec::new();
    let mut renders = String::new();
    for (name, kind) in [("cylinder", SceneKind::Cylinder), ("knob", SceneKind::Knob)] {
        let renderer = Renderer::new(SceneDescription::new(kind))?;
        let mut images = Vec::new();
        let _ = write!(renders, " The {name}:");
        for (k, (label, sampling, scattering)) in VARIANTS.into_iter().enumerate() {
            let path = PathSettings {
                spp: options.path_spp,
                fresnel: metal.conductor().into(),
                sampling,
                scattering,
                ..Default::default()
            };
            let output = renderer.render_path(ModelKind::Takagi, &settings, &path, &environment, &|| {})?;
            let (mean, variance) = image_statistics(&output);
            let separator = if k + 1 < VARIANTS.len() { ";" } else { "." };
            let _ = write!(renders, " {label} mean {mean:.4}, mean variance {variance:.3e}{separator}");
            images.push((label.to_owned(), tone_mapped(&output.image, 1.0)));
        }
        files.push(save_strip(out, &format!("path_{name}_scattering"), &images)?);
    }
    let microfacet = settings.models.microfacet();
    let weights = weight_lines(Specular::Takagi(microfacet));
    let path = PathSettings::default();
    Ok(vec![Figure {
        number: "P4".into(),
        title: "Beyond the paper: Takagi's facet samplers and the energy of multiple scattering".into(),
        caption: format!(
            "Beyond the paper: the cylinder and the knob as an {} conductor with Takagi's BSDF (a={}, b={}, c={}), \
             {} samples per pixel, {} bounces, MIS of the studio and the BSDF on a diffuse ground, ACES tone \
             mapping. (a) draws facet normals with density D cos, the paper-exact sampler; (b) draws visible \
             normals; (c) adds the energy-compensation lobe of the light that bounces between facets, which \
             single scattering (a, b) loses. Per render, the mean linear radiance and the mean per-pixel variance \
             of the estimate:{renders} Sample weights with F = 1 over a {GRID} x {GRID} stratified grid, the eye \
             along the scratches, and the albedo by cubature:{weights}",
            metal.name(),
            microfacet.a(),
            microfacet.b(),
            microfacet.c(),
            options.path_spp,
            path.max_depth,
        ),
        files,
    }])
}
