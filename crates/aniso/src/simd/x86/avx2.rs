//! AVX2, 8 lanes, with FMA: comparisons into vector-register masks, blends, and 32- and
//! 64-bit gathers.

use std::arch::x86_64::*;

use super::VectorMask;
use crate::lanes::{Lanes, gather_by_lane, gather_f16x4_by_lane};
use crate::point::Kernel;
use crate::simd::{Sweep, drive_at};
use crate::soa::ShadingBatch;

#[derive(Clone, Copy)]
pub(super) struct Avx2(__m256);
lane_operators!(Avx2, _mm256_add_ps, _mm256_sub_ps, _mm256_mul_ps, _mm256_div_ps);
vector_mask_operators!(__m256, _mm256_and_ps, _mm256_or_ps);

/// The lanes' integer table indices, clamped into `[0, len - 1]` (`len >= 1`; NaN, which
/// converts to `i32::MIN`, to 0).
///
/// # Safety
/// AVX2 must be available (called inside its entry functions only).
#[inline(always)]
unsafe fn clamped_indices(index: __m256, len: usize) -> __m256i {
    // SAFETY: the caller's.
    unsafe {
        _mm256_min_epi32(
            _mm256_max_epi32(_mm256_cvttps_epi32(index), _mm256_set1_epi32(0)),
            _mm256_set1_epi32((len - 1) as i32),
        )
    }
}

impl Lanes for Avx2 {
    const WIDTH: usize = 8;
    type Mask = VectorMask<__m256>;

    same_shape_methods! {
        set1: _mm256_set1_ps, loadu: _mm256_loadu_ps, storeu: _mm256_storeu_ps,
        max: _mm256_max_ps, min: _mm256_min_ps, sqrt: _mm256_sqrt_ps,
        set1_epi32: _mm256_set1_epi32, sub_epi32: _mm256_sub_epi32,
        to_int: _mm256_castps_si256, to_float: _mm256_castsi256_ps,
        cvtepi32: _mm256_cvtepi32_ps, cvttps: _mm256_cvttps_epi32,
        compare: VectorMask {
            gt: _mm256_cmp_ps::<_CMP_GT_OQ>,
            ge: _mm256_cmp_ps::<_CMP_GE_OQ>,
            le: _mm256_cmp_ps::<_CMP_LE_OQ>,
        },
        // `rsqrt_estimate`: within 1.5 * 2^-12 relative.
        rsqrt: _mm256_rsqrt_ps, rcp: _mm256_rcp_ps,
    }
    fused_multiply_adds! { fmadd: _mm256_fmadd_ps, fnmadd: _mm256_fnmadd_ps }

    #[inline(always)]
    fn and_bits(self, bits: u32) -> Self {
        // SAFETY: AVX2 detected (see `Lanes`).
        Self(unsafe { _mm256_and_ps(self.0, _mm256_castsi256_ps(_mm256_set1_epi32(bits as i32))) })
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
    fn gather(table: &[f32], index: Self) -> Self {
        if table.is_empty() || table.len() > i32::MAX as usize {
            return gather_by_lane(table, index);
        }
        // SAFETY: AVX2 detected (see `Lanes`); every index is clamped into `table`.
        Self(unsafe {
            let index = clamped_indices(index.0, table.len());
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
            let index = clamped_indices(index.0, table.len());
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
}

/// # Safety
/// The CPU must support AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(in crate::simd) unsafe fn run_avx2<const K: usize, F: Kernel<K>>(
    kernel: &F,
    input: &ShadingBatch<'_>,
    out: [&mut [f32]; K],
) {
    drive_at::<Avx2, K, F>(kernel, input, out)
}

/// # Safety
/// The CPU must support AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(in crate::simd) unsafe fn sweep_avx2<T: Sweep>(task: &mut T) {
    task.sweep::<Avx2>()
}
