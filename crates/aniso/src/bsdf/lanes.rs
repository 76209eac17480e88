//! The BSDF in lane form: `f`, `pdf` and sampling in `f32`, written once over [`Lanes`] and
//! run by the batch functions at every SIMD level (the scalar level is this code at one lane).
//! The `f64` functions of [`super::Bsdf`] are the reference it is tested against
//! ([`super::TOLERANCE`]).
//!
//! Same formulas as the reference, with the tables in `f32`: Smith's `T` (bilinear), the
//! azimuth CDF normalized to 1 (searched through a guide table) and its per-bin density; `I(k)`,
//! `J(k)` and the conditional CDFs in closed form through `ln`, `exp` and `atan` polynomials
//! (`crate::lane_math`); the microfacet conditional is inverted for `sin^2(theta_h)` (or, near
//! the horizon, `cos`) rather than `cos`, which `f32` cannot resolve inside sharp lobes
//! ([`invert_microfacet_cdf`]), by Halley steps from a per-BSDF table of starts
//! ([`StartTable`]). The sampler returns `f` and `pdf` of the very light direction it
//! stores, by the same operations as the `eval` and `pdf` batches, so `pdf` from the sample
//! equals the `pdf` batch at that direction bit for bit at the same level.

use std::f64::consts::FRAC_PI_2;

use super::{Lobe, Schlick};
use crate::lane_math::{atan2_positive, exp, exp_m1, floor, horner, ln, ln_1p};
use crate::lanes::{Lanes, V3};
use crate::limits::{IN_RANGE_MAX, IN_RANGE_MIN, PARALLEL_SINE_SQUARED};
use crate::lobe::{AzimuthTable, BINS};
use crate::point::{Kernel, usable, zero};
use crate::simd::{Level, Sweep, sweep};
use crate::smith::{COLUMNS, FIRST_OCTAVE, OCTAVE_STEPS, ROWS, SmithTable, pseudo_exp2, pseudo_log2};

#[inline(always)]
fn splat<S: Lanes>(value: f32) -> S {
    S::splat(value)
}

#[inline(always)]
fn negate<S: Lanes>(x: S) -> S {
    zero::<S>() - x
}

/// The azimuth table of `crate::lobe` in `f32`: the CDF normalized to 1, each bin's mass, its
/// density factor (`mass A B / (4 width)`: the density per radian of azimuth is that over
/// `k^2`) and the cosine and sine of the stretched angle where it starts.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AzimuthLanes {
    a: f32,
    b: f32,
    cdf: Vec<f32>,
    /// Per bin, side by side for one 64-bit gather each: `(cdf, mass)` and the `(cos, sin)` of
    /// the bin's starting angle.
    start_mass: Vec<f32>,
    start_trig: Vec<f32>,
    density: Vec<f32>,
    /// A guide table: `guide[j]` is the last bin starting at or below `j / BINS`, so the bin
    /// of any `t` lies at most `guide_steps` bins after `guide[floor(t BINS)]`.
    guide: Vec<f32>,
    guide_steps: usize,
}

const BIN_WIDTH: f64 = FRAC_PI_2 / BINS as f64;

impl AzimuthLanes {
    fn new(table: &AzimuthTable) -> Self {
        let (a, b) = table.stretch();
        let total = table.cdf()[BINS];
        let mut cdf: Vec<f32> = table.cdf().iter().map(|&c| (c / total) as f32).collect();
        cdf[BINS] = 1.0;
        let mass: Vec<f32> = cdf.windows(2).map(|pair| pair[1] - pair[0]).collect();
        let density = mass.iter().map(|&m| (0.25 * f64::from(m) / BIN_WIDTH * a * b) as f32).collect();
        let start = |i: usize| i as f64 * BIN_WIDTH;
        // The last bin with cdf <= j / BINS, the first of those the CDF can reach in that cell.
        let guide: Vec<usize> = (0..BINS)
            .map(|j| cdf[..BINS].partition_point(|&c| c <= j as f32 / BINS as f32).saturating_sub(1))
            .collect();
        let last_in_cell = |j: usize| {
            let end = (j + 1) as f32 / BINS as f32;
            cdf[..BINS].partition_point(|&c| c < end).saturating_sub(1)
        };
        let guide_steps = (0..BINS).map(|j| last_in_cell(j) - guide[j]).max().unwrap_or(0);
        Self {
            a: a as f32,
            b: b as f32,
            start_mass: (0..BINS).flat_map(|i| [cdf[i], mass[i]]).collect(),
            start_trig: (0..BINS).flat_map(|i| [start(i).cos() as f32, start(i).sin() as f32]).collect(),
            cdf,
            density,
            guide: guide.iter().map(|&g| g as f32).collect(),
            guide_steps,
        }
    }

    /// `(cos, sin)` of an azimuth drawn with `u` in `[0, 1)`, as the reference draws it: the
    /// quadrant from `4u`, the bin (through a guide table), the stretched angle uniform in it.
    #[inline(always)]
    fn sample<S: Lanes>(&self, u: S) -> (S, S) {
        const BELOW_ONE: f32 = 1.0 - f32::EPSILON / 2.0;
        let scaled = u.max(zero()).min(splat(BELOW_ONE)) * splat(4.0);
        let quadrant = floor(scaled);
        let target = scaled - quadrant;
        // The bin: from the guide table, then forward while the next bin starts at or below t.
        let cell = floor(target * splat(BINS as f32)).min(splat((BINS - 1) as f32));
        let mut bin = S::gather(&self.guide, cell);
        for _ in 0..self.guide_steps {
            let candidate = (bin + splat(1.0)).min(splat((BINS - 1) as f32));
            bin = S::select(S::gather(&self.cdf, candidate).le(target), candidate, bin);
        }
        let (start, mass) = S::gather_pair(&self.start_mass, bin + bin);
        let within = S::select(mass.gt(zero()), quotient(target - start, mass).max(zero()).min(splat(1.0)), splat(0.5));
        // psi = start + delta, delta < 6.2e-3: its cosine and sine to f32 precision by Taylor.
        let delta = within * splat(BIN_WIDTH as f32);
        let d2 = delta * delta;
        let cos_delta = splat::<S>(1.0) - d2 * (splat::<S>(0.5) - d2 * splat(1.0 / 24.0));
        let sin_delta = delta * (splat::<S>(1.0) - d2 * (splat::<S>(1.0 / 6.0) - d2 * splat(1.0 / 120.0)));
        let (c0, s0) = S::gather_pair(&self.start_trig, bin + bin);
        let (cos_psi, sin_psi) = (c0 * cos_delta - s0 * sin_delta, s0 * cos_delta + c0 * sin_delta);
        // tan(az) = (A/B) tan(psi).
        let (x, y) = (splat::<S>(self.b) * cos_psi, splat::<S>(self.a) * sin_psi);
        let scale = (x * x + y * y).fast_rsqrt();
        let (cos, sin) = (x * scale, y * scale);
        // Quadrants 1 and 2 negate the cosine, 2 and 3 the sine.
        let negative_cos = quadrant.gt(splat(0.5)) & quadrant.lt(splat(2.5));
        let negative_sin = quadrant.gt(splat(1.5));
        (S::select(negative_cos, negate(cos), cos), S::select(negative_sin, negate(sin), sin))
    }

