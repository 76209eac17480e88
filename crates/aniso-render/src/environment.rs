//! Environment light for the path tracer: a latitude-longitude radiance map (`y` up), the
//! built-in studio or one read from a Radiance `.hdr` or OpenEXR file, importance-sampled by
//! a piecewise-constant 2D distribution over its texels with the exact density.
//!
//! Mapping: `theta = acos(d.y)` from the zenith, `phi = atan2(d.z, d.x)` in `[0, 2 pi)`;
//! texel `(phi / 2 pi, theta / pi)`, `sin theta = |(d.x, d.z)|` (computed without inverse
//! trigonometry, `crate::latlong`). Radiance is constant per
//! texel (nearest lookup), so the sampled density `p(u, v) / (2 pi^2 sin theta)` is exactly
//! proportional to the map where the weights are `luminance sin theta`.

use std::f32::consts::PI;
use std::path::Path;

use aniso::glam::Vec3;

use crate::latlong::LatLong;
use crate::render::Image;
use crate::sampling::{Distribution2D, Draw};

/// Errors loading an environment.
#[derive(Debug, thiserror::Error)]
pub enum EnvironmentError {
    /// The file could not be read or decoded.
    #[error("cannot read environment {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        #[source]
        source: image::ImageError,
    },
    /// The map holds a negative or non-finite value.
    #[error("environment {path}: texel {index} is {value}, not a finite value >= 0")]
    Value {
        /// The file.
        path: String,
        /// The first bad value's index.
        index: usize,
        /// The value.
        value: f32,
    },
}

/// A lat-long environment map and its sampling distribution.
#[derive(Debug, Clone)]
pub struct Environment {
    width: usize,
    height: usize,
    /// Per texel, row by row: its radiance and its sampling density, side by side (one load).
    texels: Vec<Texel>,
    distribution: Distribution2D,
    grid: LatLong,
}

/// Buffers for [`Environment::sample_all`] and [`Environment::lookup_all`], reused from call
/// to call.
#[derive(Debug, Default)]
pub struct EnvironmentBuffers {
    draws: Vec<Draw>,
    /// Per pair of uniform numbers, what [`Environment::sample`] returns.
    pub samples: Vec<Option<(Vec3, Vec3, f32)>>,
    texels: Vec<(usize, f32)>,
    /// Per direction, what [`Environment::lookup`] returns.
    pub lookups: Vec<(Vec3, f32)>,
}

/// One texel's radiance and the density over `(u, v)` with which the map is sampled there.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(16))]
struct Texel {
    radiance: Vec3,
    density: f32,
}

/// Luminance of linear sRGB (Rec. 709 weights).
pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

impl Environment {
    /// A map of `width x height` texels, top row (the zenith) first.
    pub fn from_texels(width: usize, height: usize, rgb: Vec<Vec3>) -> Self {
        assert_eq!(rgb.len(), width * height, "one colour per texel");
        let weights: Vec<f32> = (0..width * height)
            .map(|i| {
                let theta = PI * ((i / width) as f32 + 0.5) / height as f32;
                luminance(rgb[i]).max(0.0) * theta.sin()
            })
            .collect();
        let distribution = Distribution2D::new(&weights, width, height);
        let texels =
            rgb.into_iter().enumerate().map(|(i, radiance)| Texel { radiance, density: distribution.cell_density(i) });
        Self { width, height, texels: texels.collect(), distribution, grid: LatLong::new(width, height) }
    }

    /// Radiance `value` from every direction (the white furnace).
    pub fn uniform(value: Vec3) -> Self {
        Self::from_texels(4, 2, vec![value; 8])
    }

