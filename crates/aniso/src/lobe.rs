//! The mathematics both ellipsoid lobes share once normalized (beyond the paper; see
//! `PAPER.md`, "Towards a BSDF"), in `f64` and in lanes.
//!
//! Eq. 9 and eq. 5 have one shape: for a unit direction at `x = cos(theta)` from the lobe's
//! axis and azimuth `az` from its first tangent axis, the value is
//! `2w x / q`, `q = x^2 + k^2 (1 - x^2)`, `k^2(az) = A^2 cos^2(az) + B^2 sin^2(az)`
//! (`A = c/a, B = c/b, w = c` for eq. 9; `A = r/p, B = r/q, w = r` for eq. 5). With `m = k^2 - 1`:
//! - the microfacet density `D cos` is proportional to `x^2 / q`, whose integral over `x` is
//!   `I(k) = int_0^1 x^2 / (k^2 - m x^2) dx` ([`i_integral`]);
//! - Ohira's lobe is proportional to `x / q`, with `J(k) = ln(k) / (k^2 - 1)` ([`j_integral`]).
//!
//! The azimuth is sampled through the stretch `tan(psi) = (B/A) tan(az)`, under which the
//! density `1/k^2` is uniform (`d az / d psi = k^2 / (A B)`), so that what is left to tabulate,
//! `k^2 I(k)` or `k^2 J(k)`, varies slowly: [`AzimuthTable`]. The lane forms of the same
//! functions stand beside them in [`lanes`].

use std::f64::consts::{FRAC_PI_2, PI};

/// Gauss-Legendre nodes and weights on `[-1, 1]`, `n` of them (Newton on the Legendre
/// polynomial, Golub-Welsch not needed at these sizes).
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut derivative = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for j in 2..=n {
                    let p2 = ((2 * j - 1) as f64 * x * p1 - (j - 1) as f64 * p0) / j as f64;
                    (p0, p1) = (p1, p2);
                }
                derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / derivative;
                x -= step;
                if step.abs() < 1e-15 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * derivative * derivative))
        })
        .collect()
}

/// `S(w) = sum_n w^n / (2n + 3) = (atanh(sqrt w) - sqrt w) / w^(3/2)` (its analytic
/// continuation `(sqrt(-w) - atan(sqrt(-w))) / (-w)^(3/2)` for `w < 0`), for `w < 1`, with
/// `one_minus_w = 1 - w` passed in exactly.
pub(crate) fn s_series(w: f64, one_minus_w: f64) -> f64 {
    if w.abs() < 1e-3 {
        1.0 / 3.0 + w * (1.0 / 5.0 + w * (1.0 / 7.0 + w * (1.0 / 9.0 + w / 11.0)))
    } else if w > 0.0 {
        let r = w.sqrt();
        // atanh(r) = ln((1 + r)^2 / (1 - w)) / 2, exact for r near 1.
        let atanh = (1.0 + r).ln() - 0.5 * one_minus_w.ln();
        (atanh - r) / (w * r)
    } else {
        let r = (-w).sqrt();
        (r - r.atan()) / (-w * r)
    }
}

/// `G(x) = int_0^x t^2 / (k^2 - m t^2) dt = (x^3 / k^2) S(m x^2 / k^2)`, `m = k^2 - 1`.
pub(crate) fn microfacet_partial(k2: f64, x: f64) -> f64 {
    let x2 = x * x;
    let q = x2 + k2 * (1.0 - x2);
    x2 * x / k2 * s_series((k2 - 1.0) * x2 / k2, q / k2)
}

/// `I(k) = int_0^1 x^2 / (k^2 - m x^2) dx`: `-1/m + k/m^(3/2) atanh(sqrt(m)/k)` for `m > 0`,
/// the `atan` form for `m < 0`, `1/3` at `m = 0`.
pub(crate) fn i_integral(k2: f64) -> f64 {
    microfacet_partial(k2, 1.0)
}

/// `J(k) = int_0^1 x / (k^2 - m x^2) dx = ln(k) / (k^2 - 1)`, `1/2` at `k = 1`.
pub(crate) fn j_integral(k2: f64) -> f64 {
    let m = k2 - 1.0;
    if m.abs() < 1e-9 { 0.5 * (1.0 - 0.5 * m) } else { 0.5 * m.ln_1p() / m }
}

