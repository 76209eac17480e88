//! Independent reference values for the tests: the paper's textbook formulas in `f64`.

use aniso::Specular;
use aniso::glam::{DVec3, Vec3};

/// `2 (x_w / r) / ((x_u / p)^2 + (x_v / q)^2 + (x_w / r)^2)` for unit local `x`, 0 where
/// `x_w <= 0`: the chord of eq. 9 (`p, q, r = a, b, c`) and of eq. 5.
pub fn chord(x: DVec3, p: f64, q: f64, r: f64) -> f64 {
    if x.z <= 0.0 { 0.0 } else { 2.0 * (x.z / r) / ((x.x / p).powi(2) + (x.y / q).powi(2) + (x.z / r).powi(2)) }
}

/// Ohira's eq. 1-5 in `f64` for unit `n`, scratch direction `m` (any sign, in the tangent
/// plane), light `l` and eye `e`: `R = 2 (N.L) N - L`, `W = R`, `V = W x M`, `U = V x W`.
pub fn ohira_f64(p: f64, q: f64, r: f64, n: DVec3, m: DVec3, l: DVec3, e: DVec3) -> f64 {
    let (l, e) = (l.normalize(), e.normalize());
    let w = (n * (2.0 * n.dot(l)) - l).normalize();
    // Where R is parallel to M, the library's documented fallback V = W x N.
    let v = w.cross(m).try_normalize().unwrap_or_else(|| w.cross(n).normalize());
    chord(DVec3::new(e.dot(v.cross(w)), e.dot(v), e.dot(w)), p, q, r)
}

/// Eq. 9 and eq. 5 in `f64`, textbook form: normalize everything, build the frames, evaluate.
pub fn truth(model: &Specular, n: Vec3, t: Vec3, l: Vec3, v: Vec3) -> f64 {
    let (n, t, l, v) = (n.as_dvec3().normalize(), t.as_dvec3(), l.as_dvec3().normalize(), v.as_dvec3().normalize());
    let u = (t - n * t.dot(n)).normalize();
    match model {
        Specular::Takagi(m) => {
            let h = l + v;
            if h.length() < 1e-5 {
                return 0.0; // opposite light and eye: no half vector (eq. 14)
            }
            let local = DVec3::new(h.dot(u), h.dot(n.cross(u)), h.dot(n)) / h.length();
            chord(local, m.a() as f64, m.b() as f64, m.c() as f64)
        }
        Specular::Ohira(m) => ohira_f64(m.p() as f64, m.q() as f64, m.r() as f64, n, u, l, v),
        // No local-shading form: its factor is 0 by definition.
        Specular::Ggx(_) => 0.0,
    }
}
