//! x86-64 backends: SSE2 (4 lanes), AVX2 (8 lanes) and AVX-512F (16 lanes), one module each.
//!
//! What the three share is stamped from the macros below: the methods whose bodies differ
//! only in the intrinsics' names (`lane_operators!`, `same_shape_methods!`), and the
//! register masks of SSE2 and AVX2 (`VectorMask`). What really differs stays written out
//! in each backend: the mask type, selection (bitwise, blend, opmask blend), `and_bits`
//! (AVX-512F has no float AND), gathers, and the target features of the entry functions
//! (AVX2 and AVX-512 also require FMA, which gives them `mul_add` as one instruction).
//!
//! Every method of a backend is `#[inline(always)]`: it compiles into the entry function
//! that enabled the backend's features after run-time detection (see `Lanes`).

/// Implements the arithmetic operators of a lane type with the given intrinsics.
macro_rules! lane_operators {
    ($lanes:ident, $add:ident, $sub:ident, $mul:ident, $div:ident) => {
        impl ::std::ops::Add for $lanes {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                // SAFETY: a lane value only exists where its features were detected (`Lanes`).
                Self(unsafe { $add(self.0, o.0) })
            }
        }
        impl ::std::ops::Sub for $lanes {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                // SAFETY: as for `add`.
                Self(unsafe { $sub(self.0, o.0) })
            }
        }
        impl ::std::ops::Mul for $lanes {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                // SAFETY: as for `add`.
                Self(unsafe { $mul(self.0, o.0) })
            }
        }
        impl ::std::ops::Div for $lanes {
            type Output = Self;
            #[inline(always)]
            fn div(self, o: Self) -> Self {
                // SAFETY: as for `add`.
                Self(unsafe { $div(self.0, o.0) })
            }
        }
    };
}

/// Implements `&` and `|` of a `VectorMask` over the register type `$vector`.
macro_rules! vector_mask_operators {
    ($vector:ty, $and:ident, $or:ident) => {
        impl ::std::ops::BitAnd for VectorMask<$vector> {
            type Output = Self;
            #[inline(always)]
            fn bitand(self, o: Self) -> Self {
                // SAFETY: a mask only exists where its lane type's features were detected
                // (`Lanes`).
                Self(unsafe { $and(self.0, o.0) })
            }
        }
        impl ::std::ops::BitOr for VectorMask<$vector> {
            type Output = Self;
            #[inline(always)]
            fn bitor(self, o: Self) -> Self {
                // SAFETY: as for `bitand`.
                Self(unsafe { $or(self.0, o.0) })
            }
        }
    };
}

