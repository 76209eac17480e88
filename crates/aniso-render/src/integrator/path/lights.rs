//! Light sampling at a bounce and the MIS weights: the environment (importance-sampled) and
//! the scene's distant or point light (a delta light) at every segment end, each sample's
//! shadow ray traced, its contribution weighted by the power heuristic against the BSDF's
//! (or the ground's) density; and the weight of the environment seen by an escaping path.

use std::f32::consts::PI;
use std::time::Instant;

use aniso::glam::Vec3;
use aniso::{ShadingBuf, Soa3Buf};

use super::statistics::TileSums;
use super::wavefront::{PathState, SegmentEnd};
use super::{PathRender, Strategy};
use crate::environment::EnvironmentBuffers;
use crate::sampling::power_heuristic;

/// A light sample and its shadow ray.
struct LightSample {
    /// The path's index in the wavefront.
    path: usize,
    end: SegmentEnd,
    origin: Vec3,
    direction: Vec3,
    distance: f32,
    /// `Le / pdf_light` (the light's radiance for a delta light).
    radiance: Vec3,
    /// The light's density (0 for a delta light: nothing to weigh against).
    light_pdf: f32,
}

/// The buffers of a bounce's light samples.
#[derive(Default)]
pub(super) struct LightBuffers {
    /// Per segment end, the environment sample's two uniform numbers.
    uniforms: Vec<[f32; 2]>,
    samples: Vec<LightSample>,
    /// Per sample, whether its shadow ray is unblocked.
    visible: Vec<bool>,
    /// The object's visible samples: the BSDF's inputs, and per sample the path, `Le /
    /// pdf_light` and `pdf_light`.
    shading: ShadingBuf,
    object_samples: Vec<(usize, Vec3, f32)>,
    /// The BSDF's value and density of each of the object's samples.
    bsdf_value: Soa3Buf,
    bsdf_pdf: Vec<f32>,
}

