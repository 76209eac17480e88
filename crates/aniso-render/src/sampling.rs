//! Sampling for the path tracer: the counter-based random numbers, piecewise-constant 1D and
//! 2D distributions with their exact densities (pbrt's `PiecewiseConstant1D/2D`), cosine
//! hemisphere sampling and the power heuristic.

use std::f32::consts::PI;

use aniso::glam::Vec3;
use rand_xoshiro::SplitMix64;
use rand_xoshiro::rand_core::{RngCore, SeedableRng};

/// Random numbers that depend only on `(pixel, sample, dimension)`: SplitMix64 (Vigna's
/// reference generator), whose `d`-th output is a hash of `key + d * 0x9E37_79B9_7F4A_7C15`, a
/// counter, keyed by the first output of a SplitMix64 seeded with `base ^ (pixel << 32 |
/// sample)`, where `base` is the first output of one seeded with `seed` (so that seeds do not
/// share samples). An image is therefore the same whatever the number of threads and the
/// order of the tiles; the C++ host draws exactly these numbers.
pub struct Counter {
    rng: SplitMix64,
}

impl Counter {
    /// The numbers of `pixel`'s `sample`.
    #[inline]
    pub fn new(seed: u64, pixel: u64, sample: u32) -> Self {
        let base = SplitMix64::seed_from_u64(seed).next_u64();
        let key = SplitMix64::seed_from_u64(base ^ (pixel << 32 | u64::from(sample))).next_u64();
        Self { rng: SplitMix64::seed_from_u64(key) }
    }

    /// The next dimension, uniform in `[0, 1)` (the output's top 24 bits).
    #[inline]
    pub fn uniform(&mut self) -> f32 {
        (self.rng.next_u64() >> 40) as f32 * (1.0 / (1u32 << 24) as f32)
    }
}

/// A piecewise-constant density over `[0, 1)` with `n` bins, each `1/n` wide, read from
/// slices: the normalized CDF (`n + 1` values from 0 to 1), the density per bin and a guide
/// table. [`Distribution1D`] owns one; [`Distribution2D`] keeps its rows side by side.
#[derive(Debug, Clone, Copy)]
struct Piecewise<'a> {
    cdf: &'a [f64],
    density: &'a [f32],
    /// `guide[j]`: the last bin whose CDF is at most `j / n`, where the search for a `u` in
    /// `[j / n, (j + 1) / n)` starts (then it steps forward).
    guide: &'a [u32],
}

/// What [`Piecewise`] is built from: `weights` as `(cdf, density, guide, integral)`; all zero
/// (or none) is uniform, with `integral` 0.
fn tabulate(weights: &[f32]) -> (Vec<f64>, Vec<f32>, Vec<u32>, f64) {
    let n = weights.len().max(1);
    let mut cdf = Vec::with_capacity(n + 1);
    let mut total = 0.0f64;
    cdf.push(0.0);
    for &w in weights {
        total += f64::from(w.max(0.0)) / n as f64;
        cdf.push(total);
    }
    let density: Vec<f32> = if total > 0.0 {
        cdf.iter_mut().for_each(|c| *c /= total);
        weights.iter().map(|&w| (f64::from(w.max(0.0)) / total) as f32).collect()
    } else {
        cdf = (0..=n).map(|i| i as f64 / n as f64).collect();
        vec![1.0; n]
    };
    let guide = (0..n).map(|j| (cdf[..n].partition_point(|&c| c <= j as f64 / n as f64).max(1) - 1) as u32).collect();
    (cdf, density, guide, total)
}

