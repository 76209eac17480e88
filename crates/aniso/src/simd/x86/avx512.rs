//! AVX-512F, 16 lanes, with AVX2 and FMA: comparisons into opmask registers (one bit per
//! lane), masked blends, and 32- and 64-bit gathers.

use std::arch::x86_64::*;
use std::ops::{BitAnd, BitOr};

use crate::lanes::{Lanes, gather_by_lane, gather_f16x4_by_lane, gather_pair_by_gathers};
use crate::point::Kernel;
use crate::simd::{Sweep, drive_at};
use crate::soa::ShadingBatch;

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

/// The lanes' integer table indices, clamped into `[0, len - 1]` (`len >= 1`; NaN, which
/// converts to `i32::MIN`, to 0).
///
/// # Safety
/// AVX-512F must be available (called inside its entry functions only).
#[inline(always)]
unsafe fn clamped_indices(index: __m512, len: usize) -> __m512i {
    // SAFETY: the caller's.
    unsafe {
        _mm512_min_epi32(
            _mm512_max_epi32(_mm512_cvttps_epi32(index), _mm512_set1_epi32(0)),
            _mm512_set1_epi32((len - 1) as i32),
        )
    }
}

impl Lanes for Avx512 {
    const WIDTH: usize = 16;
    type Mask = OpMask;

    same_shape_methods! {
        set1: _mm512_set1_ps, loadu: _mm512_loadu_ps, storeu: _mm512_storeu_ps,
        max: _mm512_max_ps, min: _mm512_min_ps, sqrt: _mm512_sqrt_ps,
        set1_epi32: _mm512_set1_epi32, sub_epi32: _mm512_sub_epi32,
        to_int: _mm512_castps_si512, to_float: _mm512_castsi512_ps,
        cvtepi32: _mm512_cvtepi32_ps, cvttps: _mm512_cvttps_epi32,
        compare: OpMask {
            gt: _mm512_cmp_ps_mask::<_CMP_GT_OQ>,
            ge: _mm512_cmp_ps_mask::<_CMP_GE_OQ>,
            le: _mm512_cmp_ps_mask::<_CMP_LE_OQ>,
        },
        // `rsqrt_estimate`: within 2^-14 relative.
        rsqrt: _mm512_rsqrt14_ps, rcp: _mm512_rcp14_ps,
    }
    fused_multiply_adds! { fmadd: _mm512_fmadd_ps, fnmadd: _mm512_fnmadd_ps }

    #[inline(always)]
    fn and_bits(self, bits: u32) -> Self {
        // AVX-512F has no float AND (that is AVX-512DQ): the integer one, through casts.
        // SAFETY: AVX-512F detected (see `Lanes`).
        Self(unsafe {
            _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(self.0), _mm512_set1_epi32(bits as i32)))
        })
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
    fn gather(table: &[f32], index: Self) -> Self {
        if table.is_empty() || table.len() > i32::MAX as usize {
            return gather_by_lane(table, index);
        }
        // SAFETY: AVX-512F detected (see `Lanes`); every index is clamped into `table`.
        Self(unsafe {
            let index = clamped_indices(index.0, table.len());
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
            let index = clamped_indices(index.0, table.len());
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
            let index = clamped_indices(index.0, table.len() - 1);
            let base = table.as_ptr().cast::<i64>();
            let low = _mm512_castsi512_ps(_mm512_i32gather_epi64::<4>(_mm512_castsi512_si256(index), base));
            let high = _mm512_castsi512_ps(_mm512_i32gather_epi64::<4>(_mm512_extracti64x4_epi64::<1>(index), base));
            // low and high hold (t[i], t[i + 1]) per lane: even floats first, odd second.
            let even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
            let odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
            (Self(_mm512_permutex2var_ps(low, even, high)), Self(_mm512_permutex2var_ps(low, odd, high)))
        }
    }
}

/// # Safety
/// The CPU must support AVX-512F, AVX2 and FMA.
#[target_feature(enable = "avx512f,avx2,fma")]
pub(in crate::simd) unsafe fn run_avx512<const K: usize, F: Kernel<K>>(
    kernel: &F,
    input: &ShadingBatch<'_>,
    out: [&mut [f32]; K],
) {
    drive_at::<Avx512, K, F>(kernel, input, out)
}

/// # Safety
/// The CPU must support AVX-512F, AVX2 and FMA.
#[target_feature(enable = "avx512f,avx2,fma")]
pub(in crate::simd) unsafe fn sweep_avx512<T: Sweep>(task: &mut T) {
    task.sweep::<Avx512>()
}
