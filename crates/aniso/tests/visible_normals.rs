//! Takagi's visible-normal sampler, with `F0 = 1`, at the chi-square test's lobes and views,
//! over 10^6 samples of the batches: the largest weight (exact visible-normal sampling gives
//! `G2 / G1(E) <= 1`; the tables allow [`LARGEST_WEIGHT`]), and the share of failed samples
//! against exact visible-normal sampling's, computed here by quadrature of eq. 9 written out in
//! `f64`: `int <E,h>+ phi(h) [2 (E.h) h_z < E_z] dw_h / int <E,h>+ phi(h) dw_h` (the
//! normalization of `D` and `G1(E)` drop out). The paper-exact `D cos` sampler's figures are
//! printed beside (`cargo test --test visible_normals -- --nocapture`). Exact visible normals
//! would meet 1.25 and 1%; the tables' worst cases are 1.284 and 1.8% (`docs/bsdf.md`).

use aniso::bsdf::{SampleBatch, SampleOut, Schlick};
use aniso::glam::Vec3;
use aniso::{Bsdf, BsdfOptions, FacetSampling, Level, Microfacet, Soa3, Soa3Buf, Specular};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

#[allow(dead_code)]
mod bsdf_cases;
use bsdf_cases::PARAMETERS;

const VIEW_DEGREES: [f64; 5] = [0.0, 30.0, 60.0, 80.0, 89.0];
const SAMPLES: usize = 1_000_000;
/// The bound on the weights, and on the failed share's excess over exact visible normals.
const LARGEST_WEIGHT: f64 = 1.3;
const FAILED_EXCESS: f64 = 0.02;

/// The largest weight and the share of failed samples over `count` batch samples.
fn weights(bsdf: &Bsdf, tangent: Vec3, view: Vec3, count: usize, seed: u64) -> (f64, f64) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let chunk = 8192;
    let repeat = |v: f32| vec![v; chunk];
    let column = |v: Vec3| [repeat(v.x), repeat(v.y), repeat(v.z)];
    let (n, t, e) = (column(Vec3::Z), column(tangent), column(view));
    fn soa(c: &[Vec<f32>; 3]) -> Soa3<'_> {
        Soa3::new(&c[0], &c[1], &c[2])
    }
    let (mut light, mut weight, mut pdf) = (Soa3Buf::zeros(chunk), Soa3Buf::zeros(chunk), vec![0.0f32; chunk]);
    let (mut largest, mut failed, mut drawn) = (0.0f64, 0usize, 0usize);
    while drawn < count {
        let (u1, u2): (Vec<f32>, Vec<f32>) = (0..chunk).map(|_| (rng.random::<f32>(), rng.random::<f32>())).unzip();
        let input = SampleBatch { normal: soa(&n), tangent: soa(&t), view: soa(&e), u1: &u1, u2: &u2 };
        let out = SampleOut { light: light.as_soa_mut(), pdf: &mut pdf, weight: weight.as_soa_mut() };
        bsdf.sample_batch_at(Level::best(), &input, out).unwrap();
        for (i, &p) in pdf.iter().enumerate().take(chunk.min(count - drawn)) {
            if p > 0.0 {
                largest = largest.max(f64::from(weight.get(i).max_element()));
            } else {
                failed += 1;
            }
        }
        drawn += chunk.min(count - drawn);
    }
    (largest, failed as f64 / count as f64)
}

