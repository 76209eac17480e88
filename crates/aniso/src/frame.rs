//! The local shading frame of section 3, and the unit direction of a vector (the rules that
//! make an input degenerate are in [`crate::limits`]).

use glam::Vec3;

use crate::limits::{PARALLEL_SINE_SQUARED, is_usable_length_squared, prescaled};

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
