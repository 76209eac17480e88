//! The integrators: [`direct`] (the paper's local shading, eq. 7, under the scene's light)
//! and [`path`] (path tracing with the core's BSDFs). Both split the image into tiles of
//! [`TILE`] x [`TILE`] pixels, compute each tile alone and combine the tiles in tile order, so
//! the image does not depend on the thread count. What they share is here: the tile grid, the
//! thread pool, the size check and the camera's rays (also behind [`Renderer::shading_point`]).

pub mod direct;
pub mod path;

use aniso::glam::Vec3;

use crate::render::{RenderError, Renderer};
use crate::scene::SceneDescription;
use crate::settings::Settings;

/// Tile edge in pixels: one task's work, 256 shading points per batch.
pub const TILE: usize = 16;

/// A tile of the image: its top left pixel and its size ([`TILE`], or less at the right and
/// bottom edges).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tile {
    pub(crate) x0: usize,
    pub(crate) y0: usize,
    pub(crate) width: usize,
    pub(crate) height: usize,
}

impl Tile {
    /// The tile whose top left pixel is `(x0, y0)` in an image of `width` x `height` pixels.
    pub(crate) fn at(x0: usize, y0: usize, width: usize, height: usize) -> Self {
        Self { x0, y0, width: TILE.min(width - x0), height: TILE.min(height - y0) }
    }

    /// Every tile of an image of `width` x `height` pixels, row by row.
    pub(crate) fn grid(width: usize, height: usize) -> impl Iterator<Item = Tile> {
        (0..height)
            .step_by(TILE)
            .flat_map(move |y0| (0..width).step_by(TILE).map(move |x0| Tile::at(x0, y0, width, height)))
    }

    /// The number of pixels in the tile.
    pub(crate) fn pixels(&self) -> usize {
        self.width * self.height
    }

    /// The image coordinates of the tile's pixel `index` (row by row within the tile).
    pub(crate) fn pixel(&self, index: usize) -> (usize, usize) {
        (self.x0 + index % self.width, self.y0 + index / self.width)
    }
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
    pub(crate) fn direction(&self, x: usize, y: usize, width: usize, height: usize) -> Vec3 {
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

impl Renderer {
    /// Checks the image size.
    pub(crate) fn check_size(&self, settings: &Settings) -> Result<(), RenderError> {
        if settings.width == 0 || settings.height == 0 || settings.width > 1 << 15 || settings.height > 1 << 15 {
            return Err(RenderError::Setting(format!("image size {}x{}", settings.width, settings.height)));
        }
        Ok(())
    }

    /// The camera's rays for `settings`.
    pub(crate) fn camera(&self, settings: &Settings) -> Result<PrimaryRays, RenderError> {
        PrimaryRays::new(self.description(), settings)
    }

    /// The shading point seen through the centre of pixel `(x, y)`: normal, brush tangent and
    /// the direction to the eye; `None` where the camera ray misses.
    pub fn shading_point(&self, settings: &Settings, x: usize, y: usize) -> Result<Option<[Vec3; 3]>, RenderError> {
        let camera = self.camera(settings)?;
        let direction = camera.direction(x, y, settings.width, settings.height);
        let Some((t, geometry)) = self.scene().intersect(camera.origin.to_array(), direction.to_array(), f32::INFINITY)
        else {
            return Ok(None);
        };
        let p = camera.origin + direction * t;
        let normal = self.description().surfaces[geometry as usize].0.normal(p);
        Ok(Some([normal, self.description().tangent(p, normal), -direction]))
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
}

#[cfg(test)]
mod tests {
    use aniso::glam::DVec3;

    use super::*;
    use crate::description::default_scene;
    use crate::scene::{Face, SceneKind};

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
        let segments = renderer.description().constants.segments as f64;
        let sagitta = 1.0 - (std::f64::consts::PI / segments).cos();
        for size in [512, 1024] {
            let mut settings = default_scene().settings;
            settings.width = size;
            settings.height = size;
            let camera = renderer.camera(&settings).unwrap();
            // Object-space length of a pixel at the object.
            let radius = f64::from(renderer.description().radius);
            let pixel = 2.0 * f64::from(camera.tan_half) * f64::from(settings.camera.distance) * radius / size as f64;
            let (mut checked, mut wrong) = (0, Vec::new());
            for y in 0..size {
                for x in 0..size {
                    let d = camera.direction(x, y, size, size);
                    let hit = renderer.scene().intersect(camera.origin.to_array(), d.to_array(), f32::INFINITY);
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
                    let got = hit.map(|(t, g)| (f64::from(t), renderer.description().surfaces[g as usize].1));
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
}
