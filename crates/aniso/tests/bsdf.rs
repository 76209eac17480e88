//! The BSDFs against independent values: Pearson's chi-square test of the sampling against
//! the pdf integrated over each cell by adaptive cubature, a white furnace by quadrature (and
//! against the Monte Carlo mean of the sample weights), normalization, reciprocity and the
//! consistency of `sample` with `eval` and `pdf`. The sampling and energy tests run on both
//! forms of the BSDF: the `f64` reference (`Bsdf::sample`, `Bsdf::pdf`) and the `f32` lane form
//! of the batches at the best SIMD level of this CPU.

use std::f64::consts::PI;

use aniso::bsdf::Schlick;
use aniso::bsdf::{SampleBatch, SampleOut};
use aniso::glam::Vec3;
use aniso::microfacet::TakagiNdf;
use aniso::{Bsdf, BsdfOptions, Level, Microfacet, Scattering, ShadingBatch, Soa3, Soa3Buf, Soa3Mut, Specular};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use statrs::distribution::{ChiSquared, ContinuousCDF};

#[allow(dead_code)]
mod bsdf_cases;
use bsdf_cases::{PARAMETERS, models};
const VIEW_DEGREES: [f64; 5] = [0.0, 30.0, 60.0, 80.0, 89.0];

/// The local frame of every case: normal `z`, and the tangent along (`x`) or across (`y`) the
/// view's azimuth, which lies in the `x z` plane.
fn view(degrees: f64) -> Vec3 {
    let t = degrees.to_radians();
    Vec3::new(t.sin() as f32, 0.0, t.cos() as f32)
}

fn direction(cos: f64, az: f64) -> Vec3 {
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    Vec3::new((sin * az.cos()) as f32, (sin * az.sin()) as f32, cos as f32)
}

use aniso::quadrature::over_cells;

/// Integration error well below the Poisson noise of a cell expecting `N p` samples.
fn below_noise(samples: f64) -> impl Fn(f64) -> f64 {
    move |p: f64| 0.03 * (samples * p.abs() + 1.0).sqrt() / samples
}

const COS_CELLS: usize = 16;
const AZ_CELLS: usize = 32;

/// The form of the BSDF a test runs on.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Form {
    /// The `f64` single-point functions.
    Reference,
    /// The batches at a SIMD level.
    Batch(Level),
}

/// A drawn direction: `(light, pdf, weight)`, `None` for a failed sample.
type Drawn = Option<(Vec3, f32, Vec3)>;

impl Form {
    /// `(f, pdf)` of one point.
    fn eval_pdf(self, bsdf: &Bsdf, tangent: Vec3, light: Vec3, view: Vec3) -> (Vec3, f32) {
        let Form::Batch(level) = self else { return bsdf.eval_pdf(Vec3::Z, tangent, light, view) };
        let column = |v: Vec3| [[v.x], [v.y], [v.z]];
        let (n, t, l, e) = (column(Vec3::Z), column(tangent), column(light), column(view));
        fn soa(c: &[[f32; 1]; 3]) -> Soa3<'_> {
            Soa3::new(&c[0], &c[1], &c[2])
        }
        let batch = ShadingBatch { normal: soa(&n), tangent: soa(&t), light: soa(&l), view: soa(&e) };
        let (mut r, mut g, mut b, mut pdf) = ([0.0f32], [0.0f32], [0.0f32], [0.0f32]);
        bsdf.eval_batch_at(level, &batch, Soa3Mut::new(&mut r, &mut g, &mut b)).unwrap();
        bsdf.pdf_batch_at(level, &batch, &mut pdf).unwrap();
        (Vec3::new(r[0], g[0], b[0]), pdf[0])
    }

    /// `count` samples with uniform numbers from `rng`.
    fn sample(self, bsdf: &Bsdf, case: &Case, count: usize, rng: &mut Pcg64) -> Vec<Drawn> {
        let Form::Batch(level) = self else {
            return (0..count)
                .map(|_| {
                    bsdf.sample(Vec3::Z, case.tangent, case.view, rng.random(), rng.random())
                        .map(|s| (s.light, s.pdf, s.weight))
                })
                .collect();
        };
        let mut drawn = Vec::with_capacity(count);
        let chunk = 4096;
        let repeat = |v: f32| vec![v; chunk];
        let column = |v: Vec3| [repeat(v.x), repeat(v.y), repeat(v.z)];
        let (n, t, e) = (column(Vec3::Z), column(case.tangent), column(case.view));
        fn soa(c: &[Vec<f32>; 3]) -> Soa3<'_> {
            Soa3::new(&c[0], &c[1], &c[2])
        }
        let (mut light, mut weight, mut pdf) = (Soa3Buf::zeros(chunk), Soa3Buf::zeros(chunk), vec![0.0f32; chunk]);
        while drawn.len() < count {
            let (u1, u2): (Vec<f32>, Vec<f32>) = (0..chunk).map(|_| (rng.random::<f32>(), rng.random::<f32>())).unzip();
            let input = SampleBatch { normal: soa(&n), tangent: soa(&t), view: soa(&e), u1: &u1, u2: &u2 };
            let out = SampleOut { light: light.as_soa_mut(), pdf: &mut pdf, weight: weight.as_soa_mut() };
            bsdf.sample_batch_at(level, &input, out).unwrap();
            let take = chunk.min(count - drawn.len());
            drawn.extend((0..take).map(|i| (pdf[i] > 0.0).then(|| (light.get(i), pdf[i], weight.get(i)))));
        }
        drawn
    }
}

