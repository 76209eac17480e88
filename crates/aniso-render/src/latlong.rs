//! The texel grid of a latitude-longitude map (`y` up) without inverse trigonometry: the
//! direction at a point of a texel from the cosine and sine of the texel's edges turned by a
//! short series, and the texel of a direction by searching the edges (through guide tables)
//! rather than by `acos` and `atan2`.
//!
//! Texel `(column, row)` spans `phi` in `[2 pi column / width, 2 pi (column + 1) / width)`,
//! `phi = atan2(d.z, d.x)` in `[0, 2 pi)`, and `theta` in `[pi row / height, pi (row + 1) /
//! height)` from the zenith, `cos theta = d.y`.

use std::f64::consts::PI;

use aniso::glam::Vec3;

/// Edges of the grid along one angle: the cosine and sine where each bin starts, and the
/// increasing keys of every edge (`-cos theta` for rows, the diamond angle for columns), with
/// a guide table over the keys.
#[derive(Debug, Clone)]
struct Edges {
    /// Per bin: the cosine and sine of its first angle.
    start: Vec<(f32, f32)>,
    /// The bin's width in radians.
    width: f32,
    /// `bins + 1` increasing keys, then infinity.
    keys: Vec<f32>,
    /// `guide[g]`: the last bin whose first key is at or below `lowest + g / scale`.
    guide: Vec<u32>,
    lowest: f32,
    scale: f32,
}

impl Edges {
    /// `bins` bins of `width` radians from 0, keyed by `key(angle)` (increasing).
    fn new(bins: usize, width: f64, key: impl Fn(f64) -> f32) -> Self {
        let start = (0..bins).map(|i| ((i as f64 * width).cos() as f32, (i as f64 * width).sin() as f32)).collect();
        let mut keys: Vec<f32> = (0..=bins).map(|i| key(i as f64 * width)).collect();
        let (lowest, highest) = (keys[0], keys[bins]);
        keys.push(f32::INFINITY);
        // Four guide cells per bin: the densest bins (near the poles in -cos theta) then hold a
        // few edges per cell.
        let cells = 4 * bins;
        let scale = cells as f32 / (highest - lowest);
        let guide = (0..cells)
            .map(|g| {
                // Half a cell early: a key whose rounded cell is g lies above this.
                let at = lowest + (g as f32 - 0.5) / scale;
                (keys[..bins].partition_point(|&k| k <= at).max(1) - 1) as u32
            })
            .collect();
        Self { start, width: width as f32, keys, guide, lowest, scale }
    }

    /// The bin whose keys hold `key`: `keys[bin] <= key < keys[bin + 1]`, clamped to the bins
    /// (NaN to the first).
    #[inline]
    fn bin(&self, key: f32) -> usize {
        let cell = (((key - self.lowest) * self.scale) as usize).min(self.guide.len() - 1);
        let mut bin = self.guide[cell] as usize;
        // Two steps without a branch (a cell holds at most two edges away from the poles),
        // then any left; the infinite last key ends every search.
        bin += usize::from(self.keys[bin + 1] <= key);
        bin += usize::from(self.keys[bin + 1] <= key);
        while self.keys[bin + 1] <= key {
            bin += 1;
        }
        bin.min(self.start.len() - 1)
    }

    /// `(cos, sin)` of the angle `fraction` of the way through `bin`.
    #[inline]
    fn cos_sin(&self, bin: usize, fraction: f32) -> (f32, f32) {
        let (c0, s0) = self.start[bin];
        let (sin, cos) = sin_cos_within_quarter_turn(fraction * self.width);
        (c0 * cos - s0 * sin, s0 * cos + c0 * sin)
    }
}

/// `sin` and `cos` of `x` by Taylor series to `x^13` and `x^12`: within 1.5e-7 for `|x| <=
/// pi/2` (the width of a bin of four or more columns, two or more rows); wider angles through
/// the library.
#[inline]
fn sin_cos_within_quarter_turn(x: f32) -> (f32, f32) {
    if x.abs() > std::f32::consts::FRAC_PI_2 {
        return x.sin_cos();
    }
    // Nested Horner, 1 - x^2 / ((2k)(2k + 1)) (1 - ...) for sin / x and 1 - x^2 / ((2k - 1)(2k))
    // (1 - ...) for cos, the divisions by constants written as products.
    const SIN: [f32; 6] = [1.0 / 6.0, 1.0 / 20.0, 1.0 / 42.0, 1.0 / 72.0, 1.0 / 110.0, 1.0 / 156.0];
    const COS: [f32; 6] = [1.0 / 2.0, 1.0 / 12.0, 1.0 / 30.0, 1.0 / 56.0, 1.0 / 90.0, 1.0 / 132.0];
    let x2 = x * x;
    let nested = |reciprocals: &[f32; 6]| reciprocals.iter().rev().fold(1.0, |inner, &r| 1.0 - x2 * r * inner);
    let (sin, cos) = (x * nested(&SIN), nested(&COS));
    (sin, cos)
}

