//! SSE2, 4 lanes: part of x86-64, so this level needs no detection. It has no gather and no
//! fused multiply-add: those take the trait's defaults (lane by lane, and two roundings).

use std::arch::x86_64::*;

use super::VectorMask;
use crate::lanes::{Lanes, gather_by_lane};
use crate::point::Kernel;
use crate::simd::{Sweep, drive_at};
use crate::soa::ShadingBatch;

#[derive(Clone, Copy)]
pub(super) struct Sse2(__m128);
lane_operators!(Sse2, _mm_add_ps, _mm_sub_ps, _mm_mul_ps, _mm_div_ps);
vector_mask_operators!(__m128, _mm_and_ps, _mm_or_ps);

impl Lanes for Sse2 {
    const WIDTH: usize = 4;
    type Mask = VectorMask<__m128>;

    same_shape_methods! {
        set1: _mm_set1_ps, loadu: _mm_loadu_ps, storeu: _mm_storeu_ps,
        max: _mm_max_ps, min: _mm_min_ps, sqrt: _mm_sqrt_ps,
        set1_epi32: _mm_set1_epi32, sub_epi32: _mm_sub_epi32,
        to_int: _mm_castps_si128, to_float: _mm_castsi128_ps,
        cvtepi32: _mm_cvtepi32_ps, cvttps: _mm_cvttps_epi32,
        compare: VectorMask { gt: _mm_cmpgt_ps, ge: _mm_cmpge_ps, le: _mm_cmple_ps },
        // `rsqrt_estimate`: within 1.5 * 2^-12 relative.
        rsqrt: _mm_rsqrt_ps, rcp: _mm_rcp_ps,
    }

    #[inline(always)]
    fn and_bits(self, bits: u32) -> Self {
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_and_ps(self.0, _mm_castsi128_ps(_mm_set1_epi32(bits as i32))) })
    }
    #[inline(always)]
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self {
        // SSE2 has no blend: `(mask & yes) | (!mask & no)`.
        // SAFETY: SSE2 is part of x86-64.
        Self(unsafe { _mm_or_ps(_mm_and_ps(mask.0, yes.0), _mm_andnot_ps(mask.0, no.0)) })
    }
    #[inline(always)]
    fn all(mask: Self::Mask) -> bool {
        // SAFETY: SSE2 is part of x86-64.
        unsafe { _mm_movemask_ps(mask.0) == 0xf }
    }
    #[inline(always)]
    fn gather(table: &[f32], index: Self) -> Self {
        gather_by_lane(table, index)
    }
}

/// SSE2 is part of x86-64, so this level needs no detection.
pub(in crate::simd) fn run_sse2<const K: usize, F: Kernel<K>>(
    kernel: &F,
    input: &ShadingBatch<'_>,
    out: [&mut [f32]; K],
) {
    drive_at::<Sse2, K, F>(kernel, input, out)
}

pub(in crate::simd) fn sweep_sse2<T: Sweep>(task: &mut T) {
    task.sweep::<Sse2>()
}
