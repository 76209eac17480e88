//! Anisotropic GGX against the test's own textbook formulas, written in spherical
//! coordinates as Walter et al. (2007) and Heitz (2014) give them, independent of the crate's
//! Cartesian forms: `D`, `Lambda`, `G1`, the BSDF's `f` and visible-normal `pdf`, and the
//! identities that tie `D` and `Lambda` together (`int D cos = 1`, and the projected area
//! `int G1(e) max(0, e.h) D(h) dh = e.z` for every eye).

use std::f64::consts::PI;

use aniso::glam::{DVec3, Vec3};
use aniso::quadrature::over_cells;
use aniso::{Bsdf, Ggx, Level, ShadingBuf, Soa3Buf, Specular};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

#[allow(dead_code)]
mod bsdf_cases;
use bsdf_cases::GGX_PARAMETERS;

/// `tan^2 theta` and `(cos^2 phi, sin^2 phi)` of a unit direction.
fn spherical(w: DVec3) -> (f64, f64, f64) {
    let sin2 = w.x * w.x + w.y * w.y;
    let (c2, s2) = if sin2 > 0.0 { (w.x * w.x / sin2, w.y * w.y / sin2) } else { (1.0, 0.0) };
    (sin2 / (w.z * w.z), c2, s2)
}

/// Walter et al.'s anisotropic `D`:
/// `1 / (pi au av cos^4 theta (1 + tan^2 theta (cos^2 phi / au^2 + sin^2 phi / av^2))^2)`.
fn textbook_d(au: f64, av: f64, h: DVec3) -> f64 {
    let (tan2, c2, s2) = spherical(h);
    let e = 1.0 + tan2 * (c2 / (au * au) + s2 / (av * av));
    1.0 / (PI * au * av * h.z.powi(4) * e * e)
}

/// Heitz's `Lambda = (-1 + sqrt(1 + alpha(phi)^2 tan^2 theta)) / 2`,
/// `alpha(phi)^2 = cos^2 phi au^2 + sin^2 phi av^2`.
fn textbook_lambda(au: f64, av: f64, w: DVec3) -> f64 {
    let (tan2, c2, s2) = spherical(w);
    (-1.0 + (1.0 + (c2 * au * au + s2 * av * av) * tan2).sqrt()) / 2.0
}

fn unit_above(rng: &mut Pcg64) -> DVec3 {
    DVec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(0.05..1.0)).normalize()
}

fn relative(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs().max(1e-300)
}

#[test]
fn d_lambda_and_g1_match_the_textbook() {
    let mut rng = Pcg64::seed_from_u64(21);
    for &(u, v) in &GGX_PARAMETERS {
        let ggx = Ggx::new(u, v).unwrap();
        let (au, av) = (f64::from(u), f64::from(v));
        for _ in 0..2000 {
            let w = unit_above(&mut rng);
            assert!(relative(ggx.d(w), textbook_d(au, av, w)) < 1e-12, "({u}, {v}) D at {w}");
            let lambda = textbook_lambda(au, av, w);
            assert!((ggx.lambda(w) - lambda).abs() <= 1e-12 * lambda.max(1e-3), "({u}, {v}) Lambda at {w}");
            assert!(relative(ggx.g1(w), 1.0 / (1.0 + lambda)) < 1e-12, "({u}, {v}) G1 at {w}");
        }
        assert_eq!(ggx.d(DVec3::new(0.0, 0.6, -0.8)), 0.0);
        assert!(relative(f64::from(ggx.peak()), textbook_d(au, av, DVec3::Z)) < 1e-6);
    }
}

