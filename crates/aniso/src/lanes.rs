//! The vector abstraction the kernels are written in, its scalar implementation (the scalar
//! reference is the kernel at one lane), and a 3-vector of lanes.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Sub};

/// A vector of `f32` lanes.
///
/// SIMD implementations wrap an intrinsic vector type and may only be created (and so used)
/// inside a function whose target features cover that type, after run-time detection: every
/// method is `#[inline(always)]` so that it compiles into such a function.
///
/// Every implementation must round as IEEE 754 `f32` does (`+ - * /` and `sqrt` correctly
/// rounded, no fusing): that is what makes every level bit-identical to the scalar one. The
/// estimates and fused forms (`mul_add`, `rsqrt_estimate`, `fast_*`) are the exception, for
/// kernels held to a tolerance instead (the BSDF's).
pub(crate) trait Lanes:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// Number of lanes.
    const WIDTH: usize;
    /// A per-lane boolean.
    type Mask: Copy + BitAnd<Output = Self::Mask> + BitOr<Output = Self::Mask>;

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
    /// Rounded toward zero to an integer value, for `|self| < 2^31` (other lanes, NaN
    /// included, are unspecified and must be masked out).
    fn truncate(self) -> Self;
    /// The lanes' bits read as `i32` and converted to `f32` (exact below `2^24`).
    fn bits_to_float(self) -> Self;
    /// Integer-valued lanes converted to `i32`, returned as the bits of the lanes.
    fn float_to_bits(self) -> Self;
    /// `table[index]` per lane for integer-valued `index`, clamped into the table (NaN to
    /// 0); 0 for an empty table.
    fn gather(table: &[f32], index: Self) -> Self;

    /// `(table[i], table[i + 1])` per lane, `i` the integer-valued `index` clamped into
    /// `0..=table.len() - 2` (NaN to 0), for a table of at least two entries: two neighbours
    /// at once, as one 64-bit gather where the backend has it.
    #[inline(always)]
    fn gather_pair(table: &[f32], index: Self) -> (Self, Self) {
        gather_pair_by_gathers(table, index)
    }

    /// The four 16-bit floats packed in `table[i]` (lowest bits first), decoded as
    /// [`decode_f16`] does, per lane; `i` the integer-valued `index` clamped into the table
    /// (NaN to 0); zeros for an empty table. One 64-bit gather where the backend has it.
    #[inline(always)]
    fn gather_f16x4(table: &[u64], index: Self, multiplier: f32) -> [Self; 4] {
        gather_f16x4_by_lane(table, index, multiplier)
    }

    /// `self * b + c`, rounded once where the level has FMA (AVX2, AVX-512, NEON) and twice
    /// elsewhere (the scalar level, SSE2). Not for the bit-identical kernels.
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        self * b + c
    }
    /// `c - self * b`, rounded as [`Self::mul_add`].
    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        c - self * b
    }

    /// `1 / sqrt(self)` within 4e-4 relative for positive normal lanes (the hardware estimate,
    /// refined only where it is coarser; exact at one lane), for table coordinates.
    #[inline(always)]
    fn rsqrt_estimate(self) -> Self {
        self.fast_rsqrt()
    }
    /// `1 / sqrt(self)` within 1e-6 relative for positive normal lanes (a hardware estimate
    /// and one Newton step; exact at one lane). Not for the bit-identical kernels.
    #[inline(always)]
    fn fast_rsqrt(self) -> Self {
        Self::splat(1.0) / self.sqrt()
    }
    /// `1 / self` within 1e-6 relative for normal lanes (as [`Self::fast_rsqrt`]).
    #[inline(always)]
    fn fast_recip(self) -> Self {
        Self::splat(1.0) / self
    }

    #[inline(always)]
    fn lt(self, other: Self) -> Self::Mask {
        other.gt(self)
    }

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
    #[inline(always)]
    fn truncate(self) -> Self {
        self.trunc()
    }
    #[inline(always)]
    fn bits_to_float(self) -> Self {
        self.to_bits() as i32 as f32
    }
    #[inline(always)]
    fn float_to_bits(self) -> Self {
        f32::from_bits(self as i32 as u32)
    }
    #[inline(always)]
    fn gather(table: &[f32], index: Self) -> Self {
        gather_one(table, index)
    }
}

/// One lane of [`Lanes::gather`], for the backends without a gather instruction.
#[inline(always)]
pub(crate) fn gather_one(table: &[f32], index: f32) -> f32 {
    // `as` saturates and sends NaN to 0.
    let last = table.len().saturating_sub(1);
    table.get((index as usize).min(last)).copied().unwrap_or(0.0)
}