    /// The built-in studio: a dim dome, brighter towards the zenith, over a dark floor colour,
    /// with three rectangular softboxes (a key at the upper right of the default view, a
    /// wide fill opposite it and a strip overhead).
    pub fn studio() -> Self {
        let (width, height) = (256, 128);
        let mut rgb = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                let theta = 180.0 * (y as f32 + 0.5) / height as f32;
                let phi = 360.0 * (x as f32 + 0.5) / width as f32;
                let elevation = 90.0 - theta;
                let dome = if elevation > 0.0 {
                    Vec3::new(0.06, 0.065, 0.075) * (0.35 + 0.65 * (elevation / 90.0))
                } else {
                    Vec3::splat(0.01)
                };
                let inside = |t0: f32, t1: f32, p0: f32, p1: f32| (t0..t1).contains(&theta) && (p0..p1).contains(&phi);
                let light = if inside(30.0, 55.0, 20.0, 55.0) {
                    Vec3::splat(14.0)
                } else if inside(45.0, 80.0, 190.0, 250.0) {
                    Vec3::new(3.0, 3.1, 3.4)
                } else if inside(4.0, 16.0, 80.0, 280.0) {
                    Vec3::splat(5.0)
                } else {
                    Vec3::ZERO
                };
                rgb.push(dome + light);
            }
        }
        Self::from_texels(width, height, rgb)
    }

    /// A lat-long map from a Radiance `.hdr` or OpenEXR file, times `scale`.
    pub fn from_file(path: &Path) -> Result<Self, EnvironmentError> {
        let name = path.display().to_string();
        let image = image::open(path).map_err(|source| EnvironmentError::Read { path: name.clone(), source })?;
        let image = image.to_rgb32f();
        let (width, height) = (image.width() as usize, image.height() as usize);
        let values = image.into_raw();
        if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v >= 0.0)) {
            return Err(EnvironmentError::Value { path: name, index, value });
        }
        let rgb = values.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
        Ok(Self::from_texels(width, height, rgb))
    }

    /// The map as a linear image, top row (the zenith) first: what [`Self::from_file`] reads.
    pub fn to_image(&self) -> Image {
        let rgb = self.texels.iter().flat_map(|t| t.radiance.to_array()).collect();
        Image { width: self.width, height: self.height, rgb }
    }

    /// The radiance arriving from `direction` (towards the environment) and the solid-angle
    /// density with which [`Self::sample`] draws it: `p(u, v) / (2 pi^2 sin theta)`.
    #[inline]
    pub fn lookup(&self, direction: Vec3) -> (Vec3, f32) {
        let (texel, sin) = self.texel_of(direction);
        self.seen(texel, sin)
    }

    /// [`Self::lookup`] for every direction, into `into.lookups`: first every texel, then
    /// their reads (which then overlap rather than wait behind the searches).
    pub fn lookup_all(&self, directions: impl Iterator<Item = Vec3>, into: &mut EnvironmentBuffers) {
        into.texels.clear();
        into.texels.extend(directions.map(|direction| self.texel_of(direction)));
        into.lookups.clear();
        into.lookups.extend(into.texels.iter().map(|&(texel, sin)| self.seen(texel, sin)));
    }

    /// The texel (`row * width + column`) of `direction` and its `sin theta`.
    #[inline]
    fn texel_of(&self, direction: Vec3) -> (usize, f32) {
        let d = direction.normalize();
        let (column, row) = self.grid.texel(d);
        (row * self.width + column, (d.x * d.x + d.z * d.z).sqrt())
    }

    /// The radiance and density seen in `texel` at `sin theta`.
    #[inline]
    fn seen(&self, texel: usize, sin: f32) -> (Vec3, f32) {
        let texel = self.texels[texel];
        (texel.radiance, if sin > 0.0 { texel.density / (2.0 * PI * PI * sin) } else { 0.0 })
    }

    /// The radiance arriving from `direction` (towards the environment).
    pub fn radiance(&self, direction: Vec3) -> Vec3 {
        self.lookup(direction).0
    }

    /// The solid-angle density with which [`Self::sample`] draws `direction`.
    pub fn pdf(&self, direction: Vec3) -> f32 {
        self.lookup(direction).1
    }

    /// A direction drawn in proportion to radiance times `sin theta` per texel: the direction,
    /// its radiance and its solid-angle density (`None` at the poles).
    #[inline]
    pub fn sample(&self, u1: f32, u2: f32) -> Option<(Vec3, Vec3, f32)> {
        let (uv, cell) = self.distribution.sample(u1, u2);
        self.direction_in(uv, cell)
    }

    /// [`Self::sample`] for every pair of `uniforms`, into `into.samples` (the table reads of
    /// different pairs overlap: see `Distribution2D::sample_all`).
    pub fn sample_all(&self, uniforms: &[[f32; 2]], into: &mut EnvironmentBuffers) {
        self.distribution.sample_all(uniforms, &mut into.draws);
        into.samples.clear();
        into.samples.extend(into.draws.iter().map(|draw| self.direction_in(draw.uv, draw.cell)));
    }

    /// The direction at `uv` in texel `(column, row)`, its radiance and its density.
    #[inline]
    fn direction_in(&self, uv: [f32; 2], (column, row): (usize, usize)) -> Option<(Vec3, Vec3, f32)> {
        let (direction, sin) = self.grid.direction((column, row), uv);
        let texel = self.texels[row * self.width + column];
        if !(sin > 0.0 && texel.density > 0.0) {
            return None;
        }
        Some((direction, texel.radiance, texel.density / (2.0 * PI * PI * sin)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_studio_density_integrates_to_one_and_follows_its_radiance() {
        let env = Environment::studio();
        // int pdf dw over the sphere by a midpoint rule finer than the texels.
        let (n_theta, n_phi) = (1024, 2048);
        let mut total = 0.0f64;
        for i in 0..n_theta {
            let theta = PI * (i as f32 + 0.5) / n_theta as f32;
            for j in 0..n_phi {
                let phi = 2.0 * PI * (j as f32 + 0.5) / n_phi as f32;
                let d = Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
                total += f64::from(env.pdf(d) * theta.sin()) * f64::from(PI / n_theta as f32 * 2.0 * PI / n_phi as f32);
            }
        }
        assert!((total - 1.0).abs() < 2e-3, "int pdf = {total}");
        for i in 0..200 {
            let (direction, radiance, pdf) =
                env.sample(((i as f32 + 0.5) * 0.618) % 1.0, ((i as f32 + 0.5) * 0.377) % 1.0).unwrap();
            assert!((env.pdf(direction) - pdf).abs() <= 1e-3 * pdf, "{direction}");
            assert_eq!(env.radiance(direction), radiance);
        }
    }

    #[test]
    fn the_studio_survives_a_round_trip_through_exr_and_hdr() {
        let studio = Environment::studio();
        let folder = std::env::temp_dir().join(format!("aniso-environment-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        let (exr, hdr) = (folder.join("studio.exr"), folder.join("studio.hdr"));
        crate::output::write_exr(&studio.to_image(), &exr).unwrap();
        crate::output::write_hdr(&studio.to_image(), &hdr).unwrap();
        let from_exr = Environment::from_file(&exr).unwrap();
        let from_hdr = Environment::from_file(&hdr).unwrap();
        std::fs::remove_dir_all(&folder).unwrap();
        // EXR stores f32: every texel comes back exactly. RGBE keeps 8 bits of mantissa under
        // the largest channel's exponent.
        assert_eq!(from_exr.texels, studio.texels);
        assert_eq!((from_hdr.width, from_hdr.height), (studio.width, studio.height));
        for (got, want) in from_hdr.texels.iter().zip(&studio.texels) {
            let (got, want) = (got.radiance, want.radiance);
            assert!((got - want).abs().max_element() <= want.max_element() / 128.0, "{got} vs {want}");
        }
        let bad = Environment::from_file(&folder.join("missing.exr")).unwrap_err().to_string();
        assert!(bad.contains("missing.exr"), "{bad}");
    }
}
