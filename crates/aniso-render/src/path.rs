//! Unidirectional path tracing with the core's BSDFs (`aniso::Bsdf`): the environment light
//! and the scene's light sampled directly, the environment's samples and the BSDF's combined
//! by multiple importance sampling (power heuristic), a diffuse ground, Russian roulette.
//!
//! Each tile traces its paths as a wavefront, one sample of every pixel at a time: the object
//! hits of a bounce are shaded as SoA batches through the SIMD BSDF (`eval_pdf_batch`,
//! `sample_batch`). Random numbers come from a counter keyed by pixel, sample and
//! dimension, so the image does not depend on the thread count.

use std::time::{Duration, Instant};

use aniso::bsdf::{SampleBatch, SampleOut};
use aniso::glam::Vec3;
use aniso::{Bsdf, ModelKind, ShadingBuf, Soa3Buf};
use rayon::prelude::*;

use crate::embree::{Scene, TriangleMesh};
use crate::environment::{Environment, EnvironmentBuffers};
use crate::render::{Image, PrimaryRays, RenderError, Renderer, TILE};
use crate::sampling::{Counter, cosine_hemisphere_up, power_heuristic};
use crate::settings::Settings;

/// Which estimator of direct light from the environment a render uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// Light sampling and BSDF sampling, weighted by the power heuristic.
    Mis,
    /// BSDF sampling only: the environment counts where a path escapes.
    Bsdf,
    /// Light sampling only: escaping paths after a bounce count nothing.
    Light,
}

/// The settings of a path-traced render besides [`Settings`].
#[derive(Debug, Clone, Copy)]
pub struct PathSettings {
    /// Samples per pixel.
    pub spp: u32,
    /// Bounces at most (1: direct light only).
    pub max_depth: u32,
    /// Russian roulette from this bounce on.
    pub roulette_depth: u32,
    /// The estimator of direct light.
    pub strategy: Strategy,
    /// A diffuse ground under the object.
    pub ground: bool,
    /// The ground's albedo.
    pub ground_albedo: f32,
    /// The conductor's Schlick `F0`.
    pub f0: Vec3,
    /// Radiance scale of the scene's distant or point light (0: the environment alone).
    pub light_intensity: f32,
    /// The seed of the random numbers.
    pub seed: u64,
    /// Camera rays through random points of each pixel (a box filter); `false` sends them
    /// through the pixel centres (for tests that compare pixels with a value at the centre).
    pub jitter: bool,
}

impl Default for PathSettings {
    fn default() -> Self {
        Self {
            spp: 64,
            max_depth: 5,
            roulette_depth: 3,
            strategy: Strategy::Mis,
            ground: true,
            ground_albedo: 0.18,
            f0: aniso::Metal::Aluminium.f0(),
            light_intensity: 0.0,
            seed: 0x0061_6e69_736f,
            jitter: true,
        }
    }
}

/// A finished path-traced render.
#[derive(Debug, Clone)]
pub struct PathOutput {
    /// The mean radiance per pixel (linear).
    pub image: Image,
    /// The variance of that mean per pixel and channel (sample variance / spp).
    pub variance: Image,
    /// Rays traced: path segments and shadow rays.
    pub rays: u64,
    /// Time of the render alone.
    pub elapsed: Duration,
    /// Time spent inside Embree, summed over threads.
    pub embree: Duration,
    /// Thread time of the tiles, summed (for the share of time in Embree).
    pub busy: Duration,
}

impl PathOutput {
    /// Rays traced per second of the render.
    pub fn mrays_per_second(&self) -> f64 {
        self.rays as f64 / self.elapsed.as_secs_f64().max(1e-9) / 1e6
    }

    /// The share of the tiles' time spent inside Embree, in percent.
    pub fn embree_percent(&self) -> f64 {
        100.0 * self.embree.as_secs_f64() / self.busy.as_secs_f64().max(1e-9)
    }
}