/// [`Lanes::gather_pair`] as two [`Lanes::gather`]s, for the backends without a 64-bit gather
/// (and for tables a 64-bit gather cannot index).
#[inline(always)]
pub(crate) fn gather_pair_by_gathers<S: Lanes>(table: &[f32], index: S) -> (S, S) {
    let index = S::select(index.ge(S::splat(0.0)), index, S::splat(0.0));
    let index = index.min(S::splat(table.len().saturating_sub(2) as f32));
    (S::gather(table, index), S::gather(table, index + S::splat(1.0)))
}

/// A non-negative 16-bit float (IEEE binary16 bits, sign clear) as `f32`, times
/// `multiplier`: its exponent and mantissa moved into `f32` position give the value times
/// `2^-112`, and `multiplier` carries that factor back (with any scale of the table). Exact
/// for every finite value; the backends decode with the same two steps.
#[inline(always)]
pub(crate) fn decode_f16(bits: u64, multiplier: f32) -> f32 {
    f32::from_bits(((bits as u32) << 13) & F16_IN_F32_BITS) * multiplier
}

/// Where [`decode_f16`] puts a binary16's exponent and mantissa in an `f32`.
pub(crate) const F16_IN_F32_BITS: u32 = 0x0fff_e000;

/// [`Lanes::gather_f16x4`] one lane at a time, through memory.
#[inline(always)]
pub(crate) fn gather_f16x4_by_lane<S: Lanes>(table: &[u64], index: S, multiplier: f32) -> [S; 4] {
    let mut lanes = [0.0f32; 32];
    index.store(&mut lanes);
    let mut values = [[0.0f32; 32]; 4];
    let last = table.len().saturating_sub(1);
    for (k, &i) in lanes[..S::WIDTH].iter().enumerate() {
        // `as` saturates and sends NaN to 0.
        let record = table.get((i as usize).min(last)).copied().unwrap_or(0);
        for (part, value) in values.iter_mut().enumerate() {
            value[k] = decode_f16(record >> (16 * part), multiplier);
        }
    }
    [S::load(&values[0]), S::load(&values[1]), S::load(&values[2]), S::load(&values[3])]
}

/// [`Lanes::gather`] one lane at a time, through memory.
#[inline(always)]
pub(crate) fn gather_by_lane<S: Lanes>(table: &[f32], index: S) -> S {
    let mut lanes = [0.0f32; 32];
    index.store(&mut lanes);
    for lane in &mut lanes[..S::WIDTH] {
        *lane = gather_one(table, *lane);
    }
    S::load(&lanes)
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

    /// [`Self::dot`] through [`Lanes::mul_add`] (not for the bit-identical kernels).
    #[inline(always)]
    pub fn fused_dot(self, o: Self) -> S {
        self.x.mul_add(o.x, self.y.mul_add(o.y, self.z * o.z))
    }

    /// [`Self::cross`] through [`Lanes::neg_mul_add`] (not for the bit-identical kernels).
    #[inline(always)]
    pub fn fused_cross(self, o: Self) -> Self {
        Self {
            x: o.y.neg_mul_add(self.z, self.y * o.z),
            y: o.z.neg_mul_add(self.x, self.z * o.x),
            z: o.x.neg_mul_add(self.y, self.x * o.y),
        }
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

/// Two vectors of `S` as one of twice the width: every operation runs on both halves, two
/// independent dependency chains that the CPU overlaps. For long, latency-bound kernels (the
/// BSDF sampler's Newton steps); the halves round exactly as `S` does.
#[derive(Clone, Copy)]
pub(crate) struct Pair<S>(pub S, pub S);

/// The per-lane booleans of a [`Pair`].
#[derive(Clone, Copy)]
pub(crate) struct PairMask<M>(M, M);

impl<M: BitAnd<Output = M>> BitAnd for PairMask<M> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        Self(self.0 & o.0, self.1 & o.1)
    }
}

impl<M: BitOr<Output = M>> BitOr for PairMask<M> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        Self(self.0 | o.0, self.1 | o.1)
    }
}

/// Implements a binary operator of [`Pair`] halfwise.
macro_rules! pair_operator {
    ($trait:ident, $method:ident) => {
        impl<S: Lanes> $trait for Pair<S> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                Self(self.0.$method(o.0), self.1.$method(o.1))
            }
        }
    };
}
pair_operator!(Add, add);
pair_operator!(Sub, sub);
pair_operator!(Mul, mul);
pair_operator!(Div, div);