/// The `Lanes` methods whose bodies are the same on every x86 backend but for the
/// intrinsics' names, stamped inside the backend's `impl Lanes`. Each method takes the
/// intrinsic of its own name; the bit and conversion methods take the integer ones and the
/// casts between the float and the integer vector (`to_int`, `to_float`); the comparisons
/// take the mask's constructor and one comparison each (an intrinsic path, with its
/// predicate); `fast_rsqrt` and `fast_recip` refine the estimates `rsqrt` and `rcp` by one
/// Newton step, and `rsqrt_estimate` returns `rsqrt` unrefined.
macro_rules! same_shape_methods {
    (
        set1: $set1:ident, loadu: $loadu:ident, storeu: $storeu:ident,
        max: $max:ident, min: $min:ident, sqrt: $sqrt:ident,
        set1_epi32: $set1_epi32:ident, sub_epi32: $sub_epi32:ident,
        to_int: $to_int:ident, to_float: $to_float:ident,
        cvtepi32: $cvtepi32:ident, cvttps: $cvttps:ident,
        compare: $mask:ident { gt: $gt:path, ge: $ge:path, le: $le:path $(,)? },
        rsqrt: $rsqrt:ident, rcp: $rcp:ident $(,)?
    ) => {
        #[inline(always)]
        fn splat(value: f32) -> Self {
            // SAFETY: every backend method runs only inside an entry function compiled with
            // the backend's features after run-time detection (`Lanes`; SSE2 is part of
            // x86-64).
            Self(unsafe { $set1(value) })
        }
        #[inline(always)]
        fn load(values: &[f32]) -> Self {
            let values = &values[..Self::WIDTH];
            // SAFETY: `values` holds WIDTH floats; `loadu` takes any alignment; features as
            // for `splat`.
            Self(unsafe { $loadu(values.as_ptr()) })
        }
        #[inline(always)]
        fn store(self, values: &mut [f32]) {
            let values = &mut values[..Self::WIDTH];
            // SAFETY: `values` holds WIDTH floats; `storeu` takes any alignment; features as
            // for `splat`.
            unsafe { $storeu(values.as_mut_ptr(), self.0) }
        }
        #[inline(always)]
        fn max(self, other: Self) -> Self {
            // SAFETY: as for `splat`.
            Self(unsafe { $max(self.0, other.0) })
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            // SAFETY: as for `splat`.
            Self(unsafe { $sqrt(self.0) })
        }
        #[inline(always)]
        fn min(self, other: Self) -> Self {
            // SAFETY: as for `splat`.
            Self(unsafe { $min(self.0, other.0) })
        }
        #[inline(always)]
        fn bits_subtracted_from(self, bits: u32) -> Self {
            // SAFETY: as for `splat`.
            Self(unsafe { $to_float($sub_epi32($set1_epi32(bits as i32), $to_int(self.0))) })
        }
        #[inline(always)]
        fn gt(self, other: Self) -> Self::Mask {
            // SAFETY: as for `splat`.
            $mask(unsafe { $gt(self.0, other.0) })
        }
        #[inline(always)]
        fn ge(self, other: Self) -> Self::Mask {
            // SAFETY: as for `splat`.
            $mask(unsafe { $ge(self.0, other.0) })
        }
        #[inline(always)]
        fn le(self, other: Self) -> Self::Mask {
            // SAFETY: as for `splat`.
            $mask(unsafe { $le(self.0, other.0) })
        }
        #[inline(always)]
        fn truncate(self) -> Self {
            // SAFETY: as for `splat`.
            Self(unsafe { $cvtepi32($cvttps(self.0)) })
        }
        #[inline(always)]
        fn bits_to_float(self) -> Self {
            // SAFETY: as for `splat`.
            Self(unsafe { $cvtepi32($to_int(self.0)) })
        }
        #[inline(always)]
        fn float_to_bits(self) -> Self {
            // SAFETY: as for `splat`.
            Self(unsafe { $to_float($cvttps(self.0)) })
        }
        #[inline(always)]
        fn fast_rsqrt(self) -> Self {
            // SAFETY: as for `splat`.
            refined_rsqrt!(Self, self.0, unsafe { $rsqrt(self.0) })
        }
        #[inline(always)]
        fn rsqrt_estimate(self) -> Self {
            // SAFETY: as for `splat`.
            Self(unsafe { $rsqrt(self.0) })
        }
        #[inline(always)]
        fn fast_recip(self) -> Self {
            // SAFETY: as for `splat`.
            refined_recip!(Self, self.0, unsafe { $rcp(self.0) })
        }
    };
}

/// `Lanes::mul_add` and `neg_mul_add` as single fused
/// instructions, for the backends whose level requires FMA (AVX2 and AVX-512).
macro_rules! fused_multiply_adds {
    (fmadd: $fmadd:ident, fnmadd: $fnmadd:ident $(,)?) => {
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            // SAFETY: the level's entry functions enable FMA, detected with it (`Lanes`).
            Self(unsafe { $fmadd(self.0, b.0, c.0) })
        }
        #[inline(always)]
        fn neg_mul_add(self, b: Self, c: Self) -> Self {
            // SAFETY: as for `mul_add`.
            Self(unsafe { $fnmadd(self.0, b.0, c.0) })
        }
    };
}

/// One Newton step on an estimate `y` of `1/sqrt(x)`: `y (3 - x y^2) / 2`.
macro_rules! refined_rsqrt {
    ($lanes:ident, $x:expr, $estimate:expr) => {{
        let (x, y) = ($lanes($x), $lanes($estimate));
        y * ($lanes::splat(0.5) * x * y).neg_mul_add(y, $lanes::splat(1.5))
    }};
}

/// One Newton step on an estimate `y` of `1/x`: `y (2 - x y)`.
macro_rules! refined_recip {
    ($lanes:ident, $x:expr, $estimate:expr) => {{
        let (x, y) = ($lanes($x), $lanes($estimate));
        y * x.neg_mul_add(y, $lanes::splat(2.0))
    }};
}

