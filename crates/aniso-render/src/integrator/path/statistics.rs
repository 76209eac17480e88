//! What a path-traced render reports: the per-pixel mean and variance from the tiles' sums of
//! samples, the speed (Mrays/s, the share of time inside Embree) and each tile's mean with its
//! standard error.

use std::time::Duration;

use aniso::glam::Vec3;

use super::PathOutput;
use crate::integrator::Tile;
use crate::render::Image;
use crate::settings::Settings;

/// What one tile computed: per pixel the sum of its samples' radiance and of their squares.
pub(super) struct TileSums {
    tile: Tile,
    sum: Vec<Vec3>,
    sum2: Vec<Vec3>,
    /// Rays traced: path segments and shadow rays.
    pub(super) rays: u64,
    /// Time inside Embree.
    pub(super) embree: Duration,
    /// Time of the whole tile.
    pub(super) busy: Duration,
}

impl TileSums {
    /// No samples yet.
    pub(super) fn new(tile: Tile) -> Self {
        let zeros = vec![Vec3::ZERO; tile.pixels()];
        Self { tile, sum: zeros.clone(), sum2: zeros, rays: 0, embree: Duration::ZERO, busy: Duration::ZERO }
    }

    /// Adds a sample of `radiance` (counted as 0 when not finite) to the tile's pixel `pixel`.
    pub(super) fn add(&mut self, pixel: usize, radiance: Vec3) {
        let value = if radiance.is_finite() { radiance } else { Vec3::ZERO };
        self.sum[pixel] += value;
        self.sum2[pixel] += value * value;
    }
}

impl PathOutput {
    /// The mean and its variance per pixel from every tile's sums of `spp` samples per pixel,
    /// and the rays and times summed.
    pub(super) fn from_tile_sums(tiles: &[TileSums], settings: &Settings, spp: u32, elapsed: Duration) -> Self {
        let pixels = settings.width * settings.height;
        let (mut image, mut variance) = (vec![0.0; 3 * pixels], vec![0.0; 3 * pixels]);
        let (mut rays, mut embree, mut busy) = (0, Duration::ZERO, Duration::ZERO);
        let n = spp as f32;
        for sums in tiles {
            for (i, (sum, sum2)) in sums.sum.iter().zip(&sums.sum2).enumerate() {
                let (x, y) = sums.tile.pixel(i);
                let mean = *sum / n;
                let var = ((*sum2 / n - mean * mean) * (n / (n - 1.0).max(1.0))).max(Vec3::ZERO) / n;
                let at = 3 * (y * settings.width + x);
                image[at..at + 3].copy_from_slice(&mean.to_array());
                variance[at..at + 3].copy_from_slice(&var.to_array());
            }
            rays += sums.rays;
            embree += sums.embree;
            busy += sums.busy;
        }
        let image_of = |rgb| Image { width: settings.width, height: settings.height, rgb };
        PathOutput { image: image_of(image), variance: image_of(variance), rays, elapsed, embree, busy }
    }

    /// Rays traced per second of the render.
    pub fn mrays_per_second(&self) -> f64 {
        self.rays as f64 / self.elapsed.as_secs_f64().max(1e-9) / 1e6
    }

    /// The share of the tiles' time spent inside Embree, in percent.
    pub fn embree_percent(&self) -> f64 {
        100.0 * self.embree.as_secs_f64() / self.busy.as_secs_f64().max(1e-9)
    }

    /// Every tile's statistics, row by row.
    pub fn tiles(&self) -> Vec<TileStatistics> {
        let width = self.image.width;
        Tile::grid(width, self.image.height)
            .map(|tile| {
                let (mut mean, mut variance, mut count) = ([0.0f64; 3], [0.0f64; 3], 0.0);
                for i in 0..tile.pixels() {
                    let (x, y) = tile.pixel(i);
                    for k in 0..3 {
                        mean[k] += f64::from(self.image.rgb[3 * (y * width + x) + k]);
                        variance[k] += f64::from(self.variance.rgb[3 * (y * width + x) + k]);
                    }
                    count += 1.0;
                }
                TileStatistics {
                    corner: (tile.x0, tile.y0),
                    mean: mean.map(|m| m / count),
                    error: variance.map(|v| v.sqrt() / count),
                }
            })
            .collect()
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
