//! The vector abstraction the generic kernel is written in, and a 3-vector of lanes.

use std::ops::{Add, BitAnd, Div, Mul, Sub};

/// A vector of `f32` lanes.
///
/// Implementations wrap an intrinsic vector type and may only be created (and so used) inside
/// a function whose target features cover that type, after run-time detection: every method
/// is `#[inline(always)]` so that it compiles into such a function.
pub(crate) trait Lanes:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// Number of lanes.
    const WIDTH: usize;
    /// A per-lane boolean.
    type Mask: Copy + BitAnd<Output = Self::Mask>;

    fn splat(value: f32) -> Self;
    /// Loads the first `WIDTH` values; panics if `values` is shorter.
    fn load(values: &[f32]) -> Self;
    /// Stores into the first `WIDTH` values; panics if `values` is shorter.
    fn store(self, values: &mut [f32]);
    /// Lane-wise maximum (operands are never NaN where the result is used).
    fn max(self, other: Self) -> Self;
    /// Correctly rounded square root (IEEE 754), as `f32::sqrt`.
    fn sqrt(self) -> Self;
    /// Ordered comparisons: false where either side is NaN.
    fn gt(self, other: Self) -> Self::Mask;
    fn ge(self, other: Self) -> Self::Mask;
    fn le(self, other: Self) -> Self::Mask;
    /// `if mask { yes } else { no }` per lane.
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;

}

/// Three lane vectors: `WIDTH` 3-vectors in structure-of-arrays form.
#[derive(Clone, Copy)]
pub(crate) struct V3<S> {
    pub x: S,
    pub y: S,
    pub z: S,
}

impl<S: Lanes> V3<S> {
    /// The same operation order as `glam::Vec3::dot`, so rounding matches the reference.
    #[inline(always)]
    pub fn dot(self, o: Self) -> S {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// The same operation order as `glam::Vec3::cross`.
    #[inline(always)]
    pub fn cross(self, o: Self) -> Self {
        Self {
            x: self.y * o.z - o.y * self.z,
            y: self.z * o.x - o.z * self.x,
            z: self.x * o.y - o.x * self.y,
        }
    }

    #[inline(always)]
    pub fn scale(self, s: S) -> Self {
        Self { x: self.x * s, y: self.y * s, z: self.z * s }
    }

    #[inline(always)]
    pub fn select(mask: S::Mask, yes: Self, no: Self) -> Self {
        Self { x: S::select(mask, yes.x, no.x), y: S::select(mask, yes.y, no.y), z: S::select(mask, yes.z, no.z) }
    }
}

impl<S: Lanes> Add for V3<S> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl<S: Lanes> Sub for V3<S> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}
