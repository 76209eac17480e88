//! The local shading frame of section 3, and the unit direction of a vector (the rules that
//! make an input degenerate are in [`crate::limits`]); both also in lanes.

use glam::Vec3;

use crate::lanes::{Lanes, V3};
use crate::limits::{IN_RANGE_MAX, IN_RANGE_MIN, PARALLEL_SINE_SQUARED, is_usable_length_squared, prescaled};
use crate::point::{usable, zero};

/// The unit vector along `v`, or `None` when `v` is degenerate (zero, NaN, ±inf).
#[inline]
pub fn direction(v: Vec3) -> Option<Vec3> {
    let v = prescaled(v);
    let length_squared = v.length_squared();
    is_usable_length_squared(length_squared).then(|| v * length_squared.sqrt().recip())
}

/// A right-handed orthonormal frame at a shading point (section 3, figure 5):
/// `u` along the scratches, `v` across them, `w` the surface normal; `u x v = w`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Along the scratches (the paper's `U`; Ohira's scratch direction `M`).
    pub u: Vec3,
    /// Across the scratches (the paper's `V`), `w x u`.
    pub v: Vec3,
    /// The unit normal (the paper's `W = N`).
    pub w: Vec3,
}

impl Frame {
    /// Builds the frame from a normal and a brush tangent; neither needs unit length.
    ///
    /// `w = normalize(normal)`, `u` = the tangent projected into the tangent plane (twice, so
    /// that `u.w` stays at rounding level) and normalized, `v = w x u`. Returns `None` when the normal or the tangent is degenerate
    /// or the tangent is parallel to the normal (see [`PARALLEL_SINE_SQUARED`]).
    #[inline]
    pub fn new(normal: Vec3, tangent: Vec3) -> Option<Self> {
        let w = direction(normal)?;
        let tangent = prescaled(tangent);
        let tangent_length_squared = tangent.length_squared();
        if !is_usable_length_squared(tangent_length_squared) {
            return None;
        }
        let across = tangent - w * tangent.dot(w);
        let across_length_squared = across.length_squared();
        if !is_usable_length_squared(across_length_squared)
            || across_length_squared <= tangent_length_squared * PARALLEL_SINE_SQUARED
        {
            return None;
        }
        let u = across * across_length_squared.sqrt().recip();
        // Project once more: for a tangent close to the normal the first projection keeps a
        // rounding error of about 1e-7 / sin(t, n) along w; the second removes it.
        let u = u - w * u.dot(w);
        let u = u * u.length_squared().sqrt().recip();
        Some(Self { u, v: w.cross(u), w })
    }

    /// The components `(d.u, d.v, d.w)` of `d` in this frame.
    #[inline]
    pub fn to_local(&self, d: Vec3) -> Vec3 {
        Vec3::new(d.dot(self.u), d.dot(self.v), d.dot(self.w))
    }
}

/// `v` prescaled into range (see `crate::point`) unless every lane already is, its squared
/// length and whether it has a direction (every lane does when all are in range).
#[inline(always)]
pub(crate) fn in_range<S: Lanes>(v: V3<S>) -> (V3<S>, S, S::Mask) {
    let length_squared = v.fused_dot(v);
    if S::all(length_squared.ge(S::splat(IN_RANGE_MIN)) & length_squared.le(S::splat(IN_RANGE_MAX))) {
        return (v, length_squared, zero::<S>().le(zero()));
    }
    let v = v.prescaled();
    let length_squared = v.fused_dot(v);
    (v, length_squared, usable(length_squared))
}

/// The unit vector along `v` and whether `v` has a direction, in lanes.
#[inline(always)]
pub(crate) fn unit<S: Lanes>(v: V3<S>) -> (V3<S>, S::Mask) {
    let (v, length_squared, ok) = in_range(v);
    (v.scale(length_squared.fast_rsqrt()), ok)
}