impl<S: Lanes> Lanes for Pair<S> {
    const WIDTH: usize = 2 * S::WIDTH;
    type Mask = PairMask<S::Mask>;

    #[inline(always)]
    fn splat(value: f32) -> Self {
        Self(S::splat(value), S::splat(value))
    }
    #[inline(always)]
    fn load(values: &[f32]) -> Self {
        Self(S::load(values), S::load(&values[S::WIDTH..]))
    }
    #[inline(always)]
    fn store(self, values: &mut [f32]) {
        self.0.store(values);
        self.1.store(&mut values[S::WIDTH..]);
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Self(self.0.max(o.0), self.1.max(o.1))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Self(self.0.min(o.0), self.1.min(o.1))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self(self.0.sqrt(), self.1.sqrt())
    }
    #[inline(always)]
    fn and_bits(self, bits: u32) -> Self {
        Self(self.0.and_bits(bits), self.1.and_bits(bits))
    }
    #[inline(always)]
    fn bits_subtracted_from(self, bits: u32) -> Self {
        Self(self.0.bits_subtracted_from(bits), self.1.bits_subtracted_from(bits))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Self::Mask {
        PairMask(self.0.gt(o.0), self.1.gt(o.1))
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Self::Mask {
        PairMask(self.0.ge(o.0), self.1.ge(o.1))
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self::Mask {
        PairMask(self.0.le(o.0), self.1.le(o.1))
    }
    #[inline(always)]
    fn select(mask: Self::Mask, yes: Self, no: Self) -> Self {
        Self(S::select(mask.0, yes.0, no.0), S::select(mask.1, yes.1, no.1))
    }
    #[inline(always)]
    fn all(mask: Self::Mask) -> bool {
        S::all(mask.0) && S::all(mask.1)
    }
    #[inline(always)]
    fn truncate(self) -> Self {
        Self(self.0.truncate(), self.1.truncate())
    }
    #[inline(always)]
    fn bits_to_float(self) -> Self {
        Self(self.0.bits_to_float(), self.1.bits_to_float())
    }
    #[inline(always)]
    fn float_to_bits(self) -> Self {
        Self(self.0.float_to_bits(), self.1.float_to_bits())
    }
    #[inline(always)]
    fn gather(table: &[f32], index: Self) -> Self {
        Self(S::gather(table, index.0), S::gather(table, index.1))
    }
    #[inline(always)]
    fn gather_pair(table: &[f32], index: Self) -> (Self, Self) {
        let ((a0, b0), (a1, b1)) = (S::gather_pair(table, index.0), S::gather_pair(table, index.1));
        (Self(a0, a1), Self(b0, b1))
    }
    #[inline(always)]
    fn gather_f16x4(table: &[u64], index: Self, multiplier: f32) -> [Self; 4] {
        let [a0, b0, c0, d0] = S::gather_f16x4(table, index.0, multiplier);
        let [a1, b1, c1, d1] = S::gather_f16x4(table, index.1, multiplier);
        [Self(a0, a1), Self(b0, b1), Self(c0, c1), Self(d0, d1)]
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        Self(self.0.mul_add(b.0, c.0), self.1.mul_add(b.1, c.1))
    }
    #[inline(always)]
    fn neg_mul_add(self, b: Self, c: Self) -> Self {
        Self(self.0.neg_mul_add(b.0, c.0), self.1.neg_mul_add(b.1, c.1))
    }
    #[inline(always)]
    fn rsqrt_estimate(self) -> Self {
        Self(self.0.rsqrt_estimate(), self.1.rsqrt_estimate())
    }
    #[inline(always)]
    fn fast_rsqrt(self) -> Self {
        Self(self.0.fast_rsqrt(), self.1.fast_rsqrt())
    }
    #[inline(always)]
    fn fast_recip(self) -> Self {
        Self(self.0.fast_recip(), self.1.fast_recip())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every finite non-negative binary16 decodes to the value `half` gives it, exactly.
    #[test]
    fn decode_f16_is_exact_for_every_finite_non_negative_value() {
        for bits in 0..0x7c00u16 {
            let want = f64::from(half::f16::from_bits(bits).to_f32());
            let got = f64::from(decode_f16(u64::from(bits), 2f32.powi(112)));
            assert_eq!(got, want, "bits {bits:#06x}");
            // And with the table's scale folded into the multiplier.
            let got = f64::from(decode_f16(u64::from(bits), 2f32.powi(100)));
            assert_eq!(got, want * 2f64.powi(-12), "bits {bits:#06x} scaled");
        }
    }
}