impl Piecewise<'_> {
    /// `x` in `[0, 1)` for uniform `u`, and its bin.
    #[inline]
    fn sample(self, u: f32) -> (f32, usize) {
        self.search(u, self.guide_start(u))
    }

    /// Where the search for `u` starts: the guide table's bin for it.
    #[inline]
    fn guide_start(self, u: f32) -> usize {
        let n = self.density.len();
        self.guide[((u.clamp(0.0, 1.0) * n as f32) as usize).min(n - 1)] as usize
    }

    /// [`Self::sample`] from the bin `start` of [`Self::guide_start`].
    #[inline]
    fn search(self, u: f32, start: usize) -> (f32, usize) {
        self.search_from(u, start, self.around(start))
    }

    /// `cdf[bin]` and `cdf[bin + 1]`.
    #[inline]
    fn around(self, bin: usize) -> [f64; 2] {
        [self.cdf[bin], self.cdf[bin + 1]]
    }

    /// [`Self::search`] with the CDF around `start` read ahead.
    #[inline]
    fn search_from(self, u: f32, start: usize, [mut low, mut high]: [f64; 2]) -> (f32, usize) {
        let n = self.density.len();
        let target = f64::from(u.clamp(0.0, 1.0));
        let mut bin = start;
        while bin + 1 < n && high <= target {
            bin += 1;
            (low, high) = (high, self.cdf[bin + 1]);
        }
        // x = (bin + (target - cdf[bin]) / mass) / n, with one division.
        let (start, mass) = (low, high - low);
        let x = if mass > 0.0 {
            (bin as f64 * mass + (target - start).clamp(0.0, mass)) / (mass * n as f64)
        } else {
            (bin as f64 + 0.5) / n as f64
        };
        (x.min(1.0 - f64::EPSILON) as f32, bin)
    }

    /// The bin of `x` in `[0, 1]`.
    #[inline]
    fn bin(self, x: f32) -> usize {
        ((x * self.density.len() as f32) as usize).min(self.density.len() - 1)
    }
}

/// A piecewise-constant density over `[0, 1)` proportional to `weights` (each bin `1/n`
/// wide), and its inversion.
#[derive(Debug, Clone)]
pub struct Distribution1D {
    cdf: Vec<f64>,
    density: Vec<f32>,
    guide: Vec<u32>,
    integral: f64,
}

impl Distribution1D {
    /// The distribution of non-negative `weights`; all zero is uniform.
    pub fn new(weights: &[f32]) -> Self {
        let (cdf, density, guide, integral) = tabulate(weights);
        Self { cdf, density, guide, integral }
    }

    fn piecewise(&self) -> Piecewise<'_> {
        Piecewise { cdf: &self.cdf, density: &self.density, guide: &self.guide }
    }

    /// `int_0^1` of the weights (bin value times width, summed; 0 for weights all zero).
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// Number of bins.
    pub fn len(&self) -> usize {
        self.density.len()
    }

    /// Whether there are no bins (never: an empty list becomes one uniform bin).
    pub fn is_empty(&self) -> bool {
        self.density.is_empty()
    }

    /// `x` in `[0, 1)` for uniform `u`, with its density and bin.
    pub fn sample(&self, u: f32) -> (f32, f32, usize) {
        let (x, bin) = self.piecewise().sample(u);
        (x, self.density[bin], bin)
    }

    /// The density in bin `bin`.
    pub fn density(&self, bin: usize) -> f32 {
        self.density[bin]
    }

    /// The bin of `x` in `[0, 1]`.
    pub fn bin(&self, x: f32) -> usize {
        self.piecewise().bin(x)
    }
}

/// One draw of [`Distribution2D::sample_all`]: `(u, v)` and its cell `(column, row)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Draw {
    /// The point in `[0, 1)^2`.
    pub uv: [f32; 2],
    /// Its cell, `(column, row)`.
    pub cell: (usize, usize),
    /// While drawing: the row's CDF around where its search starts, read ahead.
    around: [f64; 2],
}

/// A piecewise-constant density over `[0, 1)^2` on a `width x height` grid of weights (rows
/// top to bottom): the marginal over rows, then the row's conditional, the rows' tables side
/// by side in three flat arrays.
#[derive(Debug, Clone)]
pub struct Distribution2D {
    width: usize,
    marginal: Distribution1D,
    cdf: Vec<f64>,
    density: Vec<f32>,
    guide: Vec<u32>,
}

