//! The renderer: primary and shadow rays through Embree, eq. 7 through the core's SIMD batch
//! kernels in SoA batches per tile, tiles in parallel with rayon. The image does not depend on
//! the thread count: each tile is computed alone and reductions run in tile order.

use std::time::{Duration, Instant};

use aniso::glam::Vec3;
use aniso::{Material, ModelKind, ShadingBatch, ShadingBuf, Soa3Buf};
use rayon::prelude::*;

use crate::embree::{Device, EmbreeError, PACKET, RayPacket, Scene};
use crate::scene::{Face, Finish, SceneDescription};
use crate::settings::Settings;

/// Tile edge in pixels: 256 shading points per batch.
pub const TILE: usize = 16;

/// Edge in pixels of the blocks whose camera rays are traced as one packet.
const BLOCK: usize = 4;
const _: () = assert!(BLOCK * BLOCK == PACKET && TILE.is_multiple_of(BLOCK));

/// A linear RGB image, row-major, top row first.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `3 * width * height` linear values.
    pub rgb: Vec<f32>,
}

/// The highlight centres of section 4.2: `theta` (radians, paper's coordinates) of the
/// largest specular factor among the hits on the top and on the side where the light and
/// the eye are both above the surface.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Highlight {
    /// On the top face.
    pub top: Option<f32>,
    /// On the side.
    pub side: Option<f32>,
    /// The largest specular factor counted, on either face (0 if none).
    pub peak: f32,
}

impl Highlight {
    /// The centres in degrees in `[0, 360)`, the top folded into the half-turn nearest the
    /// side (or `alpha` when the side has none): the top is symmetric under `theta + 180`.
    pub fn degrees(&self, alpha: f32) -> (Option<f32>, Option<f32>) {
        use aniso::cylinder::fold_half_turn;
        let top = self.top.map(|top| fold_half_turn(top, self.side.unwrap_or(alpha)).to_degrees());
        let side = self.side.map(|side| fold_half_turn(side, side).to_degrees());
        (top, side)
    }
}

/// A finished render.
#[derive(Debug, Clone)]
pub struct Output {
    /// The image.
    pub image: Image,
    /// The highlight centres (for scenes with a top and a side).
    pub highlight: Highlight,
    /// Rays traced: primary and shadow.
    pub rays: u64,
    /// Time of the render alone.
    pub elapsed: Duration,
}