/// A monotonic stand-in for `atan2(z, x)` in `[0, 2 pi)`: `[0, 4)`, one unit per quadrant,
/// `z / (x + z)` in the first. NaN for `x = z = 0`.
#[inline]
fn diamond_angle(x: f32, z: f32) -> f32 {
    match (z >= 0.0, x >= 0.0) {
        (true, true) => z / (x + z),
        (true, false) => 1.0 - x / (z - x),
        (false, false) => 2.0 - z / (-x - z),
        (false, true) => 3.0 + x / (x - z),
    }
}

/// The grid of a `width x height` lat-long map.
#[derive(Debug, Clone)]
pub(crate) struct LatLong {
    columns: Edges,
    rows: Edges,
}

impl LatLong {
    pub(crate) fn new(width: usize, height: usize) -> Self {
        let diamond = |phi: f64| {
            if phi >= 2.0 * PI - 1e-12 { 4.0 } else { diamond_angle(phi.cos() as f32, phi.sin() as f32) }
        };
        Self {
            columns: Edges::new(width, 2.0 * PI / width as f64, diamond),
            rows: Edges::new(height, PI / height as f64, |theta| -(theta.cos() as f32)),
        }
    }

    /// The texel `(column, row)` of a unit `direction`.
    #[inline]
    pub(crate) fn texel(&self, direction: Vec3) -> (usize, usize) {
        (self.columns.bin(diamond_angle(direction.x, direction.z)), self.rows.bin(-direction.y))
    }

    /// The unit direction at `(u, v)` in `[0, 1]^2` of texel `(column, row)` (`u = (column +
    /// fraction) / width`), and its `sin theta`.
    #[inline]
    pub(crate) fn direction(&self, (column, row): (usize, usize), [u, v]: [f32; 2]) -> (Vec3, f32) {
        let along = u * self.columns.start.len() as f32 - column as f32;
        let down = v * self.rows.start.len() as f32 - row as f32;
        let (cos_phi, sin_phi) = self.columns.cos_sin(column, along.clamp(0.0, 1.0));
        let (cos_theta, sin_theta) = self.rows.cos_sin(row, down.clamp(0.0, 1.0));
        (Vec3::new(sin_theta * cos_phi, cos_theta, sin_theta * sin_phi), sin_theta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series against `f64` over the widest angle it serves.
    #[test]
    fn the_series_is_within_1_5e_7_of_sin_and_cos() {
        for i in 0..=10_000 {
            let x = std::f32::consts::FRAC_PI_2 * (i as f32 / 5000.0 - 1.0);
            let (sin, cos) = sin_cos_within_quarter_turn(x);
            let x64 = f64::from(x);
            assert!((f64::from(sin) - x64.sin()).abs() <= 1.5e-7, "sin {x}");
            assert!((f64::from(cos) - x64.cos()).abs() <= 1.5e-7, "cos {x}");
        }
    }

    /// The texel of a direction is the one `acos` and `atan2` (in `f64`) give, except within
    /// 1e-5 rad of an edge, and the direction at a texel's point lies in that texel and at its
    /// angles, for maps from 1 x 1 to 2048 x 1024.
    #[test]
    fn texels_and_directions_match_the_angles() {
        let mut state = 0x853c_49e6_748f_ea9bu64;
        let mut uniform = move || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64) / (1u64 << 53) as f64
        };
        for (width, height) in [(1, 1), (3, 2), (4, 2), (256, 128), (2048, 1024)] {
            let grid = LatLong::new(width, height);
            let (dphi, dtheta) = (2.0 * PI / width as f64, PI / height as f64);
            for _ in 0..20_000 {
                let (theta, phi) = (uniform() * PI, uniform() * 2.0 * PI);
                let d =
                    Vec3::new((theta.sin() * phi.cos()) as f32, theta.cos() as f32, (theta.sin() * phi.sin()) as f32);
                let (column, row) = grid.texel(d);
                let (near_column_edge, near_row_edge) = (
                    (phi / dphi - (phi / dphi).round()).abs() * dphi < 1e-5,
                    (theta / dtheta - (theta / dtheta).round()).abs() * dtheta < 1e-5,
                );
                let want = (((phi / dphi) as usize).min(width - 1), ((theta / dtheta) as usize).min(height - 1));
                assert!(
                    near_column_edge || column == want.0,
                    "{width}x{height} phi {phi}: column {column}, want {}",
                    want.0
                );
                assert!(near_row_edge || row == want.1, "{width}x{height} theta {theta}: row {row}, want {}", want.1);
                // The direction at this point of its texel.
                let (u, v) = ((phi / (2.0 * PI)) as f32, (theta / PI) as f32);
                let (back, sin) = grid.direction(want, [u, v]);
                assert!((f64::from(sin) - theta.sin()).abs() < 1e-6, "{width}x{height}: sin {sin} vs {}", theta.sin());
                assert!((back - d).length() < 2e-6, "{width}x{height} ({theta}, {phi}): {back} vs {d}");
                assert!((back.length() - 1.0).abs() < 1e-6);
            }
        }
    }
}
