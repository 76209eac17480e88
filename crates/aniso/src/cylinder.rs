//! The paper's brushed cylinder (section 4.2, figure 9) in the paper's own coordinates:
//! origin at the top face's centre, `y` the axis, `x` and `z` in the top face. The top is
//! brushed concentrically and the side around the axis: one [`Spun`] field about `y`.
//!
//! A top point and a side point at angle `theta` from `x` share a half-plane.

use glam::Vec3;

use crate::frame::{Frame, direction};
use crate::model::Specular;
use crate::tangent::{Spun, TangentField};

/// A face of the cylinder.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Face {
    /// The top, `y = 0`, normal `(0, 1, 0)`, brushed concentrically.
    Top,
    /// The side, normal `(cos t, 0, sin t)`, brushed around the axis.
    Side,
}

/// The brush field of the whole cylinder: spun about the `y` axis through the origin.
pub fn brush() -> Spun {
    Spun::new(Vec3::ZERO, Vec3::Y).expect("the y axis is a valid spin axis")
}

/// A point of `face` at angle `theta`: radius 1/2 on the top, height -1/2 on the side (any
/// point of the same half-plane has the same frame).
pub fn point(face: Face, theta: f32) -> Vec3 {
    let (sin, cos) = theta.sin_cos();
    match face {
        Face::Top => Vec3::new(0.5 * cos, 0.0, 0.5 * sin),
        Face::Side => Vec3::new(cos, -0.5, sin),
    }
}

/// The surface normal of `face` at angle `theta`.
pub fn normal(face: Face, theta: f32) -> Vec3 {
    let (sin, cos) = theta.sin_cos();
    match face {
        Face::Top => Vec3::Y,
        Face::Side => Vec3::new(cos, 0.0, sin),
    }
}

/// The microfacet frame at angle `theta`, from the normal and the spun tangent. It equals
/// eq. 15 on the top, `u = (-sin t, 0, cos t)`, `v = (cos t, 0, sin t)`, `w = (0, 1, 0)`, and
/// eq. 19 on the side, `u = (-sin t, 0, cos t)`, `v = (0, -1, 0)`, `w = (cos t, 0, sin t)`.
pub fn frame(face: Face, theta: f32) -> Frame {
    let n = normal(face, theta);
    Frame::new(n, brush().tangent(point(face, theta), n)).expect("cylinder frames are never degenerate")
}

/// `alpha` of eq. 18 and eq. 22: `tan(alpha) = h_z / h_x`, in `(-pi, pi]`.
pub fn alpha(h: Vec3) -> f32 {
    h.z.atan2(h.x)
}

/// `theta` at `index` of `samples` equal steps over a full turn.
pub fn sample_angle(index: usize, samples: usize) -> f32 {
    std::f32::consts::TAU * index as f32 / samples as f32
}

/// The highlight centre on `face` for a distant light and eye: the `theta` (of `samples`
/// equal steps over a turn) where the specular factor is largest, counting only points where
/// the light and the eye are both above the surface. `None` when the factor is 0 everywhere.
pub fn highlight_centre(model: &Specular, face: Face, light: Vec3, eye: Vec3, samples: usize) -> Option<f32> {
    let (light, eye) = (direction(light)?, direction(eye)?);
    let mut best: Option<(f32, f32)> = None;
    for index in 0..samples {
        let theta = sample_angle(index, samples);
        let normal = normal(face, theta);
        if normal.dot(light) <= 0.0 || normal.dot(eye) <= 0.0 {
            continue;
        }
        let value = model.eval(normal, brush().tangent(point(face, theta), normal), light, eye);
        if value > 0.0 && best.is_none_or(|(_, top)| value > top) {
            best = Some((theta, value));
        }
    }
    best.map(|(theta, _)| theta)
}

/// The signed difference `a - b` of two angles, wrapped into `(-pi, pi]`.
pub fn angle_difference(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(std::f32::consts::TAU);
    if d > std::f32::consts::PI { d - std::f32::consts::TAU } else { d }
}

/// The top face is symmetric under `theta -> theta + pi` (eq. 18): the one of `theta`,
/// `theta + pi` nearest `reference`.
pub fn fold_half_turn(theta: f32, reference: f32) -> f32 {
    let other = theta + std::f32::consts::PI;
    if angle_difference(theta, reference).abs() <= angle_difference(other, reference).abs() {
        theta.rem_euclid(std::f32::consts::TAU)
    } else {
        other.rem_euclid(std::f32::consts::TAU)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_the_papers_eq_15_and_19() {
        for theta in [0.0f32, 0.7, 2.0, 3.5, 5.9] {
            let (s, c) = theta.sin_cos();
            let top = frame(Face::Top, theta);
            let side = frame(Face::Side, theta);
            let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-5;
            assert!(close(top.u, Vec3::new(-s, 0.0, c)) && close(top.v, Vec3::new(c, 0.0, s)) && close(top.w, Vec3::Y));
            assert!(
                close(side.u, Vec3::new(-s, 0.0, c)) && close(side.v, -Vec3::Y) && close(side.w, Vec3::new(c, 0.0, s))
            );
        }
    }

    #[test]
    fn angle_helpers() {
        assert!((angle_difference(0.1, 6.2) - (0.1 + std::f32::consts::TAU - 6.2)).abs() < 1e-5);
        assert!((fold_half_turn(4.0, 1.0) - (4.0 - std::f32::consts::PI)).abs() < 1e-5);
    }
}
