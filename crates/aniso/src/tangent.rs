//! Brush tangent fields: the scratch direction at each point of a brushed surface.
//!
//! A field gives a tangent at a position; it need not be unit length nor lie in the tangent
//! plane: [`Frame::new`](crate::Frame::new) projects it there. A field that has no direction
//! at a point returns [`Vec3::ZERO`]; the models then give 0 (no specular term) at that point.

use glam::Vec3;

use crate::error::ParamError;
use crate::frame::direction;
use crate::lanes::{Lanes, V3};
use crate::point::{Kernel, point, zero};

/// A brush pattern: the scratch direction at a surface point.
pub trait TangentField {
    /// The tangent at `position` on a surface with normal `normal`. `Vec3::ZERO` where the
    /// pattern has no direction.
    fn tangent(&self, position: Vec3, normal: Vec3) -> Vec3;
}

fn unit(model: &'static str, name: &'static str, v: Vec3) -> Result<Vec3, ParamError> {
    direction(v).ok_or(ParamError::Degenerate { model, name })
}

fn finite(model: &'static str, name: &'static str, v: Vec3) -> Result<Vec3, ParamError> {
    if v.is_finite() { Ok(v) } else { Err(ParamError::Degenerate { model, name }) }
}

/// Scratches that run in circles about an axis: concentric on a face across the axis (the
/// cylinder's top, a knob, figure 9), around the side of a surface of revolution.
///
/// The tangent is `(p - centre) x axis`: on the cylinder's top at angle `theta` it is
/// `(-sin t, 0, cos t)`, the paper's `u` of eq. 15 and eq. 19. On the axis itself the
/// circles shrink to a point and the tangent is `Vec3::ZERO`: no brush direction, so the
/// specular term is 0 there (a single point of a disk's centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spun {
    centre: Vec3,
    axis: Vec3,
}

impl Spun {
    /// A field spun about the line through `centre` along `axis` (any non-zero length).
    pub fn new(centre: Vec3, axis: Vec3) -> Result<Self, ParamError> {
        Ok(Self { centre: finite("spun", "centre", centre)?, axis: unit("spun", "axis", axis)? })
    }
    /// A point on the spin axis.
    pub fn centre(&self) -> Vec3 {
        self.centre
    }
    /// The unit spin axis.
    pub fn axis(&self) -> Vec3 {
        self.axis
    }
}

impl TangentField for Spun {
    #[inline]
    fn tangent(&self, position: Vec3, _normal: Vec3) -> Vec3 {
        (position - self.centre).cross(self.axis)
    }
}

/// Record grooves: an Archimedean spiral about an axis, whose radius grows by `pitch` per
/// turn. `pitch = 0` gives [`Spun`]; a negative pitch winds the other way.
///
/// The tangent is `rho * phi_hat + (pitch / 2 pi) * rho_hat`, with `rho` the distance from the
/// axis; `Vec3::ZERO` on the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spiral {
    spun: Spun,
    pitch: f32,
}

impl Spiral {
    /// A spiral about the line through `centre` along `axis`, `pitch` radius gained per turn.
    pub fn new(centre: Vec3, axis: Vec3, pitch: f32) -> Result<Self, ParamError> {
        if !pitch.is_finite() {
            return Err(ParamError::Degenerate { model: "spiral", name: "pitch" });
        }
        Ok(Self { spun: Spun::new(centre, axis)?, pitch })
    }
    /// Radius gained per turn.
    pub fn pitch(&self) -> f32 {
        self.pitch
    }
}

impl TangentField for Spiral {
    #[inline]
    fn tangent(&self, position: Vec3, normal: Vec3) -> Vec3 {
        let around = self.spun.tangent(position, normal);
        let offset = position - self.spun.centre;
        let radial = offset - self.spun.axis * offset.dot(self.spun.axis);
        let rho = radial.length();
        if !(rho > 0.0) || !rho.is_finite() {
            return Vec3::ZERO;
        }
        around + radial * (self.pitch / (std::f32::consts::TAU * rho))
    }
}

/// Straight parallel scratches along one direction (a brushed plate; section 4.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear {
    direction: Vec3,
}

impl Linear {
    /// Scratches along `direction` (any non-zero length).
    pub fn new(direction: Vec3) -> Result<Self, ParamError> {
        Ok(Self { direction: unit("linear", "direction", direction)? })
    }
    /// The unit scratch direction.
    pub fn direction(&self) -> Vec3 {
        self.direction
    }
}

impl TangentField for Linear {
    #[inline]
    fn tangent(&self, _position: Vec3, _normal: Vec3) -> Vec3 {
        self.direction
    }
}

/// The caller's own tangent, from a function of position and normal.
#[derive(Debug, Clone, Copy)]
pub struct Explicit<F>(pub F);

impl<F: Fn(Vec3, Vec3) -> Vec3> TangentField for Explicit<F> {
    #[inline]
    fn tangent(&self, position: Vec3, normal: Vec3) -> Vec3 {
        (self.0)(position, normal)
    }
}