#[test]
fn d_is_normalized_and_lambda_keeps_the_projected_area() {
    let accept = |value: f64| 1e-8f64.max(1e-7 * value.abs());
    for &(u, v) in &GGX_PARAMETERS {
        let ggx = Ggx::new(u, v).unwrap();
        // Over the hemisphere in `s` with `cos = 1 - (1 - s)^4` (Jacobian `4 (1 - s)^3`), which
        // spreads the sharp peak at the normal over many cells.
        let integrate = |g: &dyn Fn(DVec3) -> f64| -> f64 {
            let in_s = |s: f64, az: f64| {
                let r = 1.0 - s;
                let cos = 1.0 - r.powi(4);
                let sin = (1.0 - cos * cos).max(0.0).sqrt();
                4.0 * r.powi(3) * g(DVec3::new(sin * az.cos(), sin * az.sin(), cos))
            };
            over_cells(&in_s, 16, 32, &accept).iter().sum()
        };
        let total = integrate(&|h| ggx.d(h) * h.z);
        assert!((total - 1.0).abs() < 2e-4, "({u}, {v}): int D cos = {total}");
        for degrees in [0.0f64, 40.0, 75.0, 88.0] {
            for az in [0.0f64, 1.0, 2.5] {
                let t = degrees.to_radians();
                let e = DVec3::new(t.sin() * az.cos(), t.sin() * az.sin(), t.cos());
                let area = integrate(&|h| ggx.g1(e) * e.dot(h).max(0.0) * ggx.d(h));
                assert!((area - e.z).abs() < 2e-4 * e.z.max(0.05), "({u}, {v}) eye {e}: {area} vs {}", e.z);
            }
        }
    }
}

#[test]
fn the_bsdf_is_the_height_correlated_conductor_with_visible_normal_pdf() {
    let mut rng = Pcg64::seed_from_u64(22);
    for &(u, v) in &GGX_PARAMETERS {
        let bsdf = Bsdf::conductor(Specular::Ggx(Ggx::new(u, v).unwrap()), Vec3::ONE).unwrap();
        let (au, av) = (f64::from(u), f64::from(v));
        let (mut points, mut want) = (ShadingBuf::with_capacity(1000), Vec::new());
        for _ in 0..1000 {
            let (l, e) = (unit_above(&mut rng), unit_above(&mut rng));
            let h = (l + e).normalize();
            let (lambda_l, lambda_e) = (textbook_lambda(au, av, l), textbook_lambda(au, av, e));
            let d = textbook_d(au, av, h);
            let f = d / (1.0 + lambda_l + lambda_e) / (4.0 * l.z * e.z);
            let pdf = d / (1.0 + lambda_e) / (4.0 * e.z);
            let (got_f, got_pdf) = bsdf.eval_pdf(Vec3::Z, Vec3::X, l.as_vec3(), e.as_vec3());
            // The reference runs in f64 from f32 inputs: the inputs' rounding bounds it.
            assert!(relative(f64::from(got_f.x), f) < 2e-5, "({u}, {v}) f: {} vs {f}", got_f.x);
            assert!(relative(f64::from(got_pdf), pdf) < 2e-5, "({u}, {v}) pdf: {got_pdf} vs {pdf}");
            points.push(Vec3::Z, Vec3::X, l.as_vec3(), e.as_vec3());
            want.push((f, pdf));
        }
        // The batches at every level against the same textbook values.
        let n = points.len();
        for level in Level::supported() {
            let mut f = Soa3Buf::zeros(n);
            let mut pdf = vec![0.0; n];
            bsdf.eval_pdf_batch_at(level, &points.batch(), f.as_soa_mut(), &mut pdf).unwrap();
            let tolerance = f64::from(aniso::bsdf::TOLERANCE);
            for (i, &(want_f, want_pdf)) in want.iter().enumerate() {
                let got_f = f64::from(f.get(i).x);
                assert!(relative(got_f, want_f) < tolerance, "({u}, {v}) {level} f[{i}]: {got_f} vs {want_f}");
                assert!(relative(f64::from(pdf[i]), want_pdf) < tolerance, "({u}, {v}) {level} pdf[{i}]");
            }
        }
    }
}