/// One 16 x 16 tile's statistics of a [`PathOutput`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TileStatistics {
    /// The tile's top left pixel.
    pub corner: (usize, usize),
    /// The mean over its pixels of each channel.
    pub mean: [f64; 3],
    /// Each mean's standard error, from the pixels' sample variances.
    pub error: [f64; 3],
}

impl PathOutput {
    /// Every tile's statistics, row by row.
    pub fn tiles(&self) -> Vec<TileStatistics> {
        let (w, h) = (self.image.width, self.image.height);
        let mut tiles = Vec::new();
        for y0 in (0..h).step_by(TILE) {
            for x0 in (0..w).step_by(TILE) {
                let (mut mean, mut variance, mut count) = ([0.0f64; 3], [0.0f64; 3], 0.0);
                for y in y0..(y0 + TILE).min(h) {
                    for x in x0..(x0 + TILE).min(w) {
                        for k in 0..3 {
                            mean[k] += f64::from(self.image.rgb[3 * (y * w + x) + k]);
                            variance[k] += f64::from(self.variance.rgb[3 * (y * w + x) + k]);
                        }
                        count += 1.0;
                    }
                }
                tiles.push(TileStatistics {
                    corner: (x0, y0),
                    mean: mean.map(|m| m / count),
                    error: variance.map(|v| v.sqrt() / count),
                });
            }
        }
        tiles
    }

    /// [`Self::tiles`] as text, one line per tile: `x0 y0`, the three means, the three errors
    /// (the C++ host writes the same, for a statistical comparison).
    pub fn tile_statistics(&self) -> String {
        self.tiles()
            .iter()
            .map(|t| {
                let ((x0, y0), m, e) = (t.corner, t.mean, t.error);
                format!("{x0} {y0} {} {} {} {} {} {}\n", m[0], m[1], m[2], e[0], e[1], e[2])
            })
            .collect()
    }
}

/// One path of the wavefront.
struct PathState {
    pixel: usize,
    origin: Vec3,
    direction: Vec3,
    throughput: Vec3,
    radiance: Vec3,
    /// The BSDF density of `direction` (0 for a camera ray).
    pdf: f32,
    rng: Counter,
    alive: bool,
}

/// Where a path's segment ended.
#[derive(Clone, Copy)]
enum Hit {
    /// On the object: the analytic normal and the brush tangent there.
    Object {
        p: Vec3,
        normal: Vec3,
        tangent: Vec3,
    },
    Ground {
        p: Vec3,
    },
}

impl Hit {
    /// The point and its normal.
    fn point_normal(self) -> (Vec3, Vec3) {
        match self {
            Hit::Object { p, normal, .. } => (p, normal),
            Hit::Ground { p } => (p, Vec3::Y),
        }
    }
}

/// What one tile computed.
struct TileSums {
    x0: usize,
    y0: usize,
    width: usize,
    sum: Vec<Vec3>,
    sum2: Vec<Vec3>,
    rays: u64,
    embree: Duration,
    busy: Duration,
}

impl TileSums {
    /// Adds the radiance of the paths that `ended` to their pixels and drops those paths.
    fn retire(&mut self, paths: &mut Vec<PathState>, ended: impl Fn(&PathState) -> bool) {
        paths.retain(|p| {
            if !ended(p) {
                return true;
            }
            let value = if p.radiance.is_finite() { p.radiance } else { Vec3::ZERO };
            self.sum[p.pixel] += value;
            self.sum2[p.pixel] += value * value;
            false
        });
    }
}

/// A light sample and its shadow ray.
struct Shadow {
    path: usize,
    hit: Hit,
    origin: Vec3,
    direction: Vec3,
    distance: f32,
    /// `Le / pdf_light` (the light's radiance for a delta light).
    radiance: Vec3,
    /// The light's density (0 for a delta light: nothing to weigh against).
    pdf: f32,
}

