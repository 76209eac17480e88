//! aarch64 backend: NEON, 4 lanes. NEON is part of aarch64, so it needs no detection.

use std::arch::aarch64::*;
use std::ops::{Add, BitAnd, BitOr, Div, Mul, Sub};

use super::{Sweep, drive_at};
use crate::lanes::{Lanes, gather_by_lane};
use crate::point::Kernel;
use crate::soa::ShadingBatch;

#[derive(Clone, Copy)]
pub(super) struct Neon(float32x4_t);

/// A NEON comparison result: all bits set per true lane.
#[derive(Clone, Copy)]
pub(super) struct NeonMask(uint32x4_t);

impl Add for Neon {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self(vaddq_f32(self.0, o.0))
    }
}

impl Sub for Neon {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self(vsubq_f32(self.0, o.0))
    }
}

impl Mul for Neon {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self(vmulq_f32(self.0, o.0))
    }
}

impl Div for Neon {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        Self(vdivq_f32(self.0, o.0))
    }
}

impl BitAnd for NeonMask {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        Self(vandq_u32(self.0, o.0))
    }
}

impl BitOr for NeonMask {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        Self(vorrq_u32(self.0, o.0))
    }
}

impl Lanes for Neon {
    const WIDTH: usize = 4;
    type Mask = NeonMask;

    #[inline(always)]
    fn splat(value: f32) -> Self {
        Self(vdupq_n_f32(value))
    }
    #[inline(always)]
    fn load(values: &[f32]) -> Self {
        let values = &values[..Self::WIDTH];
        // SAFETY: `values` holds WIDTH floats; `vld1q` takes any alignment of f32.
        Self(unsafe { vld1q_f32(values.as_ptr()) })
    }
    #[inline(always)]
    fn store(self, values: &mut [f32]) {
        let values = &mut values[..Self::WIDTH];
        // SAFETY: `values` holds WIDTH floats.
        unsafe { vst1q_f32(values.as_mut_ptr(), self.0) }
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        Self(vmaxq_f32(self.0, other.0))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self(vsqrtq_f32(self.0))
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        Self(vminq_f32(self.0, other.0))
    }
    #[inline(always)]
    fn and_bits(self, bits: u32) -> Self {
        Self(vreinterpretq_f32_u32(vandq_u32(vreinterpretq_u32_f32(self.0), vdupq_n_u32(bits))))
    }
    #[inline(always)]
    fn bits_subtracted_from(self, bits: u32) -> Self {
        Self(vreinterpretq_f32_u32(vsubq_u32(vdupq_n_u32(bits), vreinterpretq_u32_f32(self.0))))
    }
    #[inline(always)]
    fn gt(self, other: Self) -> Self::Mask {
        NeonMask(vcgtq_f32(self.0, other.0))
    }
    #[inline(always)]
    fn ge(self, other: Self) -> Self::Mask {
        NeonMask(vcgeq_f32(self.0, other.0))
    }
    #[inline(always)]
    fn le(self, other: Self) -> Self::Mask {
        NeonMask(vcleq_f32(self.0, other.0))
    }
    #[inline(always)]
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self {
        Self(vbslq_f32(mask.0, yes.0, no.0))
    }
    #[inline(always)]
    fn all(mask: Self::Mask) -> bool {
        vminvq_u32(mask.0) != 0
    }
    #[inline(always)]
    fn truncate(self) -> Self {
        Self(vcvtq_f32_s32(vcvtq_s32_f32(self.0)))
    }
    #[inline(always)]
    fn bits_to_float(self) -> Self {
        Self(vcvtq_f32_s32(vreinterpretq_s32_f32(self.0)))
    }
    #[inline(always)]
    fn float_to_bits(self) -> Self {
        Self(vreinterpretq_f32_s32(vcvtq_s32_f32(self.0)))
    }
    #[inline(always)]
    fn gather(table: &[f32], index: Self) -> Self {
        gather_by_lane(table, index)
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        Self(vfmaq_f32(c.0, self.0, b.0))
    }
    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        Self(vfmsq_f32(c.0, self.0, b.0))
    }
    #[inline(always)]
    fn rsqrt_estimate(self) -> Self {
        // The estimate (8 bits) and one Newton step of vrsqrts (about 2^-16).
        let y = vrsqrteq_f32(self.0);
        Self(vmulq_f32(y, vrsqrtsq_f32(vmulq_f32(self.0, y), y)))
    }
    #[inline(always)]
    fn fast_rsqrt(self) -> Self {
        // The estimate (8 bits) and two Newton steps of vrsqrts: (3 - x y^2) / 2.
        let mut y = vrsqrteq_f32(self.0);
        y = vmulq_f32(y, vrsqrtsq_f32(vmulq_f32(self.0, y), y));
        Self(vmulq_f32(y, vrsqrtsq_f32(vmulq_f32(self.0, y), y)))
    }
    #[inline(always)]
    fn fast_recip(self) -> Self {
        // The estimate (8 bits) and two Newton steps of vrecps: 2 - x y.
        let mut y = vrecpeq_f32(self.0);
        y = vmulq_f32(y, vrecpsq_f32(self.0, y));
        Self(vmulq_f32(y, vrecpsq_f32(self.0, y)))
    }
}

pub(super) fn run_neon<const K: usize, F: Kernel<K>>(kernel: &F, input: &ShadingBatch<'_>, out: [&mut [f32]; K]) {
    drive_at::<Neon, K, F>(kernel, input, out)
}

pub(super) fn sweep_neon<T: Sweep>(task: &mut T) {
    task.sweep::<Neon>()
}