impl Distribution2D {
    /// The distribution of `weights` (`width * height`, row-major).
    pub fn new(weights: &[f32], width: usize, height: usize) -> Self {
        assert!(width > 0 && height > 0 && weights.len() == width * height, "a weight per cell");
        let (mut cdf, mut density, mut guide) = (Vec::new(), Vec::new(), Vec::new());
        let mut integrals = Vec::with_capacity(height);
        for row in weights.chunks_exact(width) {
            let (c, d, g, integral) = tabulate(row);
            cdf.extend(c);
            density.extend(d);
            guide.extend(g);
            integrals.push(integral as f32);
        }
        Self { width, marginal: Distribution1D::new(&integrals), cdf, density, guide }
    }

    fn row(&self, row: usize) -> Piecewise<'_> {
        let w = self.width;
        Piecewise {
            cdf: &self.cdf[row * (w + 1)..(row + 1) * (w + 1)],
            density: &self.density[row * w..(row + 1) * w],
            guide: &self.guide[row * w..(row + 1) * w],
        }
    }

    /// `(u, v)` and its cell `(column, row)` for two uniform numbers; its density is that
    /// cell's [`Self::cell_density`] (kept with the caller's own per-cell data, one load fewer).
    #[inline]
    pub fn sample(&self, u1: f32, u2: f32) -> ([f32; 2], (usize, usize)) {
        let (v, row) = self.marginal.piecewise().sample(u1);
        let (u, column) = self.row(row).sample(u2);
        ([u, v], (column, row))
    }

    /// [`Self::sample`] for every pair of `uniforms`, into `out`: first every row and its
    /// guide table's start, then the CDF there, then every search, so that the table reads of
    /// different pairs overlap rather than wait for each other.
    pub fn sample_all(&self, uniforms: &[[f32; 2]], out: &mut Vec<Draw>) {
        out.clear();
        out.extend(uniforms.iter().map(|&[u1, u2]| {
            let (v, row) = self.marginal.piecewise().sample(u1);
            Draw { uv: [u2, v], cell: (self.row(row).guide_start(u2), row), around: [0.0; 2] }
        }));
        for draw in out.iter_mut() {
            draw.around = self.row(draw.cell.1).around(draw.cell.0);
        }
        for Draw { uv: [u, _], cell: (column, row), around } in out.iter_mut() {
            (*u, *column) = self.row(*row).search_from(*u, *column, *around);
        }
    }

    /// The density of cell `cell` (what [`Self::sample`] returns for a point in it).
    pub fn cell_density(&self, cell: usize) -> f32 {
        self.marginal.density(cell / self.width) * self.density[cell]
    }

    /// The cell of `(u, v)` in `[0, 1]^2`.
    pub fn cell(&self, [u, v]: [f32; 2]) -> usize {
        let row = self.marginal.bin(v);
        row * self.width + self.row(row).bin(u)
    }

    /// The density at `(u, v)`.
    pub fn pdf(&self, uv: [f32; 2]) -> f32 {
        self.cell_density(self.cell(uv))
    }
}

/// A direction about `+y` (the ground's normal) with density `cos / pi` (Malley's method:
/// the unit disc's uniform point `(r cos phi, r sin phi)` lifted to `(x, sqrt(1 - r^2), z)`),
/// and that density.
pub fn cosine_hemisphere_up(u1: f32, u2: f32) -> (Vec3, f32) {
    let r = u1.sqrt();
    let (sin, cos) = (2.0 * PI * u2).sin_cos();
    let direction = Vec3::new(r * cos, (1.0 - u1).max(0.0).sqrt(), r * sin).normalize();
    (direction, direction.y / PI)
}

