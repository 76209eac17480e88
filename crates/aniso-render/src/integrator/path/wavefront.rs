//! One tile's paths as a wavefront: every pixel's path of one sample traced bounce by bounce,
//! each bounce's segments traced in one go, the object's continuations sampled as one BSDF
//! batch, then Russian roulette. The light samples at each bounce are [`super::lights`]'.

use std::time::{Duration, Instant};

use aniso::Soa3Buf;
use aniso::bsdf::{SampleBatch, SampleOut};
use aniso::glam::Vec3;

use super::PathRender;
use super::lights::LightBuffers;
use super::statistics::TileSums;
use crate::environment::EnvironmentBuffers;
use crate::integrator::Tile;
use crate::sampling::{Counter, cosine_hemisphere_up};

/// One path of the wavefront.
pub(super) struct PathState {
    /// The path's pixel in its tile.
    pixel: usize,
    pub(super) origin: Vec3,
    pub(super) direction: Vec3,
    pub(super) throughput: Vec3,
    pub(super) radiance: Vec3,
    /// The BSDF density of `direction` (0 for a camera ray).
    direction_pdf: f32,
    pub(super) rng: Counter,
    pub(super) alive: bool,
}

/// Where a path's segment ended.
#[derive(Clone, Copy)]
pub(super) enum SegmentEnd {
    /// On the object: the analytic normal and the brush tangent there.
    Object { p: Vec3, normal: Vec3, tangent: Vec3 },
    /// On the ground.
    Ground { p: Vec3 },
}

impl SegmentEnd {
    /// The point and its normal.
    pub(super) fn point_normal(self) -> (Vec3, Vec3) {
        match self {
            SegmentEnd::Object { p, normal, .. } => (p, normal),
            SegmentEnd::Ground { p } => (p, Vec3::Y),
        }
    }
}

/// The buffers of one tile's wavefront, reused from bounce to bounce, sample to sample and
/// tile to tile.
#[derive(Default)]
pub(super) struct Wavefront {
    paths: Vec<PathState>,
    /// Per path: Embree's nearest hit of its segment (distance, geometry).
    embree_hits: Vec<Option<(f32, u32)>>,
    /// Per path: where its segment ended (`None`: it escaped, or it had ended before).
    segment_ends: Vec<Option<SegmentEnd>>,
    /// The environment's lookups for the escaped paths and its samples for the hits.
    environment: EnvironmentBuffers,
    lights: LightBuffers,
    continuations: ContinuationBuffers,
}

/// The object's continuations: per sample the path and point, then the inputs and outputs of
/// the BSDF's sampling.
#[derive(Default)]
struct ContinuationBuffers {
    object: Vec<(usize, Vec3)>,
    normal: Soa3Buf,
    tangent: Soa3Buf,
    view: Soa3Buf,
    u1: Vec<f32>,
    u2: Vec<f32>,
    direction: Soa3Buf,
    pdf: Vec<f32>,
    weight: Soa3Buf,
}

/// Adds the radiance of the paths that `ended` to their pixels in `sums` and drops those
/// paths.
fn retire(paths: &mut Vec<PathState>, sums: &mut TileSums, ended: impl Fn(&PathState) -> bool) {
    paths.retain(|p| {
        if !ended(p) {
            return true;
        }
        sums.add(p.pixel, p.radiance);
        false
    });
}