/// Errors of the renderer.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// Embree failed.
    #[error(transparent)]
    Embree(#[from] EmbreeError),
    /// The thread pool could not start.
    #[error("thread pool: {0}")]
    Threads(String),
    /// A setting is out of range.
    #[error("invalid setting: {0}")]
    Setting(String),
    /// `ANISO_SIMD` names no SIMD level this CPU can run.
    #[error(transparent)]
    Simd(#[from] aniso::SimdError),
}

/// A scene built into Embree, ready to render many times.
pub struct Renderer {
    description: SceneDescription,
    scene: Scene,
    device: Device,
}

/// The camera's rays.
pub(crate) struct PrimaryRays {
    pub(crate) origin: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    tan_half: f32,
}

impl PrimaryRays {
    fn new(description: &SceneDescription, settings: &Settings) -> Result<Self, RenderError> {
        let direction =
            settings.camera.direction.try_normalize().ok_or_else(|| RenderError::Setting("eye direction".into()))?;
        let distance = settings.camera.distance * description.radius;
        let origin = description.centre + direction * distance;
        let forward = -direction;
        let world_up = if forward.y.abs() > 0.999 { Vec3::Z } else { Vec3::Y };
        let right = forward.cross(world_up).normalize();
        let up = right.cross(forward);
        let tan_half = match settings.camera.fov_degrees {
            Some(fov) => (fov.to_radians() * 0.5).tan(),
            None => {
                description.constants.fit * description.radius
                    / (distance * distance - description.radius * description.radius).max(1e-6).sqrt()
            }
        };
        Ok(Self { origin, forward, right, up, tan_half })
    }

    /// The ray through the centre of pixel `(x, y)`.
    #[inline]
    fn direction(&self, x: usize, y: usize, width: usize, height: usize) -> Vec3 {
        self.direction_at(x as f32 + 0.5, y as f32 + 0.5, width, height)
    }

    /// The ray through the image point `(x, y)` in pixels from the top left corner.
    #[inline]
    pub(crate) fn direction_at(&self, x: f32, y: f32, width: usize, height: usize) -> Vec3 {
        let aspect = width as f32 / height as f32;
        let sx = (2.0 * x / width as f32 - 1.0) * aspect * self.tan_half;
        let sy = (1.0 - 2.0 * y / height as f32) * self.tan_half;
        (self.forward + self.right * sx + self.up * sy).normalize()
    }
}

/// What tiles report besides their pixels.
#[derive(Default)]
struct TileSummary {
    /// Largest specular factor and its `theta`, on the top and on the side.
    top: Option<(f32, f32)>,
    side: Option<(f32, f32)>,
    rays: u64,
}

impl TileSummary {
    /// Adds `later`'s tiles (a tie keeps the earlier tile's highlight).
    fn merge(&mut self, later: TileSummary) {
        if let Some((value, theta)) = later.top {
            self.top = better(self.top, value, || theta);
        }
        if let Some((value, theta)) = later.side {
            self.side = better(self.side, value, || theta);
        }
        self.rays += later.rays;
    }
}

/// A worker's buffers for one tile at a time, reused from tile to tile.
#[derive(Default)]
struct TileScratch {
    /// Normal, tangent, light (zero where shadowed), view of each hit.
    points: ShadingBuf,
    /// The light of each hit, unshadowed.
    unshadowed: Soa3Buf,
    /// Each hit's pixel in the band, face and position.
    hits: Vec<(usize, Face, Vec3)>,
    /// The shaded colour of each hit.
    shaded: Soa3Buf,
    /// The specular factor of each hit.
    factor: Vec<f32>,
}

impl TileScratch {
    fn clear(&mut self) {
        self.points.clear();
        self.unshadowed.clear();
        self.hits.clear();
    }
}

/// `(value, theta)` if `value` beats `current`; `theta` is computed only then.
fn better(current: Option<(f32, f32)>, value: f32, theta: impl FnOnce() -> f32) -> Option<(f32, f32)> {
    match current {
        Some((best, _)) if best >= value => current,
        _ if value > 0.0 => Some((value, theta())),
        _ => current,
    }
}

impl Renderer {
    /// Builds the scene in a new Embree device.
    pub fn new(description: SceneDescription) -> Result<Self, RenderError> {
        let device = Device::new()?;
        let scene = Scene::new(&device, &description.meshes())?;
        Ok(Self { description, scene, device })
    }

    /// Whether the direct integrator traces its camera and shadow rays as 16-ray packets
    /// (blocks of 4x4 pixels): the default where Embree has native 16-ray packets. `false`
    /// traces one ray at a time, as the renderer did before 2026-12-15 (the `render`
    /// benchmark's baseline). The image is the same either way.
    pub fn with_packets(mut self, packets: bool) -> Self {
        self.scene.set_packets(&self.device, packets);
        self
    }

    /// The Embree device.
    pub(crate) fn device(&self) -> &Device {
        &self.device
    }

    /// Checks the image size.
    pub(crate) fn check_size(&self, settings: &Settings) -> Result<(), RenderError> {
        if settings.width == 0 || settings.height == 0 || settings.width > 1 << 15 || settings.height > 1 << 15 {
            return Err(RenderError::Setting(format!("image size {}x{}", settings.width, settings.height)));
        }
        Ok(())
    }

    /// The camera's rays for `settings`.
    pub(crate) fn camera(&self, settings: &Settings) -> Result<PrimaryRays, RenderError> {
        PrimaryRays::new(&self.description, settings)
    }

    /// The shading point seen through the centre of pixel `(x, y)`: normal, brush tangent and
    /// the direction to the eye; `None` where the camera ray misses.
    pub fn shading_point(&self, settings: &Settings, x: usize, y: usize) -> Result<Option<[Vec3; 3]>, RenderError> {
        let camera = self.camera(settings)?;
        let direction = camera.direction(x, y, settings.width, settings.height);
        let Some((t, geometry)) = self.scene.intersect(camera.origin.to_array(), direction.to_array(), f32::INFINITY)
        else {
            return Ok(None);
        };
        let p = camera.origin + direction * t;
        let normal = self.description.surfaces[geometry as usize].0.normal(p);
        Ok(Some([normal, self.description.tangent(p, normal), -direction]))
    }

    /// The top left corners of the tiles, row by row.
    pub(crate) fn tiles(&self, settings: &Settings) -> Vec<(usize, usize)> {
        (0..settings.height.div_ceil(TILE))
            .flat_map(|ty| (0..settings.width.div_ceil(TILE)).map(move |tx| (tx * TILE, ty * TILE)))
            .collect()
    }

    /// Runs `work` on `settings.threads` threads (rayon's default pool when `None`).
    pub(crate) fn run_in_pool<T: Send>(
        &self,
        settings: &Settings,
        work: impl FnOnce() -> T + Send,
    ) -> Result<T, RenderError> {
        match settings.threads {
            Some(threads) => Ok(rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| RenderError::Threads(e.to_string()))?
                .install(work)),
            None => Ok(work()),
        }
    }

    /// The scene.
    pub fn description(&self) -> &SceneDescription {
        &self.description
    }

    /// The material of the scene under `model`. The Ohira material's `k` is scaled so that its
    /// peak `2r` gives the same brightest highlight as the microfacet peak `2c`.
    pub fn material(&self, model: ModelKind, settings: &Settings) -> Result<Material, RenderError> {
        let microfacet = settings.models.get(ModelKind::Takagi);
        let base = match self.description.finish {
            Finish::Metal(colour) => Material::metal(colour, microfacet),
            Finish::Plastic(colour) => Material::plastic(colour, microfacet),
        };
        // Every other model gets the microfacet material's brightest highlight.
        match model {
            ModelKind::Takagi => base,
            other => base.and_then(|base| base.with_model_matched_peak(settings.models.get(other))),
        }
        .map_err(|e| RenderError::Setting(e.to_string()))
    }

    /// Renders with `model`; `shade = false` traces the same rays and shades nothing (the
    /// benchmark's `trace_only`).
    pub fn render(&self, model: ModelKind, settings: &Settings, shade: bool) -> Result<Output, RenderError> {
        self.check_size(settings)?;
        if !(settings.exposure.is_finite() && settings.exposure > 0.0) {
            return Err(RenderError::Setting(format!("exposure {}", settings.exposure)));
        }
        let camera = self.camera(settings)?;
        let material = self.material(model, settings)?;
        let level = aniso::simd::active_level()?;
        let settings = &Settings { light: settings.light.normalized(), ..*settings };
        let mut image = Image {
            width: settings.width,
            height: settings.height,
            rgb: vec![self.description.constants.background; 3 * settings.width * settings.height],
        };
        // Bands of TILE rows, each written in place by one task, tile by tile.
        let run = || -> Vec<TileSummary> {
            image
                .rgb
                .par_chunks_mut(3 * settings.width * TILE)
                .enumerate()
                .map_init(TileScratch::default, |scratch, (band, rgb)| {
                    let mut summary = TileSummary::default();
                    for x0 in (0..settings.width).step_by(TILE) {
                        let tile = (x0, band * TILE);
                        summary.merge(self.tile(scratch, rgb, tile, &camera, &material, level, settings, shade));
                    }
                    summary
                })
                .collect()
        };
        let start = Instant::now();
        let bands = self.run_in_pool(settings, run)?;
        let elapsed = start.elapsed();
        let mut summary = TileSummary::default();
        for band in bands {
            summary.merge(band);
        }
        let TileSummary { top, side, rays } = summary;
        let peak = top.map_or(0.0, |(v, _)| v).max(side.map_or(0.0, |(v, _)| v));
        let highlight = Highlight { top: top.map(|(_, theta)| theta), side: side.map(|(_, theta)| theta), peak };
        Ok(Output { image, highlight, rays, elapsed })
    }

    /// Renders the tile at `(x0, y0)` into `band`, the image's rows from `y0` on.
    #[allow(clippy::too_many_arguments)]
    fn tile(
        &self,
        scratch: &mut TileScratch,
        band: &mut [f32],
        (x0, y0): (usize, usize),
        camera: &PrimaryRays,
        material: &Material,
        level: aniso::Level,
        settings: &Settings,
        shade: bool,
    ) -> TileSummary {
        let width = TILE.min(settings.width - x0);
        let height = TILE.min(settings.height - y0);
        let constants = &self.description.constants;
        scratch.clear();
        let TileScratch { points, unshadowed, hits, shaded, factor } = scratch;
        let mut rays = 0u64;
        // Blocks of BLOCK x BLOCK pixels: one packet of camera rays, then one of shadow rays.
        let (mut primary, mut shadow) = (RayPacket::new(), RayPacket::new());
        for (bx, by) in (0..height).step_by(BLOCK).flat_map(|by| (0..width).step_by(BLOCK).map(move |bx| (bx, by))) {
            let pixel = |lane: usize| (bx + lane % BLOCK, by + lane / BLOCK);
            let mut directions = [Vec3::ZERO; PACKET];
            primary.clear();
            for (lane, direction) in directions.iter_mut().enumerate() {
                let (x, y) = pixel(lane);
                if x < width && y < height {
                    *direction = camera.direction(x0 + x, y0 + y, settings.width, settings.height);
                    primary.set(lane, camera.origin.to_array(), direction.to_array(), f32::INFINITY);
                    rays += 1;
                }
            }
            self.scene.intersect_packet(&mut primary);
            // Each hit's point, face, normal and unshadowed light.
            let mut seen = [None; PACKET];
            shadow.clear();
            for (lane, seen) in seen.iter_mut().enumerate() {
                let Some((t, geometry)) = primary.hit(lane) else { continue };
                let (surface, face) = self.description.surfaces[geometry as usize];
                let p = camera.origin + directions[lane] * t;
                let normal = surface.normal(p);
                let (light, light_distance) = settings.light.towards(p);
                if normal.dot(light) > 0.0 {
                    let origin = p + normal * constants.shadow_offset;
                    shadow.set(lane, origin.to_array(), light.to_array(), light_distance);
                    rays += 1;
                }
                *seen = Some((p, face, normal, light));
            }
            self.scene.occluded_packet(&mut shadow);
            for (lane, seen) in seen.into_iter().enumerate() {
                let Some((p, face, normal, towards_light)) = seen else { continue };
                // A zero light direction is degenerate: eq. 7 leaves the ambient term.
                let light = if shadow.occluded(lane) { Vec3::ZERO } else { towards_light };
                points.push(normal, self.description.tangent(p, normal), light, -directions[lane]);
                unshadowed.push(towards_light);
                let (x, y) = pixel(lane);
                hits.push((y * settings.width + x0 + x, face, p));
            }
        }
        let (mut top, mut side) = (None, None);
        if shade && !hits.is_empty() {
            let n = hits.len();
            let batch = points.batch();
            shaded.reset_zeros(n);
            material
                .shade_batch_at(level, &batch, shaded.as_soa_mut())
                .expect("columns have equal lengths and the level was checked");
            let e = settings.exposure;
            let shaded = shaded.as_soa();
            for (i, &(pixel, ..)) in hits.iter().enumerate() {
                band[3 * pixel..3 * pixel + 3].copy_from_slice(&(shaded.get(i) * e).to_array());
            }
            // The specular factor alone, unshadowed, for the highlight centres.
            if hits.iter().any(|&(_, face, ..)| face != Face::Other) {
                let batch = ShadingBatch { light: unshadowed.as_soa(), ..batch };
                factor.clear();
                factor.resize(n, 0.0);
                material
                    .model()
                    .eval_batch_at(level, &batch, factor)
                    .expect("columns have equal lengths and the level was checked");
                for (i, &(_, face, p)) in hits.iter().enumerate() {
                    let normal = batch.normal.get(i);
                    if normal.dot(batch.light.get(i)) <= 0.0 || normal.dot(batch.view.get(i)) <= 0.0 {
                        continue;
                    }
                    let theta = || p.z.atan2(p.x);
                    match face {
                        Face::Top => top = better(top, factor[i], theta),
                        Face::Side => side = better(side, factor[i], theta),
                        Face::Other => {}
                    }
                }
            }
        }
        TileSummary { top, side, rays }
    }
}

