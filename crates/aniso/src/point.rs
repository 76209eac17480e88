//! The shading point shared by every model, in lane form: its inputs prescaled into range,
//! the frame of section 3 in unnormalized form, and which parts of it are degenerate. Also
//! the [`Kernel`] trait every model implements, and the textbook chord both models share.
//!
//! The textbook forms ([`crate::Microfacet::phi`] in a [`crate::Frame`],
//! [`crate::Ohira::chord`]) normalize every vector. The lane forms, in each model's module,
//! multiply eq. 9 and eq. 5 through by the squared lengths instead, so that one evaluation
//! needs only three square roots and one division (microfacet), one of each (Ohira). The
//! inputs are first scaled by exact powers of two ([`V3::prescaled`]), which every model
//! ignores, to keep the products in range. At one `f32` lane this is the scalar reference;
//! at 4, 8 or 16 lanes a SIMD backend, with the same operations in the same order.

use glam::Vec3;

use crate::lanes::{Lanes, V3};
use crate::limits::{IN_RANGE_MAX, IN_RANGE_MIN, MAX_LENGTH_SQUARED, MIN_LENGTH_SQUARED, PARALLEL_SINE_SQUARED};

/// Something evaluated per shading point into `K` outputs.
pub(crate) trait Kernel<const K: usize> {
    /// How many vectors the backends run per step: 1, 2 or 4 ([`crate::lanes::Pair`]s of
    /// them). More than one for long kernels whose dependency chains, not the arithmetic,
    /// bound their speed.
    const VECTORS: usize = 1;

    /// `S::WIDTH` points at once; at `S = f32`, the scalar reference.
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; K];

    /// One point, at the scalar level.
    #[inline]
    fn point(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> [f32; K] {
        let v3 = |v: Vec3| V3 { x: v.x, y: v.y, z: v.z };
        self.lanes::<f32>(v3(normal), v3(tangent), v3(light), v3(view))
    }
}

/// A squared length of a prescaled vector that has a direction (not zero, not NaN or inf).
#[inline(always)]
pub(crate) fn usable<S: Lanes>(length_squared: S) -> S::Mask {
    length_squared.ge(S::splat(MIN_LENGTH_SQUARED)) & length_squared.le(S::splat(MAX_LENGTH_SQUARED))
}

#[inline(always)]
pub(crate) fn zero<S: Lanes>() -> S {
    S::splat(0.0)
}

/// A shading point with its inputs prescaled and the frame in unnormalized form.
#[derive(Clone, Copy)]
pub(crate) struct Point<S: Lanes> {
    pub(crate) normal: V3<S>,
    pub(crate) light: V3<S>,
    pub(crate) view: V3<S>,
    /// `|N|^2`, `|L|^2`, `|E|^2`.
    pub(crate) normal_squared: S,
    pub(crate) light_squared: S,
    pub(crate) view_squared: S,
    /// `T |N|^2 - N (T.N)`: the tangent's part across the normal, `|N|^2` times (the frame's
    /// `u` direction), and `|across|^2`.
    pub(crate) across: V3<S>,
    pub(crate) across_squared: S,
    /// Normal, light and view have a direction.
    pub(crate) directions_ok: S::Mask,
    /// The frame exists: the normal and tangent have directions and are not parallel.
    pub(crate) frame_ok: S::Mask,
}

#[inline(always)]
fn in_range<S: Lanes>(length_squared: S) -> S::Mask {
    length_squared.ge(S::splat(IN_RANGE_MIN)) & length_squared.le(S::splat(IN_RANGE_MAX))
}

/// The vector and its squared length, prescaled in the lanes where it is out of range.
#[inline(always)]
fn brought_into_range<S: Lanes>(v: V3<S>, length_squared: S, fine: S::Mask) -> (V3<S>, S) {
    let scaled = v.prescaled();
    (V3::select(fine, v, scaled), S::select(fine, length_squared, scaled.dot(scaled)))
}

#[inline(always)]
pub(crate) fn point<S: Lanes>(normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> Point<S> {
    let (n2, t2, l2, v2) = (normal.dot(normal), tangent.dot(tangent), light.dot(light), view.dot(view));
    let fine = [in_range(n2), in_range(t2), in_range(l2), in_range(v2)];
    if S::all(fine[0] & fine[1] & fine[2] & fine[3]) {
        return frame_point::<S, false>([normal, tangent, light, view], [n2, t2, l2, v2], fine[0]);
    }
    let (normal, n2) = brought_into_range(normal, n2, fine[0]);
    let (tangent, t2) = brought_into_range(tangent, t2, fine[1]);
    let (light, l2) = brought_into_range(light, l2, fine[2]);
    let (view, v2) = brought_into_range(view, v2, fine[3]);
    frame_point::<S, true>([normal, tangent, light, view], [n2, t2, l2, v2], fine[0])
}

/// The rest of [`point`], for vectors in range. `CHECKED` tests that each vector has a
/// direction; without it every lane of every vector is known to be in range (`all_in_range`
/// is then an all-true mask), so each has one.
#[inline(always)]
fn frame_point<S: Lanes, const CHECKED: bool>(vectors: [V3<S>; 4], squared: [S; 4], all_in_range: S::Mask) -> Point<S> {
    let [normal, tangent, light, view] = vectors;
    let [normal_squared, tangent_squared, light_squared, view_squared] = squared;
    let across = tangent.scale(normal_squared) - normal.scale(tangent.dot(normal));
    let across_squared = across.dot(across);
    // |across|^2 = |T|^2 |N|^4 sin^2(T, N).
    let not_parallel =
        across_squared.gt(S::splat(PARALLEL_SINE_SQUARED) * tangent_squared * (normal_squared * normal_squared));
    let (directions_ok, frame_ok) = if CHECKED {
        let normal_ok = usable(normal_squared);
        (
            normal_ok & usable(light_squared) & usable(view_squared),
            normal_ok & usable(tangent_squared) & usable(across_squared) & not_parallel,
        )
    } else {
        // In range, so usable; and not_parallel bounds |across|^2 below by a normal number.
        (all_in_range, not_parallel)
    };
    Point {
        normal,
        light,
        view,
        normal_squared,
        light_squared,
        view_squared,
        across,
        across_squared,
        directions_ok,
        frame_ok,
    }
}

/// `numerator / denominator` where `ok` and the quotient is finite and `>= 0`, else 0.
#[inline(always)]
pub(crate) fn guarded_quotient<S: Lanes>(ok: S::Mask, numerator: S, denominator: S) -> S {
    let value = numerator / denominator;
    S::select(ok & value.ge(zero()) & value.le(S::splat(f32::MAX)), value, zero())
}

/// The textbook chord shared by eq. 9 and eq. 5:
/// `2 k_w x_w / (k_u^2 x_u^2 + k_v^2 x_v^2 + x_w^2)`, with `x` in frame components. Returns 0
/// where `x_w <= 0` or the value is not finite.
#[inline]
pub(crate) fn ellipsoid_chord(local: Vec3, along_squared: f32, across_squared: f32, two_w: f32) -> f32 {
    if !(local.z > 0.0) {
        return 0.0;
    }
    let denominator = along_squared * (local.x * local.x) + across_squared * (local.y * local.y) + local.z * local.z;
    let chord = (two_w * local.z) / denominator;
    if (0.0..=f32::MAX).contains(&chord) { chord } else { 0.0 }
}