/// Exact visible-normal sampling's share of failed samples for the lobe `(a, b, c)` and the
/// local unit eye `e`, by the midpoint rule in the stretched slope plane:
/// `h ~ (X / A, Y / B, 1)`, `A = c/a`, `B = c/b`, `X = R cos beta`, `Y = R sin beta`,
/// `R = exp(sigma)`, sigma over [-12, 14]. There `phi dw_h = 2c (1 + r^2)^(-1) dX dY / (A B (1 + R^2))`,
/// `r` the slope, and `dX dY = R^2 dsigma dbeta`.
fn failed_share_by_quadrature(a: f64, b: f64, c: f64, e: [f64; 3]) -> f64 {
    let (big_a, big_b) = (c / a, c / b);
    let (sigma_steps, beta_steps) = (2600, 4096);
    let (sigma_step, beta_step) = (26.0 / sigma_steps as f64, std::f64::consts::TAU / beta_steps as f64);
    let (mut visible, mut failing) = (0.0f64, 0.0f64);
    for i in 0..sigma_steps {
        let radius = (-12.0 + sigma_step * (i as f64 + 0.5)).exp();
        let radial = radius * radius / (1.0 + radius * radius);
        for j in 0..beta_steps {
            let beta = beta_step * (j as f64 + 0.5);
            let (x, y) = (radius * beta.cos() / big_a, radius * beta.sin() / big_b);
            let norm_squared = 1.0 + x * x + y * y;
            let norm = norm_squared.sqrt();
            let h = [x / norm, y / norm, 1.0 / norm];
            let eh = e[0] * h[0] + e[1] * h[1] + e[2] * h[2];
            if eh <= 0.0 {
                continue;
            }
            let weight = radial * eh / norm_squared;
            visible += weight;
            if 2.0 * eh * h[2] - e[2] <= 0.0 {
                failing += weight;
            }
        }
    }
    failing / visible
}

fn bsdf(a: f32, b: f32, c: f32, sampling: FacetSampling) -> Bsdf {
    let model = Specular::Takagi(Microfacet::new(a, b, c).unwrap());
    let white = Schlick::new(Vec3::ONE).unwrap();
    Bsdf::with_options(model, white, BsdfOptions::default().with_sampling(sampling))
}

#[test]
fn visible_normal_weights_are_bounded_and_fail_nearly_as_often_as_exact_visible_normals() {
    let mut failures = Vec::new();
    let mut table = String::from(
        "| lobe | view | tangent | largest weight (D cos) | largest weight (visible) | failed (D cos) | failed (visible) | failed (exact, quadrature) |\n",
    );
    for &(a, b, c) in &PARAMETERS {
        let (visible, paper) =
            (bsdf(a, b, c, FacetSampling::VisibleNormals), bsdf(a, b, c, FacetSampling::Distribution));
        for degrees in VIEW_DEGREES {
            let theta = degrees.to_radians();
            for (tangent, label) in [(Vec3::X, "along"), (Vec3::Y, "across")] {
                let view = Vec3::new(theta.sin() as f32, 0.0, theta.cos() as f32);
                // The eye in the frame of the tangent: along puts it in the x z plane.
                let e =
                    if tangent == Vec3::X { [theta.sin(), 0.0, theta.cos()] } else { [0.0, -theta.sin(), theta.cos()] };
                let exact = failed_share_by_quadrature(f64::from(a), f64::from(b), f64::from(c), e);
                let seed = (a * 1000.0 + b * 10.0 + c) as u64 ^ degrees as u64;
                let (largest, failed) = weights(&visible, tangent, view, SAMPLES, seed);
                let (paper_largest, paper_failed) = weights(&paper, tangent, view, SAMPLES / 4, seed);
                table += &format!(
                    "| ({a}, {b}, {c}) | {degrees} | {label} | {paper_largest:.3} | {largest:.3} | {paper_failed:.4} | {failed:.4} | {exact:.4} |\n"
                );
                if largest > LARGEST_WEIGHT {
                    failures.push(format!("({a}, {b}, {c}) at {degrees} deg, {label}: largest weight {largest}"));
                }
                if (failed - exact).abs() > FAILED_EXCESS {
                    failures.push(format!("({a}, {b}, {c}) at {degrees} deg, {label}: failed {failed}, exact {exact}"));
                }
            }
        }
    }
    println!("{table}");
    assert!(failures.is_empty(), "{}\n{table}", failures.join("\n"));
}
