//! Visible-normal sampling of eq. 9's normalized NDF (beyond the paper; Heitz and d'Eon 2014):
//! `h` drawn with a density close to `<E,h>+ D(h) G1(E) / E.z`, so that a sample's weight is
//! close to `G2(L, E) / G1(E) <= 1` instead of the `D cos` sampler's unbounded one.
//!
//! Eq. 9's NDF is not stretch-invariant: there is no closed form as for GGX. The exact `D cos`
//! sampler ([`TakagiNdf::sample`]) is the base map from the unit square `(s, u2)` to `h`, with
//! density `p_base(h)`; it keeps the sharp peak resolved. The visible density relative to it,
//! `<E,h>+ D(h) / p_base(h)`, smooth but for the clamp, is tabulated per BSDF over that square
//! in the coordinates `(s, t)`, `u2 = t^3` (the factor grows as `1 / h_z` towards the horizon,
//! where `u2 ~ h_z^3`: in `t` it vanishes there), on 64 columns of `s` and 32 rows
//! `t_j = sin^2(pi j / 64)`, finer towards the horizon and the pole. A cell holds Simpson's
//! average over its nine nodes, raised to within `OVERESTIMATE` of their largest (which bounds
//! the weights), plus a defensive share spread over the square (so no visible normal has
//! density 0). One table per eye, on a grid over a quadrant of eyes (the NDF is symmetric in
//! `h_x` and in `h_y`; other eyes are reflected into it): 17 polar angles, finer towards
//! grazing, by 5 azimuths.
//!
//! Between eyes, the four neighbouring tables `k` are mixed with bilinear weights `l_k`, each
//! table picked with probability `w_k = l_k N_k / sum l N` (`N_k` its total), so that the mixture
//! is the bilinear interpolation of the unnormalized tables. The density is exactly the
//! mixture's: `p(h | E) = p_base(h) sum_k w_k q_k(s, t) / (3 t^2)`, `q_k` table `k`'s
//! piecewise-constant density in `(s, t)`.

use glam::DVec3;

use super::TakagiNdf;
use super::inversion::{invert_cdf, microfacet_partial_from_pole};
use crate::lane_math::{atan2_positive, below_one, exp, ln, negate, quotient, splat};
use crate::lanes::{Lanes, V3};
use crate::lobe::lanes::microfacet_partial_with;
use crate::lobe::{i_integral, microfacet_partial};
use crate::point::zero;
use crate::reflection::view_grid::ViewGrid;

/// Columns of a table per quadrant of `s`, and in all.
const QUADRANT_COLUMNS: usize = 16;
const COLUMNS: usize = 4 * QUADRANT_COLUMNS;
/// Rows of a table in `t`.
const ROWS: usize = 32;
/// The eyes of the tables: 17 polar angles by 5 azimuths over a quadrant.
const EYES: ViewGrid = ViewGrid { polar: 17, azimuth: 5 };
/// How far a cell's value may lie below the largest at its nodes: the bound on the weights'
/// excess over `G2 / G1(E)` that the cells' resolution leaves.
const OVERESTIMATE: f64 = 1.15;
/// The share of each table spread uniformly over `(s, t)`.
const DEFENSIVE: f64 = 1e-3;

/// The visible-normal tables of one BSDF, in `f32`, used by the `f64` reference and the lanes
/// alike (the tables define the density both sample).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct VisibleNormals {
    /// Per eye, the CDF over the columns: `COLUMNS + 1` entries from 0 to 1.
    marginal: Vec<f32>,
    /// Per eye and column, the CDF over the rows: `ROWS + 1` entries from 0 to 1.
    conditional: Vec<f32>,
    /// Per eye, the table's total `N_k = int v ds dt`.
    mass: Vec<f32>,
    /// The row edges `t_j`, `ROWS + 1` of them.
    edges: Vec<f32>,
}