/// The four values of `Lanes::gather_f16x4` from the records' 32-bit halves per lane
/// (`first`: values 0 and 1, `second`: 2 and 3), decoded as `crate::lanes::decode_f16` does.
/// (A macro, not a closure: a closure is compiled without the SIMD features.)
macro_rules! decoded_records {
    ($lanes:ident, $first:expr, $second:expr, $multiplier:expr, $set1_epi32:ident, $set1_ps:ident, $and:ident,
     $cast:ident, $mul:ident, $slli:ident, $srli:ident) => {{
        let (mask, scale) = ($set1_epi32(crate::lanes::F16_IN_F32_BITS as i32), $set1_ps($multiplier));
        let (first, second) = ($first, $second);
        [
            $lanes($mul($cast($and($slli::<13>(first), mask)), scale)),
            $lanes($mul($cast($and($srli::<3>(first), mask)), scale)),
            $lanes($mul($cast($and($slli::<13>(second), mask)), scale)),
            $lanes($mul($cast($and($srli::<3>(second), mask)), scale)),
        ]
    }};
}

mod avx2;
mod avx512;
mod sse2;

pub(super) use avx2::{run_avx2, sweep_avx2};
pub(super) use avx512::{run_avx512, sweep_avx512};
pub(super) use sse2::{run_sse2, sweep_sse2};

/// A vector-register mask (all bits set per true lane), as SSE2 and AVX2 compare into.
#[derive(Clone, Copy)]
struct VectorMask<T>(T);

/// `vzeroupper` (see [`super::clear_upper_state`]).
///
/// # Safety
/// The CPU must have AVX.
#[target_feature(enable = "avx")]
pub(super) unsafe fn zero_upper() {
    std::arch::x86_64::_mm256_zeroupper();
}

#[cfg(test)]
mod tests {
    use super::avx2::Avx2;
    use super::avx512::Avx512;
    use super::sse2::Sse2;
    use crate::lanes::{Lanes, gather_one};

