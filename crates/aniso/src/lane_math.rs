//! Elementary functions over [`Lanes`] for the BSDF's lane form: `ln`, `exp`, `atan2` of
//! non-negative arguments, `floor`. Polynomials after Cephes' single-precision `logf`, `expf`
//! and `atanf` (S. L. Moshier), about 2 ulp in `f32`; written over the lane trait so that every
//! backend runs the same operations. Tested against `f64` below.

use std::f32::consts::{FRAC_PI_2, FRAC_PI_4};

use crate::lanes::Lanes;

/// Evaluates the polynomial with coefficients `c` (highest degree first) at `x` (Horner). A
/// plain loop: iterator adaptors are functions of their own, which would keep the lane
/// operations from inlining into the SIMD entry functions.
#[inline(always)]
pub(crate) fn horner<S: Lanes, const N: usize>(x: S, c: &[f32; N]) -> S {
    let mut acc = S::splat(c[0]);
    let mut i = 1;
    while i < N {
        acc = acc.mul_add(x, S::splat(c[i]));
        i += 1;
    }
    acc
}

/// `floor(x)` for `|x| < 2^31`.
#[inline(always)]
pub(crate) fn floor<S: Lanes>(x: S) -> S {
    let t = x.truncate();
    S::select(t.gt(x), t - S::splat(1.0), t)
}

/// `ln(x)` for finite `x >= f32::MIN_POSITIVE` (other lanes unspecified).
#[inline(always)]
pub(crate) fn ln<S: Lanes>(x: S) -> S {
    const EXPONENT_BITS: u32 = 0x7f80_0000;
    const MANTISSA_BITS: u32 = 0x007f_ffff;
    const HALF_BITS: u32 = 0x3f00_0000;
    // x = m 2^e with m in [0.5, 1): e from the exponent field, m from the mantissa.
    let biased = x.and_bits(EXPONENT_BITS).bits_to_float() * S::splat(1.0 / (1u32 << 23) as f32);
    let mut e = biased - S::splat(126.0);
    // m = mantissa | 0.5: setting the exponent bits of 0.5 is adding 0.5's bits to the mantissa.
    let mut m = x.and_bits(MANTISSA_BITS).bits_subtracted_from(0).bits_subtracted_from(HALF_BITS);
    // Keep m in [sqrt(1/2), sqrt(2)): then ln(m) = ln(1 + f) with |f| < 0.42.
    let small = m.lt(S::splat(std::f32::consts::FRAC_1_SQRT_2));
    e = S::select(small, e - S::splat(1.0), e);
    m = S::select(small, m + m, m) - S::splat(1.0);
    let z = m * m;
    const P: [f32; 9] = [
        7.037_683_6e-2,
        -1.151_461_1e-1,
        1.167_699_9e-1,
        -1.242_014_1e-1,
        1.424_932_3e-1,
        -1.666_805_8e-1,
        2.000_071_4e-1,
        -2.499_999_4e-1,
        0.333_333_3,
    ];
    let y = (horner(m, &P) * m).mul_add(z, S::splat(-0.5) * z);
    // ln 2 split into an exact part and a correction (Cephes' C1, C2).
    e.mul_add(S::splat(0.693_359_4), e.mul_add(S::splat(-2.121_944_4e-4), m + y))
}

/// `exp(x)`, with `x` clamped to `[-87, 88]` (so it never overflows or goes subnormal).
#[inline(always)]
pub(crate) fn exp<S: Lanes>(x: S) -> S {
    let x = x.max(S::splat(-87.0)).min(S::splat(88.0));
    let n = floor(x.mul_add(S::splat(std::f32::consts::LOG2_E), S::splat(0.5)));
    let r = n.neg_mul_add(S::splat(-2.121_944_4e-4), n.neg_mul_add(S::splat(0.693_359_4), x));
    const P: [f32; 6] = [1.987_569_1e-4, 1.398_199_9e-3, 8.333_452e-3, 4.166_579_6e-2, 1.666_666_5e-1, 0.5];
    let y = horner(r, &P).mul_add(r * r, r) + S::splat(1.0);
    // 2^n from its exponent bits, (n + 127) << 23.
    let two_n = ((n + S::splat(127.0)) * S::splat((1u32 << 23) as f32)).float_to_bits();
    y * two_n
}

