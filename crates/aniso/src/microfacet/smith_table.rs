//! Smith's table of eq. 9's NDF ([`SmithTable`]), built in lanes at the best SIMD level:
//! the rows (`theta_w`) side by side in lanes, each entry the azimuth quadrature of
//! [`crate::smith`] over the closed-form inner integral of [`TakagiNdf`]'s
//! `facing_away` (the same formulas, in `f32`); and the table as the BSDF's lanes read it
//! ([`SmithLanes`]).

use super::TakagiNdf;
use crate::lane_math::splat;
use crate::lanes::{Lanes, V3};
use crate::lobe::lanes::{microfacet_partial_with, s_series};
use crate::lobe::s_series as s_series_f64;
use crate::point::zero;
use crate::simd::{Level, Sweep, sweep};
use crate::smith::{AwayNodes, COLUMNS, Columns, FIRST_OCTAVE, Ndf, OCTAVE_STEPS, ROWS, SmithTable, azimuth_rule};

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

/// Smith's table for the lanes: per cell of the bilinear interpolation, its four corners as
/// 16-bit floats in one 64-bit record (one gather per lookup), the table scaled by a power of
/// two into the 16-bit range. Relative rounding 2^-11 of `T`, far inside `crate::bsdf::TOLERANCE`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SmithLanes {
    /// Record `i COLUMNS + j`: `T` at `(i, j)`, `(i, j + 1)`, `(i + 1, j)`, `(i + 1, j + 1)`,
    /// lowest bits first.
    cells: Vec<u64>,
    /// What turns a decoded record back into `T` (see `crate::lanes::decode_f16`).
    multiplier: f32,
    /// `r^2 - 1` and `sqrt(r + 1) COLUMNS` of the column coordinate, and whether it starts
    /// from `y`.
    ratio_squared_minus_one: f32,
    column_scale: f32,
    swapped: bool,
}

impl SmithLanes {
    pub(crate) fn new(table: &SmithTable) -> Self {
        let columns = table.columns();
        let r = columns.ratio;
        let values = table.values();
        // The largest value to [2^14, 2^15): binary16 holds up to 65504.
        let largest = values.iter().copied().filter(|v| v.is_finite()).fold(0.0f64, f64::max);
        let exponent = if largest > 0.0 { (14 - largest.log2().floor() as i32).clamp(-15, 126) } else { 0 };
        let scale = 2f64.powi(exponent);
        let half = |v: f64| u64::from(half::f16::from_f64((v * scale).clamp(0.0, 65504.0)).to_bits());
        let at = |i: usize, j: usize| half(values[i * (COLUMNS + 1) + j]);
        let cells = (0..ROWS - 1)
            .flat_map(|i| (0..COLUMNS).map(move |j| (i, j)))
            .map(|(i, j)| at(i, j) | at(i, j + 1) << 16 | at(i + 1, j) << 32 | at(i + 1, j + 1) << 48)
            .collect();
        Self {
            cells,
            multiplier: (2f64.powi(112) / scale) as f32,
            ratio_squared_minus_one: (r * r - 1.0) as f32,
            column_scale: ((r + 1.0).sqrt() * COLUMNS as f64) as f32,
            swapped: columns.swapped,
        }
    }

    /// `cos(theta_w) Lambda(w) = sin(theta_w) T` for a unit local `w` with `w.z > 0`, by
    /// [`SmithTable::lambda`]'s interpolation, with no division: `G2 / (4 L.z E.z) = 1 / (4
    /// (L.z E.z + E.z cos_lambda(L) + L.z cos_lambda(E)))`. Finite for every `w`.
    #[inline(always)]
    pub(crate) fn cos_lambda<S: Lanes>(&self, w: V3<S>) -> S {
        let one = splat::<S>(1.0);
        // Kept above 2^-120 so that its 1/sqrt stays finite; sin and s are then 0 at the normal.
        let tangent2 = w.x.mul_add(w.x, w.y * w.y).max(splat(f32::from_bits(0x0380_0000)));
        let inverse_sin = tangent2.rsqrt_estimate();
        let sin = tangent2 * inverse_sin;
        // At most 2^60 (NaN or negative only in lanes masked out later: the row's clamps
        // keep them in the table).
        let mu = w.z * inverse_sin;
        // The float bits of mu as a number, 2^23 (127 + e + f) for mu = 2^e (1 + f): rows
        // uniform in e + f.
        let row = (mu.bits_to_float().mul_add(
            splat(OCTAVE_STEPS as f32 / 8_388_608.0),
            splat(-((OCTAVE_STEPS as i32 * (127 + FIRST_OCTAVE)) as f32)),
        ))
        .max(zero())
        .min(splat((ROWS - 1) as f32));
        // sqrt(v) = s sqrt((r + 1) / (h + 1)), h = sqrt(1 + (r^2 - 1) s^2), s = sin(az).
        let across = if self.swapped { w.x } else { w.y };
        let s = across.abs() * inverse_sin;
        let x = (splat::<S>(self.ratio_squared_minus_one) * s).mul_add(s, one);
        let h = x * x.rsqrt_estimate();
        // At most COLUMNS up to the estimates' rounding (j is clamped below).
        let column = s * splat::<S>(self.column_scale) * (h + one).rsqrt_estimate();
        // Both coordinates are >= 0, so truncation is their floor.
        let i = row.truncate().min(splat((ROWS - 2) as f32));
        let j = column.truncate().min(splat((COLUMNS - 1) as f32));
        let (fx, fy) = (row - i, column - j);
        let [t00, t01, t10, t11] = S::gather_f16x4(&self.cells, i.mul_add(splat(COLUMNS as f32), j), self.multiplier);
        let t0 = fy.mul_add(t01 - t00, t00);
        let t1 = fy.mul_add(t11 - t10, t10);
        sin * fx.mul_add(t1 - t0, t0)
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

    /// The 16-bit records hold every value of Smith's table to binary16's rounding (2^-11
    /// relative; absolute below its normal range), each corner where the lookup expects it.
    #[test]
    fn smith_records_hold_the_table_to_half_precision() {
        for (a, b, c) in [(1.0, 4.0, 40.0), (0.1, 4.0, 40.0), (4.0, 4.0, 40.0), (1.0, 1.0, 1.0), (20.0, 30.0, 40.0)] {
            let ndf = TakagiNdf::new(&crate::Microfacet::new(a, b, c).unwrap());
            let (table, lanes) = (ndf.smith_table(), SmithLanes::new(ndf.smith_table()));
            let largest = table.values().iter().copied().fold(0.0, f64::max);
            let value = |i: usize, j: usize| table.values()[i * (COLUMNS + 1) + j];
            for i in 0..ROWS - 1 {
                for j in 0..COLUMNS {
                    let record = lanes.cells[i * COLUMNS + j];
                    let corners = [value(i, j), value(i, j + 1), value(i + 1, j), value(i + 1, j + 1)];
                    for (part, want) in corners.into_iter().enumerate() {
                        let got = f64::from(crate::lanes::decode_f16(record >> (16 * part), lanes.multiplier));
                        let bound = want.abs() * 2f64.powi(-11) + largest * 2f64.powi(-38);
                        assert!(
                            (got - want).abs() <= bound,
                            "({a}, {b}, {c}) cell ({i}, {j}) corner {part}: {got} vs {want}"
                        );
                    }
                }
            }
        }
    }
}