impl PathRender<'_> {
    /// The MIS weight of a light sample of density `light_pdf` (0 for a delta light) against
    /// the surface's sampling density `bsdf_pdf`: 1 unless the strategy is MIS.
    fn light_weight(&self, light_pdf: f32, bsdf_pdf: f32) -> f32 {
        if light_pdf > 0.0 && self.path.strategy == Strategy::Mis { power_heuristic(light_pdf, bsdf_pdf) } else { 1.0 }
    }

    /// The weight of the environment seen by a path escaping after `depth` bounces along a
    /// direction sampled with density `bsdf_pdf`, where light sampling has density
    /// `light_pdf`: camera rays and BSDF sampling alone count it fully, light sampling alone
    /// not at all.
    pub(super) fn escape_weight(&self, depth: u32, bsdf_pdf: f32, light_pdf: f32) -> f32 {
        match (depth, self.path.strategy) {
            (0, _) | (_, Strategy::Bsdf) => 1.0,
            (_, Strategy::Light) => 0.0,
            (_, Strategy::Mis) => power_heuristic(bsdf_pdf, light_pdf),
        }
    }

    /// Light samples at every segment end: the environment (two dimensions, drawn whatever
    /// the strategy so that every path uses the same dimensions) and the scene's light. First
    /// every sample and its shadow ray, then the rays in one go (timed as Embree's share),
    /// then the contributions, the object's through the BSDF's batches.
    pub(super) fn sample_lights(
        &self,
        paths: &mut [PathState],
        segment_ends: &[Option<SegmentEnd>],
        environment: &mut EnvironmentBuffers,
        lights: &mut LightBuffers,
        sums: &mut TileSums,
    ) {
        self.draw_samples(paths, segment_ends, environment, lights);
        let timed = Instant::now();
        let LightBuffers { samples, visible, .. } = &mut *lights;
        visible.clear();
        visible.extend(
            samples.iter().map(|s| !self.scene.occluded(s.origin.to_array(), s.direction.to_array(), s.distance)),
        );
        sums.embree += timed.elapsed();
        sums.rays += samples.len() as u64;
        self.add_visible(paths, lights);
    }

    /// Every segment end's light samples that face its surface, with their shadow rays.
    fn draw_samples(
        &self,
        paths: &mut [PathState],
        segment_ends: &[Option<SegmentEnd>],
        environment: &mut EnvironmentBuffers,
        lights: &mut LightBuffers,
    ) {
        let shadow_offset = self.renderer.description().constants.shadow_offset;
        let LightBuffers { uniforms, samples, .. } = lights;
        uniforms.clear();
        uniforms.extend(paths.iter_mut().zip(segment_ends.iter()).filter(|(_, end)| end.is_some()).map(|(p, _)| {
            let u1 = p.rng.uniform();
            [u1, p.rng.uniform()]
        }));
        let sampled = self.path.strategy != Strategy::Bsdf;
        if sampled {
            self.environment.sample_all(uniforms, environment);
        }
        let mut drawn = environment.samples.iter();
        samples.clear();
        for (index, end) in segment_ends.iter().enumerate() {
            let Some(end) = *end else { continue };
            let (point, normal) = end.point_normal();
            let origin = point + normal * shadow_offset;
            if sampled
                && let Some(&Some((direction, radiance, pdf))) = drawn.next()
                && direction.dot(normal) > 0.0
            {
                let radiance = radiance / pdf;
                samples.push(LightSample {
                    path: index,
                    end,
                    origin,
                    direction,
                    distance: f32::INFINITY,
                    radiance,
                    light_pdf: pdf,
                });
            }
            if self.path.light_intensity > 0.0 {
                let (direction, distance) = self.settings.light.towards(point);
                if direction.dot(normal) > 0.0 {
                    let radiance = Vec3::splat(self.path.light_intensity);
                    samples.push(LightSample {
                        path: index,
                        end,
                        origin,
                        direction,
                        distance,
                        radiance,
                        light_pdf: 0.0,
                    });
                }
            }
        }
    }

    /// Adds the visible samples' light: the ground's (Lambert) at once, the object's through
    /// one batch of the BSDF.
    fn add_visible(&self, paths: &mut [PathState], lights: &mut LightBuffers) {
        let LightBuffers { samples, visible, shading, object_samples, bsdf_value, bsdf_pdf, .. } = lights;
        shading.clear();
        object_samples.clear();
        for (sample, _) in samples.iter().zip(visible.iter()).filter(|(_, visible)| **visible) {
            let p = &mut paths[sample.path];
            match sample.end {
                SegmentEnd::Object { normal, tangent, .. } => {
                    shading.push(normal, tangent, sample.direction, -p.direction);
                    object_samples.push((sample.path, sample.radiance, sample.light_pdf));
                }
                SegmentEnd::Ground { .. } => {
                    let cos = sample.direction.y;
                    let weight = self.light_weight(sample.light_pdf, cos / PI);
                    let f = self.path.ground_albedo / PI;
                    p.radiance += p.throughput * sample.radiance * (f * cos * weight);
                }
            }
        }
        if shading.is_empty() {
            return;
        }
        let n = shading.len();
        bsdf_value.reset_zeros(n);
        bsdf_pdf.clear();
        bsdf_pdf.resize(n, 0.0);
        let batch = shading.batch();
        self.bsdf
            .eval_pdf_batch(&batch, bsdf_value.as_soa_mut(), bsdf_pdf)
            .expect("equal lengths, level checked at start");
        for (k, &(index, radiance, light_pdf)) in object_samples.iter().enumerate() {
            let cos = batch.light.get(k).dot(batch.normal.get(k)).max(0.0);
            let weight = self.light_weight(light_pdf, bsdf_pdf[k]);
            let p = &mut paths[index];
            p.radiance += p.throughput * bsdf_value.get(k) * radiance * (cos * weight);
        }
    }
}