/// Both forms: the reference and the batches at the best level.
fn forms() -> [Form; 2] {
    [Form::Reference, Form::Batch(Level::best())]
}

struct Case {
    model: Specular,
    options: BsdfOptions,
    view: Vec3,
    tangent: Vec3,
    label: String,
}

impl Case {
    /// The case's BSDF with `F = 1`.
    fn white(&self) -> Bsdf {
        Bsdf::with_options(self.model, Schlick::new(Vec3::ONE).unwrap(), self.options)
    }
}

/// Every model at every view with the tangent along and across; then Takagi's (1, 4, 40),
/// (0.1, 4, 40) and (20, 30, 40) and GGX's (0.05, 0.3) and (1, 0.6) with their multiple
/// scattering compensated, at three views with the tangent along.
fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    let single = BsdfOptions::default();
    for model in models() {
        for degrees in VIEW_DEGREES {
            for (tangent, along) in [(Vec3::X, "along"), (Vec3::Y, "across")] {
                out.push(Case {
                    model,
                    options: single,
                    view: view(degrees),
                    tangent,
                    label: format!("{model:?} at {degrees} deg, tangent {along}"),
                });
            }
        }
    }
    let compensated = single.with_scattering(Scattering::Compensated);
    let facets = models().into_iter().filter(|model| !matches!(model, Specular::Ohira(_)));
    for model in facets.enumerate().filter(|(i, _)| [0, 1, 4, 5, 9].contains(i)).map(|(_, m)| m) {
        for degrees in [0.0, 60.0, 89.0] {
            out.push(Case {
                model,
                options: compensated,
                view: view(degrees),
                tangent: Vec3::X,
                label: format!("{model:?} compensated at {degrees} deg, tangent along"),
            });
        }
    }
    out
}

/// Pearson's statistic with cells of expected count below 5 pooled, and its p-value.
fn pearson(observed: &[f64], expected: &[f64]) -> (f64, f64, usize) {
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let (mut chi2, mut cells, mut pooled_o, mut pooled_e) = (0.0, 0usize, 0.0, 0.0);
    for i in order {
        if expected[i] < 5.0 || pooled_e > 0.0 && pooled_e < 5.0 {
            pooled_o += observed[i];
            pooled_e += expected[i];
            if pooled_e >= 5.0 {
                chi2 += (pooled_o - pooled_e).powi(2) / pooled_e;
                cells += 1;
                (pooled_o, pooled_e) = (0.0, 0.0);
            }
        } else {
            chi2 += (observed[i] - expected[i]).powi(2) / expected[i];
            cells += 1;
        }
    }
    if pooled_e > 0.0 {
        chi2 += (pooled_o - pooled_e).powi(2) / pooled_e.max(1e-300);
        cells += 1;
    }
    let dof = cells.saturating_sub(1).max(1);
    (chi2, 1.0 - ChiSquared::new(dof as f64).unwrap().cdf(chi2), dof)
}

const SAMPLES: usize = 1_000_000;

