//! The models written once over [`Lanes`], mirroring the scalar reference operation by
//! operation (same IEEE operations, same order), and the loop that feeds them a batch.

use glam::Vec3;

use super::lanes::{Lanes, V3};
use crate::batch::{ShadingBatch, Soa3};
use crate::frame::{MAX_LENGTH_SQUARED, MIN_LENGTH_SQUARED, PARALLEL_SINE_SQUARED};
use crate::microfacet::MIN_HALF_VECTOR_LENGTH_SQUARED;
use crate::ohira::PARALLEL_MIRROR_SINE_SQUARED;
use crate::{Material, Microfacet, Ohira, Specular};

/// Something evaluated per shading point into `K` outputs: the scalar reference and its
/// lane form.
pub(crate) trait Kernel<const K: usize> {
    /// The scalar reference for one point.
    fn point(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> [f32; K];
    /// The same for `S::WIDTH` points.
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; K];
}

/// The widest lane count of any backend.
const MAX_WIDTH: usize = 16;

#[inline(always)]
fn load3<S: Lanes>(soa: &Soa3<'_>, start: usize) -> V3<S> {
    V3 { x: S::load(&soa.x[start..]), y: S::load(&soa.y[start..]), z: S::load(&soa.z[start..]) }
}

#[inline(always)]
fn load_padded<S: Lanes>(padded: &[[f32; MAX_WIDTH]; 12], first: usize) -> V3<S> {
    V3 { x: S::load(&padded[first]), y: S::load(&padded[first + 1]), z: S::load(&padded[first + 2]) }
}

/// Runs `kernel` over a batch whose lengths were checked (`out[k].len()` = batch length).
/// Full chunks are loaded in place; the tail is copied into zero-padded buffers (zero vectors
/// are degenerate, so padding lanes compute 0) and only its real lanes are stored.
#[inline(always)]
pub(super) fn drive<S: Lanes, const K: usize, F: Kernel<K>>(
    kernel: &F,
    input: &ShadingBatch<'_>,
    mut out: [&mut [f32]; K],
) {
    let n = out[0].len();
    let full = n - n % S::WIDTH;
    let mut start = 0;
    while start < full {
        let values = kernel.lanes(
            load3::<S>(&input.normal, start),
            load3::<S>(&input.tangent, start),
            load3::<S>(&input.light, start),
            load3::<S>(&input.view, start),
        );
        for (slot, value) in out.iter_mut().zip(values) {
            value.store(&mut slot[start..]);
        }
        start += S::WIDTH;
    }
    let tail = n - full;
    if tail == 0 {
        return;
    }
    let mut padded = [[0.0f32; MAX_WIDTH]; 12];
    let sources = [input.normal, input.tangent, input.light, input.view]
        .into_iter()
        .flat_map(|soa| [soa.x, soa.y, soa.z]);
    for (buffer, source) in padded.iter_mut().zip(sources) {
        buffer[..tail].copy_from_slice(&source[full..]);
    }
    let values = kernel.lanes(
        load_padded::<S>(&padded, 0),
        load_padded::<S>(&padded, 3),
        load_padded::<S>(&padded, 6),
        load_padded::<S>(&padded, 9),
    );
    for (slot, value) in out.iter_mut().zip(values) {
        let mut buffer = [0.0f32; MAX_WIDTH];
        value.store(&mut buffer);
        slot[full..].copy_from_slice(&buffer[..tail]);
    }
}

#[inline(always)]
fn usable<S: Lanes>(length_squared: S) -> S::Mask {
    length_squared.ge(S::splat(MIN_LENGTH_SQUARED)) & length_squared.le(S::splat(MAX_LENGTH_SQUARED))
}

/// `crate::frame::direction`: the unit vector and whether it exists.
#[inline(always)]
fn direction<S: Lanes>(v: V3<S>) -> (V3<S>, S::Mask) {
    let length_squared = v.dot(v);
    (v.scale(S::splat(1.0) / length_squared.sqrt()), usable(length_squared))
}

/// The surface frame (`Frame::new`) and the unit light and view directions.
#[derive(Clone, Copy)]
struct Geometry<S: Lanes> {
    w: V3<S>,
    u: V3<S>,
    light: V3<S>,
    view: V3<S>,
    /// Normal, light and view all have a direction.
    directions_ok: S::Mask,
    /// The frame exists (normal and tangent usable, not parallel).
    frame_ok: S::Mask,
}

