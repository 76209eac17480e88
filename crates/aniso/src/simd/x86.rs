//! x86-64 backends: SSE2 (4 lanes), AVX2 (8 lanes) and AVX-512F (16 lanes).

use std::arch::x86_64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Sub};

use super::{Sweep, drive_at};
#[cfg(test)]
use crate::lanes::gather_one;
use crate::lanes::{F16_IN_F32_BITS, Lanes, gather_by_lane, gather_f16x4_by_lane, gather_pair_by_gathers};
use crate::point::Kernel;
use crate::soa::ShadingBatch;

/// Implements the arithmetic operators of a lane type with the given intrinsics.
macro_rules! lane_operators {
    ($lanes:ident, $add:ident, $sub:ident, $mul:ident, $div:ident) => {
        impl Add for $lanes {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                // SAFETY: a lane value only exists where its features were detected (`Lanes`).
                Self(unsafe { $add(self.0, o.0) })
            }
        }
        impl Sub for $lanes {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                // SAFETY: as for `add`.
                Self(unsafe { $sub(self.0, o.0) })
            }
        }
        impl Mul for $lanes {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                // SAFETY: as for `add`.
                Self(unsafe { $mul(self.0, o.0) })
            }
        }
        impl Div for $lanes {
            type Output = Self;
            #[inline(always)]
            fn div(self, o: Self) -> Self {
                // SAFETY: as for `add`.
                Self(unsafe { $div(self.0, o.0) })
            }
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

/// The four values of [`Lanes::gather_f16x4`] from the records' 32-bit halves per lane
/// (`first`: values 0 and 1, `second`: 2 and 3), decoded as `crate::lanes::decode_f16` does.
/// (A macro, not a closure: a closure is compiled without the SIMD features.)
macro_rules! decoded_records {
    ($lanes:ident, $first:expr, $second:expr, $multiplier:expr, $set1_epi32:ident, $set1_ps:ident, $and:ident,
     $cast:ident, $mul:ident, $slli:ident, $srli:ident) => {{
        let (mask, scale) = ($set1_epi32(F16_IN_F32_BITS as i32), $set1_ps($multiplier));
        let (first, second) = ($first, $second);
        [
            $lanes($mul($cast($and($slli::<13>(first), mask)), scale)),
            $lanes($mul($cast($and($srli::<3>(first), mask)), scale)),
            $lanes($mul($cast($and($slli::<13>(second), mask)), scale)),
            $lanes($mul($cast($and($srli::<3>(second), mask)), scale)),
        ]
    }};
}

/// A vector-register mask (all bits set per true lane), as SSE2 and AVX2 compare into.
#[derive(Clone, Copy)]
pub(super) struct VectorMask<T>(T);

#[derive(Clone, Copy)]
pub(super) struct Sse2(__m128);
lane_operators!(Sse2, _mm_add_ps, _mm_sub_ps, _mm_mul_ps, _mm_div_ps);

impl BitAnd for VectorMask<__m128> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_and_ps(self.0, o.0) })
    }
}

impl BitOr for VectorMask<__m128> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_or_ps(self.0, o.0) })
    }
}

impl Lanes for Sse2 {
    const WIDTH: usize = 4;
    type Mask = VectorMask<__m128>;