/// One of the data-described brush patterns, for scene descriptions and the C ABI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Brush {
    /// Concentric or around-the-axis brushing.
    Spun(Spun),
    /// Record grooves.
    Spiral(Spiral),
    /// Straight brushing.
    Linear(Linear),
}

impl TangentField for Brush {
    #[inline]
    fn tangent(&self, position: Vec3, normal: Vec3) -> Vec3 {
        match self {
            Self::Spun(field) => field.tangent(position, normal),
            Self::Spiral(field) => field.tangent(position, normal),
            Self::Linear(field) => field.tangent(position, normal),
        }
    }
}

/// A rotation of the brush direction about the normal by a fixed angle, as OpenPBR's and
/// Blender's tangent `rotation`: positive angles turn the tangent counter-clockwise seen from
/// above the surface (from `u` towards `normal x u`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotation {
    cos: f32,
    sin: f32,
}

impl Rotation {
    /// No rotation: tangents pass through unchanged.
    pub const NONE: Self = Self { cos: 1.0, sin: 0.0 };

    /// A rotation by `degrees` (finite; any number of turns).
    pub fn degrees(degrees: f32) -> Result<Self, ParamError> {
        if !degrees.is_finite() {
            return Err(ParamError::OutOfRange {
                model: "tangent",
                name: "rotation",
                value: degrees,
                low: f32::MIN,
                high: f32::MAX,
            });
        }
        let (sin, cos) = f64::from(degrees).to_radians().sin_cos();
        Ok(Self { cos: cos as f32, sin: sin as f32 })
    }

    /// The angle in degrees, in `(-180, 180]`.
    pub fn to_degrees(&self) -> f32 {
        f64::from(self.sin).atan2(f64::from(self.cos)).to_degrees() as f32
    }

    /// `tangent` projected into the plane of `normal` and turned about it: `cos t + sin (n x t)`
    /// with `n` unit and `t` the projection. Unchanged when this is [`Self::NONE`] or `normal`
    /// has no direction; zero where the tangent has no part across the normal.
    #[inline]
    pub fn apply(&self, tangent: Vec3, normal: Vec3) -> Vec3 {
        if *self == Self::NONE {
            return tangent;
        }
        let Some(n) = direction(normal) else { return tangent };
        let across = tangent - n * tangent.dot(n);
        across * self.cos + n.cross(across) * self.sin
    }
}

impl Default for Rotation {
    fn default() -> Self {
        Self::NONE
    }
}

#[inline(always)]
fn splat3<S: Lanes>(v: Vec3) -> V3<S> {
    V3 { x: S::splat(v.x), y: S::splat(v.y), z: S::splat(v.z) }
}

impl Spun {
    /// [`TangentField::tangent`] at `S::WIDTH` positions.
    #[inline(always)]
    fn tangent_lanes<S: Lanes>(&self, position: V3<S>) -> V3<S> {
        (position - splat3(self.centre)).cross(splat3(self.axis))
    }
}

impl Brush {
    /// [`TangentField::tangent`] at `S::WIDTH` positions, with the same operations (the normal
    /// is not needed by any brush).
    #[inline(always)]
    fn tangent_lanes<S: Lanes>(&self, position: V3<S>) -> V3<S> {
        match self {
            Self::Spun(field) => field.tangent_lanes(position),
            Self::Spiral(field) => {
                let axis = splat3::<S>(field.spun.axis);
                let offset = position - splat3(field.spun.centre);
                let radial = offset - axis.scale(offset.dot(axis));
                let rho = radial.dot(radial).sqrt();
                let spiral = field.spun.tangent_lanes(position)
                    + radial.scale(S::splat(field.pitch) / (S::splat(std::f32::consts::TAU) * rho));
                let has_direction = rho.gt(zero()) & rho.le(S::splat(f32::MAX));
                V3::select(has_direction, spiral, splat3(Vec3::ZERO))
            }
            Self::Linear(field) => splat3(field.direction),
        }
    }
}

/// The unit tangent of a [`Brush`] projected into the tangent plane (`Frame::new(normal,
/// field.tangent(..)).u`, or zero where there is no frame), per point. The batch driver's
/// `tangent` slot carries the positions (its `light` and `view` slots are not read).
pub(crate) struct UnitTangentKernel<'a>(pub(crate) &'a Brush);