/// `exp(x) - 1`, accurate near 0 (Taylor to `x^9` where `|x| < 1/2`).
#[inline(always)]
pub(crate) fn exp_m1<S: Lanes>(x: S) -> S {
    const TAYLOR: [f32; 9] =
        [1.0 / 362_880.0, 1.0 / 40_320.0, 1.0 / 5_040.0, 1.0 / 720.0, 1.0 / 120.0, 1.0 / 24.0, 1.0 / 6.0, 0.5, 1.0];
    let near = x.abs().lt(S::splat(0.5));
    S::select(near, horner(x, &TAYLOR) * x, exp(x) - S::splat(1.0))
}

/// `ln(1 + m)`, accurate near 0 (Goldberg's `ln(u) m / (u - 1)` with `u = 1 + m` rounded), for
/// `m > -1`.
#[inline(always)]
pub(crate) fn ln_1p<S: Lanes>(m: S) -> S {
    let u = S::splat(1.0) + m;
    let exact = u - S::splat(1.0);
    S::select(exact.abs().gt(S::splat(0.0)), ln(u) * (m / exact), m)
}

/// `atan(t)` for `t` in `[0, 1]`.
#[inline(always)]
fn atan_unit<S: Lanes>(t: S) -> S {
    // Reduce t > tan(pi/8) by atan(t) = pi/4 + atan((t - 1) / (t + 1)).
    let big = t.gt(S::splat(0.414_213_57));
    let reduced = S::select(big, (t - S::splat(1.0)) / (t + S::splat(1.0)), t);
    let z = reduced * reduced;
    const P: [f32; 4] = [8.053_744_5e-2, -1.387_768_6e-1, 1.997_771_1e-1, -0.333_329_5];
    let y = (horner(z, &P) * z).mul_add(reduced, reduced);
    S::select(big, y + S::splat(FRAC_PI_4), y)
}

/// `atan2(y, x)` for `y, x >= 0`, in `[0, pi/2]`; 0 where both are 0.
#[inline(always)]
pub(crate) fn atan2_positive<S: Lanes>(y: S, x: S) -> S {
    let (low, high) = (y.min(x), y.max(x));
    let angle = atan_unit(S::select(high.gt(S::splat(0.0)), low / high, S::splat(0.0)));
    S::select(y.gt(x), S::splat(FRAC_PI_2) - angle, angle)
}

/// `value` in every lane.
#[inline(always)]
pub(crate) fn splat<S: Lanes>(value: f32) -> S {
    S::splat(value)
}

/// A uniform number clamped into `[0, 1)`: to 0 from below and to the largest `f32` below 1
/// from above, so that `floor(u n) < n` for a table of `n` bins.
#[inline(always)]
pub(crate) fn below_one<S: Lanes>(u: S) -> S {
    const LARGEST_BELOW_ONE: f32 = 1.0 - f32::EPSILON / 2.0;
    u.max(S::splat(0.0)).min(S::splat(LARGEST_BELOW_ONE))
}

/// `-x`.
#[inline(always)]
pub(crate) fn negate<S: Lanes>(x: S) -> S {
    S::splat(0.0) - x
}

/// `a / b` as `a` times [`Lanes::fast_recip`] of `b` (1e-6 relative): a vector division
/// occupies the divider for 10-16 cycles, the estimate and its Newton step three operations.
#[inline(always)]
pub(crate) fn quotient<S: Lanes>(a: S, b: S) -> S {
    a * b.fast_recip()
}

/// The lanes `mask` does not select.
#[inline(always)]
pub(crate) fn not<S: Lanes>(mask: S::Mask) -> S::Mask {
    S::select(mask, S::splat(0.0), S::splat(1.0)).gt(S::splat(0.5))
}

/// Whether the lanes are finite (not NaN, not infinite).
#[inline(always)]
pub(crate) fn finite<S: Lanes>(x: S) -> S::Mask {
    x.ge(S::splat(-f32::MAX)) & x.le(S::splat(f32::MAX))
}

/// Whether the lanes are finite and `>= 0`.
#[inline(always)]
pub(crate) fn finite_non_negative<S: Lanes>(x: S) -> S::Mask {
    x.ge(S::splat(0.0)) & x.le(S::splat(f32::MAX))
}