impl PathRender<'_> {
    /// Traces `spp` paths from every pixel of `tile`.
    pub(super) fn tile(&self, tile: Tile, wavefront: &mut Wavefront) -> TileSums {
        let started = Instant::now();
        let mut sums = TileSums::new(tile);
        for sample in 0..self.path.spp {
            self.camera_paths(tile, sample, &mut wavefront.paths);
            for depth in 0..=self.path.max_depth {
                self.bounce(wavefront, depth, &mut sums);
                // The paths that ended leave the wavefront (one per pixel and sample, so the
                // pixels' sums are added in the same order whenever a path ends).
                retire(&mut wavefront.paths, &mut sums, |p| !p.alive);
                if wavefront.paths.is_empty() {
                    break;
                }
            }
            retire(&mut wavefront.paths, &mut sums, |_| true);
        }
        sums.busy = started.elapsed();
        sums
    }

    /// Starts the paths of `sample` from the camera, one per pixel of `tile`: through a random
    /// point of the pixel (two dimensions, drawn with or without jitter).
    fn camera_paths(&self, tile: Tile, sample: u32, paths: &mut Vec<PathState>) {
        let (settings, camera) = (self.settings, self.camera);
        paths.clear();
        paths.extend((0..tile.pixels()).map(|i| {
            let (x, y) = tile.pixel(i);
            let mut rng = Counter::new(self.path.seed, (y * settings.width + x) as u64, sample);
            let (jx, jy) = (rng.uniform(), rng.uniform());
            let (jx, jy) = if self.path.jitter { (jx, jy) } else { (0.5, 0.5) };
            let direction = camera.direction_at(x as f32 + jx, y as f32 + jy, settings.width, settings.height);
            PathState {
                pixel: i,
                origin: camera.origin,
                direction,
                throughput: Vec3::ONE,
                radiance: Vec3::ZERO,
                direction_pdf: 0.0,
                rng,
                alive: true,
            }
        }));
    }

    /// Traces every live path's segment, adds what it sees, and (below the maximum depth)
    /// samples the lights at its end and continues it.
    fn bounce(&self, wavefront: &mut Wavefront, depth: u32, sums: &mut TileSums) {
        sums.embree += self.trace_segments(wavefront);
        sums.rays += wavefront.paths.iter().filter(|p| p.alive).count() as u64;
        self.find_segment_ends(wavefront);
        self.add_escaped(wavefront, depth);
        if depth == self.path.max_depth {
            return;
        }
        let Wavefront { paths, segment_ends, environment, lights, .. } = wavefront;
        self.sample_lights(paths, segment_ends, environment, lights, sums);
        self.continue_paths(wavefront);
        self.roulette(wavefront, depth);
    }

    /// Embree's nearest hit of every live path's segment; returns the time it took.
    fn trace_segments(&self, wavefront: &mut Wavefront) -> Duration {
        let traced = Instant::now();
        let Wavefront { paths, embree_hits, .. } = wavefront;
        embree_hits.clear();
        embree_hits.extend(paths.iter().map(|p| {
            p.alive.then(|| self.scene.intersect(p.origin.to_array(), p.direction.to_array(), f32::INFINITY)).flatten()
        }));
        traced.elapsed()
    }

    /// Where each traced segment ended: the analytic normal and brush tangent on the object.
    fn find_segment_ends(&self, wavefront: &mut Wavefront) {
        let description = self.renderer.description();
        let Wavefront { paths, embree_hits, segment_ends, .. } = wavefront;
        segment_ends.clear();
        segment_ends.extend(paths.iter().zip(embree_hits.iter()).map(|(p, embree_hit)| {
            let (t, geometry) = (*embree_hit)?;
            let point = p.origin + p.direction * t;
            Some(if Some(geometry) == self.ground {
                SegmentEnd::Ground { p: point }
            } else {
                let normal = description.surfaces[geometry as usize].0.normal(point);
                SegmentEnd::Object { p: point, normal, tangent: description.tangent(point, normal) }
            })
        }));
    }

    /// The escaped paths see the environment (weighted against its light samples) and end.
    fn add_escaped(&self, wavefront: &mut Wavefront, depth: u32) {
        let Wavefront { paths, segment_ends, environment, .. } = wavefront;
        let escaped = |(p, end): &(&PathState, &Option<SegmentEnd>)| p.alive && end.is_none();
        let directions = paths.iter().zip(segment_ends.iter()).filter(escaped).map(|(p, _)| p.direction);
        self.environment.lookup_all(directions, environment);
        let mut lookups = environment.lookups.iter();
        for (p, end) in paths.iter_mut().zip(segment_ends.iter()) {
            if p.alive && end.is_none() {
                let &(radiance, light_pdf) = lookups.next().expect("a lookup per escaped path");
                p.radiance += p.throughput * radiance * self.escape_weight(depth, p.direction_pdf, light_pdf);
                p.alive = false;
            }
        }
    }

    /// Continues every path with a segment end (two dimensions each): the BSDF's samples on
    /// the object (one batch), cosine samples on the ground.
    fn continue_paths(&self, wavefront: &mut Wavefront) {
        let shadow_offset = self.renderer.description().constants.shadow_offset;
        let Wavefront { paths, segment_ends, continuations, .. } = wavefront;
        let ContinuationBuffers { object, normal, tangent, view, u1, u2, direction, pdf, weight } = continuations;
        object.clear();
        for buf in [&mut *normal, &mut *tangent, &mut *view] {
            buf.clear();
        }
        u1.clear();
        u2.clear();
        for (index, (p, end)) in paths.iter_mut().zip(segment_ends.iter()).enumerate() {
            let Some(end) = *end else { continue };
            let (first, second) = (p.rng.uniform(), p.rng.uniform());
            match end {
                SegmentEnd::Object { p: point, normal: n, tangent: t } => {
                    object.push((index, point));
                    normal.push(n);
                    tangent.push(t);
                    view.push(-p.direction);
                    u1.push(first);
                    u2.push(second);
                }
                SegmentEnd::Ground { p: point } => {
                    let (sampled, sampled_pdf) = cosine_hemisphere_up(first, second);
                    p.throughput *= self.path.ground_albedo;
                    p.origin = point + Vec3::Y * shadow_offset;
                    p.direction = sampled;
                    p.direction_pdf = sampled_pdf;
                }
            }
        }
        if object.is_empty() {
            return;
        }
        let n = object.len();
        direction.reset_zeros(n);
        weight.reset_zeros(n);
        pdf.clear();
        pdf.resize(n, 0.0);
        let input = SampleBatch { normal: normal.as_soa(), tangent: tangent.as_soa(), view: view.as_soa(), u1, u2 };
        let out = SampleOut { light: direction.as_soa_mut(), pdf, weight: weight.as_soa_mut() };
        self.bsdf.sample_batch(&input, out).expect("equal lengths, level checked at start");
        for (k, &(index, point)) in object.iter().enumerate() {
            let p = &mut paths[index];
            if pdf[k] > 0.0 {
                p.throughput *= weight.get(k);
                p.origin = point + normal.get(k) * shadow_offset;
                p.direction = direction.get(k);
                p.direction_pdf = pdf[k];
            } else {
                p.alive = false;
            }
        }
    }

    /// Russian roulette from `roulette_depth` on (one dimension, drawn on every live path
    /// with a segment end at every depth).
    fn roulette(&self, wavefront: &mut Wavefront, depth: u32) {
        for (p, end) in wavefront.paths.iter_mut().zip(&wavefront.segment_ends) {
            if end.is_none() || !p.alive {
                continue;
            }
            let u = p.rng.uniform();
            if depth + 1 >= self.path.roulette_depth {
                let survive = p.throughput.max_element().clamp(0.05, 1.0);
                if u >= survive {
                    p.alive = false;
                } else {
                    p.throughput /= survive;
                }
            }
        }
    }
}