    /// The density per radian with which [`Self::sample`] draws the azimuth of a direction
    /// with tangent components `along`, `across` and that direction's `k^2`.
    #[inline(always)]
    fn density<S: Lanes>(&self, along: S, across: S, k2: S) -> S {
        let psi = atan2_positive(splat::<S>(self.b) * across.abs(), splat::<S>(self.a) * along.abs());
        let bin = floor(psi * splat((1.0 / BIN_WIDTH) as f32)).min(splat((BINS - 1) as f32));
        quotient(S::gather(&self.density, bin), k2)
    }
}

/// Smith's table for the lanes: per cell of the bilinear interpolation, its four corners as
/// 16-bit floats in one 64-bit record (one gather per lookup), the table scaled by a power of
/// two into the 16-bit range. Relative rounding 2^-11 of `T`, far inside [`super::TOLERANCE`].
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
    fn new(table: &SmithTable) -> Self {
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
    fn cos_lambda<S: Lanes>(&self, w: V3<S>) -> S {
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

/// Cells of [`StartTable`] along `log2(k^2)` and along `sqrt(u)`.
const START_ROWS: usize = 32;
const START_COLUMNS: usize = 128;

/// Where the microfacet sampler's Halley steps start ([`invert_microfacet_cdf`]): per BSDF,
/// the solution `y = sin^2(theta_h)` on a grid over `(log2(k^2), sqrt(u))` (rows uniform in
/// `crate::smith`'s pseudo-logarithm, the float's bits, from the lobe's least `k^2` to its
/// greatest), stored as `r = ln(1 + m y) / (2 m I(k))` (close to `1 - u`, smooth in both
/// coordinates) and interpolated bilinearly. The start is then within 1e-2 of its scale nearly everywhere, so
/// that one step converges (instead of two or three from the closed-form starts).
#[derive(Debug, Clone, PartialEq)]
struct StartTable {
    /// Row-major, `(START_ROWS + 1) x (START_COLUMNS + 1)` grid points.
    values: Vec<f32>,
    /// The row coordinate from the bits of `k^2` read as a number, `2^23 (127 + e + f)` for
    /// `k^2 = 2^e (1 + f)`: `bits bits_scale + bits_offset`.
    bits_scale: f32,
    bits_offset: f32,
}

impl StartTable {
    /// Solves every grid point of the lobe `k^2 = a2 cos^2 + b2 sin^2` at `level`, from the
    /// closed-form starts.
    fn new(a2: f32, b2: f32, level: Level) -> Self {
        let (lowest, highest) = (pseudo_log2(f64::from(a2.min(b2))), pseudo_log2(f64::from(a2.max(b2))));
        // A lobe of one k^2 (a = b) has every row at it.
        let span = highest - lowest;
        let row_scale = if span > 0.0 { START_ROWS as f64 / span } else { 0.0 };
        let points = (START_ROWS + 1) * (START_COLUMNS + 1);
        let padded = points.div_ceil(16) * 16;
        let (mut k2, mut u) = (vec![1.0; padded], vec![0.5; padded]);
        for (index, (k2, u)) in k2.iter_mut().zip(u.iter_mut()).enumerate().take(points) {
            let (row, column) = (index / (START_COLUMNS + 1), index % (START_COLUMNS + 1));
            *k2 = pseudo_exp2(lowest + span * row as f64 / START_ROWS as f64) as f32;
            let s = column as f32 / START_COLUMNS as f32;
            *u = s * s;
        }
        let mut task = StartBuild { k2, u, values: vec![0.0; padded] };
        sweep(level, &mut task).expect("a supported level");
        task.values.truncate(points);
        // Lobes the f32 lanes cannot resolve: the leading order, r = 1 - u (the Halley steps
        // are safeguarded, so a start only changes their number).
        for (value, u) in task.values.iter_mut().zip(&task.u) {
            if !value.is_finite() {
                *value = 1.0 - u;
            }
        }
        Self {
            values: task.values,
            bits_scale: (row_scale / 8_388_608.0) as f32,
            bits_offset: (-(127.0 + lowest) * row_scale) as f32,
        }
    }

    /// The start `y` for `u` at `k2`, with the lane's `m = k^2 - 1` and `I(k)`.
    #[inline(always)]
    fn start<S: Lanes>(&self, k2: S, u: S, m: S, total: S) -> S {
        let row = k2
            .bits_to_float()
            .mul_add(splat(self.bits_scale), splat(self.bits_offset))
            .max(zero())
            .min(splat(START_ROWS as f32));
        let column = u.sqrt() * splat(START_COLUMNS as f32);
        let i = row.truncate().min(splat((START_ROWS - 1) as f32));
        let j = column.truncate().min(splat((START_COLUMNS - 1) as f32));
        let (fx, fy) = (row - i, column - j);
        let index = i.mul_add(splat((START_COLUMNS + 1) as f32), j);
        let (r00, r01) = S::gather_pair(&self.values, index);
        let (r10, r11) = S::gather_pair(&self.values, index + splat((START_COLUMNS + 1) as f32));
        let r0 = fy.mul_add(r01 - r00, r00);
        let r1 = fy.mul_add(r11 - r10, r10);
        let two_total_r = (total + total) * fx.mul_add(r1 - r0, r0);
        let exponent = m * two_total_r;
        S::select(exponent.abs().gt(splat(1e-30)), quotient(exp_m1(exponent), m), two_total_r)
    }
}

/// The grid points of a [`StartTable`], solved in lanes.
struct StartBuild {
    k2: Vec<f32>,
    u: Vec<f32>,
    values: Vec<f32>,
}

impl Sweep for StartBuild {
    #[inline(always)]
    fn sweep<S: Lanes>(&mut self) {
        for start in (0..self.values.len()).step_by(S::WIDTH) {
            let (k2, u) = (S::load(&self.k2[start..]), S::load(&self.u[start..]));
            let ok = k2.ge(zero());
            let (y, _, _) = invert_microfacet_cdf(k2, u, ok, None);
            let m = k2 - splat(1.0);
            let total = i_integral(k2, k2.fast_recip());
            let my = m * y;
            let two_total = total + total;
            let r = S::select(my.abs().gt(splat(1e-30)), quotient(ln_1p(my), m * two_total), quotient(y, two_total));
            r.store(&mut self.values[start..]);
        }
    }
}

/// `S(w) = sum w^n / (2n + 3)` of `crate::lobe` (its closed forms away from 0), with
/// `one_minus_w = 1 - w` passed in exactly.
#[inline(always)]
pub(crate) fn s_series<S: Lanes>(w: S, one_minus_w: S) -> S {
    const SERIES: [f32; 10] = [
        1.0 / 21.0,
        1.0 / 19.0,
        1.0 / 17.0,
        1.0 / 15.0,
        1.0 / 13.0,
        1.0 / 11.0,
        1.0 / 9.0,
        1.0 / 7.0,
        1.0 / 5.0,
        1.0 / 3.0,
    ];
    let small = w.abs().lt(splat(0.1));
    if S::all(small) {
        return horner(w, &SERIES);
    }
    let r = w.abs().sqrt();
    // atanh(r) = ln((1 + r)^2 / (1 - w)) / 2 for w > 0 (one logarithm; 1 - w passed in
    // exactly); atan(r) for w < 0. Only the forms some lane needs are evaluated.
    // (Functions, not closures: a closure is compiled without the SIMD features and would
    // keep the lane operations from inlining.)
    #[inline(always)]
    fn positive<S: Lanes>(w: S, r: S, one_minus_w: S) -> S {
        let one_plus_r = splat::<S>(1.0) + r;
        quotient(splat::<S>(0.5).mul_add(ln(quotient(one_plus_r * one_plus_r, one_minus_w)), negate(r)), w * r)
    }
    #[inline(always)]
    fn negative<S: Lanes>(w: S, r: S) -> S {
        quotient(r - atan2_positive(r, splat(1.0)), negate(w) * r)
    }
    let closed = if S::all(w.gt(zero())) {
        positive(w, r, one_minus_w)
    } else if S::all(w.lt(zero())) {
        negative(w, r)
    } else {
        S::select(w.gt(zero()), positive(w, r, one_minus_w), negative(w, r))
    };
    if S::all(w.abs().ge(splat(0.1))) { closed } else { S::select(small, horner(w, &SERIES), closed) }
}

/// `G(x) = int_0^x t^2 / (k^2 - m t^2) dt`, `m = k^2 - 1`.
#[cfg(test)]
fn microfacet_partial<S: Lanes>(k2: S, x: S) -> S {
    microfacet_partial_with(k2, k2.fast_recip(), x)
}

/// `I(k) = G(1)`, the azimuthal marginal of the microfacet density.
#[inline(always)]
fn i_integral<S: Lanes>(k2: S, inverse_k2: S) -> S {
    microfacet_partial_with(k2, inverse_k2, splat(1.0))
}

/// `x^2` with `ln(1 - w x^2) / ln(1 - w) = u`, `w = m / k^2`: the inverse CDF of the density
/// `x / (k^2 - m x^2)` (Ohira's conditional).
#[inline(always)]
fn inverse_log_cdf<S: Lanes>(k2: S, m: S, log_k2: S, u: S) -> S {
    S::select(m.abs().gt(zero()), quotient(negate(exp_m1(negate(u) * log_k2)) * k2, m), u)
}

/// [`microfacet_partial`] with `1 / k^2` given.
#[inline(always)]
pub(crate) fn microfacet_partial_with<S: Lanes>(k2: S, inverse_k2: S, x: S) -> S {
    let x2 = x * x;
    let q = x2 + k2 * (splat::<S>(1.0) - x2);
    x2 * x * inverse_k2 * s_series((k2 - splat(1.0)) * x2 * inverse_k2, q * inverse_k2)
}

/// `a / b` as `a` times [`Lanes::fast_recip`] of `b` (1e-6 relative): a vector division
/// occupies the divider for 10-16 cycles, the estimate and its Newton step three operations.
#[inline(always)]
fn quotient<S: Lanes>(a: S, b: S) -> S {
    a * b.fast_recip()
}

/// The lanes `mask` does not select.
#[inline(always)]
fn not<S: Lanes>(mask: S::Mask) -> S::Mask {
    S::select(mask, zero(), splat(1.0)).gt(splat(0.5))
}

/// Whether the lanes are finite (not NaN, not infinite).
#[inline(always)]
fn finite<S: Lanes>(x: S) -> S::Mask {
    x.ge(splat(-f32::MAX)) & x.le(splat(f32::MAX))
}

/// Schlick's `F0 + (1 - F0) m5` for one channel, `m5 = (1 - cos)^5`.
#[inline(always)]
fn schlick<S: Lanes>(f0: f32, m5: S) -> S {
    splat::<S>(1.0 - f0).mul_add(m5, splat(f0))
}

/// Whether the lanes are finite and `>= 0`.
#[inline(always)]
fn finite_non_negative<S: Lanes>(x: S) -> S::Mask {
    x.ge(zero()) & x.le(splat(f32::MAX))
}

/// `ln(k^2)` given `k^2` and `m = k^2 - 1`, accurate both near `k^2 = 1` and far from it.
#[inline(always)]
fn ln_k2<S: Lanes>(k2: S, m: S) -> S {
    S::select(m.abs().lt(splat(0.5)), ln_1p(m), ln(k2))
}

/// `J(k) = ln(k^2) / (2 (k^2 - 1))`, `1/2` at `k = 1`.
#[inline(always)]
fn j_integral<S: Lanes>(k2: S) -> S {
    let m = k2 - splat(1.0);
    splat::<S>(0.5) * S::select(m.abs().gt(zero()), quotient(ln_k2(k2, m), m), splat(1.0))
}

/// `k^2` of a direction from its tangent components (`min(A^2, B^2)` along the axis).
#[inline(always)]
fn k_squared<S: Lanes>(a2: f32, b2: f32, along: S, across: S) -> S {
    let s2 = along * along + across * across;
    let value = quotient((splat::<S>(a2) * along).mul_add(along, splat::<S>(b2) * across * across), s2);
    S::select(s2.gt(zero()), value, splat(a2.min(b2)))
}

/// `v` prescaled into range (see `crate::point`) unless every lane already is, its squared
/// length and whether it has a direction (every lane does when all are in range).
#[inline(always)]
fn in_range<S: Lanes>(v: V3<S>) -> (V3<S>, S, S::Mask) {
    let length_squared = v.fused_dot(v);
    if S::all(length_squared.ge(splat(IN_RANGE_MIN)) & length_squared.le(splat(IN_RANGE_MAX))) {
        return (v, length_squared, zero::<S>().le(zero()));
    }
    let v = v.prescaled();
    let length_squared = v.fused_dot(v);
    (v, length_squared, usable(length_squared))
}

/// The unit vector along `v` and whether `v` has a direction.
#[inline(always)]
fn unit<S: Lanes>(v: V3<S>) -> (V3<S>, S::Mask) {
    let (v, length_squared, ok) = in_range(v);
    (v.scale(length_squared.fast_rsqrt()), ok)
}

/// The frame of section 3 (`u` along the scratches, `w` the normal), as `crate::Frame`.
#[derive(Clone, Copy)]
struct LocalFrame<S: Lanes> {
    u: V3<S>,
    v: V3<S>,
    w: V3<S>,
    ok: S::Mask,
}

impl<S: Lanes> LocalFrame<S> {
    #[inline(always)]
    fn new(normal: V3<S>, tangent: V3<S>) -> Self {
        let (w, normal_ok) = unit(normal);
        let (tangent, tangent2, tangent_ok) = in_range(tangent);
        let along = tangent.fused_dot(w);
        let across = V3 {
            x: w.x.neg_mul_add(along, tangent.x),
            y: w.y.neg_mul_add(along, tangent.y),
            z: w.z.neg_mul_add(along, tangent.z),
        };
        let across2 = across.fused_dot(across);
        // A usable tangent is at least 2^-8 long squared, so this also makes `across` usable.
        let ok = normal_ok & tangent_ok & across2.gt(splat::<S>(PARALLEL_SINE_SQUARED) * tangent2);
        let u = across.scale(across2.fast_rsqrt());
        Self { u, v: w.fused_cross(u), w, ok }
    }

    #[inline(always)]
    fn to_local(self, d: V3<S>) -> V3<S> {
        V3 { x: d.fused_dot(self.u), y: d.fused_dot(self.v), z: d.fused_dot(self.w) }
    }

    #[inline(always)]
    fn to_world(self, d: V3<S>) -> V3<S> {
        let (u, v, w) = (self.u, self.v, self.w);
        V3 {
            x: u.x.mul_add(d.x, v.x.mul_add(d.y, w.x * d.z)),
            y: u.y.mul_add(d.x, v.y.mul_add(d.y, w.y * d.z)),
            z: u.z.mul_add(d.x, v.z.mul_add(d.y, w.z * d.z)),
        }
    }
}

/// The lobe's constants in `f32`.
#[derive(Debug, Clone, PartialEq)]
enum LobeLanes {
    /// `D = 4 quarter_d_scale h_z / q`, `quarter_d_scale = 2c / (4 Z)`.
    Takagi { a2: f32, b2: f32, quarter_d_scale: f32, smith: SmithLanes, starts: StartTable },
    /// `psi / Z_psi = psi_scale d_z / q`, `psi_scale = 2r / Z_psi`.
    Ohira { a2: f32, b2: f32, psi_scale: f32 },
}

/// The lane form of a [`Bsdf`]: its lobe, azimuth table and `F0` in `f32`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BsdfLanes {
    lobe: LobeLanes,
    azimuth: AzimuthLanes,
    f0: [f32; 3],
}

/// What one evaluation gives: `f` (RGB), `pdf`, and `cos(theta_L)`, all 0 where invalid.
struct Evaluated<S: Lanes> {
    f: [S; 3],
    pdf: S,
    cos_light: S,
}

impl BsdfLanes {
    pub(crate) fn new(lobe: &Lobe, fresnel: &Schlick) -> Self {
        let f0 = fresnel.f0().to_array();
        let (lobe, azimuth) = match lobe {
            Lobe::Takagi(ndf) => {
                let (a, b) = ndf.azimuth().stretch();
                let (a2, b2) = ((a * a) as f32, (b * b) as f32);
                let lobe = LobeLanes::Takagi {
                    a2,
                    b2,
                    starts: StartTable::new(a2, b2, Level::best()),
                    quarter_d_scale: (0.25 * ndf.two_c() / ndf.normalization()) as f32,
                    smith: SmithLanes::new(ndf.smith_table()),
                };
                (lobe, AzimuthLanes::new(ndf.azimuth()))
            }
            Lobe::Ohira(lobe) => {
                let (a, b) = lobe.azimuth().stretch();
                let psi_scale = (lobe.two_r() / lobe.normalization()) as f32;
                (
                    LobeLanes::Ohira { a2: (a * a) as f32, b2: (b * b) as f32, psi_scale },
                    AzimuthLanes::new(lobe.azimuth()),
                )
            }
        };
        Self { lobe, azimuth, f0 }
    }

    /// Schlick's `F` for `cos = E.h`, per channel.
    #[inline(always)]
    fn fresnel<S: Lanes>(&self, cos: S) -> [S; 3] {
        // cos = E.h >= 0 up to rounding wherever the result is used.
        let m = (splat::<S>(1.0) - cos).max(zero());
        let m2 = m * m;
        let m5 = m2 * m2 * m;
        // Written out: array `map` is a function of its own, compiled without the SIMD
        // features, so the lane operations inside it would not inline.
        let [r, g, b] = self.f0;
        [schlick(r, m5), schlick(g, m5), schlick(b, m5)]
    }

    /// `f`, and `pdf` when `PDF`, for unit local `l`, `e` where `ok`.
    #[inline(always)]
    fn eval_local<S: Lanes, const PDF: bool>(&self, l: V3<S>, e: V3<S>, ok: S::Mask) -> Evaluated<S> {
        let ok = ok & l.z.gt(zero()) & e.z.gt(zero());
        // Smith's table lookups first, so that their gathers overlap the rest.
        let cos_lambdas = match &self.lobe {
            LobeLanes::Takagi { smith, .. } => (smith.cos_lambda(l), smith.cos_lambda(e)),
            LobeLanes::Ohira { .. } => (zero(), zero()),
        };
        let sum = l + e;
        let h = sum.scale(sum.fused_dot(sum).fast_rsqrt());
        let eh = e.fused_dot(h);
        let fresnel = self.fresnel(eh);
        let (value, pdf) = match &self.lobe {
            LobeLanes::Takagi { a2, b2, quarter_d_scale, .. } => {
                let tangential = (splat::<S>(*a2) * h.x).mul_add(h.x, splat::<S>(*b2) * h.y * h.y);
                let q = h.z.mul_add(h.z, tangential);
                let masking = l.z.mul_add(e.z, e.z.mul_add(cos_lambdas.0, l.z * cos_lambdas.1));
                // D G2 / (4 L.z E.z) = (D q / 4) / (q masking), one reciprocal.
                let value = splat::<S>(*quarter_d_scale) * h.z * (q * masking).fast_recip();
                let pdf = if PDF {
                    let k2 = k_squared(*a2, *b2, h.x, h.y);
                    let i = i_integral(k2, k2.fast_recip());
                    self.azimuth.density(h.x, h.y, k2) * h.z * h.z * (splat::<S>(4.0) * q * i * eh).fast_recip()
                } else {
                    zero()
                };
                (value, pdf)
            }
            LobeLanes::Ohira { a2, b2, psi_scale } => {
                let frame = ohira_frame(e);
                let d = frame.to_local(l);
                let lobe_ok = d.z.gt(zero());
                let q = d.z.mul_add(d.z, (splat::<S>(*a2) * d.x).mul_add(d.x, splat::<S>(*b2) * d.y * d.y));
                let value = S::select(lobe_ok, splat::<S>(*psi_scale) * d.z * q.fast_recip(), zero());
                let pdf = if PDF {
                    let k2 = k_squared(*a2, *b2, d.x, d.y);
                    S::select(lobe_ok, quotient(self.azimuth.density(d.x, d.y, k2) * d.z, q * j_integral(k2)), zero())
                } else {
                    zero()
                };
                (value, pdf)
            }
        };
        let f = [fresnel[0] * value, fresnel[1] * value, fresnel[2] * value];
        // F lies in [0, 1] (up to one rounding), so f is finite and >= 0 where `value` is at
        // most half the largest float and >= 0 (false for NaN).
        let valid = ok & value.ge(zero()) & value.le(splat(f32::MAX / 2.0)) & finite_non_negative(pdf);
        Evaluated {
            f: [S::select(valid, f[0], zero()), S::select(valid, f[1], zero()), S::select(valid, f[2], zero())],
            pdf: S::select(valid, pdf, zero()),
            cos_light: S::select(valid, l.z, zero()),
        }
    }

    /// The evaluation of world-space inputs, as every batch performs it.
    #[inline(always)]
    fn evaluate<S: Lanes, const PDF: bool>(
        &self,
        normal: V3<S>,
        tangent: V3<S>,
        light: V3<S>,
        view: V3<S>,
    ) -> Evaluated<S> {
        let frame = LocalFrame::new(normal, tangent);
        let (e, view_ok) = unit(view);
        self.evaluate_in::<S, PDF>(&frame, frame.to_local(e), view_ok, light)
    }

    /// [`Self::evaluate`] with the frame, the local unit eye and its validity already made.
    #[inline(always)]
    fn evaluate_in<S: Lanes, const PDF: bool>(
        &self,
        frame: &LocalFrame<S>,
        e: V3<S>,
        view_ok: S::Mask,
        light: V3<S>,
    ) -> Evaluated<S> {
        let (l, light_ok) = unit(light);
        self.eval_local::<S, PDF>(frame.to_local(l), e, frame.ok & light_ok & view_ok)
    }

    /// A light direction in the local frame for `u1`, `u2` and the unit local eye `e`, and
    /// whether it is above the surface.
    #[inline(always)]
    fn sample_local<S: Lanes>(&self, e: V3<S>, u1: S, u2: S, ok: S::Mask) -> (V3<S>, S::Mask) {
        let (cos_az, sin_az) = self.azimuth.sample(u1);
        let u = u2.max(zero()).min(splat(1.0));
        let (a2, b2) = match self.lobe {
            LobeLanes::Takagi { a2, b2, .. } | LobeLanes::Ohira { a2, b2, .. } => (a2, b2),
        };
        let k2 = splat::<S>(a2) * cos_az * cos_az + splat::<S>(b2) * sin_az * sin_az;
        match &self.lobe {
            LobeLanes::Takagi { starts, .. } => {
                let (y, x, _) = invert_microfacet_cdf(k2, u, ok, Some(starts));
                let sin = y.sqrt();
                let h = V3 { x: sin * cos_az, y: sin * sin_az, z: x };
                let eh = e.dot(h);
                let l = h.scale(eh + eh) - e;
                (l, ok & eh.gt(zero()) & l.z.gt(zero()))
            }
            LobeLanes::Ohira { .. } => {
                // The conditional CDF inverted for x^2 and for 1 - x^2 (each accurate where
                // it is small).
                let m = k2 - splat(1.0);
                let log_k2 = ln_k2(k2, m);
                let x2 = inverse_log_cdf(k2, m, log_k2, u);
                let y2 = S::select(
                    m.abs().gt(zero()),
                    quotient(exp_m1((splat::<S>(1.0) - u) * log_k2), m),
                    splat::<S>(1.0) - u,
                );
                let (x, sin) = (x2.max(zero()).min(splat(1.0)).sqrt(), y2.max(zero()).min(splat(1.0)).sqrt());
                let frame = ohira_frame(e);
                let l = frame.u.scale(sin * cos_az) + frame.v.scale(sin * sin_az) + frame.w.scale(x);
                (l, ok & l.z.gt(zero()))
            }
        }
    }
}

/// Ohira's lobe frame about the eye's mirror direction (`super::lobe_frame`): `W = R`,
/// `V = normalize(W x u)` (`W x n` where `R` is along the scratches), `U = V x W`.
#[inline(always)]
fn ohira_frame<S: Lanes>(e: V3<S>) -> LocalFrame<S> {
    let w = V3 { x: negate(e.x), y: negate(e.y), z: e.z };
    // W x (1, 0, 0) = (0, W_z, -W_y); W x (0, 0, 1) = (W_y, -W_x, 0).
    let across2 = w.z * w.z + w.y * w.y;
    let along = across2.gt(splat(1e-20));
    let v = V3::select(along, V3 { x: zero(), y: w.z, z: negate(w.y) }, V3 { x: w.y, y: negate(w.x), z: zero() });
    let v = v.scale(v.dot(v).fast_rsqrt());
    // `ok` is unused here (the eye is above the surface wherever this frame is used).
    LocalFrame { u: v.cross(w), v, w, ok: w.z.ge(w.z) }
}

/// `C(y) = G(1) - G(x) = int_x^1 r^2 / (k^2 - m r^2) dr`, `x = sqrt(1 - y)`: the conditional CDF
/// of the microfacet density counted from the pole, without cancellation near it. With
/// `D = k^2 y + x + x^2`, `e = y / D`, `t = k^2 e`, `w = m e t`:
/// `C = e (x + t^2 S(w))`, `1 - w = (k^2 y + x^2) (1 + x)^2 / D^2` (`S` as in [`s_series`]).
/// Returns `C`, `x` and `k^2 y + x^2 = 1 + m y`.
#[inline(always)]
fn microfacet_partial_from_pole<S: Lanes>(k2: S, m: S, y: S) -> (S, S, S) {
    let one = splat::<S>(1.0);
    let x = (one - y).max(zero()).sqrt();
    let q = k2 * y + x * x;
    let inverse_d = k2.mul_add(y, x * (one + x)).fast_recip();
    let e = y * inverse_d;
    let t = k2 * e;
    let scale = (one + x) * inverse_d;
    (e * (x + t * t * s_series(m * e * t, q * scale * scale)), x, q)
}

/// A pole lane's residual `C(y) - target`, Halley step for `y` and the scale its step is
/// compared with (`min(y, 1 - y)`): `C' = x / (2q)`, `C'' = -(q + 2 m x^2) / (4 x q^2)`,
/// `q = 1 + m y`, so `2 r C' / (2 C'^2 - r C'') = 4 r x^2 q / (2 x^3 + r (q + 2 m x^2))`.
#[inline(always)]
fn pole_step<S: Lanes>(k2: S, m: S, y: S, target: S) -> (S, S, S) {
    let (partial, x, q) = microfacet_partial_from_pole(k2, m, y);
    let residual = partial - target;
    let x2 = x * x;
    let step = splat::<S>(4.0) * residual * x2 * q * ((x2 + x2) * x + residual * (q + (m + m) * x2)).fast_recip();
    (residual, step, y.min(x2))
}

/// A horizon lane's residual `G(x) - target`, Halley step for `x` and its scale `x`:
/// `G' = x^2 / q`, `G'' = 2 x k^2 / q^2`, `q = k^2 - m x^2`, so the step is
/// `r x q / (x^3 - r k^2)`.
#[inline(always)]
fn horizon_step<S: Lanes>(k2: S, inverse_k2: S, x: S, target: S) -> (S, S, S) {
    let residual = microfacet_partial_with(k2, inverse_k2, x) - target;
    let x2 = x * x;
    let q = x2 + k2 * (splat::<S>(1.0) - x2);
    let step = residual * x * q * (x2 * x - residual * k2).fast_recip();
    (residual, step, x)
}

/// `(sin^2, cos)` of `theta_h` with `G(x) = u G(1)`, `x = cos(theta_h)`, by safeguarded Halley
/// steps, each lane in the variable that keeps its `f32` resolution: `y = 1 - x^2` with
/// `C(y) = (1 - u) G(1)` (sharp lobes are narrower than the spacing of `f32` near `x = 1`),
/// except near the horizon (`x^2 < 0.01`, or `x^2 < 1/4` for `k^2 < 1`, lobes flattened
/// towards the horizon) `x` with `G(x) = u G(1)`. The `y` lanes start from the BSDF's
/// [`StartTable`] when `starts` gives one, else from closed forms. A lane is
/// done when its residual is below `1e-6` of `G(1)`, when a step falls below `1e-2` of its
/// scale (the error after it is of order `1e-6` of the scale: Halley's error cubes), or when
/// it reaches the rounding of its variable; at most eight steps. Lanes not `ok` are left
/// alone. Also returns the number of evaluations of the CDF the lanes took together.
#[inline(always)]
fn invert_microfacet_cdf<S: Lanes>(k2: S, u: S, ok: S::Mask, starts: Option<&StartTable>) -> (S, S, u32) {
    let one = splat::<S>(1.0);
    let m = k2 - one;
    let inverse_k2 = k2.fast_recip();
    let total = i_integral(k2, inverse_k2);
    // G(x) ~ x^3 / (3 k^2) near the horizon: x^3 ~ tail_cube.
    let tail_cube = splat::<S>(3.0) * k2 * u * total;
    let horizon = tail_cube.lt(splat(1e-3)) | (tail_cube.lt(splat(0.125)) & k2.lt(one));
    let pole = not::<S>(horizon);
    let target = S::select(horizon, u * total, (one - u) * total);
    // Closed-form starts: from G(x) ~ x^3 / (3 k^2) where x^2 < 1/4 or the lobe is near the
    // sphere (|m| < 0.3 k^2); elsewhere from the density 1 / (2 (1 + m y)), which `sqrt(1 - y)`
    // times it meets at the pole (`ln(1 + m y) / (2 m) = target`), and one Newton step on its
    // first-order term in `y` (`C(y0) ~ target - (y0 - 2 target) / (4m)`). With a table, its
    // start for every `y` lane. Each is computed only if a lane needs it.
    let from_horizon = match starts {
        Some(_) => horizon,
        None => tail_cube.lt(splat(0.125)) | m.abs().lt(splat::<S>(0.3) * k2),
    };
    let from_pole = not::<S>(from_horizon);
    let mut v = zero::<S>();
    if !S::all(from_horizon) {
        v = match starts {
            Some(table) => table.start(k2, u, m, total),
            None => {
                let two_target = target + target;
                let two_m_target = m * two_target;
                let y0 = S::select(two_m_target.abs().gt(splat(1e-30)), quotient(exp_m1(two_m_target), m), two_target);
                let x0 = (one - y0).max(splat(1e-6)).sqrt();
                y0 + (y0 - two_target) * m.mul_add(y0, one) * quotient(splat(0.5), m * x0)
            }
        };
    }
    if !S::all(from_pole) {
        let x = exp(splat::<S>(1.0 / 3.0) * ln(tail_cube));
        v = S::select(from_horizon, S::select(horizon, x, one - x * x), v);
    }
    v = v.max(zero()).min(one);
    let (mut low, mut high) = (zero::<S>(), one);
    let mut done = not::<S>(ok);
    let mut evaluations = 0;
    while evaluations < 8 && !S::all(done) {
        evaluations += 1;
        let (residual, step, scale) = if S::all(pole) {
            pole_step(k2, m, v, target)
        } else if S::all(horizon) {
            horizon_step(k2, inverse_k2, v, target)
        } else {
            let (r0, s0, c0) = pole_step(k2, m, v, target);
            let (r1, s1, c1) = horizon_step(k2, inverse_k2, v, target);
            (S::select(horizon, r1, r0), S::select(horizon, s1, s0), S::select(horizon, c1, c0))
        };
        done = done | residual.abs().le(splat::<S>(1e-6) * total);
        if S::all(done) {
            break;
        }
        high = S::select(residual.gt(zero()), v, high);
        low = S::select(residual.lt(zero()), v, low);
        let halley = v - step;
        let inside = halley.gt(low) & halley.lt(high);
        let next = S::select(inside, halley, splat::<S>(0.5) * (low + high));
        let converged = inside & step.abs().le(splat::<S>(1e-2) * scale);
        let at_rounding = (next - v).abs().le(splat::<S>(2.4e-7) * v);
        v = S::select(done, v, next);
        done = done | converged | at_rounding;
    }
    let v = v.max(zero()).min(one);
    let y = S::select(horizon, (one - v) * (one + v), v);
    let x = S::select(horizon, v, (one - v).sqrt());
    (y, x, evaluations)
}

/// `f` (RGB) per point.
pub(crate) struct EvalKernel<'a>(pub(crate) &'a BsdfLanes);