/// The lobe's `k^2(az)` from the squares of the direction's two tangent components.
#[inline]
pub(crate) fn k_squared(a2: f64, b2: f64, along: f64, across: f64) -> f64 {
    let s2 = along * along + across * across;
    if s2 > 0.0 { (a2 * along * along + b2 * across * across) / s2 } else { a2.min(b2) }
}

/// A piecewise-constant distribution of the azimuth in the stretched angle `psi`, over one
/// quadrant (the lobes are symmetric in all four), and the exact density it samples.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AzimuthTable {
    a: f64,
    b: f64,
    /// Cumulative mass at the start of each bin, and after the last; `cdf[BINS] = total`.
    cdf: Vec<f64>,
}

/// Bins of the azimuth table over a quadrant of `psi`.
pub(crate) const BINS: usize = 256;

impl AzimuthTable {
    /// The table for a lobe with stretch `A`, `B` and azimuthal marginal `marginal(k^2)`
    /// (`I` or `J`): bin masses of `k^2 marginal(k^2)` over `psi`, each by 4-point
    /// Gauss-Legendre (the integrand is smooth in `psi`).
    pub(crate) fn new(a: f64, b: f64, marginal: impl Fn(f64) -> f64) -> Self {
        let nodes = gauss_legendre(4);
        let width = FRAC_PI_2 / BINS as f64;
        let mut cdf = Vec::with_capacity(BINS + 1);
        let mut total = 0.0;
        cdf.push(0.0);
        for i in 0..BINS {
            let mass: f64 = nodes
                .iter()
                .map(|&(t, weight)| {
                    let psi = width * (i as f64 + 0.5 + 0.5 * t);
                    let az = (a * psi.sin()).atan2(b * psi.cos());
                    let k2 = k_squared(a * a, b * b, az.cos(), az.sin());
                    0.5 * width * weight * k2 * marginal(k2)
                })
                .sum();
            total += mass;
            cdf.push(total);
        }
        Self { a, b, cdf }
    }

    /// The stretch `(A, B)`.
    pub(crate) fn stretch(&self) -> (f64, f64) {
        (self.a, self.b)
    }

    /// The cumulative bin masses, `BINS + 1` of them, from 0.
    pub(crate) fn cdf(&self) -> &[f64] {
        &self.cdf
    }

    /// `int_0^{2 pi} marginal(k^2(az)) d az` (= `4 total / (A B)`).
    pub(crate) fn full_turn_integral(&self) -> f64 {
        4.0 * self.cdf[BINS] / (self.a * self.b)
    }

    /// An azimuth for uniform `u` in `[0, 1)`, as `(cos, sin)` of it: the quadrant from the
    /// first two bits' worth of `u`, then the bin and a uniform `psi` inside it.
    pub(crate) fn sample(&self, u: f64) -> (f64, f64) {
        let scaled = (u.clamp(0.0, 1.0) * 4.0).min(4.0 - 1e-12);
        let quadrant = scaled as usize;
        let (cos, sin) = self.sample_in_quadrant(scaled - quadrant as f64);
        match quadrant {
            0 => (cos, sin),
            1 => (-cos, sin),
            2 => (-cos, -sin),
            _ => (cos, -sin),
        }
    }

    /// The azimuth in the first quadrant whose share of the quadrant's mass is `fraction`
    /// (in `[0, 1]`), as `(cos, sin)`.
    pub(crate) fn sample_in_quadrant(&self, fraction: f64) -> (f64, f64) {
        let target = fraction.clamp(0.0, 1.0) * self.cdf[BINS];
        let bin = self.cdf.partition_point(|&c| c <= target).clamp(1, BINS) - 1;
        let mass = self.cdf[bin + 1] - self.cdf[bin];
        let within = if mass > 0.0 { ((target - self.cdf[bin]) / mass).clamp(0.0, 1.0) } else { 0.5 };
        let psi = FRAC_PI_2 / BINS as f64 * (bin as f64 + within);
        let az = (self.a * psi.sin()).atan2(self.b * psi.cos());
        let (sin, cos) = az.sin_cos();
        (cos, sin)
    }

