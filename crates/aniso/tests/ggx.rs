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

#[test]
fn the_openpbr_mapping_keeps_the_mean_square_roughness_and_the_aspect() {
    for r in [0.05f32, 0.3, 0.5, 0.8, 1.0] {
        for a in [0.0f32, 0.25, 0.5, 0.9] {
            let ggx = Ggx::from_openpbr(r, a).unwrap();
            let (u, v) = (f64::from(ggx.alpha_u()), f64::from(ggx.alpha_v()));
            // Written from the definition: alpha_b / alpha_t = 1 - a, mean of squares r^4.
            let r4 = f64::from(r).powi(4);
            if u <= f64::from(Ggx::MIN_ALPHA) {
                continue; // raised to the smallest roughness, below
            }
            assert!(((u * u + v * v) / 2.0 - r4).abs() <= 1e-6 * r4.max(1e-6), "r {r} a {a}: {u} {v}");
            assert!((u / v - (1.0 - f64::from(a))).abs() < 1e-6, "r {r} a {a}: {u} {v}");
        }
    }
    // Isotropic: alpha = r^2; a mirror and full anisotropy clamp to the smallest roughness.
    let iso = Ggx::from_openpbr(0.5, 0.0).unwrap();
    assert!((iso.alpha_u() - 0.25).abs() < 1e-7 && (iso.alpha_v() - 0.25).abs() < 1e-7);
    assert_eq!(Ggx::from_openpbr(0.0, 0.0).unwrap().alpha_u(), Ggx::MIN_ALPHA);
    assert_eq!(Ggx::from_openpbr(0.5, 1.0).unwrap().alpha_u(), Ggx::MIN_ALPHA);
    for (r, a, name) in
        [(1.5, 0.0, "roughness"), (-0.1, 0.0, "roughness"), (0.5, f32::NAN, "anisotropy"), (0.5, 1.1, "anisotropy")]
    {
        match Ggx::from_openpbr(r, a) {
            Err(aniso::ParamError::OutOfRange { name: got, .. }) => assert_eq!(got, name),
            other => panic!("({r}, {a}): {other:?}"),
        }
    }
}

/// The facet slope along `u` (or `v`) at which `d` falls to half its value at the normal, by
/// bisection.
fn half_maximum_slope(d: impl Fn(f64) -> f64) -> f64 {
    let (mut low, mut high) = (0.0, 10.0);
    let half = d(0.0) / 2.0;
    for _ in 0..200 {
        let mid = (low + high) / 2.0;
        if d(mid) > half { low = mid } else { high = mid }
    }
    low
}

#[test]
fn the_matched_lobe_has_the_microfacet_lobe_s_half_widths() {
    for (a, b, c) in [(1.0f32, 4.0f32, 40.0f32), (0.1, 4.0, 40.0), (20.0, 30.0, 400.0)] {
        let ggx = Ggx::matched_to(&aniso::Microfacet::new(a, b, c).unwrap()).unwrap();
        for (width, alpha) in [(a, ggx.alpha_u()), (b, ggx.alpha_v())] {
            let (width, alpha) = (f64::from(width) / f64::from(c), f64::from(alpha));
            // Eq. 9 and GGX's D at the unit facet normal of slope x, written from the formulas.
            let eq9 = |x: f64| {
                let h_w = 1.0 / (1.0 + x * x).sqrt();
                let h_u = x * h_w;
                2.0 * h_w / ((h_u / width).powi(2) + h_w * h_w)
            };
            let ggx_d = |x: f64| {
                let h_w = 1.0 / (1.0 + x * x).sqrt();
                let h_u = x * h_w;
                1.0 / ((h_u / alpha).powi(2) + h_w * h_w).powi(2)
            };
            let (want, got) = (half_maximum_slope(eq9), half_maximum_slope(ggx_d));
            assert!((got / want - 1.0).abs() < 0.01 + 2.0 * width * width, "({a},{b},{c}): {got} vs {want}");
        }
    }
}
