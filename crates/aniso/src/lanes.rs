//! The vector abstraction the kernels are written in, its scalar implementation (the scalar
//! reference is the kernel at one lane), and a 3-vector of lanes.

use std::ops::{Add, BitAnd, Div, Mul, Sub};

/// A vector of `f32` lanes.
///
/// SIMD implementations wrap an intrinsic vector type and may only be created (and so used)
/// inside a function whose target features cover that type, after run-time detection: every
/// method is `#[inline(always)]` so that it compiles into such a function.
///
/// Every implementation must round as IEEE 754 `f32` does (`+ - * /` and `sqrt` correctly
/// rounded, no fusing): that is what makes every level bit-identical to the scalar one.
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
    /// `if self > other { self } else { other }` (x86 `maxps`); lanes holding NaN may differ
    /// between backends and are always masked out later.
    fn max(self, other: Self) -> Self;
    /// `if self < other { self } else { other }` (x86 `minps`), NaN as for `max`.
    fn min(self, other: Self) -> Self;
    /// Correctly rounded square root.
    fn sqrt(self) -> Self;
    /// The lanes' bits ANDed with `bits`.
    fn and_bits(self, bits: u32) -> Self;
    /// The lanes' bits subtracted from `bits`, as integers (wrapping).
    fn bits_subtracted_from(self, bits: u32) -> Self;
    /// Ordered comparisons: false where either side is NaN.
    fn gt(self, other: Self) -> Self::Mask;
    fn ge(self, other: Self) -> Self::Mask;
    fn le(self, other: Self) -> Self::Mask;
    /// `if mask { yes } else { no }` per lane.
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self;
    /// Whether every lane of `mask` is true.
    fn all(mask: Self::Mask) -> bool;

    #[inline(always)]
    fn abs(self) -> Self {
        self.and_bits(0x7fff_ffff)
    }

    /// For `self = max |component|`: the power of two `2^-e` that brings the largest component
    /// into `[1, 2)` (`e` its exponent, capped so that the scale stays a normal number).
    /// Scaling by it is exact, so every backend gets the same bits.
    #[inline(always)]
    fn exponent_scale(self) -> Self {
        const EXPONENT_BITS: u32 = 0x7f80_0000;
        const TWO_POW_126: f32 = f32::from_bits(253 << 23);
        self.and_bits(EXPONENT_BITS).min(Self::splat(TWO_POW_126)).bits_subtracted_from(254 << 23)
    }
}

/// The scalar reference: one lane of plain `f32`.
impl Lanes for f32 {
    const WIDTH: usize = 1;
    type Mask = bool;

    #[inline(always)]
    fn splat(value: f32) -> Self {
        value
    }
    #[inline(always)]
    fn load(values: &[f32]) -> Self {
        values[0]
    }
    #[inline(always)]
    fn store(self, values: &mut [f32]) {
        values[0] = self;
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        if self > other { self } else { other }
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        if self < other { self } else { other }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn and_bits(self, bits: u32) -> Self {
        f32::from_bits(self.to_bits() & bits)
    }
    #[inline(always)]
    fn bits_subtracted_from(self, bits: u32) -> Self {
        f32::from_bits(bits.wrapping_sub(self.to_bits()))
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn ge(self, other: Self) -> bool {
        self >= other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn select(mask: bool, yes: Self, no: Self) -> Self {
        if mask { yes } else { no }
    }
    #[inline(always)]
    fn all(mask: bool) -> bool {
        mask
    }
}

/// Three lane vectors: `WIDTH` 3-vectors in structure-of-arrays form.
#[derive(Clone, Copy)]
pub(crate) struct V3<S> {
    pub x: S,
    pub y: S,
    pub z: S,
}

impl<S: Lanes> V3<S> {
    #[inline(always)]
    pub fn dot(self, o: Self) -> S {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    #[inline(always)]
    pub fn cross(self, o: Self) -> Self {
        Self { x: self.y * o.z - o.y * self.z, y: self.z * o.x - o.z * self.x, z: self.x * o.y - o.x * self.y }
    }

    #[inline(always)]
    pub fn scale(self, s: S) -> Self {
        Self { x: self.x * s, y: self.y * s, z: self.z * s }
    }

    /// The vector scaled by a power of two so that its largest component lies in `[1, 2)`
    /// (exact; zero stays zero, non-finite stays non-finite). All models are unchanged by a
    /// positive scale of any input, so this only keeps the arithmetic in range.
    #[inline(always)]
    pub fn prescaled(self) -> Self {
        self.scale(self.x.abs().max(self.y.abs()).max(self.z.abs()).exponent_scale())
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