/// The `k`-th quadrant's reflection of a direction in the first quadrant, as the base map
/// places its quadrants: `(+, +)`, `(-, +)`, `(-, -)`, `(+, -)`.
fn reflect(quadrant: usize, d: DVec3) -> DVec3 {
    match quadrant {
        0 => d,
        1 => DVec3::new(-d.x, d.y, d.z),
        2 => DVec3::new(-d.x, -d.y, d.z),
        _ => DVec3::new(d.x, -d.y, d.z),
    }
}

/// The row edges `t_j = sin^2(pi j / (2 ROWS))`, finer towards the horizon and the pole.
fn row_edge(j: usize) -> f64 {
    (std::f64::consts::FRAC_PI_2 * j as f64 / ROWS as f64).sin().powi(2)
}

/// The row edges `t_j` in `f32`, as the tables store them.
fn row_edges() -> Vec<f32> {
    (0..=ROWS).map(|j| row_edge(j) as f32).collect()
}

/// The half-step nodes of the base map in the first quadrant (corners, edge midpoints and
/// centres of every cell; row-major, `2 QUADRANT_COLUMNS + 1` per row of `t`): `h` and the
/// factor `D / p_base` times the Jacobian `3 t^2` of `u2 = t^3` (0 at the horizon, `t = 0`).
fn base_nodes(ndf: &TakagiNdf, edges: &[f32]) -> Vec<(DVec3, f64)> {
    let node = |fraction: f64, t: f64| -> (DVec3, f64) {
        if t <= 0.0 {
            return (DVec3::X, 0.0);
        }
        let (cos, sin) = ndf.azimuth().sample_in_quadrant(fraction);
        let x = invert_cdf(ndf.k_squared(cos, sin), t * t * t);
        let sin_theta = ((1.0 - x) * (1.0 + x)).max(0.0).sqrt();
        let h = DVec3::new(sin_theta * cos, sin_theta * sin, x);
        let base = ndf.sample_density(h);
        let factor = if base > 0.0 { ndf.phi(h) / ndf.normalization() / base * 3.0 * t * t } else { 0.0 };
        (h, factor)
    };
    let half = |j: usize| {
        if j.is_multiple_of(2) {
            f64::from(edges[j / 2])
        } else {
            0.5 * (f64::from(edges[j / 2]) + f64::from(edges[j / 2 + 1]))
        }
    };
    (0..=2 * ROWS)
        .flat_map(|j| (0..=2 * QUADRANT_COLUMNS).map(move |c| (c, j)))
        .map(|(c, j)| node(c as f64 / (2 * QUADRANT_COLUMNS) as f64, half(j)))
        .collect()
}

/// Facet normals and weights with `sum w g(h) ~ int g(h) D(h) dw_h` for `g` smooth over the
/// base map: composite Simpson over the tables' cells in `(s, t)`, every quadrant by
/// reflection.
pub(crate) fn facet_quadrature(ndf: &TakagiNdf) -> Vec<(DVec3, f64)> {
    let edges = row_edges();
    let width = |row: usize| f64::from(edges[row + 1]) - f64::from(edges[row]);
    let last_column = 2 * QUADRANT_COLUMNS;
    let s_weight = |c: usize| {
        let simpson = if c == 0 || c == last_column {
            1.0
        } else if c % 2 == 1 {
            4.0
        } else {
            2.0
        };
        simpson / (6.0 * COLUMNS as f64)
    };
    let t_weight = |j: usize| {
        let row = j / 2;
        if j % 2 == 1 {
            4.0 * width(row) / 6.0
        } else {
            let lower = if row > 0 { width(row - 1) } else { 0.0 };
            let upper = if row < ROWS { width(row) } else { 0.0 };
            (lower + upper) / 6.0
        }
    };
    base_nodes(ndf, &edges)
        .into_iter()
        .enumerate()
        .filter(|(_, (_, factor))| *factor > 0.0)
        .flat_map(|(k, (h, factor))| {
            let weight = factor * s_weight(k % (last_column + 1)) * t_weight(k / (last_column + 1));
            (0..4).map(move |quadrant| (reflect(quadrant, h), weight))
        })
        .collect()
}