#[inline(always)]
fn geometry<S: Lanes>(normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> Geometry<S> {
    let (w, normal_ok) = direction(normal);
    let tangent_length_squared = tangent.dot(tangent);
    let across = tangent - w.scale(tangent.dot(w));
    let across_length_squared = across.dot(across);
    let tangent_ok = usable(tangent_length_squared)
        & usable(across_length_squared)
        & across_length_squared.gt(tangent_length_squared * S::splat(PARALLEL_SINE_SQUARED));
    let (light, light_ok) = direction(light);
    let (view, view_ok) = direction(view);
    Geometry {
        w,
        u: across.scale(S::splat(1.0) / across_length_squared.sqrt()),
        light,
        view,
        directions_ok: normal_ok & light_ok & view_ok,
        frame_ok: normal_ok & tangent_ok,
    }
}

/// `ellipsoid_chord`: `2 k_w x_w / (k_u^2 x_u^2 + k_v^2 x_v^2 + x_w^2)`, 0 where `x_w <= 0`
/// or not finite.
#[inline(always)]
fn ellipsoid_chord<S: Lanes>(local: V3<S>, along_squared: f32, across_squared: f32, two_w: S) -> S {
    let denominator =
        S::splat(along_squared) * (local.x * local.x) + S::splat(across_squared) * (local.y * local.y) + local.z * local.z;
    let chord = (two_w * local.z) / denominator;
    let ok = local.z.gt(S::splat(0.0)) & chord.ge(S::splat(0.0)) & chord.le(S::splat(f32::MAX));
    S::select(ok, chord, S::splat(0.0))
}

#[inline(always)]
fn to_local<S: Lanes>(d: V3<S>, u: V3<S>, v: V3<S>, w: V3<S>) -> V3<S> {
    V3 { x: d.dot(u), y: d.dot(v), z: d.dot(w) }
}

/// `Microfacet::eval_in_frame`, eq. 9 with `H = L + E`.
#[inline(always)]
fn microfacet<S: Lanes>(model: &Microfacet, g: &Geometry<S>) -> S {
    let h = g.light + g.view;
    let length_squared = h.dot(h);
    let ok = g.directions_ok
        & g.frame_ok
        & length_squared.gt(S::splat(MIN_HALF_VECTOR_LENGTH_SQUARED))
        & usable(length_squared);
    let v = g.w.cross(g.u);
    let length = length_squared.sqrt();
    let phi = ellipsoid_chord(to_local(h, g.u, v, g.w), model.along_squared, model.across_squared, S::splat(model.two_c) * length);
    S::select(ok, phi, S::splat(0.0))
}

/// `Ohira::eval_in_frame`, eq. 1-5.
#[inline(always)]
fn ohira<S: Lanes>(model: &Ohira, g: &Geometry<S>) -> S {
    let mirror = g.w.scale(S::splat(2.0) * g.w.dot(g.light)) - g.light;
    let (w, mirror_ok) = direction(mirror);
    let across_scratches = w.cross(g.u);
    let not_parallel = across_scratches.dot(across_scratches).gt(S::splat(PARALLEL_MIRROR_SINE_SQUARED));
    let across = V3::select(not_parallel, across_scratches, w.cross(g.w));
    let across_length_squared = across.dot(across);
    let v = across.scale(S::splat(1.0) / across_length_squared.sqrt());
    let u = v.cross(w);
    let ok = g.directions_ok & g.frame_ok & mirror_ok & usable(across_length_squared);
    let rho = ellipsoid_chord(to_local(g.view, u, v, w), model.along_squared, model.across_squared, S::splat(model.two_r));
    S::select(ok, rho, S::splat(0.0))
}

impl Kernel<1> for Microfacet {
    #[inline(always)]
    fn point(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> [f32; 1] {
        [self.eval(normal, tangent, light, view)]
    }
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 1] {
        [microfacet(self, &geometry(normal, tangent, light, view))]
    }
}

impl Kernel<1> for Ohira {
    #[inline(always)]
    fn point(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> [f32; 1] {
        [self.eval(normal, tangent, light, view)]
    }
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 1] {
        [ohira(self, &geometry(normal, tangent, light, view))]
    }
}

/// `Material::shade`: eq. 7 with its hemisphere masking.
impl Kernel<3> for Material {
    #[inline(always)]
    fn point(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> [f32; 3] {
        self.shade(normal, tangent, light, view).to_array()
    }
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 3] {
        let g = geometry(normal, tangent, light, view);
        let zero = S::splat(0.0);
        let cos_light = g.w.dot(g.light);
        let cos_view = g.w.dot(g.view);
        let specular = match self.model() {
            Specular::Microfacet(model) => microfacet(model, &g),
            Specular::Ohira(model) => ohira(model, &g),
        };
        let specular = S::select(g.directions_ok & cos_light.gt(zero) & cos_view.gt(zero), specular, zero);
        let cos_light = S::select(g.directions_ok, cos_light.max(zero), zero);
        let lit = S::splat(self.ambient()) + S::splat(self.diffuse()) * cos_light;
        let specular = S::splat(self.specular()) * specular;
        let (colour, specular_colour) = (self.colour(), self.specular_colour());
        [
            lit * (S::splat(colour.x) + specular * S::splat(specular_colour.x)),
            lit * (S::splat(colour.y) + specular * S::splat(specular_colour.y)),
            lit * (S::splat(colour.z) + specular * S::splat(specular_colour.z)),
        ]
    }
}