/// [`Frame`] in lanes (`u` along the scratches, `w` the normal), with the lanes where it
/// exists.
#[derive(Clone, Copy)]
pub(crate) struct LaneFrame<S: Lanes> {
    pub(crate) u: V3<S>,
    pub(crate) v: V3<S>,
    pub(crate) w: V3<S>,
    pub(crate) ok: S::Mask,
}

impl<S: Lanes> LaneFrame<S> {
    #[inline(always)]
    pub(crate) fn new(normal: V3<S>, tangent: V3<S>) -> Self {
        let (w, normal_ok) = unit(normal);
        let (tangent, tangent2, tangent_ok) = in_range(tangent);
        let along = tangent.fused_dot(w);
        let across = V3 {
            x: w.x.neg_mul_add(along, tangent.x),
            y: w.y.neg_mul_add(along, tangent.y),
            z: w.z.neg_mul_add(along, tangent.z),
        };
        let across2 = across.fused_dot(across);
        // A usable tangent is at least 2^-8 long squared, so this also makes `across` usable.
        let ok = normal_ok & tangent_ok & across2.gt(S::splat(PARALLEL_SINE_SQUARED) * tangent2);
        let u = across.scale(across2.fast_rsqrt());
        Self { u, v: w.fused_cross(u), w, ok }
    }

    /// The components of `d` in this frame.
    #[inline(always)]
    pub(crate) fn to_local(self, d: V3<S>) -> V3<S> {
        V3 { x: d.fused_dot(self.u), y: d.fused_dot(self.v), z: d.fused_dot(self.w) }
    }

    /// The vector with components `d` in this frame.
    #[inline(always)]
    pub(crate) fn to_world(self, d: V3<S>) -> V3<S> {
        let (u, v, w) = (self.u, self.v, self.w);
        V3 {
            x: u.x.mul_add(d.x, v.x.mul_add(d.y, w.x * d.z)),
            y: u.y.mul_add(d.x, v.y.mul_add(d.y, w.y * d.z)),
            z: u.z.mul_add(d.x, v.z.mul_add(d.y, w.z * d.z)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_right_handed_and_orthonormal() {
        let frame = Frame::new(Vec3::new(0.0, 3.0, 0.0), Vec3::new(1.0, 0.5, 0.0)).unwrap();
        assert!((frame.u.cross(frame.v) - frame.w).length() < 1e-6);
        assert!((frame.u - Vec3::X).length() < 1e-6);
        assert!((frame.w - Vec3::Y).length() < 1e-6);
        assert!(frame.u.dot(frame.w).abs() < 1e-6);
    }

    #[test]
    fn a_tangent_near_the_normal_still_gives_an_orthonormal_frame() {
        let n = Vec3::new(-1.0, 8e-11, 0.0);
        let t = Vec3::new(-1.0, 2e-5, 1e-10);
        let frame = Frame::new(n, t).unwrap();
        assert!(frame.u.dot(frame.w).abs() < 1e-6, "{}", frame.u.dot(frame.w));
        assert!((frame.u.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn degenerate_inputs_give_no_frame() {
        let n = Vec3::Y;
        assert!(Frame::new(Vec3::ZERO, Vec3::X).is_none());
        assert!(Frame::new(n, Vec3::ZERO).is_none());
        assert!(Frame::new(n, Vec3::new(0.0, 2.0, 0.0)).is_none());
        assert!(Frame::new(n, Vec3::new(f32::NAN, 0.0, 1.0)).is_none());
        assert!(Frame::new(Vec3::new(0.0, f32::INFINITY, 0.0), Vec3::X).is_none());
        // Length alone never makes a vector degenerate.
        for scale in [1e-40f32, 1e-20, 1e20, f32::MAX] {
            let frame = Frame::new(Vec3::new(0.0, scale, 0.0), Vec3::new(scale, 0.0, 0.0)).unwrap();
            assert!((frame.w - Vec3::Y).length() < 1e-6 && (frame.u - Vec3::X).length() < 1e-6);
        }
    }
}