/// The entry of `cdf` whose interval holds `u`, and `u`'s place in it.
fn invert(cdf: &[f32], u: f64) -> (usize, f64) {
    let n = cdf.len() - 1;
    let i = cdf.partition_point(|&c| f64::from(c) <= u).clamp(1, n) - 1;
    let (low, high) = (f64::from(cdf[i]), f64::from(cdf[i + 1]));
    (i, if high > low { ((u - low) / (high - low)).clamp(0.0, 1.0) } else { 0.5 })
}

/// [`invert`] in lanes, for the CDF of `entries` intervals starting at `table[first]`: the
/// interval (by binary search; `entries` a power of two) and `u`'s place in it.
#[inline(always)]
fn invert_lanes<S: Lanes>(table: &[f32], first: S, entries: usize, u: S) -> (S, S) {
    let mut i = zero::<S>();
    let mut step = entries / 2;
    while step > 0 {
        let candidate = i + splat(step as f32);
        i = S::select(S::gather(table, first + candidate).le(u), candidate, i);
        step /= 2;
    }
    let (low, high) = S::gather_pair(table, first + i);
    (i, S::select(high.gt(low), quotient(u - low, high - low), splat(0.5)).max(zero()).min(splat(1.0)))
}

/// A cumulative distribution of `weights`, `len + 1` entries from 0 to exactly 1.
fn cumulative(weights: impl Iterator<Item = f64>, out: &mut Vec<f32>) {
    let weights: Vec<f64> = weights.collect();
    let total: f64 = weights.iter().sum();
    let mut sum = 0.0;
    out.push(0.0);
    for (i, w) in weights.iter().enumerate() {
        sum += w;
        out.push(if i + 1 == weights.len() { 1.0 } else { (sum / total) as f32 });
    }
}

impl VisibleNormals {
    /// The tables of `ndf`.
    pub(crate) fn new(ndf: &TakagiNdf) -> Self {
        let edges = row_edges();
        let nodes = base_nodes(ndf, &edges);
        let t = |j: usize| f64::from(edges[j]);
        let widths: Vec<f64> = (0..ROWS).map(|j| t(j + 1) - t(j)).collect();

        let mut tables = Self {
            marginal: Vec::with_capacity(EYES.views() * (COLUMNS + 1)),
            conditional: Vec::with_capacity(EYES.views() * COLUMNS * (ROWS + 1)),
            mass: Vec::with_capacity(EYES.views()),
            edges,
        };
        let node_columns = 2 * QUADRANT_COLUMNS + 1;
        let mut values = vec![0.0f64; COLUMNS * ROWS];
        let mut node_values = vec![0.0f64; nodes.len()];
        // Per row of nodes and cell column: Simpson's sum and the largest of its three nodes.
        let mut rows = vec![(0.0f64, 0.0f64); (2 * ROWS + 1) * QUADRANT_COLUMNS];
        for i in 0..EYES.polar {
            for j in 0..EYES.azimuth {
                let eye = EYES.node(i, j);
                // Cell (column, row), column = quadrant * QUADRANT_COLUMNS + c: Simpson's average
                // of `<E,h>+ D / p_base 3 t^2` over its nine nodes, raised to within OVERESTIMATE
                // of their largest (E.reflect(h) = reflect(E).h).
                for quadrant in 0..4 {
                    let e = reflect(quadrant, eye);
                    for (value, &(h, factor)) in node_values.iter_mut().zip(&nodes) {
                        *value = e.dot(h).max(0.0) * factor;
                    }
                    for (k, sums) in rows.iter_mut().enumerate() {
                        let (j, c) = (k / QUADRANT_COLUMNS, k % QUADRANT_COLUMNS);
                        let v = &node_values[j * node_columns + 2 * c..][..3];
                        *sums = (v[0] + 4.0 * v[1] + v[2], v[0].max(v[1]).max(v[2]));
                    }
                    for row in 0..ROWS {
                        for c in 0..QUADRANT_COLUMNS {
                            let [a, b, d] = [2 * row, 2 * row + 1, 2 * row + 2].map(|j| rows[j * QUADRANT_COLUMNS + c]);
                            let average = (a.0 + 4.0 * b.0 + d.0) / 36.0;
                            let largest = a.1.max(b.1).max(d.1);
                            values[(quadrant * QUADRANT_COLUMNS + c) * ROWS + row] =
                                average.max(largest / OVERESTIMATE);
                        }
                    }
                }
                let area = |row: usize| widths[row] / COLUMNS as f64;
                let total: f64 = (0..COLUMNS * ROWS).map(|cell| values[cell] * area(cell % ROWS)).sum();
                let floor = DEFENSIVE * total.max(f64::MIN_POSITIVE);
                values.iter_mut().for_each(|v| *v += floor);
                tables.mass.push((total + floor) as f32);
                let column_mass = |column: usize| (0..ROWS).map(|row| values[column * ROWS + row] * area(row)).sum();
                cumulative((0..COLUMNS).map(column_mass), &mut tables.marginal);
                for column in 0..COLUMNS {
                    cumulative((0..ROWS).map(|row| values[column * ROWS + row] * widths[row]), &mut tables.conditional);
                }
            }
        }
        tables
    }