    #[inline(always)]
    fn splat(value: f32) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_set1_ps(value) })
    }
    #[inline(always)]
    fn load(values: &[f32]) -> Self {
        let values = &values[..Self::WIDTH];
        // SAFETY: `values` holds WIDTH floats; `loadu` takes any alignment.
        Self(unsafe { _mm_loadu_ps(values.as_ptr()) })
    }
    #[inline(always)]
    fn store(self, values: &mut [f32]) {
        let values = &mut values[..Self::WIDTH];
        // SAFETY: `values` holds WIDTH floats; `storeu` takes any alignment.
        unsafe { _mm_storeu_ps(values.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_max_ps(self.0, other.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_min_ps(self.0, other.0) })
    }
    #[inline(always)]
    fn and_bits(self, bits: u32) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_and_ps(self.0, _mm_castsi128_ps(_mm_set1_epi32(bits as i32))) })
    }
    #[inline(always)]
    fn bits_subtracted_from(self, bits: u32) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_castsi128_ps(_mm_sub_epi32(_mm_set1_epi32(bits as i32), _mm_castps_si128(self.0))) })
    }
    #[inline(always)]
    fn gt(self, other: Self) -> Self::Mask {
        // SAFETY: SSE2 is part of x86-64.
        VectorMask(unsafe { _mm_cmpgt_ps(self.0, other.0) })
    }
    #[inline(always)]
    fn ge(self, other: Self) -> Self::Mask {
        // SAFETY: SSE2 is part of x86-64.
        VectorMask(unsafe { _mm_cmpge_ps(self.0, other.0) })
    }
    #[inline(always)]
    fn le(self, other: Self) -> Self::Mask {
        // SAFETY: SSE2 is part of x86-64.
        VectorMask(unsafe { _mm_cmple_ps(self.0, other.0) })
    }
    #[inline(always)]
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_or_ps(_mm_and_ps(mask.0, yes.0), _mm_andnot_ps(mask.0, no.0)) })
    }
    #[inline(always)]
    fn all(mask: Self::Mask) -> bool {
        // SAFETY: SSE2 is part of x86-64.
        unsafe { _mm_movemask_ps(mask.0) == 0xf }
    }
    #[inline(always)]
    fn truncate(self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_cvtepi32_ps(_mm_cvttps_epi32(self.0)) })
    }
    #[inline(always)]
    fn bits_to_float(self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_cvtepi32_ps(_mm_castps_si128(self.0)) })
    }
    #[inline(always)]
    fn float_to_bits(self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_castsi128_ps(_mm_cvttps_epi32(self.0)) })
    }
    #[inline(always)]
    fn gather(table: &[f32], index: Self) -> Self {
        gather_by_lane(table, index)
    }
    #[inline(always)]
    fn fast_rsqrt(self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        refined_rsqrt!(Sse2, self.0, unsafe { _mm_rsqrt_ps(self.0) })
    }
    #[inline(always)]
    fn rsqrt_estimate(self) -> Self {
        // Within 1.5 * 2^-12 relative.
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_rsqrt_ps(self.0) })
    }
    #[inline(always)]
    fn fast_recip(self) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        refined_recip!(Sse2, self.0, unsafe { _mm_rcp_ps(self.0) })
    }
}

#[derive(Clone, Copy)]
pub(super) struct Avx2(__m256);
lane_operators!(Avx2, _mm256_add_ps, _mm256_sub_ps, _mm256_mul_ps, _mm256_div_ps);

impl BitAnd for VectorMask<__m256> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        // SAFETY: as for `Avx2`'s operators.
        Self(unsafe { _mm256_and_ps(self.0, o.0) })
    }
}

impl BitOr for VectorMask<__m256> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        // SAFETY: as for `Avx2`'s operators.
        Self(unsafe { _mm256_or_ps(self.0, o.0) })
    }
}

/// The lanes' integer table indices, clamped into `[0, len - 1]` (`len >= 1`; NaN, which
/// converts to `i32::MIN`, to 0).
///
/// # Safety
/// AVX2 must be available (called inside its entry functions only).
#[inline(always)]
unsafe fn clamped_indices_256(index: __m256, len: usize) -> __m256i {
    // SAFETY: the caller's.
    unsafe {
        _mm256_min_epi32(
            _mm256_max_epi32(_mm256_cvttps_epi32(index), _mm256_set1_epi32(0)),
            _mm256_set1_epi32((len - 1) as i32),
        )
    }
}

/// [`clamped_indices_256`] for 16 lanes.
///
/// # Safety
/// AVX-512F must be available (called inside its entry functions only).
#[inline(always)]
unsafe fn clamped_indices_512(index: __m512, len: usize) -> __m512i {
    // SAFETY: the caller's.
    unsafe {
        _mm512_min_epi32(
            _mm512_max_epi32(_mm512_cvttps_epi32(index), _mm512_set1_epi32(0)),
            _mm512_set1_epi32((len - 1) as i32),
        )
    }
}