impl Kernel<3> for EvalKernel<'_> {
    const VECTORS: usize = 4;

    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 3] {
        self.0.evaluate::<S, false>(normal, tangent, light, view).f
    }
}

/// `pdf` per point.
pub(crate) struct PdfKernel<'a>(pub(crate) &'a BsdfLanes);

impl Kernel<1> for PdfKernel<'_> {
    const VECTORS: usize = 4;

    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 1] {
        [self.0.evaluate::<S, true>(normal, tangent, light, view).pdf]
    }
}

/// `f` (RGB) and `pdf` per point, from one evaluation.
pub(crate) struct EvalPdfKernel<'a>(pub(crate) &'a BsdfLanes);

impl Kernel<4> for EvalPdfKernel<'_> {
    const VECTORS: usize = 4;

    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 4] {
        let Evaluated { f, pdf, .. } = self.0.evaluate::<S, true>(normal, tangent, light, view);
        [f[0], f[1], f[2], pdf]
    }
}

/// One sample per point: `(light, pdf, weight)` as seven outputs. The batch driver's light
/// slot carries the uniform numbers: `light.x = u1`, `light.y = u2`.
pub(crate) struct SampleKernel<'a>(pub(crate) &'a BsdfLanes);

impl Kernel<7> for SampleKernel<'_> {
    const VECTORS: usize = 4;

    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, uniforms: V3<S>, view: V3<S>) -> [S; 7] {
        let bsdf = self.0;
        let frame = LocalFrame::new(normal, tangent);
        let (e_world, view_ok) = unit(view);
        let e = frame.to_local(e_world);
        let ok = frame.ok & view_ok & e.z.gt(zero());
        let (l, drawn) = bsdf.sample_local(e, uniforms.x, uniforms.y, ok);
        let (light, light_ok) = unit(frame.to_world(l));
        // f and pdf of the stored direction, exactly as the eval and pdf batches compute them
        // (the same frame and eye, made once).
        let value = bsdf.evaluate_in::<S, true>(&frame, e, view_ok, light);
        let scale = quotient(value.cos_light, value.pdf);
        let weight = [value.f[0] * scale, value.f[1] * scale, value.f[2] * scale];
        // Uniform numbers that are not finite fail, as in the reference.
        let success = drawn
            & finite(uniforms.x)
            & finite(uniforms.y)
            & light_ok
            & value.pdf.gt(zero())
            & value.cos_light.gt(zero())
            & finite_non_negative(weight[0])
            & finite_non_negative(weight[1])
            & finite_non_negative(weight[2]);
        [
            S::select(success, light.x, zero()),
            S::select(success, light.y, zero()),
            S::select(success, light.z, zero()),
            S::select(success, value.pdf, zero()),
            S::select(success, weight[0], zero()),
            S::select(success, weight[1], zero()),
            S::select(success, weight[2], zero()),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 16-bit records hold every value of Smith's table to binary16's rounding (2^-11
    /// relative; absolute below its normal range), each corner where the lookup expects it.
    #[test]
    fn smith_records_hold_the_table_to_half_precision() {
        use crate::microfacet::TakagiNdf;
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

    #[test]
    fn the_guide_table_finds_the_bin_of_every_target() {
        for (a, b) in [(40.0, 10.0), (400.0, 10.0), (1.0, 1.0), (2.0, 1.333), (0.5, 3.0)] {
            let table = AzimuthLanes::new(&AzimuthTable::new(a, b, crate::lobe::i_integral));
            assert!(table.guide_steps <= 4, "({a}, {b}): {} steps", table.guide_steps);
            for i in 0..20_000 {
                let t = i as f32 / 20_000.0;
                let want = table.cdf[..BINS].partition_point(|&c| c <= t) - 1;
                let cell = ((t * BINS as f32) as usize).min(BINS - 1);
                let mut bin = table.guide[cell] as usize;
                for _ in 0..table.guide_steps {
                    if table.cdf[(bin + 1).min(BINS - 1)] <= t {
                        bin = (bin + 1).min(BINS - 1);
                    }
                }
                assert_eq!(bin, want, "({a}, {b}) t = {t}");
            }
        }
    }

    /// `C(y)` in `f64` as `G(1) - G(sqrt(1 - y))` (the reference's form, accurate where `C`
    /// is not far below `G(1)`).
    fn partial_from_pole_f64(k2: f64, y: f64) -> f64 {
        crate::lobe::i_integral(k2) - crate::lobe::microfacet_partial(k2, (1.0 - y).sqrt())
    }

    #[test]
    fn the_cdf_from_the_pole_matches_the_f64_reference() {
        let mut worst = (0.0f64, 0.0, 0.0);
        for i in 0..=900 {
            let k2 = 10f64.powf(-3.0 + 9.0 * f64::from(i) / 900.0);
            for y in [1e-6f64, 1e-4, 0.01, 0.2, 0.5, 0.9, 0.999, 1.0] {
                let want = partial_from_pole_f64(k2, y);
                let (got, _, _) = microfacet_partial_from_pole(k2 as f32, (k2 - 1.0) as f32, y as f32);
                let e = (f64::from(got) - want).abs() / want;
                if e > worst.0 {
                    worst = (e, k2, y);
                }
            }
        }
        assert!(worst.0 < 1e-5, "C: worst relative error {worst:?}");
    }

    /// `(y, x)` from the inversion for `u` at `k2`: `x^2 + y = 1`, `y` in `[0, 1]`, and (when
    /// `exact`) the `f64` CDF there within 3e-6 of its target, from whichever of `cos` and
    /// `sin^2` is the more precise.
    fn check_inverse(k2: f32, u: f32, y: f32, x: f32, exact: bool) {
        let (x, y64) = (f64::from(x), f64::from(y));
        assert!((x * x + y64 - 1.0).abs() <= 3e-7, "k^2 {k2}, u {u}: x {x}, y {y}");
        assert!((0.0..=1.0).contains(&y), "k^2 {k2}, u {u}: y {y}");
        let k2 = f64::from(k2);
        let total = crate::lobe::i_integral(k2);
        let (got, want) = if x < 0.5 {
            (crate::lobe::microfacet_partial(k2, x), f64::from(u) * total)
        } else {
            (partial_from_pole_f64(k2, y64), (1.0 - f64::from(u)) * total)
        };
        assert!(!exact || (got - want).abs() <= 3e-6 * total, "k^2 {k2}, u {u}: y {y}, x {x}: {got} vs {want}");
    }

    /// Uniform numbers in `[0, 1)` from a linear congruential generator seeded with `seed`.
    fn uniforms(seed: u64) -> impl FnMut() -> f32 {
        let mut state = seed;
        move || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    /// From the BSDF's start table the inversion is as exact as from the closed forms, and one
    /// evaluation converges nearly every lane (99.9% for the paper's lobe and for the sharpest,
    /// (0.1, 4, 40), whose `k^2` spans 100 to 160 000), where the closed-form starts took two or
    /// three.
    #[test]
    fn the_start_table_makes_one_step_converge() {
        let mut uniform = uniforms(0x2545_f491_4f6c_dd1du64);
        for ((a, b, c), least) in [
            ((1.0, 4.0, 40.0), 0.99),
            ((0.1, 4.0, 40.0), 0.99),
            ((4.0, 4.0, 40.0), 0.99),
            ((1.0, 1.0, 1.0), 0.99),
            ((20.0, 30.0, 40.0), 0.99),
        ] {
            let (a2, b2) = ((c / a) * (c / a), (c / b) * (c / b));
            let table = StartTable::new(a2, b2, Level::Scalar);
            let (mut lanes, mut one_step) = (0u32, 0u32);
            for _ in 0..64 {
                for _ in 0..64 {
                    let (az, u) = (uniform() * std::f32::consts::TAU, uniform());
                    let (cos, sin) = (az.cos(), az.sin());
                    let k2 = a2 * cos * cos + b2 * sin * sin;
                    let (y, x, n) = invert_microfacet_cdf(k2, u, true, Some(&table));
                    check_inverse(k2, u, y, x, true);
                    (lanes, one_step) = (lanes + 1, one_step + u32::from(n == 1));
                }
            }
            let share = f64::from(one_step) / f64::from(lanes);
            assert!(share >= least, "({a},{b},{c}): {share} of the lanes in one step (at least {least})");
        }
    }

    #[test]
    fn the_conditional_inverse_is_exact_to_3e_6_of_the_cdf() {
        // The sample's CDF (in f64) against its target: the old inversion in x, at the f32
        // spacing near x = 1, missed by up to 1e-3 for k^2 = 1.6e5 ((0.1, 4, 40) along u).
        let mut uniform = uniforms(0x9e37_79b9_7f4a_7c15u64);
        // For k^2 in [1e-12, 1e7] (c/a and c/b up to 3000; the paper's regime a <= b <= c is
        // k^2 >= 1) to 3e-6; beyond, where the f64 reference itself cannot resolve the lobe,
        // only in range.
        let (mut steps, mut groups, mut worst_group) = (0u32, 0u32, 0u32);
        for k2 in
            [1e-12f32, 1e-8, 1e-6, 1e-4, 1e-3, 0.0625, 0.5, 1.0, 1.0 + 1e-4, 2.0, 100.0, 1600.0, 1.6e5, 1e7, 1e12, 1e30]
        {
            let within = k2 <= 1e7;
            for group in 0..200 {
                let mut group_steps = 0;
                for lane in 0..16 {
                    let u = match (group, lane) {
                        (0, 0) => 0.0,
                        (0, 1) => 1.0 - f32::EPSILON / 2.0,
                        (0, 2) => 1e-7,
                        _ => uniform(),
                    };
                    let (y, x, n) = invert_microfacet_cdf(k2, u, true, None);
                    group_steps = group_steps.max(n);
                    check_inverse(k2, u, y, x, within);
                }
                if within {
                    steps += group_steps;
                    groups += 1;
                    worst_group = worst_group.max(group_steps);
                }
            }
        }
        // The two starts (pole and horizon) leave about 2.5 evaluations per 16 lanes, at most 4 (when
        // written; Newton in x took about seven).
        let mean = f64::from(steps) / f64::from(groups);
        assert!(mean < 3.0 && worst_group <= 6, "{mean} evaluations per group of 16 lanes, worst {worst_group}");
    }

    #[test]
    fn closed_forms_match_the_f64_reference() {
        let mut worst = (0.0f64, 0.0f64, 0.0);
        for i in 0..=4000 {
            let k2 = 10f64.powf(-3.0 + 9.0 * f64::from(i) / 4000.0);
            for x in [0.01f64, 0.2, 0.7, 0.95, 0.999, 1.0] {
                let want = crate::lobe::microfacet_partial(k2, x);
                let got = f64::from(microfacet_partial(k2 as f32, x as f32));
                let e = (got - want).abs() / want;
                if e > worst.0 {
                    worst = (e, k2, x);
                }
            }
            let want = crate::lobe::j_integral(k2);
            let got = f64::from(j_integral(k2 as f32));
            assert!((got - want).abs() <= 1e-6 * want, "J({k2}) = {got} vs {want}");
        }
        assert!(worst.0 < 1e-5, "G: worst relative error {worst:?}");
    }
}