    /// The eye in the first quadrant and the signs that reflect `h` into it and back.
    fn canonical(e: DVec3) -> (DVec3, f64, f64) {
        let (sx, sy) = (if e.x < 0.0 { -1.0 } else { 1.0 }, if e.y < 0.0 { -1.0 } else { 1.0 });
        (DVec3::new(e.x.abs(), e.y.abs(), e.z), sx, sy)
    }

    /// The four tables around the canonical eye `e` and their probabilities `w_k`.
    fn mixture(&self, e: DVec3) -> [(usize, f64); 4] {
        let mut mixture = EYES.bilinear(e);
        for (k, w) in &mut mixture {
            *w *= f64::from(self.mass[*k]);
        }
        let total: f64 = mixture.iter().map(|m| m.1).sum();
        for (_, w) in &mut mixture {
            *w /= total;
        }
        mixture
    }

    /// The probability of the cell `(column, row)` in table `k`.
    fn cell_probability(&self, k: usize, column: usize, row: usize) -> f64 {
        let m = &self.marginal[k * (COLUMNS + 1) + column..];
        let c = &self.conditional[(k * COLUMNS + column) * (ROWS + 1) + row..];
        (f64::from(m[1]) - f64::from(m[0])) * (f64::from(c[1]) - f64::from(c[0]))
    }

    /// A facet normal for the unit local eye `e` (`e.z > 0`) and `u1`, `u2` in `[0, 1)`.
    pub(crate) fn sample(&self, ndf: &TakagiNdf, e: DVec3, u1: f64, u2: f64) -> DVec3 {
        let (canonical, sx, sy) = Self::canonical(e);
        let mixture = self.mixture(canonical);
        let mut u = u1.clamp(0.0, 1.0);
        let mut table = mixture[0];
        for &(k, w) in &mixture {
            if w > 0.0 {
                table = (k, w);
                if u < w {
                    break;
                }
                u -= w;
            }
        }
        let (k, w) = table;
        let u = (u / w).clamp(0.0, 1.0);
        let (column, s) = invert(&self.marginal[k * (COLUMNS + 1)..][..=COLUMNS], u);
        let conditional = &self.conditional[(k * COLUMNS + column) * (ROWS + 1)..][..=ROWS];
        let (row, within) = invert(conditional, u2.clamp(0.0, 1.0));
        let (t0, t1) = (f64::from(self.edges[row]), f64::from(self.edges[row + 1]));
        let t = t0 + within * (t1 - t0);
        let h = ndf.sample((column as f64 + s) / COLUMNS as f64, t * t * t);
        DVec3::new(h.x * sx, h.y * sy, h.z)
    }