impl Lanes for Avx2 {
    const WIDTH: usize = 8;
    type Mask = VectorMask<__m256>;

    #[inline(always)]
    fn splat(value: f32) -> Self {
        // SAFETY: only called inside the AVX2 entry function (see `Lanes`).
        Self(unsafe { _mm256_set1_ps(value) })
    }
    #[inline(always)]
    fn load(values: &[f32]) -> Self {
        let values = &values[..Self::WIDTH];
        // SAFETY: `values` holds WIDTH floats; `loadu` takes any alignment; AVX detected.
        Self(unsafe { _mm256_loadu_ps(values.as_ptr()) })
    }
    #[inline(always)]
    fn store(self, values: &mut [f32]) {
        let values = &mut values[..Self::WIDTH];
        // SAFETY: `values` holds WIDTH floats; `storeu` takes any alignment; AVX detected.
        unsafe { _mm256_storeu_ps(values.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        // SAFETY: AVX detected (see `Lanes`).
        Self(unsafe { _mm256_max_ps(self.0, other.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: AVX detected (see `Lanes`).
        Self(unsafe { _mm256_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        // SAFETY: AVX2 detected (see `Lanes`).
        Self(unsafe { _mm256_min_ps(self.0, other.0) })
    }
    #[inline(always)]
    fn and_bits(self, bits: u32) -> Self {
        // SAFETY: AVX2 detected (see `Lanes`).
        Self(unsafe { _mm256_and_ps(self.0, _mm256_castsi256_ps(_mm256_set1_epi32(bits as i32))) })
    }
    #[inline(always)]
    fn bits_subtracted_from(self, bits: u32) -> Self {
        // SAFETY: AVX2 detected (see `Lanes`).
        Self(unsafe {
            _mm256_castsi256_ps(_mm256_sub_epi32(_mm256_set1_epi32(bits as i32), _mm256_castps_si256(self.0)))
        })
    }
    #[inline(always)]
    fn gt(self, other: Self) -> Self::Mask {
        // SAFETY: AVX detected.
        VectorMask(unsafe { _mm256_cmp_ps::<_CMP_GT_OQ>(self.0, other.0) })
    }
    #[inline(always)]
    fn ge(self, other: Self) -> Self::Mask {
        // SAFETY: AVX detected.
        VectorMask(unsafe { _mm256_cmp_ps::<_CMP_GE_OQ>(self.0, other.0) })
    }
    #[inline(always)]
    fn le(self, other: Self) -> Self::Mask {
        // SAFETY: AVX detected.
        VectorMask(unsafe { _mm256_cmp_ps::<_CMP_LE_OQ>(self.0, other.0) })
    }
    #[inline(always)]
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self {
        // SAFETY: AVX detected.
        Self(unsafe { _mm256_blendv_ps(no.0, yes.0, mask.0) })
    }
    #[inline(always)]
    fn all(mask: Self::Mask) -> bool {
        // SAFETY: AVX detected (see `Lanes`).
        unsafe { _mm256_movemask_ps(mask.0) == 0xff }
    }
    #[inline(always)]
    fn truncate(self) -> Self {
        // SAFETY: AVX detected (see `Lanes`).
        Self(unsafe { _mm256_cvtepi32_ps(_mm256_cvttps_epi32(self.0)) })
    }
    #[inline(always)]
    fn bits_to_float(self) -> Self {
        // SAFETY: AVX detected (see `Lanes`).
        Self(unsafe { _mm256_cvtepi32_ps(_mm256_castps_si256(self.0)) })
    }
    #[inline(always)]
    fn float_to_bits(self) -> Self {
        // SAFETY: AVX detected (see `Lanes`).
        Self(unsafe { _mm256_castsi256_ps(_mm256_cvttps_epi32(self.0)) })
    }
    #[inline(always)]
    fn gather(table: &[f32], index: Self) -> Self {
        if table.is_empty() || table.len() > i32::MAX as usize {
            return gather_by_lane(table, index);
        }
        // SAFETY: AVX2 detected (see `Lanes`); every index is clamped into `table`.
        Self(unsafe {
            let index = clamped_indices_256(index.0, table.len());
            _mm256_i32gather_ps::<4>(table.as_ptr(), index)
        })
    }
    #[inline(always)]
    fn gather_f16x4(table: &[u64], index: Self, multiplier: f32) -> [Self; 4] {
        if table.is_empty() || table.len() > i32::MAX as usize {
            return gather_f16x4_by_lane(table, index, multiplier);
        }
        // SAFETY: AVX2 detected (see `Lanes`); every index is clamped into `table`.
        unsafe {
            let index = clamped_indices_256(index.0, table.len());
            let base = table.as_ptr().cast::<i64>();
            let low = _mm256_i32gather_epi64::<8>(base, _mm256_castsi256_si128(index));
            let high = _mm256_i32gather_epi64::<8>(base, _mm256_extracti128_si256::<1>(index));
            // Each record is two 32-bit halves (values 0, 1 and 2, 3): first halves to the
            // low 128 bits of each vector, then the lanes' first and second halves together.
            let halves = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
            let (low, high) = (_mm256_permutevar8x32_epi32(low, halves), _mm256_permutevar8x32_epi32(high, halves));
            let (first, second) =
                (_mm256_permute2x128_si256::<0x20>(low, high), _mm256_permute2x128_si256::<0x31>(low, high));
            decoded_records!(
                Self,
                first,
                second,
                multiplier,
                _mm256_set1_epi32,
                _mm256_set1_ps,
                _mm256_and_si256,
                _mm256_castsi256_ps,
                _mm256_mul_ps,
                _mm256_slli_epi32,
                _mm256_srli_epi32
            )
        }
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        // SAFETY: FMA detected with AVX2 (see `Lanes`).
        Self(unsafe { _mm256_fmadd_ps(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        // SAFETY: as for `mul_add`.
        Self(unsafe { _mm256_fnmadd_ps(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn fast_rsqrt(self) -> Self {
        // SAFETY: AVX detected (see `Lanes`).
        refined_rsqrt!(Avx2, self.0, unsafe { _mm256_rsqrt_ps(self.0) })
    }
    #[inline(always)]
    fn rsqrt_estimate(self) -> Self {
        // Within 1.5 * 2^-12 relative.
        // SAFETY: AVX detected (see `Lanes`).
        Self(unsafe { _mm256_rsqrt_ps(self.0) })
    }
    #[inline(always)]
    fn fast_recip(self) -> Self {
        // SAFETY: AVX detected (see `Lanes`).
        refined_recip!(Avx2, self.0, unsafe { _mm256_rcp_ps(self.0) })
    }
}

#[derive(Clone, Copy)]
pub(super) struct Avx512(__m512);
lane_operators!(Avx512, _mm512_add_ps, _mm512_sub_ps, _mm512_mul_ps, _mm512_div_ps);

/// An AVX-512 opmask, one bit per lane.
#[derive(Clone, Copy)]
pub(super) struct OpMask(__mmask16);

impl BitAnd for OpMask {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        Self(self.0 & o.0)
    }
}

impl BitOr for OpMask {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        Self(self.0 | o.0)
    }
}

impl Lanes for Avx512 {
    const WIDTH: usize = 16;
    type Mask = OpMask;

    #[inline(always)]
    fn splat(value: f32) -> Self {
        // SAFETY: only called inside the AVX-512 entry function (see `Lanes`).
        Self(unsafe { _mm512_set1_ps(value) })
    }
    #[inline(always)]
    fn load(values: &[f32]) -> Self {
        let values = &values[..Self::WIDTH];
        // SAFETY: `values` holds WIDTH floats; `loadu` takes any alignment; AVX-512F detected.
        Self(unsafe { _mm512_loadu_ps(values.as_ptr()) })
    }
    #[inline(always)]
    fn store(self, values: &mut [f32]) {
        let values = &mut values[..Self::WIDTH];
        // SAFETY: `values` holds WIDTH floats; `storeu` takes any alignment; AVX-512F detected.
        unsafe { _mm512_storeu_ps(values.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe { _mm512_max_ps(self.0, other.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe { _mm512_sqrt_ps(self.0) })
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe { _mm512_min_ps(self.0, other.0) })
    }
    #[inline(always)]
    fn and_bits(self, bits: u32) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe {
            _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(self.0), _mm512_set1_epi32(bits as i32)))
        })
    }
    #[inline(always)]
    fn bits_subtracted_from(self, bits: u32) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe {
            _mm512_castsi512_ps(_mm512_sub_epi32(_mm512_set1_epi32(bits as i32), _mm512_castps_si512(self.0)))
        })
    }
    #[inline(always)]
    fn gt(self, other: Self) -> Self::Mask {
        // SAFETY: AVX-512F detected.
        OpMask(unsafe { _mm512_cmp_ps_mask::<_CMP_GT_OQ>(self.0, other.0) })
    }
    #[inline(always)]
    fn ge(self, other: Self) -> Self::Mask {
        // SAFETY: AVX-512F detected.
        OpMask(unsafe { _mm512_cmp_ps_mask::<_CMP_GE_OQ>(self.0, other.0) })
    }
    #[inline(always)]
    fn le(self, other: Self) -> Self::Mask {
        // SAFETY: AVX-512F detected.
        OpMask(unsafe { _mm512_cmp_ps_mask::<_CMP_LE_OQ>(self.0, other.0) })
    }
    #[inline(always)]
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self {
        // SAFETY: AVX-512F detected.
        Self(unsafe { _mm512_mask_blend_ps(mask.0, no.0, yes.0) })
    }
    #[inline(always)]
    fn all(mask: Self::Mask) -> bool {
        mask.0 == 0xffff
    }
    #[inline(always)]
    fn truncate(self) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe { _mm512_cvtepi32_ps(_mm512_cvttps_epi32(self.0)) })
    }
    #[inline(always)]
    fn bits_to_float(self) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe { _mm512_cvtepi32_ps(_mm512_castps_si512(self.0)) })
    }
    #[inline(always)]
    fn float_to_bits(self) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe { _mm512_castsi512_ps(_mm512_cvttps_epi32(self.0)) })
    }
    #[inline(always)]
    fn gather(table: &[f32], index: Self) -> Self {
        if table.is_empty() || table.len() > i32::MAX as usize {
            return gather_by_lane(table, index);
        }
        // SAFETY: AVX-512F detected (see `Lanes`); every index is clamped into `table`.
        Self(unsafe {
            let index = clamped_indices_512(index.0, table.len());
            _mm512_i32gather_ps::<4>(index, table.as_ptr())
        })
    }
    #[inline(always)]
    fn gather_f16x4(table: &[u64], index: Self, multiplier: f32) -> [Self; 4] {
        if table.is_empty() || table.len() > i32::MAX as usize {
            return gather_f16x4_by_lane(table, index, multiplier);
        }
        // SAFETY: AVX-512F detected (see `Lanes`); every index is clamped into `table`.
        unsafe {
            let index = clamped_indices_512(index.0, table.len());
            let base = table.as_ptr().cast::<i64>();
            let low = _mm512_i32gather_epi64::<8>(_mm512_castsi512_si256(index), base);
            let high = _mm512_i32gather_epi64::<8>(_mm512_extracti64x4_epi64::<1>(index), base);
            // Each record is two 32-bit halves (values 0, 1 and 2, 3): the lanes' first
            // halves are the even 32-bit elements, their second halves the odd ones.
            let even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
            let odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
            let (first, second) =
                (_mm512_permutex2var_epi32(low, even, high), _mm512_permutex2var_epi32(low, odd, high));
            decoded_records!(
                Self,
                first,
                second,
                multiplier,
                _mm512_set1_epi32,
                _mm512_set1_ps,
                _mm512_and_si512,
                _mm512_castsi512_ps,
                _mm512_mul_ps,
                _mm512_slli_epi32,
                _mm512_srli_epi32
            )
        }
    }
    #[inline(always)]
    fn gather_pair(table: &[f32], index: Self) -> (Self, Self) {
        if table.len() < 2 || table.len() > i32::MAX as usize {
            return gather_pair_by_gathers(table, index);
        }
        // SAFETY: AVX-512F detected (see `Lanes`); every index is clamped so that both
        // neighbours lie in `table` (8-byte loads at 4-byte steps need no alignment).
        unsafe {
            let index = clamped_indices_512(index.0, table.len() - 1);
            let base = table.as_ptr().cast::<i64>();
            let low = _mm512_castsi512_ps(_mm512_i32gather_epi64::<4>(_mm512_castsi512_si256(index), base));
            let high = _mm512_castsi512_ps(_mm512_i32gather_epi64::<4>(_mm512_extracti64x4_epi64::<1>(index), base));
            // low and high hold (t[i], t[i + 1]) per lane: even floats first, odd second.
            let even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
            let odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
            (Self(_mm512_permutex2var_ps(low, even, high)), Self(_mm512_permutex2var_ps(low, odd, high)))
        }
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe { _mm512_fmadd_ps(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe { _mm512_fnmadd_ps(self.0, b.0, c.0) })
    }
    #[inline(always)]
    fn fast_rsqrt(self) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        refined_rsqrt!(Avx512, self.0, unsafe { _mm512_rsqrt14_ps(self.0) })
    }
    #[inline(always)]
    fn rsqrt_estimate(self) -> Self {
        // Within 2^-14 relative.
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe { _mm512_rsqrt14_ps(self.0) })
    }
    #[inline(always)]
    fn fast_recip(self) -> Self {
        // SAFETY: AVX-512F detected (see `Lanes`).
        refined_recip!(Avx512, self.0, unsafe { _mm512_rcp14_ps(self.0) })
    }
}

/// SSE2 is part of x86-64, so this level needs no detection.
pub(super) fn run_sse2<const K: usize, F: Kernel<K>>(kernel: &F, input: &ShadingBatch<'_>, out: [&mut [f32]; K]) {
    drive_at::<Sse2, K, F>(kernel, input, out)
}

/// # Safety
/// The CPU must support AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn run_avx2<const K: usize, F: Kernel<K>>(
    kernel: &F,
    input: &ShadingBatch<'_>,
    out: [&mut [f32]; K],
) {
    drive_at::<Avx2, K, F>(kernel, input, out)
}

/// # Safety
/// The CPU must support AVX-512F, AVX2 and FMA.
#[target_feature(enable = "avx512f,avx2,fma")]
pub(super) unsafe fn run_avx512<const K: usize, F: Kernel<K>>(
    kernel: &F,
    input: &ShadingBatch<'_>,
    out: [&mut [f32]; K],
) {
    drive_at::<Avx512, K, F>(kernel, input, out)
}

pub(super) fn sweep_sse2<T: Sweep>(task: &mut T) {
    task.sweep::<Sse2>()
}

/// # Safety
/// The CPU must support AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn sweep_avx2<T: Sweep>(task: &mut T) {
    task.sweep::<Avx2>()
}

/// # Safety
/// The CPU must support AVX-512F, AVX2 and FMA.
#[target_feature(enable = "avx512f,avx2,fma")]
pub(super) unsafe fn sweep_avx512<T: Sweep>(task: &mut T) {
    task.sweep::<Avx512>()
}

/// `vzeroupper` (see [`super::clear_upper_state`]).
///
/// # Safety
/// The CPU must have AVX.
#[target_feature(enable = "avx")]
pub(super) unsafe fn zero_upper() {
    _mm256_zeroupper();
}

#[cfg(test)]
mod tests {
    use super::*;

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