    /// The inverse of [`Self::sample_in_quadrant`] for a direction with tangent components
    /// `along`, `across` (their signs ignored): its azimuth's share of the quadrant's mass.
    pub(crate) fn fraction(&self, along: f64, across: f64) -> f64 {
        let psi = (self.b * across.abs()).atan2(self.a * along.abs());
        let width = FRAC_PI_2 / BINS as f64;
        let scaled = psi / width;
        let bin = (scaled as usize).min(BINS - 1);
        let within = (scaled - bin as f64).clamp(0.0, 1.0);
        let mass = self.cdf[bin + 1] - self.cdf[bin];
        ((self.cdf[bin] + within * mass) / self.cdf[BINS]).clamp(0.0, 1.0)
    }

    /// The density per radian with which [`Self::sample`] draws the azimuth of a direction
    /// whose tangent components are `along`, `across`, and that direction's `k^2`.
    pub(crate) fn density(&self, along: f64, across: f64, k2: f64) -> f64 {
        let psi = (self.b * across.abs()).atan2(self.a * along.abs());
        let width = FRAC_PI_2 / BINS as f64;
        let bin = ((psi / width) as usize).min(BINS - 1);
        let mass = self.cdf[bin + 1] - self.cdf[bin];
        0.25 * mass / (self.cdf[BINS] * width) * self.a * self.b / k2
    }
}

/// The same functions in `f32` lanes, for the BSDFs' lane forms: closed forms through
/// `crate::lane_math`'s `ln`, `exp` and `atan`, and the azimuth table normalized to 1.
pub(crate) mod lanes {
    use std::f64::consts::FRAC_PI_2;

    use super::{AzimuthTable, BINS};
    use crate::lane_math::{atan2_positive, below_one, floor, horner, ln, ln_1p, negate, quotient, splat};
    use crate::lanes::Lanes;
    use crate::point::zero;

    /// The azimuth table of `crate::lobe` in `f32`: the CDF normalized to 1, each bin's mass, its
    /// density factor (`mass A B / (4 width)`: the density per radian of azimuth is that over
    /// `k^2`) and the cosine and sine of the stretched angle where it starts.
    #[derive(Debug, Clone, PartialEq)]
    pub(crate) struct AzimuthLanes {
        a: f32,
        b: f32,
        /// `A^2`, `B^2` of the lobe's `k^2`.
        a2: f32,
        b2: f32,
        pub(super) cdf: Vec<f32>,
        /// Per bin, side by side for one 64-bit gather each: `(cdf, mass)` and the `(cos, sin)` of
        /// the bin's starting angle.
        start_mass: Vec<f32>,
        start_trig: Vec<f32>,
        density: Vec<f32>,
        /// A guide table: `guide[j]` is the last bin starting at or below `j / BINS`, so the bin
        /// of any `t` lies at most `guide_steps` bins after `guide[floor(t BINS)]`.
        pub(super) guide: Vec<f32>,
        pub(super) guide_steps: usize,
    }

    const BIN_WIDTH: f64 = FRAC_PI_2 / BINS as f64;