    /// The density per steradian with which [`Self::sample`] draws the unit local `h`.
    pub(crate) fn density(&self, ndf: &TakagiNdf, e: DVec3, h: DVec3) -> f64 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let (canonical, sx, sy) = Self::canonical(e);
        let h = DVec3::new(h.x * sx, h.y * sy, h.z);
        let quadrant = match (h.x < 0.0, h.y < 0.0) {
            (false, false) => 0,
            (true, false) => 1,
            (true, true) => 2,
            (false, true) => 3,
        };
        let within = ((ndf.azimuth().fraction(h.x, h.y) * QUADRANT_COLUMNS as f64) as usize).min(QUADRANT_COLUMNS - 1);
        let column = quadrant * QUADRANT_COLUMNS + within;
        let k2 = ndf.k_squared(h.x, h.y);
        let t = (microfacet_partial(k2, h.z) / i_integral(k2)).clamp(0.0, 1.0).cbrt();
        if !(t > 0.0) {
            return 0.0;
        }
        let row = self.edges.partition_point(|&edge| f64::from(edge) <= t).clamp(1, ROWS) - 1;
        let width = f64::from(self.edges[row + 1]) - f64::from(self.edges[row]);
        let probability: f64 =
            self.mixture(canonical).iter().map(|&(k, w)| w * self.cell_probability(k, column, row)).sum();
        ndf.sample_density(h) * probability * COLUMNS as f64 / (width * 3.0 * t * t)
    }
}

/// The lanes' view of the tables, with the lobe's azimuth table.
impl VisibleNormals {
    /// The four tables around the eye `(|E_x|, |E_y|, E_z)` and their unnormalized weights
    /// `l_k N_k`.
    #[inline(always)]
    fn mixture_lanes<S: Lanes>(&self, ex: S, ey: S, ez: S) -> ([S; 4], [S; 4]) {
        let one = splat::<S>(1.0);
        let (first, a, b) = EYES.bilinear_lanes(ex, ey, ez);
        let tables = [first, first + one, first + splat(EYES.azimuth as f32), first + splat((EYES.azimuth + 1) as f32)];
        let (pairs_low, pairs_high) = (S::gather_pair(&self.mass, tables[0]), S::gather_pair(&self.mass, tables[2]));
        let weights = [
            (one - a) * (one - b) * pairs_low.0,
            (one - a) * b * pairs_low.1,
            a * (one - b) * pairs_high.0,
            a * b * pairs_high.1,
        ];
        (tables, weights)
    }

    /// `(s, t)` drawn for `u1`, `u2` from the mixture at the eye `(|E_x|, |E_y|, E_z)`.
    #[inline(always)]
    pub(crate) fn sample_lanes<S: Lanes>(&self, ex: S, ey: S, ez: S, u1: S, u2: S) -> (S, S) {
        let (tables, weights) = self.mixture_lanes(ex, ey, ez);
        let total = (weights[0] + weights[1]) + (weights[2] + weights[3]);
        let x = below_one(u1) * total;
        let (mut table, mut start, mut weight) = (tables[0], zero::<S>(), weights[0]);
        let mut end = weights[0];
        for k in 1..4 {
            let later = x.ge(end) & weights[k].gt(zero());
            table = S::select(later, tables[k], table);
            start = S::select(later, end, start);
            weight = S::select(later, weights[k], weight);
            end = end + weights[k];
        }
        let u = below_one(S::select(weight.gt(zero()), quotient(x - start, weight), splat(0.5)));
        let (column, s) = invert_lanes(&self.marginal, table * splat((COLUMNS + 1) as f32), COLUMNS, u);
        let v = below_one(u2);
        let first = table.mul_add(splat(COLUMNS as f32), column) * splat((ROWS + 1) as f32);
        let (row, within) = invert_lanes(&self.conditional, first, ROWS, v);
        let (t0, t1) = S::gather_pair(&self.edges, row);
        ((column + s) * splat(1.0 / COLUMNS as f32), within.mul_add(t1 - t0, t0))
    }