#[cfg(test)]
mod tests {
    use aniso::glam::DVec3;

    use super::*;
    use crate::description::default_scene;
    use crate::scene::SceneKind;

    /// The nearest hit of a ray with the closed cylinder `x^2 + z^2 <= r^2`, `-1 - g <= y <= g`,
    /// `r = 1 + g`, in `f64`: `(t, face)` and the hit's distance to the nearest edge (the rims,
    /// or the silhouette where the ray grazes the side).
    fn analytic_hit(o: DVec3, d: DVec3, g: f64) -> Option<(f64, Face, f64)> {
        let radius = 1.0 + g;
        let mut best: Option<(f64, Face, f64)> = None;
        let mut keep = |t: f64, face: Face, margin: f64| {
            if t > 0.0 && best.is_none_or(|(b, ..)| t < b) {
                best = Some((t, face, margin));
            }
        };
        for (y, face) in [(g, Face::Top), (-1.0 - g, Face::Other)] {
            let t = (y - o.y) / d.y;
            let p = o + d * t;
            let r = p.x.hypot(p.z);
            if r <= radius {
                keep(t, face, radius - r);
            }
        }
        // |o_xz + t d_xz|^2 = r^2.
        let (a, b, c) = (d.x * d.x + d.z * d.z, o.x * d.x + o.z * d.z, o.x * o.x + o.z * o.z - radius * radius);
        let discriminant = b * b - a * c;
        if discriminant >= 0.0 {
            let t = (-b - discriminant.sqrt()) / a;
            let y = o.y + d.y * t;
            // The ray's closest approach to the axis, against the radius: the silhouette.
            let closest = (c + radius * radius - b * b / a).max(0.0).sqrt();
            if (-1.0 - g..=g).contains(&y) {
                keep(t, Face::Side, (radius - closest).min(g - y).min(1.0 + g + y));
            }
        }
        best
    }