impl Kernel<3> for UnitTangentKernel<'_> {
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, position: V3<S>, _light: V3<S>, _view: V3<S>) -> [S; 3] {
        let tangent = self.0.tangent_lanes(position);
        let point = point(normal, tangent, normal, normal);
        // `across` is the tangent's part across the normal; once normalized, projected once
        // more (as `Frame::new`: the first keeps about 1e-7 / sin(t, n) along the normal).
        let u = point.across.scale(point.across_squared.fast_rsqrt());
        let w = point.normal.scale(point.normal_squared.fast_rsqrt());
        let u = u - w.scale(u.dot(w));
        let u = u.scale(u.dot(u).fast_rsqrt());
        let ok = point.frame_ok;
        [S::select(ok, u.x, zero()), S::select(ok, u.y, zero()), S::select(ok, u.z, zero())]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spun_matches_the_papers_frames() {
        let field = Spun::new(Vec3::ZERO, Vec3::Y).unwrap();
        for t in [0.1f32, 1.0, 2.5, 4.0] {
            let u = Vec3::new(-t.sin(), 0.0, t.cos());
            let top = field.tangent(Vec3::new(t.cos(), 0.0, t.sin()) * 0.5, Vec3::Y).normalize();
            let side = field.tangent(Vec3::new(t.cos(), -0.3, t.sin()), Vec3::new(t.cos(), 0.0, t.sin()));
            assert!((top - u).length() < 1e-5);
            assert!((side.normalize() - u).length() < 1e-5);
        }
    }

    #[test]
    fn spun_on_axis_has_no_direction_and_gives_no_specular() {
        let field = Spun::new(Vec3::ZERO, Vec3::Y).unwrap();
        let tangent = field.tangent(Vec3::new(0.0, -0.5, 0.0), Vec3::Y);
        assert_eq!(tangent, Vec3::ZERO);
        let model = crate::Microfacet::default();
        assert_eq!(model.eval(Vec3::Y, tangent, Vec3::Y, Vec3::Y), 0.0);
        let spiral = Spiral::new(Vec3::ZERO, Vec3::Y, 0.01).unwrap();
        assert_eq!(spiral.tangent(Vec3::ZERO, Vec3::Y), Vec3::ZERO);
    }

    #[test]
    fn spiral_gains_pitch_per_turn() {
        let pitch = 0.05;
        let spiral = Spiral::new(Vec3::ZERO, Vec3::Y, pitch).unwrap();
        // Follow the groove once around and measure the radius gained.
        let mut p = Vec3::new(0.5, 0.0, 0.0);
        let steps = 20000;
        let mut angle = 0.0f32;
        let mut previous = p;
        while angle < std::f32::consts::TAU {
            let t = spiral.tangent(p, Vec3::Y).normalize();
            p += t * (std::f32::consts::TAU * 0.5 / steps as f32);
            let a0 = previous.z.atan2(previous.x);
            let a1 = p.z.atan2(p.x);
            let mut d = a0 - a1;
            if d < -std::f32::consts::PI {
                d += std::f32::consts::TAU;
            }
            if d > std::f32::consts::PI {
                d -= std::f32::consts::TAU;
            }
            angle += d.abs();
            previous = p;
        }
        let gained = p.length() - 0.5;
        assert!((gained - pitch).abs() < 2e-3, "gained {gained}");
    }

    #[test]
    fn rotation_turns_the_tangent_about_the_normal() {
        let quarter = Rotation::degrees(90.0).unwrap();
        assert!((quarter.apply(Vec3::X, Vec3::Z) - Vec3::Y).length() < 1e-6);
        // The part along the normal is dropped; the normal need not be unit.
        assert!((quarter.apply(Vec3::new(2.0, 0.0, 5.0), Vec3::Z * 3.0) - Vec3::new(0.0, 2.0, 0.0)).length() < 1e-5);
        let thirty = Rotation::degrees(30.0).unwrap();
        let (s, c) = 30f32.to_radians().sin_cos();
        assert!((thirty.apply(Vec3::X, Vec3::Z) - Vec3::new(c, s, 0.0)).length() < 1e-6);
        assert!((Rotation::degrees(390.0).unwrap().to_degrees() - 30.0).abs() < 1e-4);
        assert_eq!(Rotation::NONE.apply(Vec3::new(1.0, 2.0, 3.0), Vec3::Z), Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(quarter.apply(Vec3::X, Vec3::ZERO), Vec3::X);
        assert!(Rotation::degrees(f32::NAN).unwrap_err().to_string().contains("`rotation`"));
    }

    #[test]
    fn constructors_reject_degenerate_vectors() {
        assert!(Spun::new(Vec3::ZERO, Vec3::ZERO).is_err());
        assert!(Spun::new(Vec3::NAN, Vec3::Y).is_err());
        assert!(Linear::new(Vec3::new(f32::INFINITY, 0.0, 0.0)).is_err());
        assert!(Spiral::new(Vec3::ZERO, Vec3::Y, f32::NAN).is_err());
        let linear = Linear::new(Vec3::new(2.0, 0.0, 0.0)).unwrap();
        assert_eq!(linear.tangent(Vec3::ONE, Vec3::Y), Vec3::X);
        let explicit = Explicit(|p: Vec3, _n: Vec3| p);
        assert_eq!(explicit.tangent(Vec3::ONE, Vec3::Y), Vec3::ONE);
    }
}
