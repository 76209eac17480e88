//! The models' production form, written once over [`Lanes`]: at one `f32` lane it is the
//! scalar reference, at 4, 8 or 16 lanes a SIMD backend, with the same operations in the same
//! order. Also the loop that feeds a batch to it.
//!
//! The textbook forms ([`Microfacet::phi`] in a [`crate::Frame`], [`Ohira::chord`]) normalize
//! every vector. Here eq. 9 and eq. 5 are multiplied through by the squared lengths instead, so
//! that one evaluation needs only three square roots and one division (microfacet), one of
//! each (Ohira). The inputs are first scaled by exact powers of two
//! ([`V3::prescaled`]), which every model ignores, to keep the products in range.

use glam::Vec3;

use super::lanes::{Lanes, V3};
use crate::batch::{ShadingBatch, Soa3};
use crate::frame::{MAX_LENGTH_SQUARED, MIN_LENGTH_SQUARED, PARALLEL_SINE_SQUARED};
use crate::microfacet::MIN_HALF_VECTOR_LENGTH_SQUARED;
use crate::ohira::PARALLEL_MIRROR_SINE_SQUARED;
use crate::{Material, Microfacet, Ohira, Specular};

/// Something evaluated per shading point into `K` outputs.
pub(crate) trait Kernel<const K: usize> {
    /// `S::WIDTH` points at once; at `S = f32`, the scalar reference.
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; K];

    /// One point, at the scalar level.
    #[inline]
    fn point(&self, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> [f32; K] {
        let v3 = |v: Vec3| V3 { x: v.x, y: v.y, z: v.z };
        self.lanes::<f32>(v3(normal), v3(tangent), v3(light), v3(view))
    }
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
    let sources =
        [input.normal, input.tangent, input.light, input.view].into_iter().flat_map(|soa| [soa.x, soa.y, soa.z]);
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

/// A squared length of a prescaled vector that has a direction (not zero, not NaN or inf).
#[inline(always)]
fn usable<S: Lanes>(length_squared: S) -> S::Mask {
    length_squared.ge(S::splat(MIN_LENGTH_SQUARED)) & length_squared.le(S::splat(MAX_LENGTH_SQUARED))
}

#[inline(always)]
fn zero<S: Lanes>() -> S {
    S::splat(0.0)
}

/// A shading point with its inputs prescaled and the frame in unnormalized form.
#[derive(Clone, Copy)]
struct Point<S: Lanes> {
    normal: V3<S>,
    light: V3<S>,
    view: V3<S>,
    /// `|N|^2`, `|L|^2`, `|E|^2`.
    normal_squared: S,
    light_squared: S,
    view_squared: S,
    /// `T |N|^2 - N (T.N)`: the tangent's part across the normal, `|N|^2` times (the frame's
    /// `u` direction), and `|across|^2`.
    across: V3<S>,
    across_squared: S,
    /// Normal, light and view have a direction.
    directions_ok: S::Mask,
    /// The frame exists: the normal and tangent have directions and are not parallel.
    frame_ok: S::Mask,
}

/// Squared lengths in `[2^-8, 2^8]` keep every product of the kernels in range as they are;
/// a vector outside it is prescaled ([`V3::prescaled`]). The rule is per vector and per lane,
/// so the scalar reference and every backend agree bit for bit; a chunk whose vectors are all
/// in range (the usual unit-length input) skips the prescale altogether.
const IN_RANGE_MIN: f32 = 1.0 / 256.0;
const IN_RANGE_MAX: f32 = 256.0;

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
fn point<S: Lanes>(normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> Point<S> {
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
fn guarded_quotient<S: Lanes>(ok: S::Mask, numerator: S, denominator: S) -> S {
    let value = numerator / denominator;
    S::select(ok & value.ge(zero()) & value.le(S::splat(f32::MAX)), value, zero())
}

/// Eq. 9 for `H = L/|L| + E/|E|`, multiplied through by `|N|^2 |across|^2`.
///
/// With `h = L|E| + E|L|` (`H` times `|L||E|`), `h_w = h.N / |N|`, `h_u = h.across / |across|`,
/// `h_v = h.(N x across) / (|N| |across|)`:
/// `phi = 2c (h.N) |N| |h| |across|^2 / ((c/a)^2 (h.across)^2 |N|^2 + (c/b)^2 (h.(N x across))^2 + (h.N)^2 |across|^2)`.
#[inline(always)]
fn microfacet<S: Lanes>(model: &Microfacet, p: &Point<S>) -> S {
    let h = p.light.scale(p.view_squared.sqrt()) + p.view.scale(p.light_squared.sqrt());
    let h_squared = h.dot(h);
    // |h|^2 = |L|^2 |E|^2 |H|^2: the light and the eye must not be opposite.
    let half_ok = h_squared.gt(S::splat(MIN_HALF_VECTOR_LENGTH_SQUARED) * (p.light_squared * p.view_squared));
    let h_w = h.dot(p.normal);
    let h_u = h.dot(p.across);
    let h_v = h.dot(p.normal.cross(p.across));
    let denominator = S::splat(model.along_squared) * (h_u * h_u) * p.normal_squared
        + S::splat(model.across_squared) * (h_v * h_v)
        + (h_w * h_w) * p.across_squared;
    let numerator = S::splat(model.two_c) * h_w * (p.normal_squared * h_squared).sqrt() * p.across_squared;
    guarded_quotient(p.directions_ok & p.frame_ok & half_ok & h_w.gt(zero()), numerator, denominator)
}

/// Eq. 1-5 multiplied through by the squared lengths.
///
/// `R = 2(N.L)N - L|N|^2` (eq. 1, times `|N|^2 |L|`), `V = R x across` (eq. 3, unnormalized;
/// `R x N` where `R` is parallel to the scratches), `U = V x R` (eq. 4, `|V||R|` long):
/// `rho = 2r (E.R) |E| |R| |V|^2 / ((r/p)^2 (E.U)^2 + (r/q)^2 (E.V)^2 |R|^2 + (E.R)^2 |V|^2)`.
#[inline(always)]
fn ohira<S: Lanes>(model: &Ohira, p: &Point<S>) -> S {
    let mirror = p.normal.scale(S::splat(2.0) * p.normal.dot(p.light)) - p.light.scale(p.normal_squared);
    let mirror_squared = mirror.dot(mirror);
    let across_scratches = mirror.cross(p.across);
    let not_parallel = across_scratches
        .dot(across_scratches)
        .gt(S::splat(PARALLEL_MIRROR_SINE_SQUARED) * mirror_squared * p.across_squared);
    let v = V3::select(not_parallel, across_scratches, mirror.cross(p.normal));
    let v_squared = v.dot(v);
    let u = v.cross(mirror);
    let (e_u, e_v, e_w) = (p.view.dot(u), p.view.dot(v), p.view.dot(mirror));
    let denominator = S::splat(model.along_squared) * (e_u * e_u)
        + S::splat(model.across_squared) * (e_v * e_v) * mirror_squared
        + (e_w * e_w) * v_squared;
    let numerator = S::splat(model.two_r) * e_w * (p.view_squared * mirror_squared).sqrt() * v_squared;
    let ok = p.directions_ok & p.frame_ok & usable(mirror_squared) & usable(v_squared) & e_w.gt(zero());
    guarded_quotient(ok, numerator, denominator)
}

#[inline(always)]
fn specular<S: Lanes>(model: &Specular, p: &Point<S>) -> S {
    match model {
        Specular::Microfacet(model) => microfacet(model, p),
        Specular::Ohira(model) => ohira(model, p),
    }
}

impl Kernel<1> for Microfacet {
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 1] {
        [microfacet(self, &point(normal, tangent, light, view))]
    }
}

impl Kernel<1> for Ohira {
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 1] {
        [ohira(self, &point(normal, tangent, light, view))]
    }
}

impl Kernel<1> for Specular {
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 1] {
        [specular(self, &point(normal, tangent, light, view))]
    }
}

/// Eq. 7 with its hemisphere masking (see [`Material`]).
impl Kernel<3> for Material {
    #[inline(always)]
    fn lanes<S: Lanes>(&self, normal: V3<S>, tangent: V3<S>, light: V3<S>, view: V3<S>) -> [S; 3] {
        let p = point(normal, tangent, light, view);
        let cos_light = p.normal.dot(p.light);
        let above = p.directions_ok & cos_light.gt(zero()) & p.normal.dot(p.view).gt(zero());
        let specular = S::select(above, specular(self.model(), &p), zero());
        // cos(theta) = N.L / (|N||L|), clamped at 0.
        let lit_ok = p.directions_ok & cos_light.gt(zero());
        let cos_light = guarded_quotient(lit_ok, cos_light, (p.normal_squared * p.light_squared).sqrt());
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