    #[test]
    fn camera_rays_hit_the_face_of_the_analytic_cylinder_and_never_slip_between_triangles() {
        // Every pixel of the default 512^2 view and of a 1024^2 one: away from the edges (by
        // 0.25 px) Embree's hit must be on the analytic face, at the analytic distance within
        // the tessellation's sagitta. A ray slipping through a shared edge would hit the far
        // side or miss.
        let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).unwrap();
        let segments = renderer.description.constants.segments as f64;
        let sagitta = 1.0 - (std::f64::consts::PI / segments).cos();
        for size in [512, 1024] {
            let mut settings = default_scene().settings;
            settings.width = size;
            settings.height = size;
            let camera = renderer.camera(&settings).unwrap();
            // Object-space length of a pixel at the object.
            let radius = f64::from(renderer.description.radius);
            let pixel = 2.0 * f64::from(camera.tan_half) * f64::from(settings.camera.distance) * radius / size as f64;
            let (mut checked, mut wrong) = (0, Vec::new());
            for y in 0..size {
                for x in 0..size {
                    let d = camera.direction(x, y, size, size);
                    let hit = renderer.scene.intersect(camera.origin.to_array(), d.to_array(), f32::INFINITY);
                    let (o, d64) = (camera.origin.as_dvec3(), d.as_dvec3());
                    let want = analytic_hit(o, d64, 0.0);
                    let edge = 0.25 * pixel + sagitta;
                    let near_edge = match want {
                        Some((.., margin)) => margin < edge,
                        None => analytic_hit(o, d64, edge).is_some(),
                    };
                    if near_edge {
                        continue;
                    }
                    checked += 1;
                    let got = hit.map(|(t, g)| (f64::from(t), renderer.description.surfaces[g as usize].1));
                    let agrees = match (got, want) {
                        (None, None) => true,
                        (Some((t, face)), Some((t0, face0, _))) => {
                            // The mesh lies within the sagitta inside the circle: along the ray
                            // that is sagitta / cos(incidence).
                            let p = o + d64 * t0;
                            let normal = match face0 {
                                Face::Side => DVec3::new(p.x, 0.0, p.z).normalize(),
                                _ => DVec3::Y,
                            };
                            face == face0 && (t - t0).abs() <= 2.0 * sagitta / d64.dot(normal).abs() + 1e-4
                        }
                        _ => false,
                    };
                    if !agrees {
                        wrong.push((x, y, got, want));
                    }
                }
            }
            assert!(checked > size * size / 2, "{checked} pixels checked");
            assert!(
                wrong.is_empty(),
                "{size}^2: {} of {checked} rays disagree, first {:?}",
                wrong.len(),
                &wrong[..wrong.len().min(5)]
            );
        }
    }

    #[test]
    fn packets_render_the_image_of_single_rays() {
        // Bit for bit: the same hits, in every scene, under a distant and a point light, at a
        // size whose tiles end in part blocks.
        for kind in [SceneKind::Cylinder, SceneKind::Knob, SceneKind::Record] {
            let packets = Renderer::new(SceneDescription::new(kind)).unwrap();
            let single = Renderer::new(SceneDescription::new(kind)).unwrap().with_packets(false);
            for (size, light) in [(512, None), (77, Some(crate::Light::Point(Vec3::new(0.5, 3.0, 2.0))))] {
                let mut settings = default_scene().settings;
                settings.width = size;
                settings.height = size;
                if let Some(light) = light {
                    settings.light = light;
                }
                for model in [ModelKind::Takagi, ModelKind::Ohira] {
                    let a = packets.render(model, &settings, true).unwrap();
                    let b = single.render(model, &settings, true).unwrap();
                    let what = format!("{kind:?} {size}px {model:?}");
                    assert_eq!(a.rays, b.rays, "{what}: rays");
                    assert!(a.image == b.image, "{what}: images differ");
                    assert_eq!(a.highlight, b.highlight, "{what}: highlights");
                }
            }
        }
    }
}