/// `(cos, sin)` of `2 pi t` for `t` in `[0, 1]`, within 2e-7: the nearest quarter turn, then
/// Taylor series of the rest (at most `pi/4`) to `x^9` and `x^8`.
#[inline(always)]
pub(crate) fn cos_sin_turns<S: Lanes>(t: S) -> (S, S) {
    const SIN: [f32; 5] = [1.0 / 362_880.0, -1.0 / 5_040.0, 1.0 / 120.0, -1.0 / 6.0, 1.0];
    const COS: [f32; 5] = [1.0 / 40_320.0, -1.0 / 720.0, 1.0 / 24.0, -0.5, 1.0];
    let quarters = t * S::splat(4.0);
    let quadrant = floor(quarters + S::splat(0.5));
    let x = (quarters - quadrant) * S::splat(FRAC_PI_2);
    let x2 = x * x;
    let (c, s) = (horner(x2, &COS), horner(x2, &SIN) * x);
    // Quadrant 0 to 4 (4 is a whole turn): rotate (c, s) by that many quarter turns.
    let odd = (quadrant - S::splat(2.0) * floor(quadrant * S::splat(0.5))).gt(S::splat(0.5));
    let (c, s) = (S::select(odd, negate(s), c), S::select(odd, c, s));
    let half = quadrant.gt(S::splat(1.5)) & quadrant.lt(S::splat(3.5));
    (S::select(half, negate(c), c), S::select(half, negate(s), s))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn relative(got: f32, want: f64) -> f64 {
        (f64::from(got) - want).abs() / want.abs().max(1e-30)
    }

    #[test]
    fn ln_matches_f64() {
        let mut worst = 0.0f64;
        let mut x = f32::MIN_POSITIVE;
        while x < 1e38 {
            for t in [1.0f32, 1.1, 1.37, 1.414, 1.415, 1.7, 1.99] {
                let v = x * t;
                let want = f64::from(v).ln();
                let got = ln(v);
                let error = if want.abs() < 1e-3 { (f64::from(got) - want).abs() } else { relative(got, want) };
                worst = worst.max(error);
            }
            x *= 2.0;
        }
        for v in [0.999_999f32, 1.0, 1.000_001, 0.75, 1.25] {
            assert!((f64::from(ln(v)) - f64::from(v).ln()).abs() < 2e-7, "{v}");
        }
        assert!(worst < 3e-7, "ln: worst relative error {worst}");
    }

    #[test]
    fn exp_matches_f64() {
        let mut worst = 0.0f64;
        for i in -8700..=8800 {
            let x = i as f32 * 0.01;
            worst = worst.max(relative(exp(x), f64::from(x).exp()));
        }
        assert!(worst < 3e-7, "exp: worst relative error {worst}");
        assert_eq!(exp(0.0f32), 1.0);
    }

    #[test]
    fn atan2_matches_f64() {
        let mut worst = 0.0f64;
        for i in 0..=2000 {
            let angle = f64::from(i) / 2000.0 * std::f64::consts::FRAC_PI_2;
            for r in [1e-30f64, 1e-3, 1.0, 7.0, 1e30] {
                let (y, x) = ((r * angle.sin()) as f32, (r * angle.cos()) as f32);
                let want = f64::from(y).atan2(f64::from(x));
                worst = worst.max((f64::from(atan2_positive(y, x)) - want).abs());
            }
        }
        assert!(worst < 2e-7, "atan2: worst absolute error {worst}");
        assert_eq!(atan2_positive(0.0f32, 0.0), 0.0);
        assert!((atan2_positive(1.0f32, 0.0) - FRAC_PI_2).abs() < 1e-7);
    }

    #[test]
    fn exp_m1_and_ln_1p_are_accurate_near_zero() {
        let mut worst = 0.0f64;
        for i in -2000..=2000 {
            let x = i as f32 * 1e-3;
            for scale in [1.0f32, 1e-3, 1e-6] {
                let v = x * scale;
                if v != 0.0 {
                    worst = worst.max(relative(exp_m1(v), f64::from(v).exp_m1()));
                    if v > -0.99 {
                        worst = worst.max(relative(ln_1p(v), f64::from(v).ln_1p()));
                    }
                }
            }
        }
        assert!(worst < 5e-7, "worst relative error {worst}");
        assert_eq!((exp_m1(0.0f32), ln_1p(0.0f32)), (0.0, 0.0));
    }

    #[test]
    fn floor_rounds_down() {
        for (x, want) in [(2.5f32, 2.0f32), (-2.5, -3.0), (3.0, 3.0), (-0.0, 0.0), (0.99, 0.0), (-1.0, -1.0)] {
            assert_eq!(floor(x), want, "{x}");
        }
    }

    #[test]
    fn cos_sin_turns_match_f64() {
        let mut worst = 0.0f64;
        for i in 0..=100_000 {
            let t = i as f32 / 100_000.0;
            let (c, s) = cos_sin_turns(t);
            let angle = std::f64::consts::TAU * f64::from(t);
            worst = worst.max((f64::from(c) - angle.cos()).abs()).max((f64::from(s) - angle.sin()).abs());
        }
        assert!(worst < 4e-7, "cos/sin: worst error {worst}");
    }
}