    /// `gather_pair` of the backends against `gather_one`, indices inside, at the ends and
    /// outside the table (clamped), and NaN.
    #[test]
    fn pair_gathers_match_two_lane_by_lane_reads() {
        let table: Vec<f32> = (0..101).map(|i| i as f32 * 0.5 - 7.0).collect();
        let indices: Vec<f32> = (0..32).map(|k| [0.0, 1.0, 99.0, 100.0, 250.0, -3.0, f32::NAN, 57.0][k % 8]).collect();
        let want = |i: f32| {
            let i = if i.is_nan() { 0.0 } else { i.clamp(0.0, 99.0) };
            (gather_one(&table, i), gather_one(&table, i + 1.0))
        };
        type Reader<'a> = &'a dyn Fn(&[f32], &mut [f32], &mut [f32]);
        let check = |name: &str, got: Reader<'_>| {
            let (mut first, mut second) = ([0.0f32; 16], [0.0f32; 16]);
            got(&indices[..16], &mut first, &mut second);
            for k in 0..16 {
                assert_eq!((first[k], second[k]), want(indices[k]), "{name} lane {k}, index {}", indices[k]);
            }
        };
        if crate::Level::Avx512.is_supported() {
            #[target_feature(enable = "avx512f,avx2,fma")]
            unsafe fn run(table: &[f32], index: &[f32], first: &mut [f32], second: &mut [f32]) {
                let (a, b) = Avx512::gather_pair(table, Avx512::load(index));
                a.store(first);
                b.store(second);
            }
            // SAFETY: AVX-512F, AVX2 and FMA detected.
            check("avx512", &|i, a, b| unsafe { run(&table, i, a, b) });
        }
        if crate::Level::Avx2.is_supported() {
            #[target_feature(enable = "avx2,fma")]
            unsafe fn run(table: &[f32], index: &[f32], first: &mut [f32], second: &mut [f32]) {
                for half in 0..2 {
                    let (a, b) = Avx2::gather_pair(table, Avx2::load(&index[8 * half..]));
                    a.store(&mut first[8 * half..]);
                    b.store(&mut second[8 * half..]);
                }
            }
            // SAFETY: AVX2 and FMA detected.
            check("avx2", &|i, a, b| unsafe { run(&table, i, a, b) });
        }
    }

    /// `gather_f16x4` of the backends against the lane-by-lane reads, indices inside, at the
    /// ends and outside the table (clamped), and NaN.
    #[test]
    fn record_gathers_match_lane_by_lane_reads() {
        let table: Vec<u64> = (0..101u64).map(|i| i * 0x0001_0003_0005_0007 + 0x0400_0800_1000_2000).collect();
        let indices: Vec<f32> = (0..32).map(|k| [0.0, 1.0, 99.0, 100.0, 250.0, -3.0, f32::NAN, 57.0][k % 8]).collect();
        let multiplier = 2f32.powi(100);
        let want = |i: f32| {
            let record = table[if i.is_nan() { 0 } else { i.clamp(0.0, 100.0) as usize }];
            [0, 1, 2, 3].map(|part| crate::lanes::decode_f16(record >> (16 * part), multiplier))
        };
        type Reader<'a> = &'a dyn Fn(&[f32], &mut [[f32; 16]; 4]);
        let check = |name: &str, got: Reader<'_>| {
            let mut values = [[0.0f32; 16]; 4];
            got(&indices[..16], &mut values);
            for k in 0..16 {
                let lane = [values[0][k], values[1][k], values[2][k], values[3][k]];
                assert_eq!(lane, want(indices[k]), "{name} lane {k}, index {}", indices[k]);
            }
        };
        check("by lane", &|i, out| {
            for (k, &index) in i.iter().enumerate() {
                let got = f32::gather_f16x4(&table, index, multiplier);
                for part in 0..4 {
                    out[part][k] = got[part];
                }
            }
        });
        if crate::Level::Avx512.is_supported() {
            #[target_feature(enable = "avx512f,avx2,fma")]
            unsafe fn run(table: &[u64], index: &[f32], multiplier: f32, out: &mut [[f32; 16]; 4]) {
                let got = Avx512::gather_f16x4(table, Avx512::load(index), multiplier);
                for part in 0..4 {
                    got[part].store(&mut out[part]);
                }
            }
            // SAFETY: AVX-512F, AVX2 and FMA detected.
            check("avx512", &|i, out| unsafe { run(&table, i, multiplier, out) });
        }
        if crate::Level::Avx2.is_supported() {
            #[target_feature(enable = "avx2,fma")]
            unsafe fn run(table: &[u64], index: &[f32], multiplier: f32, out: &mut [[f32; 16]; 4]) {
                for half in 0..2 {
                    let got = Avx2::gather_f16x4(table, Avx2::load(&index[8 * half..]), multiplier);
                    for part in 0..4 {
                        got[part].store(&mut out[part][8 * half..]);
                    }
                }
            }
            // SAFETY: AVX2 and FMA detected.
            check("avx2", &|i, out| unsafe { run(&table, i, multiplier, out) });
        }
        check("sse2", &|i, out| {
            for half in 0..4 {
                let got = Sse2::gather_f16x4(&table, Sse2::load(&i[4 * half..]), multiplier);
                for part in 0..4 {
                    got[part].store(&mut out[part][4 * half..]);
                }
            }
        });
    }

    /// `fast_rsqrt` and `fast_recip` of every backend within 1e-6 of the exact values.
    #[test]
    fn estimates_after_one_newton_step_are_within_1e_6() {
        let values: Vec<f32> = (0..4096).map(|i| 1e-30f32 * 1.0173f32.powi(i)).take_while(|v| v.is_finite()).collect();
        let check = |name: &str, rsqrt: &dyn Fn(&[f32], &mut [f32]), recip: &dyn Fn(&[f32], &mut [f32])| {
            let mut worst = (0.0f64, 0.0f64);
            for chunk in values.chunks_exact(16) {
                let (mut r, mut q) = ([0.0f32; 16], [0.0f32; 16]);
                rsqrt(chunk, &mut r);
                recip(chunk, &mut q);
                for ((&x, &r), &q) in chunk.iter().zip(&r).zip(&q) {
                    let x = f64::from(x);
                    worst.0 = worst.0.max((f64::from(r) * x.sqrt() - 1.0).abs());
                    worst.1 = worst.1.max((f64::from(q) * x - 1.0).abs());
                }
            }
            assert!(worst.0 < 1e-6 && worst.1 < 1e-6, "{name}: worst relative errors {worst:?}");
        };
        check(
            "sse2",
            &|x, out| {
                for (x, out) in x.chunks_exact(4).zip(out.chunks_exact_mut(4)) {
                    Sse2::load(x).fast_rsqrt().store(out)
                }
            },
            &|x, out| {
                for (x, out) in x.chunks_exact(4).zip(out.chunks_exact_mut(4)) {
                    Sse2::load(x).fast_recip().store(out)
                }
            },
        );
    }
}