/// Runs `check` over every case on two threads.
fn each_case(check: impl Fn(&Case) -> Result<(), String> + Sync) {
    // ANISO_BSDF_CASES=word keeps the cases whose label contains it (for a quick look).
    let filter = std::env::var("ANISO_BSDF_CASES").unwrap_or_default();
    let cases: Vec<Case> = cases().into_iter().filter(|case| case.label.contains(&filter)).collect();
    let failures: Vec<String> = std::thread::scope(|scope| {
        let halves: Vec<_> = cases
            .chunks(cases.len().div_ceil(2))
            .map(|chunk| scope.spawn(|| chunk.iter().filter_map(|case| check(case).err()).collect::<Vec<_>>()))
            .collect();
        halves.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert!(failures.is_empty(), "{} case(s) failed:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn sampling_matches_the_pdf_by_chi_square() {
    let significance = 1.0 - (1.0 - 0.01f64).powf(1.0 / (forms().len() * cases().len()) as f64);
    each_case(|case| forms().into_iter().try_for_each(|form| chi_square(form, case, significance)));
}

fn chi_square(form: Form, case: &Case, significance: f64) -> Result<(), String> {
    {
        let bsdf = case.white();
        let mut rng = Pcg64::seed_from_u64(7);
        let mut observed = vec![0.0; COS_CELLS * AZ_CELLS];
        for (light, _, _) in form.sample(&bsdf, case, SAMPLES, &mut rng).into_iter().flatten() {
            let cos = f64::from(light.z).clamp(0.0, 1.0 - 1e-12);
            let az = f64::from(light.y).atan2(f64::from(light.x)).rem_euclid(2.0 * PI);
            let (i, j) =
                ((cos * COS_CELLS as f64) as usize, ((az / (2.0 * PI) * AZ_CELLS as f64) as usize).min(AZ_CELLS - 1));
            observed[i * AZ_CELLS + j] += 1.0;
        }
        let pdf = |cos: f64, az: f64| f64::from(form.eval_pdf(&bsdf, case.tangent, direction(cos, az), case.view).1);
        let expected: Vec<f64> = over_cells(&pdf, COS_CELLS, AZ_CELLS, &below_noise(SAMPLES as f64))
            .into_iter()
            .map(|p| p * SAMPLES as f64)
            .collect();
        let (chi2, p_value, dof) = pearson(&observed, &expected);
        if p_value < significance {
            Err(format!(
                "{} ({form:?}): chi2 {chi2:.1} with {dof} dof, p = {p_value:.2e} < {significance:.2e}",
                case.label
            ))
        } else {
            Ok(())
        }
    }
}

#[test]
fn white_furnace_and_normalization() {
    each_case(|case| forms().into_iter().try_for_each(|form| furnace(form, case)));
}

fn furnace(form: Form, case: &Case) -> Result<(), String> {
    {
        let bsdf = case.white();
        let integrand = |cos: f64, az: f64| {
            let light = direction(cos, az);
            let (f, pdf) = form.eval_pdf(&bsdf, case.tangent, light, case.view);
            (f64::from(f.x) * f64::from(light.z), f64::from(pdf))
        };
        let accept = |value: f64| 1e-6f64.max(1e-5 * value.abs());
        let albedo_on = |cells: (usize, usize)| -> f64 {
            over_cells(&|c, a| integrand(c, a).0, cells.0, cells.1, &accept).iter().sum()
        };
        let mut albedo = albedo_on((4, 8));
        let pdf_mass: f64 = over_cells(&|c, a| integrand(c, a).1, 4, 8, &accept).iter().sum();
        // Monte Carlo: the mean weight (failures count as 0) and the share of failures.
        let mut rng = Pcg64::seed_from_u64(11);
        let (mut sum, mut sum2, mut failed) = (0.0, 0.0, 0usize);
        let n = 200_000;
        for drawn in form.sample(&bsdf, case, n, &mut rng) {
            match drawn {
                Some((_, _, weight)) => {
                    let w = f64::from(weight.x);
                    (sum, sum2) = (sum + w, sum2 + w * w);
                }
                None => failed += 1,
            }
        }
        let mean = sum / n as f64;
        let error = ((sum2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt();
        let success = 1.0 - failed as f64 / n as f64;
        let success_error = (success * (1.0 - success) / n as f64).sqrt();
        let mut problems = Vec::new();
        // A lobe narrower than the first cells can fool the cubature's error estimate (GGX with
        // alpha 0.01 at 89 degrees): where the two disagree, integrate again from finer cells.
        if (mean - albedo).abs() > 3.0 * error + 1e-4 {
            albedo = albedo_on((16, 64));
        }
        // The compensation's albedo is 1 within 2e-3, 2.3e-3 for the sharpest lobe at 89 degrees.
        let excess = if case.options.scattering == Scattering::Compensated { 3e-3 } else { 1e-3 };
        if albedo > 1.0 + excess {
            problems.push(format!("albedo {albedo} > 1"));
        }
        if (mean - albedo).abs() > 3.0 * error + 1e-4 {
            problems.push(format!("MC mean weight {mean} +- {error} vs quadrature albedo {albedo}"));
        }
        if (pdf_mass - success).abs() > 1e-3 + 3.0 * success_error {
            problems.push(format!("int pdf = {pdf_mass} vs share of successful samples {success}"));
        }
        if problems.is_empty() { Ok(()) } else { Err(format!("{} ({form:?}): {}", case.label, problems.join("; "))) }
    }
}

#[test]
fn the_ndf_is_normalized_and_proportional_to_phi() {
    let mut rng = Pcg64::seed_from_u64(3);
    for &(a, b, c) in &PARAMETERS {
        let model = Microfacet::new(a, b, c).unwrap();
        let ndf = TakagiNdf::new(&model);
        let d_cos = |cos: f64, az: f64| {
            let h = direction(cos, az).as_dvec3().normalize();
            ndf.phi(h) / ndf.normalization() * h.z
        };
        let total: f64 = over_cells(&d_cos, 4, 8, &|value| 1e-7f64.max(1e-6 * value.abs())).iter().sum();
        assert!((total - 1.0).abs() < 1e-3, "({a},{b},{c}): int D cos = {total}");
        // D is proportional to eq. 9 (the f32 production form): the ratio is one constant, 1/Z.
        let frame = aniso::Frame::new(Vec3::Z, Vec3::X).unwrap();
        for _ in 0..200 {
            let h = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(0.05..1.0))
                .normalize();
            let ratio = aniso::smith::Ndf::d(&ndf, h.as_dvec3()) / f64::from(model.phi(h, &frame));
            assert!((ratio * ndf.normalization() - 1.0).abs() < 1e-5, "({a},{b},{c}) at {h}: D/phi = {ratio}");
        }
    }
}

#[test]
fn the_microfacet_models_are_reciprocal() {
    let mut rng = Pcg64::seed_from_u64(5);
    let unit_above = |rng: &mut Pcg64| {
        Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(0.02..1.0)).normalize()
    };
    let scatterings = [Scattering::Single, Scattering::Compensated];
    for model in models().into_iter().filter(|m| !matches!(m, Specular::Ohira(_))) {
        for scattering in scatterings {
            let options = BsdfOptions::default().with_scattering(scattering);
            let bsdf = Bsdf::with_options(model, Schlick::new(Vec3::new(0.9, 0.6, 0.3)).unwrap(), options);
            for _ in 0..500 {
                let (l, e, t) =
                    (unit_above(&mut rng), unit_above(&mut rng), Vec3::new(rng.random(), rng.random(), 0.0));
                let (forward, backward) = (bsdf.eval(Vec3::Z, t, l, e), bsdf.eval(Vec3::Z, t, e, l));
                let scale = forward.max_element().max(1e-30);
                assert!((forward - backward).abs().max_element() <= 1e-5 * scale, "{model:?}: {forward} vs {backward}");
            }
        }
    }
}

#[test]
fn samples_are_consistent_with_eval_and_pdf() {
    let mut rng = Pcg64::seed_from_u64(9);
    let compensated = BsdfOptions::default().with_scattering(Scattering::Compensated);
    for (model, options) in models().into_iter().flat_map(|m| [(m, BsdfOptions::default()), (m, compensated)]) {
        let bsdf = Bsdf::with_options(model, Schlick::new(Vec3::new(0.95, 0.64, 0.54)).unwrap(), options);
        for _ in 0..2000 {
            let v = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(0.0..1.0));
            let t = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let Some(s) = bsdf.sample(Vec3::Z, t, v, rng.random(), rng.random()) else { continue };
            assert!((s.light.length() - 1.0).abs() < 1e-6 && s.light.z > 0.0);
            let (f, pdf) = bsdf.eval_pdf(Vec3::Z, t, s.light, v);
            assert!((pdf - s.pdf).abs() <= 1e-5 * pdf, "{model:?}: pdf {pdf} vs sampled {}", s.pdf);
            let weight = f * s.light.z / pdf;
            assert!((weight - s.weight).abs().max_element() <= 1e-5 * weight.max_element().max(1e-30));
        }
    }
}

#[test]
fn degenerate_input_gives_zero_and_failed_samples() {
    let bsdf = Bsdf::conductor(Specular::Takagi(Microfacet::default()), Vec3::ONE).unwrap();
    let (n, t, l, v) = (Vec3::Z, Vec3::X, Vec3::new(0.3, 0.1, 1.0), Vec3::new(-0.2, 0.0, 1.0));
    for (n, t, l, v) in [
        (Vec3::ZERO, t, l, v),
        (n, Vec3::Z, l, v),
        (n, t, Vec3::new(f32::NAN, 0.0, 1.0), v),
        (n, t, l, Vec3::new(0.0, f32::INFINITY, 1.0)),
        (n, t, Vec3::new(0.3, 0.0, -1.0), v),
        (n, t, l, Vec3::new(0.3, 0.0, -1.0)),
    ] {
        assert_eq!(bsdf.eval_pdf(n, t, l, v), (Vec3::ZERO, 0.0));
        assert!(bsdf.sample(n, t, v, 0.3, 0.6).is_none() || v.z > 0.0 && n == Vec3::Z && t == Vec3::X);
    }
    assert!(bsdf.sample(n, t, v, f32::NAN, 0.5).is_none());
    assert!(bsdf.sample(n, t, Vec3::new(0.0, 0.0, -1.0), 0.3, 0.5).is_none());
    assert!(Bsdf::conductor(Specular::Takagi(Microfacet::default()), Vec3::new(1.5, 0.0, 0.0)).is_err());
}

fn local(theta_deg: f64, az_deg: f64) -> aniso::glam::DVec3 {
    let (t, a) = (theta_deg.to_radians(), az_deg.to_radians());
    aniso::glam::DVec3::new(t.sin() * a.cos(), t.sin() * a.sin(), t.cos())
}

/// Smith's integral `cos(theta) Lambda = int max(0, -w.h) D(h) dw_h` against adaptive
/// cubature over the hemisphere of `h` (independent of the azimuth quadrature and of the
/// closed-form inner integral), up to 89 degrees, across and along the scratches.
#[test]
fn the_smith_integral_agrees_with_cubature_over_the_hemisphere() {
    for &(a, b, c) in &PARAMETERS {
        let ndf = TakagiNdf::new(&Microfacet::new(a, b, c).unwrap());
        for theta in [30.0, 80.0, 89.0] {
            for az in [0.0, 2.0, 37.0, 90.0] {
                let w = local(theta, az);
                let g = |cos: f64, phi: f64| {
                    let s = (1.0 - cos * cos).max(0.0).sqrt();
                    let h = aniso::glam::DVec3::new(s * phi.cos(), s * phi.sin(), cos);
                    (-w.dot(h)).max(0.0) * aniso::smith::Ndf::d(&ndf, h)
                };
                let cubature: f64 =
                    over_cells(&g, 8, 32, &|v: f64| 1e-10f64.max(1e-8 * v.abs())).iter().sum::<f64>() / w.z;
                let quadrature = aniso::smith::lambda(&ndf, w);
                assert!(
                    (quadrature - cubature).abs() <= 2e-4 + 2e-5 * cubature,
                    "({a},{b},{c}) at {theta}, {az} degrees: Lambda {quadrature} by quadrature, {cubature} by cubature"
                );
            }
        }
    }
}

/// The table against the converged quadrature (96 azimuth nodes): within 1e-3 in `Lambda`
/// up to 89 degrees from the normal, a third of the directions beyond 85 degrees and a quarter
/// within 6 degrees of the scratches (where a sharp lobe's `Lambda` changes fastest).
#[test]
fn the_smith_table_is_within_1e_3_of_the_integral_up_to_89_degrees() {
    let mut rng = Pcg64::seed_from_u64(13);
    for &(a, b, c) in &PARAMETERS {
        let ndf = TakagiNdf::new(&Microfacet::new(a, b, c).unwrap());
        let mut worst = (0.0f64, 0.0, 0.0);
        for k in 0..600 {
            let theta = if k % 3 == 0 { rng.random_range(85.0f64..89.0) } else { rng.random_range(0.0f64..89.0) };
            let az = if k % 4 == 0 { rng.random_range(-6.0f64..6.0) } else { rng.random_range(0.0..360.0) };
            let w = local(theta, az);
            let converged = aniso::smith::cos_lambda_with_nodes(&ndf, w, 96) / w.z;
            let error = (ndf.lambda(w) - converged).abs();
            if error > worst.0 {
                worst = (error, theta, az);
            }
        }
        assert!(
            worst.0 < 1e-3,
            "({a},{b},{c}): table error in Lambda {:e} at {:.2}, {:.2} degrees",
            worst.0,
            worst.1,
            worst.2
        );
    }
}
