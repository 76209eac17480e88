//! The plain loops a user would write with glam, without aniso: normalize, build the frame,
//! evaluate the paper's formula. No hand-written SIMD; the compiler may auto-vectorize. They
//! are the honest baseline of the benchmarks (`textbook` functions), and
//! `tests/textbook.rs` checks that they agree with the library.

use aniso::glam::Vec3;
use aniso::{Material, Microfacet, Ohira, ShadingBatch, Soa3Mut};

/// Section 3's frame `(u, v, w)`: `w = N`, `u` the tangent projected into the tangent plane.
#[inline]
fn frame(normal: Vec3, tangent: Vec3) -> Option<(Vec3, Vec3, Vec3)> {
    let w = normal.try_normalize()?;
    let u = (tangent - w * tangent.dot(w)).try_normalize()?;
    Some((u, w.cross(u), w))
}

/// `2 (x_w / z) / ((x_u / p)^2 + (x_v / q)^2 + (x_w / z)^2)` for unit `x`, 0 where `x_w <= 0`:
/// eq. 9 (`p, q, z = a, b, c`) and eq. 5 (`p, q, r`).
#[inline]
fn chord(x: Vec3, (u, v, w): (Vec3, Vec3, Vec3), (p, q, z): (f32, f32, f32)) -> f32 {
    let (xu, xv, xw) = (x.dot(u) / p, x.dot(v) / q, x.dot(w) / z);
    if xw > 0.0 { 2.0 * xw / (xu * xu + xv * xv + xw * xw) } else { 0.0 }
}

/// Eq. 9 at one point, `H = normalize(L/|L| + E/|E|)`.
#[inline]
pub fn microfacet(model: &Microfacet, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> f32 {
    let eval = || {
        let frame = frame(normal, tangent)?;
        let h = (light.try_normalize()? + view.try_normalize()?).try_normalize()?;
        Some(chord(h, frame, (model.a(), model.b(), model.c())))
    };
    eval().unwrap_or(0.0)
}

/// Eq. 1-5 at one point: the chord along `E` of the ellipsoid about `R = 2 (N.L) N - L`.
#[inline]
pub fn ohira(model: &Ohira, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> f32 {
    let eval = || {
        let (m, _, n) = frame(normal, tangent)?;
        let l = light.try_normalize()?;
        let w = (2.0 * n.dot(l) * n - l).try_normalize()?;
        let v = w.cross(m).try_normalize().or_else(|| w.cross(n).try_normalize())?;
        Some(chord(view.try_normalize()?, (v.cross(w), v, w), (model.p(), model.q(), model.r())))
    };
    eval().unwrap_or(0.0)
}

/// Eq. 7 at one point: `(d + k_d cos) (C_d + k phi C_s)`, the specular term only where the
/// light and the eye are above the surface.
#[inline]
pub fn shade(material: &Material, normal: Vec3, tangent: Vec3, light: Vec3, view: Vec3) -> Vec3 {
    let (Some(n), Some(l), Some(e)) = (normal.try_normalize(), light.try_normalize(), view.try_normalize()) else {
        return material.ambient() * material.colour();
    };
    let cos = n.dot(l).max(0.0);
    let factor = if n.dot(l) > 0.0 && n.dot(e) > 0.0 {
        match material.model() {
            aniso::Specular::Takagi(m) => microfacet(m, n, tangent, l, e),
            aniso::Specular::Ohira(m) => ohira(m, n, tangent, l, e),
            // A material never holds a model without the local-shading form.
            aniso::Specular::Ggx(_) => 0.0,
        }
    } else {
        0.0
    };
    (material.ambient() + material.diffuse() * cos)
        * (material.colour() + material.specular() * factor * material.specular_colour())
}

/// Runs `one` over every point of a batch into `out`.
#[inline]
pub fn each(batch: &ShadingBatch<'_>, out: &mut [f32], one: impl Fn(Vec3, Vec3, Vec3, Vec3) -> f32) {
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = one(batch.normal.get(i), batch.tangent.get(i), batch.light.get(i), batch.view.get(i));
    }
}

/// Runs [`shade`] over every point of a batch into RGB columns.
pub fn shade_each(material: &Material, batch: &ShadingBatch<'_>, mut out: Soa3Mut<'_>) {
    for i in 0..batch.normal.x.len() {
        out.set(i, shade(material, batch.normal.get(i), batch.tangent.get(i), batch.light.get(i), batch.view.get(i)));
    }
}
