//! The direct integrator: the paper's local shading (eq. 7) under the scene's light. Camera
//! and shadow rays go through Embree as 16-ray packets (blocks of 4x4 pixels), eq. 7 through
//! the core's SIMD batch kernels in one SoA batch per tile; bands of tiles run in parallel
//! with rayon, each band writing its rows of the image in place.

use std::time::{Duration, Instant};

use aniso::glam::Vec3;
use aniso::{Material, ModelKind, ShadingBatch, ShadingBuf, Soa3Buf};
use rayon::prelude::*;

use super::{PrimaryRays, TILE, Tile};
use crate::embree::{PACKET, RayPacket};
use crate::render::{Image, RenderError, Renderer};
use crate::scene::Face;
use crate::settings::Settings;

/// Edge in pixels of the blocks whose camera rays are traced as one packet.
const BLOCK: usize = 4;
const _: () = assert!(BLOCK * BLOCK == PACKET && TILE.is_multiple_of(BLOCK));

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

/// The largest specular factor found on a face, and the `theta` of its hit.
#[derive(Debug, Clone, Copy)]
struct Peak {
    factor: f32,
    theta: f32,
}

/// Keeps the larger of `current` and a hit's specular `factor` (`current` on a tie; nothing
/// for a factor of 0); the hit's `theta` is computed only when it wins.
fn larger_peak(current: Option<Peak>, factor: f32, theta: impl FnOnce() -> f32) -> Option<Peak> {
    match current {
        Some(best) if best.factor >= factor => current,
        _ if factor > 0.0 => Some(Peak { factor, theta: theta() }),
        _ => current,
    }
}

/// What tiles report besides their pixels.
#[derive(Default)]
struct TileSummary {
    /// The largest specular factor on the top and on the side.
    top: Option<Peak>,
    side: Option<Peak>,
    rays: u64,
}

impl TileSummary {
    /// Adds `later`'s tiles (a tie keeps the earlier tile's highlight).
    fn merge(&mut self, later: TileSummary) {
        if let Some(peak) = later.top {
            self.top = larger_peak(self.top, peak.factor, || peak.theta);
        }
        if let Some(peak) = later.side {
            self.side = larger_peak(self.side, peak.factor, || peak.theta);
        }
        self.rays += later.rays;
    }

    /// The highlight centres of the merged tiles.
    fn highlight(&self) -> Highlight {
        let factor = |peak: Option<Peak>| peak.map_or(0.0, |peak| peak.factor);
        Highlight {
            top: self.top.map(|peak| peak.theta),
            side: self.side.map(|peak| peak.theta),
            peak: factor(self.top).max(factor(self.side)),
        }
    }
}

/// A camera ray's hit, waiting for its shadow ray: the point, its face and normal, and the
/// direction towards the light.
#[derive(Clone, Copy)]
struct BlockHit {
    p: Vec3,
    face: Face,
    normal: Vec3,
    towards_light: Vec3,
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
    /// The camera rays and the shadow rays of one block.
    primary: RayPacket,
    shadow: RayPacket,
}

impl TileScratch {
    fn clear(&mut self) {
        self.points.clear();
        self.unshadowed.clear();
        self.hits.clear();
    }
}

/// The top left pixels, in tile pixels, of the blocks of `tile`, row by row.
fn blocks(tile: Tile) -> impl Iterator<Item = (usize, usize)> {
    (0..tile.height).step_by(BLOCK).flat_map(move |by| (0..tile.width).step_by(BLOCK).map(move |bx| (bx, by)))
}

/// What every tile of one direct render shares.
struct DirectRender<'a> {
    renderer: &'a Renderer,
    camera: PrimaryRays,
    material: Material,
    level: aniso::Level,
    /// The render's settings, the light normalized.
    settings: &'a Settings,
    /// `false` traces the rays and shades nothing.
    shade: bool,
}

impl Renderer {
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
        let direct = DirectRender { renderer: self, camera, material, level, settings, shade };
        let mut image = Image {
            width: settings.width,
            height: settings.height,
            rgb: vec![self.description().constants.background; 3 * settings.width * settings.height],
        };
        let start = Instant::now();
        let bands = self.run_in_pool(settings, || direct.bands(&mut image.rgb))?;
        let elapsed = start.elapsed();
        let mut summary = TileSummary::default();
        for band in bands {
            summary.merge(band);
        }
        Ok(Output { image, highlight: summary.highlight(), rays: summary.rays, elapsed })
    }
}