    impl AzimuthLanes {
        pub(crate) fn new(table: &AzimuthTable) -> Self {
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
                a2: (a * a) as f32,
                b2: (b * b) as f32,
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
        pub(crate) fn sample<S: Lanes>(&self, u: S) -> (S, S) {
            let scaled = below_one(u) * splat(4.0);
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
            let within =
                S::select(mass.gt(zero()), quotient(target - start, mass).max(zero()).min(splat(1.0)), splat(0.5));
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
        pub(crate) fn density<S: Lanes>(&self, along: S, across: S, k2: S) -> S {
            let psi = atan2_positive(splat::<S>(self.b) * across.abs(), splat::<S>(self.a) * along.abs());
            let bin = floor(psi * splat((1.0 / BIN_WIDTH) as f32)).min(splat((BINS - 1) as f32));
            quotient(S::gather(&self.density, bin), k2)
        }

        /// [`Self::density`] and the azimuth's share of its quadrant's mass (the inverse of the
        /// bin and `psi` [`Self::sample`] draws), from one angle.
        #[inline(always)]
        pub(crate) fn density_and_fraction<S: Lanes>(&self, along: S, across: S, k2: S) -> (S, S) {
            let psi = atan2_positive(splat::<S>(self.b) * across.abs(), splat::<S>(self.a) * along.abs());
            let scaled = psi * splat((1.0 / BIN_WIDTH) as f32);
            let bin = floor(scaled).min(splat((BINS - 1) as f32));
            let (start, mass) = S::gather_pair(&self.start_mass, bin + bin);
            let within = (scaled - bin).max(zero()).min(splat(1.0));
            (quotient(S::gather(&self.density, bin), k2), within.mul_add(mass, start).min(splat(1.0)))
        }

        /// An azimuth drawn with `u` ([`Self::sample`]) and the lobe's `k^2` there.
        #[inline(always)]
        pub(crate) fn sample_with_k2<S: Lanes>(&self, u: S) -> (S, S, S) {
            let (cos, sin) = self.sample(u);
            (cos, sin, splat::<S>(self.a2) * cos * cos + splat::<S>(self.b2) * sin * sin)
        }

        /// The lobe's `k^2` of a direction with tangent components `along`, `across`.
        #[inline(always)]
        pub(crate) fn k_squared<S: Lanes>(&self, along: S, across: S) -> S {
            k_squared(self.a2, self.b2, along, across)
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
    pub(crate) fn microfacet_partial<S: Lanes>(k2: S, x: S) -> S {
        microfacet_partial_with(k2, k2.fast_recip(), x)
    }

    /// `I(k) = G(1)`, the azimuthal marginal of the microfacet density.
    #[inline(always)]
    pub(crate) fn i_integral<S: Lanes>(k2: S, inverse_k2: S) -> S {
        microfacet_partial_with(k2, inverse_k2, splat(1.0))
    }

    /// [`microfacet_partial`] with `1 / k^2` given.
    #[inline(always)]
    pub(crate) fn microfacet_partial_with<S: Lanes>(k2: S, inverse_k2: S, x: S) -> S {
        let x2 = x * x;
        let q = x2 + k2 * (splat::<S>(1.0) - x2);
        x2 * x * inverse_k2 * s_series((k2 - splat(1.0)) * x2 * inverse_k2, q * inverse_k2)
    }

    /// `ln(k^2)` given `k^2` and `m = k^2 - 1`, accurate both near `k^2 = 1` and far from it.
    #[inline(always)]
    pub(crate) fn ln_k2<S: Lanes>(k2: S, m: S) -> S {
        S::select(m.abs().lt(splat(0.5)), ln_1p(m), ln(k2))
    }

    /// `J(k) = ln(k^2) / (2 (k^2 - 1))`, `1/2` at `k = 1`.
    #[inline(always)]
    pub(crate) fn j_integral<S: Lanes>(k2: S) -> S {
        let m = k2 - splat(1.0);
        splat::<S>(0.5) * S::select(m.abs().gt(zero()), quotient(ln_k2(k2, m), m), splat(1.0))
    }

    /// `k^2` of a direction from its tangent components (`min(A^2, B^2)` along the axis).
    #[inline(always)]
    pub(crate) fn k_squared<S: Lanes>(a2: f32, b2: f32, along: S, across: S) -> S {
        let s2 = along * along + across * across;
        let value = quotient((splat::<S>(a2) * along).mul_add(along, splat::<S>(b2) * across * across), s2);
        S::select(s2.gt(zero()), value, splat(a2.min(b2)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `int_0^1 f` by composite Simpson with `n` (even) panels, for the closed forms.
    fn simpson(n: usize, f: impl Fn(f64) -> f64) -> f64 {
        let h = 1.0 / n as f64;
        (0..=n)
            .map(|i| {
                f(i as f64 * h)
                    * if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    }
            })
            .sum::<f64>()
            * h
            / 3.0
    }

    #[test]
    fn closed_forms_match_quadrature() {
        for k2 in [0.04, 0.5, 0.999_9, 1.0, 1.000_1, 2.0, 16.0, 100.0, 1600.0] {
            let m = k2 - 1.0;
            let i = simpson(200_000, |x| x * x / (k2 - m * x * x));
            let j = simpson(200_000, |x| x / (k2 - m * x * x));
            assert!((i_integral(k2) - i).abs() <= 1e-8 * i, "I({k2}) = {} vs {i}", i_integral(k2));
            assert!((j_integral(k2) - j).abs() <= 1e-8 * j, "J({k2}) = {} vs {j}", j_integral(k2));
            // The textbook closed forms (PAPER.md), where they are well conditioned.
            let k = k2.sqrt();
            let textbook = if m > 0.1 {
                Some(-1.0 / m + k / m.powf(1.5) * (m.sqrt() / k).atanh())
            } else if m < -0.1 {
                Some(1.0 / -m - k / (-m).powf(1.5) * ((-m).sqrt() / k).atan())
            } else {
                None
            };
            if let Some(textbook) = textbook {
                assert!((i_integral(k2) - textbook).abs() <= 1e-12 * textbook, "I({k2}) vs textbook {textbook}");
            }
            assert!((j_integral(k2) - if m == 0.0 { 0.5 } else { k.ln() / m }).abs() <= 1e-12);
            for x in [0.01, 0.3, 0.9, 0.999] {
                let n = 200_000;
                let partial = simpson(n, |t| x * (x * t) * (x * t) / (k2 - m * (x * t) * (x * t)));
                assert!(
                    (microfacet_partial(k2, x) - partial).abs() <= 1e-8 * partial,
                    "G({k2}, {x}) = {} vs {partial}",
                    microfacet_partial(k2, x)
                );
            }
        }
        assert!((i_integral(1.0) - 1.0 / 3.0).abs() < 1e-15 && (j_integral(1.0) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [4, 16, 33] {
            let nodes = gauss_legendre(n);
            let weights: f64 = nodes.iter().map(|&(_, w)| w).sum();
            assert!((weights - 2.0).abs() < 1e-13);
            let degree = 2 * n - 2;
            let integral: f64 = nodes.iter().map(|&(x, w)| w * x.powi(degree as i32)).sum();
            assert!((integral - 2.0 / (degree + 1) as f64).abs() < 1e-12, "{n}: {integral}");
        }
    }

    #[test]
    fn the_azimuth_density_integrates_to_one_and_matches_sampling() {
        let table = AzimuthTable::new(400.0, 10.0, i_integral);
        // The density is piecewise constant in psi: a midpoint rule with points inside the
        // bins integrates it exactly (up to rounding). In az, d az = k^2 / (A B) d psi.
        let steps = 4 * BINS;
        let total: f64 = (0..4 * steps)
            .map(|i| {
                let psi = 2.0 * PI * (i as f64 + 0.5) / (4 * steps) as f64;
                let az = (400.0 * psi.sin()).atan2(10.0 * psi.cos());
                let (sin, cos) = az.sin_cos();
                let k2 = k_squared(160000.0, 100.0, cos, sin);
                table.density(cos, sin, k2) * k2 / 4000.0 * 2.0 * PI / (4 * steps) as f64
            })
            .sum();
        assert!((total - 1.0).abs() < 1e-9, "{total}");
        // The sampled azimuth's quadrant and fold: every quadrant is reached.
        let quadrants: Vec<(bool, bool)> =
            [0.1, 0.3, 0.6, 0.9].iter().map(|&u| table.sample(u)).map(|(c, s)| (c > 0.0, s > 0.0)).collect();
        assert_eq!(quadrants, vec![(true, true), (false, true), (false, false), (true, false)]);
    }

    #[test]
    fn the_guide_table_finds_the_bin_of_every_target() {
        for (a, b) in [(40.0, 10.0), (400.0, 10.0), (1.0, 1.0), (2.0, 1.333), (0.5, 3.0)] {
            let table = lanes::AzimuthLanes::new(&AzimuthTable::new(a, b, i_integral));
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

    #[test]
    fn lane_closed_forms_match_the_f64_forms() {
        let mut worst = (0.0f64, 0.0f64, 0.0);
        for i in 0..=4000 {
            let k2 = 10f64.powf(-3.0 + 9.0 * f64::from(i) / 4000.0);
            for x in [0.01f64, 0.2, 0.7, 0.95, 0.999, 1.0] {
                let want = microfacet_partial(k2, x);
                let got = f64::from(lanes::microfacet_partial(k2 as f32, x as f32));
                let e = (got - want).abs() / want;
                if e > worst.0 {
                    worst = (e, k2, x);
                }
            }
            let want = j_integral(k2);
            let got = f64::from(lanes::j_integral(k2 as f32));
            assert!((got - want).abs() <= 1e-6 * want, "J({k2}) = {got} vs {want}");
        }
        assert!(worst.0 < 1e-5, "G: worst relative error {worst:?}");
    }
}
