//! The inversion of the conditional CDF of `D cos` in `x = cos(theta_h)`, given the azimuth:
//! `G(x) = u G(1)`, `G` of `crate::lobe`'s `microfacet_partial`. In `f64` by safeguarded Newton
//! ([`invert_cdf`], the reference), and in lanes by safeguarded Halley steps in the variable
//! that keeps `f32`'s resolution ([`invert_microfacet_cdf`]) from a per-BSDF table of starts
//! ([`StartTable`]).

use crate::lane_math::{exp, exp_m1, ln, ln_1p, not, quotient, splat};
use crate::lanes::Lanes;
use crate::lobe::lanes::{i_integral, microfacet_partial_with, s_series};
use crate::lobe::microfacet_partial;
use crate::point::zero;
use crate::simd::{Level, Sweep, sweep};
use crate::smith::{pseudo_exp2, pseudo_log2};

/// The `x` in `[0, 1]` with `G(x) = u G(1)`, `G` of [`microfacet_partial`].
pub(crate) fn invert_cdf(k2: f64, u: f64) -> f64 {
    let total = microfacet_partial(k2, 1.0);
    let target = u * total;
    // Start from the closed-form inverse of the neighbouring density x / (k^2 - m x^2).
    let w = (k2 - 1.0) / k2;
    let mut x = if w.abs() < 1e-12 { u.sqrt() } else { (-(u * (-w).ln_1p()).exp_m1() / w).max(0.0).sqrt() };
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..100 {
        let residual = microfacet_partial(k2, x) - target;
        // Converged to 1e-13 of the CDF (Newton gets there in about six steps).
        if residual.abs() <= 1e-13 * total {
            return x;
        }
        if residual > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let x2 = x * x;
        let slope = x2 / (x2 + k2 * (1.0 - x2));
        let mut next = if slope > 0.0 { x - residual / slope } else { 0.5 * (lo + hi) };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        // At the rounding floor of x or of the bracket.
        if (next - x).abs() <= 2e-16 * x || hi - lo <= 2e-16 {
            return next.clamp(0.0, 1.0);
        }
        x = next;
    }
    x.clamp(0.0, 1.0)
}

/// Cells of [`StartTable`] along `log2(k^2)` and along `sqrt(u)`.
const START_ROWS: usize = 32;
const START_COLUMNS: usize = 128;

/// Where the microfacet sampler's Halley steps start ([`invert_microfacet_cdf`]): per BSDF,
/// the solution `y = sin^2(theta_h)` on a grid over `(log2(k^2), sqrt(u))` (rows uniform in
/// `crate::smith`'s pseudo-logarithm, the float's bits, from the lobe's least `k^2` to its
/// greatest), stored as `r = ln(1 + m y) / (2 m I(k))` (close to `1 - u`, smooth in both
/// coordinates) and interpolated bilinearly. The start is then within 1e-2 of its scale nearly everywhere, so
/// that one step converges (the closed-form starts take two or three).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct StartTable {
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
    pub(crate) fn new(a2: f32, b2: f32, level: Level) -> Self {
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

/// `C(y) = G(1) - G(x) = int_x^1 r^2 / (k^2 - m r^2) dr`, `x = sqrt(1 - y)`: the conditional CDF
/// of the microfacet density counted from the pole, without cancellation near it. With
/// `D = k^2 y + x + x^2`, `e = y / D`, `t = k^2 e`, `w = m e t`:
/// `C = e (x + t^2 S(w))`, `1 - w = (k^2 y + x^2) (1 + x)^2 / D^2` (`S` as in [`s_series`]).
/// Returns `C`, `x` and `k^2 y + x^2 = 1 + m y`.
#[inline(always)]
pub(crate) fn microfacet_partial_from_pole<S: Lanes>(k2: S, m: S, y: S) -> (S, S, S) {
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
pub(crate) fn invert_microfacet_cdf<S: Lanes>(k2: S, u: S, ok: S::Mask, starts: Option<&StartTable>) -> (S, S, u32) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_conditional_inverse_is_exact() {
        for k2 in [0.25, 1.0, 4.0, 100.0, 160000.0] {
            for u in [0.0, 1e-6, 0.1, 0.5, 0.9, 0.999999, 1.0] {
                let x = invert_cdf(k2, u);
                let cdf = microfacet_partial(k2, x) / microfacet_partial(k2, 1.0);
                assert!((cdf - u).abs() < 1e-10, "k^2 {k2}, u {u}: x {x}, cdf {cdf}");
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
        // The sample's CDF (in f64) against its target: an inversion in x, at the f32 spacing
        // near x = 1, misses by up to 1e-3 for k^2 = 1.6e5 ((0.1, 4, 40) along u).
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
}
