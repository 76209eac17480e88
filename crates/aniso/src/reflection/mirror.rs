//! A normalized lobe about the mirror direction of the eye, over any [`MirrorLobe`]:
//! `f / F = lobe(L)` in the frame `W = R = 2 (n.E) n - E`, `V = normalize(W x T)` with `T = u`
//! the scratch direction, `U = V x W`; where `R` is along the scratches, `V = normalize(W x N)`
//! (eq. 5 with `L` and `E` exchanged, so that `L` is sampled from `E`). Not reciprocal.

use glam::DVec3;

use super::{MirrorLobe, Reflection, half_vector};
use crate::frame::LaneFrame;
use crate::lane_math::{negate, splat};
use crate::lanes::{Lanes, V3};
use crate::point::zero;

/// The lobe frame `(U, V, W)` about the mirror direction of the unit local eye `e`.
pub(crate) fn frame(e: DVec3) -> (DVec3, DVec3, DVec3) {
    let w = DVec3::new(-e.x, -e.y, e.z);
    let across = w.cross(DVec3::X);
    let v = if across.length_squared() > 1e-20 { across.normalize() } else { w.cross(DVec3::Z).normalize() };
    (v.cross(w), v, w)
}

/// [`frame`] in lanes (its `ok` is every lane: the eye is above the surface wherever it is
/// used).
#[inline(always)]
pub(crate) fn lane_frame<S: Lanes>(e: V3<S>) -> LaneFrame<S> {
    let w = V3 { x: negate(e.x), y: negate(e.y), z: e.z };
    // W x (1, 0, 0) = (0, W_z, -W_y); W x (0, 0, 1) = (W_y, -W_x, 0).
    let across2 = w.z * w.z + w.y * w.y;
    let along = across2.gt(splat(1e-20));
    let v = V3::select(along, V3 { x: zero(), y: w.z, z: negate(w.y) }, V3 { x: w.y, y: negate(w.x), z: zero() });
    let v = v.scale(v.dot(v).fast_rsqrt());
    LaneFrame { u: v.cross(w), v, w, ok: w.z.ge(w.z) }
}

/// A lobe `L` about the mirror direction.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AboutMirror<L>(pub(crate) L);

impl<L: MirrorLobe> Reflection for AboutMirror<L> {
    fn value_pdf(&self, l: DVec3, e: DVec3, _h: DVec3, with_pdf: bool) -> (f64, f64) {
        let (u, v, w) = frame(e);
        let d = DVec3::new(l.dot(u), l.dot(v), l.dot(w));
        let value = if d.z > 0.0 { self.0.value(d) } else { 0.0 };
        (value, if with_pdf && d.z > 0.0 { self.0.density(d) } else { 0.0 })
    }

    fn sample(&self, e: DVec3, u1: f64, u2: f64) -> Option<DVec3> {
        let (u, v, w) = frame(e);
        let d = self.0.sample(u1, u2);
        Some(u * d.x + v * d.y + w * d.z)
    }

    #[inline(always)]
    fn value_pdf_lanes<S: Lanes, const PDF: bool>(&self, l: V3<S>, e: V3<S>) -> (S, S, S) {
        let (_, eh) = half_vector(l, e);
        let d = lane_frame(e).to_local(l);
        let lobe_ok = d.z.gt(zero());
        let (value, density) = self.0.value_density_lanes::<S, PDF>(d);
        let pdf = if PDF { S::select(lobe_ok, density, zero()) } else { zero() };
        (S::select(lobe_ok, value, zero()), pdf, eh)
    }

    #[inline(always)]
    fn sample_lanes<S: Lanes>(&self, e: V3<S>, u1: S, u2: S, ok: S::Mask) -> (V3<S>, S::Mask) {
        let d = self.0.sample_lanes(u1, u2);
        let frame = lane_frame(e);
        let l = frame.u.scale(d.x) + frame.v.scale(d.y) + frame.w.scale(d.z);
        (l, ok & l.z.gt(zero()))
    }
}
