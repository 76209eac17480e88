//! The energy compensation of multiple scattering (`Scattering::Compensated`) against
//! independent values: the white furnace by adaptive cubature of `f` over the hemisphere
//! (`Bsdf::albedo`, which knows nothing of the albedo table) at every view of the chi-square
//! tests, for Takagi's and GGX's parameter sets; and Ohira's lobe, which has no facets, left
//! as it is. The sampling of the mixture is checked by `tests/bsdf.rs` (chi-square, furnace,
//! consistency, reciprocity) and its lanes by `tests/bsdf_levels.rs`.

use std::time::Instant;

use aniso::bsdf::Schlick;
use aniso::glam::{DVec3, Vec3};
use aniso::quadrature::over_cells;
use aniso::{Bsdf, BsdfOptions, Scattering, Specular};

#[allow(dead_code)]
mod bsdf_cases;
use bsdf_cases::models;

const VIEW_DEGREES: [f64; 6] = [0.0, 30.0, 60.0, 80.0, 85.0, 89.0];

fn compensated() -> BsdfOptions {
    BsdfOptions::default().with_scattering(Scattering::Compensated)
}

fn white(model: Specular, options: BsdfOptions) -> Bsdf {
    Bsdf::with_options(model, Schlick::new(Vec3::ONE).unwrap(), options)
}

/// The albedo `int f |n.L| dw_L` (red) by adaptive cubature from 16 x 64 cells in
/// `(cos theta, phi)`: fine enough from the start for the sharpest lobes at grazing.
fn albedo(bsdf: &Bsdf, tangent: Vec3, view: Vec3) -> f64 {
    let integrand = |cos: f64, az: f64| {
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        let light = DVec3::new(sin * az.cos(), sin * az.sin(), cos).as_vec3();
        f64::from(bsdf.eval(Vec3::Z, tangent, light, view).x) * cos
    };
    over_cells(&integrand, 16, 64, &|value: f64| 1e-7f64.max(1e-6 * value.abs())).iter().sum()
}

fn view(degrees: f64) -> Vec3 {
    let t = degrees.to_radians();
    Vec3::new(t.sin() as f32, 0.0, t.cos() as f32)
}

#[test]
fn with_f_1_the_compensated_albedo_is_1_within_2e_3_up_to_85_degrees_and_3e_3_at_89() {
    let facets: Vec<Specular> = models().into_iter().filter(|m| !matches!(m, Specular::Ohira(_))).collect();
    let failures: Vec<String> = std::thread::scope(|scope| {
        let halves: Vec<_> = facets
            .chunks(facets.len().div_ceil(2))
            .map(|chunk| {
                scope.spawn(move || {
                    let mut failures = Vec::new();
                    for &model in chunk {
                        let start = Instant::now();
                        let compensated = white(model, compensated());
                        println!("{model:?}: made in {:.1} ms", start.elapsed().as_secs_f64() * 1e3);
                        let single = white(model, BsdfOptions::default());
                        for degrees in VIEW_DEGREES {
                            for (tangent, along) in
                                [(Vec3::X, "along"), (Vec3::Y, "across"), (Vec3::new(0.866, 0.5, 0.0), "at 30")]
                            {
                                let e = view(degrees);
                                let lost = 1.0 - albedo(&single, tangent, e);
                                let total = albedo(&compensated, tangent, e);
                                println!(
                                    "{model:?} {degrees:>4} deg {along:>6}: single {:.4}, compensated {total:.5}",
                                    1.0 - lost
                                );
                                // The target, 2e-3; at 89 degrees the Simpson integrals of the
                                // sharpest lobe's table reach 2.3e-3 (docs/bsdf.md).
                                let allowed = if degrees < 89.0 { 2e-3 } else { 3e-3 };
                                if (total - 1.0).abs() > allowed {
                                    failures.push(format!(
                                        "{model:?} at {degrees} deg, tangent {along}: albedo {total} (single {})",
                                        1.0 - lost
                                    ));
                                }
                            }
                        }
                    }
                    failures
                })
            })
            .collect();
        halves.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert!(failures.is_empty(), "{} view(s) off:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn ohira_is_not_made_of_facets_and_is_left_as_it_is() {
    for model in models().into_iter().filter(|m| matches!(m, Specular::Ohira(_))) {
        let (single, compensated) = (white(model, BsdfOptions::default()), white(model, compensated()));
        for (l, e) in [(Vec3::new(0.3, 0.2, 0.9), Vec3::new(-0.4, 0.1, 0.8)), (Vec3::new(-0.7, 0.1, 0.2), Vec3::Z)] {
            assert_eq!(single.eval_pdf(Vec3::Z, Vec3::X, l, e), compensated.eval_pdf(Vec3::Z, Vec3::X, l, e));
        }
    }
}