/// The buffers of one tile's wavefront, reused from bounce to bounce, sample to sample and
/// tile to tile.
#[derive(Default)]
struct Wavefront {
    paths: Vec<PathState>,
    /// Per path: Embree's hit (distance, geometry), then where the segment ended.
    found: Vec<Option<(f32, u32)>>,
    hits: Vec<Option<Hit>>,
    shadows: Vec<Shadow>,
    visible: Vec<bool>,
    /// The object's visible light samples: the BSDF's inputs, and per sample the path, `Le /
    /// pdf_light` and `pdf_light`.
    shading: ShadingBuf,
    /// Per hit, the environment sample's two uniform numbers; the environment's samples and
    /// lookups.
    uniforms: Vec<[f32; 2]>,
    environment: EnvironmentBuffers,
    pending: Vec<(usize, Vec3, f32)>,
    f: Soa3Buf,
    pdf: Vec<f32>,
    /// The object's continuations: per sample the path and point, then the inputs and
    /// outputs of the BSDF's sampling.
    object: Vec<(usize, Vec3)>,
    normal: Soa3Buf,
    tangent: Soa3Buf,
    view: Soa3Buf,
    u1: Vec<f32>,
    u2: Vec<f32>,
    light: Soa3Buf,
    weight: Soa3Buf,
}

impl Renderer {
    /// The scene's meshes, with the ground (a large square just below the object) last.
    fn path_scene(&self, ground: bool) -> Result<(Scene, Option<u32>, f32), RenderError> {
        let description = self.description();
        let mut meshes = description.meshes();
        let lowest = meshes.iter().flat_map(|m| m.positions.iter().map(|p| p[1])).fold(f32::INFINITY, f32::min);
        let height = lowest - 1e-3 * description.radius;
        let ground_id = ground.then(|| {
            let half = 50.0 * description.radius;
            let (cx, cz) = (description.centre.x, description.centre.z);
            meshes.push(TriangleMesh {
                positions: vec![
                    [cx - half, height, cz - half],
                    [cx + half, height, cz - half],
                    [cx + half, height, cz + half],
                    [cx - half, height, cz + half],
                ],
                triangles: vec![[0, 2, 1], [0, 3, 2]],
            });
            (meshes.len() - 1) as u32
        });
        Ok((Scene::new(self.device(), &meshes)?, ground_id, height))
    }

    /// Path-traces the scene with `model` as a conductor, lit by `environment` (and the
    /// scene's light, scaled by `path.light_intensity`).
    pub fn render_path(
        &self,
        model: ModelKind,
        settings: &Settings,
        path: &PathSettings,
        environment: &Environment,
        on_tile: &(dyn Fn() + Sync),
    ) -> Result<PathOutput, RenderError> {
        self.check_size(settings)?;
        aniso::simd::active_level()?;
        if path.spp == 0 || path.max_depth == 0 {
            return Err(RenderError::Setting(format!(
                "spp {} and max depth {} must be >= 1",
                path.spp, path.max_depth
            )));
        }
        let bsdf =
            Bsdf::conductor(settings.models.get(model), path.f0).map_err(|e| RenderError::Setting(e.to_string()))?;
        let camera = self.camera(settings)?;
        let (scene, ground, _) = self.path_scene(path.ground)?;
        let settings = &Settings { light: settings.light.normalized(), ..*settings };
        let tiles = self.tiles(settings);
        let start = Instant::now();
        let run = || -> Vec<TileSums> {
            tiles
                .par_iter()
                .map_init(Wavefront::default, |wavefront, &(x0, y0)| {
                    let context =
                        Context { renderer: self, scene: &scene, ground, bsdf: &bsdf, environment, settings, path };
                    let sums = context.tile(x0, y0, &camera, wavefront);
                    on_tile();
                    sums
                })
                .collect()
        };
        let sums = self.run_in_pool(settings, run)?;
        let elapsed = start.elapsed();
        let pixels = settings.width * settings.height;
        let (mut image, mut variance) = (vec![0.0; 3 * pixels], vec![0.0; 3 * pixels]);
        let (mut rays, mut embree, mut busy) = (0, Duration::ZERO, Duration::ZERO);
        let n = path.spp as f32;
        for tile in &sums {
            for (i, (sum, sum2)) in tile.sum.iter().zip(&tile.sum2).enumerate() {
                let (x, y) = (tile.x0 + i % tile.width, tile.y0 + i / tile.width);
                let mean = *sum / n;
                let var = ((*sum2 / n - mean * mean) * (n / (n - 1.0).max(1.0))).max(Vec3::ZERO) / n;
                let at = 3 * (y * settings.width + x);
                image[at..at + 3].copy_from_slice(&mean.to_array());
                variance[at..at + 3].copy_from_slice(&var.to_array());
            }
            rays += tile.rays;
            embree += tile.embree;
            busy += tile.busy;
        }
        let image_of = |rgb| Image { width: settings.width, height: settings.height, rgb };
        Ok(PathOutput { image: image_of(image), variance: image_of(variance), rays, elapsed, embree, busy })
    }
}

