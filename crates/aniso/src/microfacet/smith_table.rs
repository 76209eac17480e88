//! Smith's table of eq. 9's NDF ([`SmithTable`]), built in lanes at the best SIMD level:
//! the rows (`theta_w`) side by side in lanes, each entry the azimuth quadrature of
//! [`crate::smith`] over the closed-form inner integral of [`TakagiNdf`]'s
//! `facing_away` (the same formulas, in `f32`).

use super::TakagiNdf;
use crate::bsdf::{microfacet_partial_with, s_series};
use crate::lanes::Lanes;
use crate::lobe::s_series as s_series_f64;
use crate::point::zero;
use crate::simd::{Level, Sweep, sweep};
use crate::smith::{AwayNodes, COLUMNS, Columns, Ndf, ROWS, SmithTable, azimuth_rule};

/// One node of a column's quadrature, in `f32`.
struct Node {
    k2: f32,
    inverse_k2: f32,
    m: f32,
    away: f32,
    weight: f32,
    /// `int_0^1 t^2 / (1 + m t^2) dt = S(-m)`.
    full: f32,
}

/// The table's entries, column by column.
struct Build {
    columns: Vec<Vec<Node>>,
    sin: Vec<f32>,
    cos: Vec<f32>,
    /// `2c / Z`.
    scale: f32,
    values: Vec<f64>,
}

/// Rows padded to a whole number of the widest vectors.
const PADDED_ROWS: usize = ROWS.div_ceil(32) * 32;

/// [`SmithTable::new`] for eq. 9, in lanes (1.5-1.9 ms against 17-33 ms; agrees within 1e-5
/// relative).
pub(super) fn build(ndf: &TakagiNdf, level: Level) -> SmithTable {
    let layout = Columns::of(ndf);
    let columns = (0..=COLUMNS)
        .map(|column| {
            let away = AwayNodes::new(ndf.stretch(), layout.azimuth(column), azimuth_rule());
            away.nodes
                .iter()
                .map(|n| {
                    let k2 = ndf.k_squared(n.cos_az, n.sin_az);
                    Node {
                        k2: k2 as f32,
                        inverse_k2: (1.0 / k2) as f32,
                        m: (k2 - 1.0) as f32,
                        away: n.away as f32,
                        weight: n.weight as f32,
                        full: s_series_f64(1.0 - k2, k2) as f32,
                    }
                })
                .collect()
        })
        .collect();
    let (mut sin, mut cos) = (vec![0.0; PADDED_ROWS], vec![0.0; PADDED_ROWS]);
    for row in 0..PADDED_ROWS {
        let (s, c) = SmithTable::row_angle(row.min(ROWS - 1));
        (sin[row], cos[row]) = (s as f32, c as f32);
    }
    let scale = (ndf.two_c() / ndf.normalization()) as f32;
    let mut task = Build { columns, sin, cos, scale, values: vec![0.0; ROWS * (COLUMNS + 1)] };
    sweep(level, &mut task).expect("a supported level");
    if task.values.iter().any(|v| !v.is_finite()) {
        // Lobes so extreme that the f32 lanes over- or underflow: the f64 quadrature.
        return SmithTable::new(ndf);
    }
    SmithTable::from_values(task.values, layout)
}

impl Sweep for Build {
    #[inline(always)]
    fn sweep<S: Lanes>(&mut self) {
        let one = S::splat(1.0);
        let mut lanes = [0.0f32; 32];
        for (column, nodes) in self.columns.iter().enumerate() {
            for start in (0..PADDED_ROWS).step_by(S::WIDTH) {
                let (sin_w, cos_w) = (S::load(&self.sin[start..]), S::load(&self.cos[start..]));
                let mut sum = zero::<S>();
                for node in nodes {
                    let g = sin_w * S::splat(node.away);
                    let inverse_r = (g * g + cos_w * cos_w).fast_rsqrt();
                    let (x0, t0) = (g * inverse_r, cos_w * inverse_r);
                    // int_{t0}^1 t^2 / (1 + m t^2) dt and G(x0), as TakagiNdf::facing_away.
                    let mt2 = S::splat(node.m) * t0 * t0;
                    let sine_part = S::splat(node.full) - t0 * t0 * t0 * s_series(zero::<S>() - mt2, one + mt2);
                    let partial = microfacet_partial_with(S::splat(node.k2), S::splat(node.inverse_k2), x0);
                    sum = sum + S::splat(node.weight) * (g * sine_part - cos_w * partial);
                }
                (sum * S::splat(self.scale) / sin_w).store(&mut lanes);
                for (lane, &value) in lanes.iter().enumerate().take(S::WIDTH) {
                    let row = start + lane;
                    if row < ROWS {
                        self.values[row * (COLUMNS + 1) + column] = f64::from(value);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Microfacet;

    /// The lane-built table against the `f64` one, at every supported level, in `Lambda = T /
    /// mu`: within 1e-5 relative or 1e-7 (the cancellation in `f32` near the normal, where
    /// `Lambda` is below 1e-4).
    #[test]
    fn the_lane_table_agrees_with_the_f64_table_at_every_level() {
        for (a, b, c) in [(1.0, 4.0, 40.0), (0.1, 4.0, 40.0), (1.0, 1.0, 1.0), (20.0, 30.0, 40.0)] {
            let ndf = TakagiNdf::new(&Microfacet::new(a, b, c).unwrap());
            let reference = SmithTable::new(&ndf);
            for level in Level::supported() {
                let table = build(&ndf, level);
                assert_eq!(table.columns(), reference.columns());
                for (k, (&got, &want)) in table.values().iter().zip(reference.values()).enumerate() {
                    let (sin, cos) = SmithTable::row_angle(k / (COLUMNS + 1));
                    let (got, want) = (got * sin / cos, want * sin / cos);
                    assert!(
                        (got - want).abs() <= 1e-5 * want + 1e-7,
                        "({a},{b},{c}) at {level}, entry {k}: {got:e}, f64 {want:e}"
                    );
                }
            }
        }
    }

    /// Lobes valid by the model's rules but far outside the layout (anisotropy of 1e28, `k`
    /// of 1e-28) build a table without panicking, and the ratio stays capped.
    #[test]
    fn extreme_lobes_build_a_finite_layout() {
        for (a, b, c) in [(1e-38, 1e-10, 1e-38), (1e-30, 1e3, 1e-38), (3e38, 1e-3, 1.0)] {
            let ndf = TakagiNdf::new(&Microfacet::new(a, b, c).unwrap());
            let columns = ndf.smith_table().columns();
            assert!(columns.ratio.is_finite() && columns.ratio >= 1.0, "({a},{b},{c}): {columns:?}");
        }
    }
}