/// Veach's power heuristic (exponent 2) for `a` samples of density `pdf_a` against one of
/// `pdf_b`.
#[inline]
pub fn power_heuristic(pdf_a: f32, pdf_b: f32) -> f32 {
    let (a, b) = (pdf_a * pdf_a, pdf_b * pdf_b);
    if a + b > 0.0 && (a + b).is_finite() {
        a / (a + b)
    } else if pdf_a > pdf_b {
        1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_2d_density_integrates_to_one_and_matches_its_sampling() {
        let (w, h) = (8, 4);
        // Row 2 is black: it must never be drawn.
        let weights: Vec<f32> = (0..w * h).map(|i| if i / w == 2 { 0.0 } else { ((i * 7) % 5) as f32 }).collect();
        let d = Distribution2D::new(&weights, w, h);
        // Exact: the density is constant per cell.
        let total: f32 = (0..w * h)
            .map(|i| d.pdf([(i % w) as f32 / w as f32 + 0.01, (i / w) as f32 / h as f32 + 0.01]))
            .sum::<f32>()
            / (w * h) as f32;
        assert!((total - 1.0).abs() < 1e-5, "{total}");
        for i in 0..500 {
            let (u1, u2) = ((i as f32 * 0.618_034) % 1.0, (i as f32 * 0.414_213_5) % 1.0);
            let (uv, (column, row)) = d.sample(u1, u2);
            let mut all = Vec::new();
            d.sample_all(&[[u1, u2]], &mut all);
            assert_eq!((all[0].uv, all[0].cell), (uv, (column, row)));
            let cell = row * w + column;
            let pdf = d.cell_density(cell);
            assert_eq!(d.pdf(uv), pdf, "{uv:?}");
            assert_eq!(cell, (uv[1] * h as f32) as usize * w + (uv[0] * w as f32) as usize);
            assert!(weights[cell] > 0.0, "sampled a cell of weight 0");
        }
    }

    #[test]
    fn the_guide_table_finds_the_bin_a_binary_search_finds() {
        let weights: Vec<f32> = (0..300)
            .map(|i| {
                if i % 37 < 3 {
                    50.0
                } else if i % 5 == 0 {
                    0.0
                } else {
                    0.1
                }
            })
            .collect();
        let d = Distribution1D::new(&weights);
        for i in 0..100_000 {
            let u = i as f32 / 100_000.0;
            let want = d.cdf.partition_point(|&c| c <= f64::from(u)).clamp(1, 300) - 1;
            assert_eq!(d.sample(u).2, want, "u = {u}");
        }
    }

    /// The contract the C++ host relies on, written out from Vigna's `splitmix64.c`.
    #[test]
    fn counters_are_splitmix64_keyed_by_seed_pixel_and_sample() {
        fn next(state: &mut u64) -> u64 {
            *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = *state;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        let (seed, pixel, sample) = (0x0061_6e69_736f_u64, 12_345u64, 67u32);
        let mut base = seed;
        let mut key = next(&mut base) ^ (pixel << 32 | u64::from(sample));
        let mut state = next(&mut key);
        let mut counter = Counter::new(seed, pixel, sample);
        for _ in 0..16 {
            let want = (next(&mut state) >> 40) as f32 / 16_777_216.0;
            assert_eq!(counter.uniform().to_bits(), want.to_bits());
        }
    }

    #[test]
    fn counters_depend_only_on_pixel_sample_and_dimension() {
        let draw = |pixel, sample| {
            let mut c = Counter::new(7, pixel, sample);
            [c.uniform(), c.uniform(), c.uniform()]
        };
        assert_eq!(draw(3, 5), draw(3, 5));
        assert_ne!(draw(3, 5), draw(4, 5));
        assert_ne!(draw(3, 5), draw(3, 6));
        let values: Vec<f32> = (0..1000).map(|s| draw(1, s)[0]).collect();
        let mean = values.iter().sum::<f32>() / values.len() as f32;
        assert!((mean - 0.5).abs() < 0.05 && values.iter().all(|v| (0.0..1.0).contains(v)));
    }
}