    /// `h_z^2` times the mixture's density in `(s, u2)`, `sum_k w_k q_k(s, t) / (3 t^2)`, at the
    /// canonical unit `h` (`h_z > 0`) for the eye `(|E_x|, |E_y|, E_z)`, given the lobe's `k^2`,
    /// `1 / k^2`, `I(k)` and the share of the quadrant's mass below `h`'s azimuth (`h_z^2 / t^2`
    /// stays finite at the horizon, where both vanish).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn square_density_lanes<S: Lanes>(
        &self,
        e: (S, S, S),
        h: V3<S>,
        k2: S,
        inverse_k2: S,
        total: S,
        fraction: S,
    ) -> S {
        let one = splat::<S>(1.0);
        let (tables, weights) = self.mixture_lanes(e.0, e.1, e.2);
        let weight_total = (weights[0] + weights[1]) + (weights[2] + weights[3]);
        // The quadrant as the base map places them: (+,+), (-,+), (-,-), (+,-).
        let (negative_x, negative_y) = (h.x.lt(zero()), h.y.lt(zero()));
        let quadrant =
            S::select(negative_y, S::select(negative_x, splat(2.0), splat(3.0)), S::select(negative_x, one, zero()));
        // The column inside the quadrant (a fraction of 1 is the quadrant's last column).
        let within = (fraction * splat(QUADRANT_COLUMNS as f32)).truncate().min(splat((QUADRANT_COLUMNS - 1) as f32));
        let column = quadrant.mul_add(splat(QUADRANT_COLUMNS as f32), within);
        // u2 = G(h_z) / I and 1 - u2, each from the form that keeps its precision.
        let y = h.x.mul_add(h.x, h.y * h.y);
        let (from_pole, _, _) = microfacet_partial_from_pole(k2, k2 - one, y);
        let from_horizon = microfacet_partial_with(k2, inverse_k2, h.z);
        let inverse_total = total.fast_recip();
        let near_horizon = h.z.lt(splat(0.7));
        let u2 = S::select(near_horizon, from_horizon * inverse_total, one - from_pole * inverse_total).max(zero());
        let rest = S::select(near_horizon, one - from_horizon * inverse_total, from_pole * inverse_total).max(zero());
        // t = u2^(1/3), 1 - t = (1 - u2) / (1 + t + t^2), and the row from asin(sqrt(t)).
        let third_log = ln(u2) * splat(1.0 / 3.0);
        let t = exp(third_log);
        let inverse_t = exp(negate(third_log));
        let one_minus_t = quotient(rest, t.mul_add(t, one + t));
        let angle = atan2_positive(t.sqrt(), one_minus_t.sqrt());
        let row =
            (angle * splat((2.0 * ROWS as f64 / std::f64::consts::PI) as f32)).truncate().min(splat((ROWS - 1) as f32));
        let (t0, t1) = S::gather_pair(&self.edges, row);
        let mut probability = zero::<S>();
        for k in 0..4 {
            let (m0, m1) = S::gather_pair(&self.marginal, tables[k].mul_add(splat((COLUMNS + 1) as f32), column));
            let first = tables[k].mul_add(splat(COLUMNS as f32), column).mul_add(splat((ROWS + 1) as f32), row);
            let (c0, c1) = S::gather_pair(&self.conditional, first);
            probability = weights[k].mul_add((m1 - m0) * (c1 - c0), probability);
        }
        let h_over_t = h.z * inverse_t;
        probability * h_over_t * h_over_t * splat::<S>(COLUMNS as f32 / 3.0) * (weight_total * (t1 - t0)).fast_recip()
    }
}