impl DirectRender<'_> {
    /// Renders the image `rgb` in bands of [`TILE`] rows, each written in place by one task,
    /// tile by tile; returns each band's summary, top to bottom.
    fn bands(&self, rgb: &mut [f32]) -> Vec<TileSummary> {
        let (width, height) = (self.settings.width, self.settings.height);
        rgb.par_chunks_mut(3 * width * TILE)
            .enumerate()
            .map_init(TileScratch::default, |scratch, (band, rgb)| {
                let mut summary = TileSummary::default();
                for x0 in (0..width).step_by(TILE) {
                    summary.merge(self.tile(scratch, rgb, Tile::at(x0, band * TILE, width, height)));
                }
                summary
            })
            .collect()
    }

    /// Renders `tile` into `band`, the image's rows from the tile's top on.
    fn tile(&self, scratch: &mut TileScratch, band: &mut [f32], tile: Tile) -> TileSummary {
        scratch.clear();
        let mut rays = 0;
        for block in blocks(tile) {
            rays += self.trace_block(scratch, tile, block);
        }
        let (mut top, mut side) = (None, None);
        if self.shade && !scratch.hits.is_empty() {
            self.shade_hits(scratch, band);
            (top, side) = self.peaks(scratch);
        }
        TileSummary { top, side, rays }
    }

    /// Traces the block of `tile` at `(bx, by)` (tile pixels): one packet of camera rays,
    /// then one of shadow rays; pushes each hit's shading inputs into `scratch`. Returns the
    /// rays traced.
    fn trace_block(&self, scratch: &mut TileScratch, tile: Tile, (bx, by): (usize, usize)) -> u64 {
        let settings = self.settings;
        let (camera, scene) = (&self.camera, self.renderer.scene());
        let description = self.renderer.description();
        let TileScratch { points, unshadowed, hits, primary, shadow, .. } = scratch;
        let mut rays = 0;
        let pixel = |lane: usize| (bx + lane % BLOCK, by + lane / BLOCK);
        let mut directions = [Vec3::ZERO; PACKET];
        primary.clear();
        for (lane, direction) in directions.iter_mut().enumerate() {
            let (x, y) = pixel(lane);
            if x < tile.width && y < tile.height {
                *direction = camera.direction(tile.x0 + x, tile.y0 + y, settings.width, settings.height);
                primary.set(lane, camera.origin.to_array(), direction.to_array(), f32::INFINITY);
                rays += 1;
            }
        }
        scene.intersect_packet(primary);
        // Each hit's point, face, normal and unshadowed light.
        let mut block_hits = [None; PACKET];
        shadow.clear();
        for (lane, block_hit) in block_hits.iter_mut().enumerate() {
            let Some((t, geometry)) = primary.hit(lane) else { continue };
            let (surface, face) = description.surfaces[geometry as usize];
            let p = camera.origin + directions[lane] * t;
            let normal = surface.normal(p);
            let (towards_light, light_distance) = settings.light.towards(p);
            if normal.dot(towards_light) > 0.0 {
                let origin = p + normal * description.constants.shadow_offset;
                shadow.set(lane, origin.to_array(), towards_light.to_array(), light_distance);
                rays += 1;
            }
            *block_hit = Some(BlockHit { p, face, normal, towards_light });
        }
        scene.occluded_packet(shadow);
        for (lane, block_hit) in block_hits.into_iter().enumerate() {
            let Some(BlockHit { p, face, normal, towards_light }) = block_hit else { continue };
            // A zero light direction is degenerate: eq. 7 leaves the ambient term.
            let light = if shadow.occluded(lane) { Vec3::ZERO } else { towards_light };
            points.push(normal, description.tangent(p, normal), light, -directions[lane]);
            unshadowed.push(towards_light);
            let (x, y) = pixel(lane);
            hits.push((y * settings.width + tile.x0 + x, face, p));
        }
        rays
    }

    /// Shades the tile's hits (eq. 7, one batch) and writes their colours, times the
    /// exposure, into `band`.
    fn shade_hits(&self, scratch: &mut TileScratch, band: &mut [f32]) {
        let TileScratch { points, hits, shaded, .. } = scratch;
        shaded.reset_zeros(hits.len());
        self.material
            .shade_batch_at(self.level, &points.batch(), shaded.as_soa_mut())
            .expect("columns have equal lengths and the level was checked");
        let exposure = self.settings.exposure;
        let shaded = shaded.as_soa();
        for (i, &(pixel, ..)) in hits.iter().enumerate() {
            band[3 * pixel..3 * pixel + 3].copy_from_slice(&(shaded.get(i) * exposure).to_array());
        }
    }

    /// The largest specular factor, unshadowed, on the top and on the side among the tile's
    /// hits where the light and the eye are both above the surface: the highlight centres.
    fn peaks(&self, scratch: &mut TileScratch) -> (Option<Peak>, Option<Peak>) {
        let TileScratch { points, unshadowed, hits, factor, .. } = scratch;
        let (mut top, mut side) = (None, None);
        if hits.iter().all(|&(_, face, ..)| face == Face::Other) {
            return (top, side);
        }
        let batch = ShadingBatch { light: unshadowed.as_soa(), ..points.batch() };
        factor.clear();
        factor.resize(hits.len(), 0.0);
        self.material
            .model()
            .eval_batch_at(self.level, &batch, factor)
            .expect("columns have equal lengths and the level was checked");
        for (i, &(_, face, p)) in hits.iter().enumerate() {
            let normal = batch.normal.get(i);
            if normal.dot(batch.light.get(i)) <= 0.0 || normal.dot(batch.view.get(i)) <= 0.0 {
                continue;
            }
            let theta = || p.z.atan2(p.x);
            match face {
                Face::Top => top = larger_peak(top, factor[i], theta),
                Face::Side => side = larger_peak(side, factor[i], theta),
                Face::Other => {}
            }
        }
        (top, side)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::description::default_scene;
    use crate::scene::{SceneDescription, SceneKind};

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