/// What every tile of one render shares.
struct Context<'a> {
    renderer: &'a Renderer,
    scene: &'a Scene,
    ground: Option<u32>,
    bsdf: &'a Bsdf,
    environment: &'a Environment,
    settings: &'a Settings,
    path: &'a PathSettings,
}

impl Context<'_> {
    fn tile(&self, x0: usize, y0: usize, camera: &PrimaryRays, wavefront: &mut Wavefront) -> TileSums {
        let started = Instant::now();
        let settings = self.settings;
        let (width, height) = (TILE.min(settings.width - x0), TILE.min(settings.height - y0));
        let mut sums = TileSums {
            x0,
            y0,
            width,
            sum: vec![Vec3::ZERO; width * height],
            sum2: vec![Vec3::ZERO; width * height],
            rays: 0,
            embree: Duration::ZERO,
            busy: Duration::ZERO,
        };
        for sample in 0..self.path.spp {
            wavefront.paths.clear();
            wavefront.paths.extend((0..width * height).map(|i| {
                let (x, y) = (x0 + i % width, y0 + i / width);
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
                    pdf: 0.0,
                    rng,
                    alive: true,
                }
            }));
            for depth in 0..=self.path.max_depth {
                self.bounce(wavefront, depth, &mut sums);
                // The paths that ended leave the wavefront (one per pixel and sample, so the
                // pixels' sums are added in the same order whenever a path ends).
                sums.retire(&mut wavefront.paths, |p| !p.alive);
                if wavefront.paths.is_empty() {
                    break;
                }
            }
            sums.retire(&mut wavefront.paths, |_| true);
        }
        sums.busy = started.elapsed();
        sums
    }

    /// The MIS weight of a light sample of density `light_pdf` (0 for a delta light) against
    /// the surface's sampling density `bsdf_pdf`: 1 unless the strategy is MIS.
    fn light_weight(&self, light_pdf: f32, bsdf_pdf: f32) -> f32 {
        if light_pdf > 0.0 && self.path.strategy == Strategy::Mis { power_heuristic(light_pdf, bsdf_pdf) } else { 1.0 }
    }

    /// Traces every live path's segment, adds what it sees, and (below the maximum depth)
    /// samples the lights at its end and continues it.
    fn bounce(&self, wavefront: &mut Wavefront, depth: u32, sums: &mut TileSums) {
        let traced = Instant::now();
        wavefront.found.clear();
        wavefront.found.extend(wavefront.paths.iter().map(|p| {
            p.alive.then(|| self.scene.intersect(p.origin.to_array(), p.direction.to_array(), f32::INFINITY)).flatten()
        }));
        sums.embree += traced.elapsed();
        sums.rays += wavefront.paths.iter().filter(|p| p.alive).count() as u64;
        self.ends(wavefront, depth);
        if depth == self.path.max_depth {
            return;
        }
        self.light_samples(wavefront, sums);
        self.continuations(wavefront);
        // Russian roulette (one dimension, drawn on every live path).
        for (p, hit) in wavefront.paths.iter_mut().zip(&wavefront.hits) {
            if hit.is_none() || !p.alive {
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

    /// Where each traced segment ended (the analytic normal and brush tangent on the object);
    /// escaped paths see the environment and end.
    fn ends(&self, wavefront: &mut Wavefront, depth: u32) {
        let description = self.renderer.description();
        let Wavefront { paths, found, hits, environment, .. } = wavefront;
        hits.clear();
        hits.extend(paths.iter().zip(found.iter()).map(|(p, found)| {
            let (t, geometry) = (*found)?;
            let point = p.origin + p.direction * t;
            Some(if Some(geometry) == self.ground {
                Hit::Ground { p: point }
            } else {
                let normal = description.surfaces[geometry as usize].0.normal(point);
                Hit::Object { p: point, normal, tangent: description.tangent(point, normal) }
            })
        }));
        let escaped = |(p, hit): &(&PathState, &Option<Hit>)| p.alive && hit.is_none();
        let directions = paths.iter().zip(hits.iter()).filter(escaped).map(|(p, _)| p.direction);
        self.environment.lookup_all(directions, environment);
        let mut seen = environment.lookups.iter();
        for (p, hit) in paths.iter_mut().zip(hits.iter()) {
            if p.alive && hit.is_none() {
                let &(radiance, light_pdf) = seen.next().expect("a lookup per escaped path");
                let weight = match (depth, self.path.strategy) {
                    (0, _) | (_, Strategy::Bsdf) => 1.0,
                    (_, Strategy::Light) => 0.0,
                    (_, Strategy::Mis) => power_heuristic(p.pdf, light_pdf),
                };
                p.radiance += p.throughput * radiance * weight;
                p.alive = false;
            }
        }
    }

    /// Light samples at every hit: the environment (two dimensions, drawn whatever the
    /// strategy so that every path uses the same dimensions) and the scene's light. First
    /// every sample and its shadow ray, then the rays in one go (timed as Embree's share),
    /// then the contributions, the object's through the BSDF's batches.
    fn light_samples(&self, wavefront: &mut Wavefront, sums: &mut TileSums) {
        let shadow_offset = self.renderer.description().constants.shadow_offset;
        let Wavefront { paths, hits, shadows, visible, shading, pending, f, pdf, uniforms, environment, .. } =
            wavefront;
        uniforms.clear();
        uniforms.extend(paths.iter_mut().zip(hits.iter()).filter(|(_, hit)| hit.is_some()).map(|(p, _)| {
            let u1 = p.rng.uniform();
            [u1, p.rng.uniform()]
        }));
        let sampled = self.path.strategy != Strategy::Bsdf;
        if sampled {
            self.environment.sample_all(uniforms, environment);
        }
        let mut drawn = environment.samples.iter();
        shadows.clear();
        for (index, hit) in hits.iter().enumerate() {
            let Some(hit) = *hit else { continue };
            let (point, normal) = hit.point_normal();
            let origin = point + normal * shadow_offset;
            if sampled
                && let Some(&Some((direction, radiance, pdf))) = drawn.next()
                && direction.dot(normal) > 0.0
            {
                shadows.push(Shadow {
                    path: index,
                    hit,
                    origin,
                    direction,
                    distance: f32::INFINITY,
                    radiance: radiance / pdf,
                    pdf,
                });
            }
            if self.path.light_intensity > 0.0 {
                let (direction, distance) = self.settings.light.towards(point);
                if direction.dot(normal) > 0.0 {
                    let radiance = Vec3::splat(self.path.light_intensity);
                    shadows.push(Shadow { path: index, hit, origin, direction, distance, radiance, pdf: 0.0 });
                }
            }
        }
        let timed = Instant::now();
        visible.clear();
        visible.extend(
            shadows.iter().map(|s| !self.scene.occluded(s.origin.to_array(), s.direction.to_array(), s.distance)),
        );
        sums.embree += timed.elapsed();
        sums.rays += shadows.len() as u64;
        shading.clear();
        pending.clear();
        for (shadow, _) in shadows.iter().zip(visible.iter()).filter(|(_, visible)| **visible) {
            let p = &mut paths[shadow.path];
            match shadow.hit {
                Hit::Object { normal, tangent, .. } => {
                    shading.push(normal, tangent, shadow.direction, -p.direction);
                    pending.push((shadow.path, shadow.radiance, shadow.pdf));
                }
                Hit::Ground { .. } => {
                    let cos = shadow.direction.y;
                    let weight = self.light_weight(shadow.pdf, cos / std::f32::consts::PI);
                    let f = self.path.ground_albedo / std::f32::consts::PI;
                    p.radiance += p.throughput * shadow.radiance * (f * cos * weight);
                }
            }
        }
        if shading.is_empty() {
            return;
        }
        let n = shading.len();
        f.reset_zeros(n);
        pdf.clear();
        pdf.resize(n, 0.0);
        let batch = shading.batch();
        self.bsdf.eval_pdf_batch(&batch, f.as_soa_mut(), pdf).expect("equal lengths, level checked at start");
        for (k, &(index, radiance, light_pdf)) in pending.iter().enumerate() {
            let cos = batch.light.get(k).dot(batch.normal.get(k)).max(0.0);
            let weight = self.light_weight(light_pdf, pdf[k]);
            let p = &mut paths[index];
            p.radiance += p.throughput * f.get(k) * radiance * (cos * weight);
        }
    }

    /// Continuations: the BSDF's samples for the object (one batch), cosine samples for the
    /// ground.
    fn continuations(&self, wavefront: &mut Wavefront) {
        let shadow_offset = self.renderer.description().constants.shadow_offset;
        let Wavefront { paths, hits, object, normal, tangent, view, u1, u2, light, pdf, weight, .. } = wavefront;
        object.clear();
        for buf in [&mut *normal, &mut *tangent, &mut *view] {
            buf.clear();
        }
        u1.clear();
        u2.clear();
        for (index, (p, hit)) in paths.iter_mut().zip(hits.iter()).enumerate() {
            let Some(hit) = *hit else { continue };
            let (first, second) = (p.rng.uniform(), p.rng.uniform());
            match hit {
                Hit::Object { p: point, normal: n, tangent: t } => {
                    object.push((index, point));
                    normal.push(n);
                    tangent.push(t);
                    view.push(-p.direction);
                    u1.push(first);
                    u2.push(second);
                }
                Hit::Ground { p: point } => {
                    let (direction, pdf) = cosine_hemisphere_up(first, second);
                    p.throughput *= self.path.ground_albedo;
                    p.origin = point + Vec3::Y * shadow_offset;
                    p.direction = direction;
                    p.pdf = pdf;
                }
            }
        }
        if object.is_empty() {
            return;
        }
        let n = object.len();
        light.reset_zeros(n);
        weight.reset_zeros(n);
        pdf.clear();
        pdf.resize(n, 0.0);
        let input = SampleBatch { normal: normal.as_soa(), tangent: tangent.as_soa(), view: view.as_soa(), u1, u2 };
        let out = SampleOut { light: light.as_soa_mut(), pdf, weight: weight.as_soa_mut() };
        self.bsdf.sample_batch(&input, out).expect("equal lengths, level checked at start");
        for (k, &(index, point)) in object.iter().enumerate() {
            let p = &mut paths[index];
            if pdf[k] > 0.0 {
                p.throughput *= weight.get(k);
                p.origin = point + normal.get(k) * shadow_offset;
                p.direction = light.get(k);
                p.pdf = pdf[k];
            } else {
                p.alive = false;
            }
        }
    }
}
