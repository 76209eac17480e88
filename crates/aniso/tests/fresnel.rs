//! The Fresnel terms against the test's own formulas: the conductor against the Fresnel
//! amplitudes `r_s`, `r_p` in complex arithmetic (written here from the equations, sharing
//! nothing with the crate's real-valued form), F82-tint against its closed form at 0°, at
//! `cos = 1/7` and at 90°, the presets against their own data; then every kind through the
//! BSDF: the Monte Carlo mean of the sample weights against the quadrature albedo (a furnace
//! per channel), and sampling that does not depend on the kind (so the chi-square test of
//! `tests/bsdf.rs` holds for every kind). `tests/bsdf_levels.rs` runs every kind's lanes at
//! every SIMD level against the f64 reference.

use std::ops::{Add, Div, Mul, Sub};

use aniso::bsdf::{ComplexIor, F82Tint, Fresnel, SampleBatch, SampleOut, Schlick};
use aniso::glam::{DVec3, Vec3};
use aniso::quadrature::over_cells;
use aniso::{Bsdf, Metal, ParamError, ShadingBuf, Soa3Buf};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

mod bsdf_cases;
use bsdf_cases::{fresnel_kinds, models};

/// A complex number, only what the Fresnel amplitudes need.
#[derive(Debug, Clone, Copy)]
struct Complex(f64, f64);

impl Add for Complex {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Complex(self.0 + o.0, self.1 + o.1)
    }
}

impl Sub for Complex {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Complex(self.0 - o.0, self.1 - o.1)
    }
}

impl Mul for Complex {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Complex(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
}

impl Div for Complex {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let d = o.0 * o.0 + o.1 * o.1;
        Complex((self.0 * o.0 + self.1 * o.1) / d, (self.1 * o.0 - self.0 * o.1) / d)
    }
}

impl Complex {
    fn norm2(self) -> f64 {
        self.0 * self.0 + self.1 * self.1
    }

    /// The principal square root.
    fn sqrt(self) -> Self {
        let r = self.norm2().sqrt();
        let re = ((r + self.0) / 2.0).max(0.0).sqrt();
        let im = ((r - self.0) / 2.0).max(0.0).sqrt();
        Complex(re, if self.1 < 0.0 { -im } else { im })
    }
}

/// The unpolarized reflectance from air onto `n = eta + i k` at `cos_i`: Snell's law
/// `sin_t = sin_i / n`, then `r_s = (cos_i - n cos_t) / (cos_i + n cos_t)`,
/// `r_p = (n cos_i - cos_t) / (n cos_i + cos_t)`, `R = (|r_s|^2 + |r_p|^2) / 2`.
fn textbook_conductor(cos_i: f64, eta: f64, k: f64) -> f64 {
    let n = Complex(eta, k);
    let cos = Complex(cos_i, 0.0);
    let sin2 = Complex(1.0 - cos_i * cos_i, 0.0);
    let cos_t = (Complex(1.0, 0.0) - sin2 / (n * n)).sqrt();
    let rs = (cos - n * cos_t) / (cos + n * cos_t);
    let rp = (n * cos - cos_t) / (n * cos + cos_t);
    (rs.norm2() + rp.norm2()) / 2.0
}

#[test]
fn the_conductor_equals_the_complex_fresnel_amplitudes() {
    let mut rng = Pcg64::seed_from_u64(1);
    let mut worst = 0.0f64;
    for _ in 0..20_000 {
        let eta = Vec3::new(rng.random_range(0.03..4.0), rng.random_range(0.03..4.0), rng.random_range(0.03..4.0));
        let k = Vec3::new(rng.random_range(0.0..8.0), rng.random_range(0.0..8.0), rng.random_range(0.0..8.0));
        let ior = ComplexIor::new(eta, k).unwrap();
        let cos: f64 = if rng.random_bool(0.1) { rng.random_range(0.0..0.01) } else { rng.random() };
        let got = ior.eval(cos);
        for c in 0..3 {
            let want = textbook_conductor(cos, f64::from(eta[c]), f64::from(k[c]));
            worst = worst.max((got[c] - want).abs());
            assert!((got[c] - want).abs() <= 1e-5, "eta {} k {} cos {cos}: {} vs {want}", eta[c], k[c], got[c]);
        }
    }
    // A dielectric (k = 0) at normal incidence, and every conductor at grazing incidence.
    let glass = ComplexIor::new(Vec3::splat(1.5), Vec3::ZERO).unwrap();
    assert!((glass.eval(1.0).x - 0.04).abs() < 1e-12);
    assert_eq!(Metal::Gold.conductor().eval(0.0), DVec3::ONE);
    assert!(worst <= 1e-5, "worst {worst}");
}

#[test]
fn f82_tint_meets_its_closed_form_at_0_82_and_90_degrees() {
    let schlick = |f0: f64, cos: f64| f0 + (1.0 - f0) * (1.0 - cos).powi(5);
    for (f0, tint) in [
        (Vec3::new(0.95, 0.64, 0.54), Vec3::new(0.9, 0.8, 0.7)),
        (Vec3::splat(0.9), Vec3::ONE),
        (Vec3::new(0.5, 0.6, 0.7), Vec3::new(0.2, 0.5, 1.0)),
    ] {
        let f = F82Tint::new(f0, tint).unwrap();
        let (at0, at82, at90) = (f.eval(1.0), f.eval(1.0 / 7.0), f.eval(0.0));
        for c in 0..3 {
            let (f0, tint) = (f64::from(f0[c]), f64::from(tint[c]));
            assert!((at0[c] - f0).abs() < 1e-7, "F(0°) = {} vs F0 {f0}", at0[c]);
            assert!((at82[c] - tint * schlick(f0, 1.0 / 7.0)).abs() < 1e-7, "F(82°) = {}", at82[c]);
            assert!((at90[c] - 1.0).abs() < 1e-12, "F(90°) = {}", at90[c]);
        }
        // cos (1 - cos)^6 peaks at 1/7, where the correction is largest.
        let dip = |cos: f64| schlick(f64::from(f0.x), cos) - f.eval(cos).x;
        assert!(dip(1.0 / 7.0) >= dip(0.1) && dip(1.0 / 7.0) >= dip(0.2));
    }
    // A tint of 1 is Schlick's term.
    let (f0, cos) = (Vec3::new(0.8, 0.5, 0.3), 0.37);
    let same = F82Tint::new(f0, Vec3::ONE).unwrap().eval(cos) - Schlick::new(f0).unwrap().eval(cos);
    assert!(same.abs().max_element() < 1e-12);
}

#[test]
fn every_preset_gives_one_normal_incidence_reflectance_in_both_forms() {
    for metal in Metal::ALL {
        let conductor = metal.conductor();
        for (c, (eta, k)) in metal.index_of_refraction().into_iter().enumerate() {
            let (eta, k) = (f64::from(eta), f64::from(k));
            let want = ((eta - 1.0).powi(2) + k * k) / ((eta + 1.0).powi(2) + k * k);
            assert!((conductor.eval(1.0)[c] - want).abs() < 1e-6, "{metal:?}");
            assert!((f64::from(metal.f0()[c]) - want).abs() < 1e-6, "{metal:?}");
            assert!((textbook_conductor(1.0, eta, k) - want).abs() < 1e-12);
        }
        let schlick = Fresnel::from(Schlick::new(metal.f0()).unwrap());
        assert!((schlick.normal_incidence() - Fresnel::from(conductor).normal_incidence()).abs().max_element() < 1e-6);
    }
}

#[test]
fn bad_indices_and_colours_are_refused_by_name() {
    let good = Vec3::new(1.5, 1.0, 0.5);
    for (eta, k, name) in [
        (Vec3::new(f32::NAN, 1.0, 1.0), good, "eta"),
        (Vec3::new(1.0, 0.0, 1.0), good, "eta"),
        (Vec3::new(1.0, 1.0, -2.0), good, "eta"),
        (good, Vec3::new(1.0, -0.1, 1.0), "k"),
        (good, Vec3::new(1.0, 1.0, f32::INFINITY), "k"),
    ] {
        match ComplexIor::new(eta, k) {
            Err(ParamError::NotPositive { name: got, .. } | ParamError::Negative { name: got, .. }) => {
                assert_eq!(got, name)
            }
            other => panic!("eta {eta} k {k}: {other:?}"),
        }
    }
    for (f0, tint, name) in [
        (Vec3::new(1.1, 0.5, 0.5), Vec3::ONE, "F0"),
        (Vec3::splat(0.5), Vec3::new(0.5, f32::NAN, 0.5), "tint"),
        (Vec3::splat(0.5), Vec3::new(0.5, 0.5, -0.01), "tint"),
    ] {
        match F82Tint::new(f0, tint) {
            Err(ParamError::OutOfRange { name: got, .. }) => assert_eq!(got, name),
            other => panic!("F0 {f0} tint {tint}: {other:?}"),
        }
    }
}

/// Random shading points around the normal `z`, view above the surface.
fn points(n: usize, seed: u64) -> ShadingBuf {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut above = move || {
        Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(0.02..1.0)).normalize()
    };
    let mut input = ShadingBuf::with_capacity(n);
    for i in 0..n {
        let (light, view) = (above(), above());
        let tangent = if i % 2 == 0 { Vec3::X } else { Vec3::new(0.3, 1.0, 0.2) };
        input.push(Vec3::Z, tangent, light, view);
    }
    input
}

#[test]
fn sampling_does_not_depend_on_the_fresnel_kind() {
    let input = points(512, 5);
    let mut rng = Pcg64::seed_from_u64(6);
    let (u1, u2): (Vec<f32>, Vec<f32>) = (0..input.len()).map(|_| (rng.random::<f32>(), rng.random::<f32>())).unzip();
    let batch = input.batch();
    let samples = SampleBatch { normal: batch.normal, tangent: batch.tangent, view: batch.view, u1: &u1, u2: &u2 };
    let (normal, tangent, view) = (batch.normal, batch.tangent, batch.view);
    for model in models() {
        // The lights and pdfs of the batch (best level) and of the f64 reference, per kind.
        let runs: Vec<_> = fresnel_kinds()
            .into_iter()
            .map(|fresnel| {
                let bsdf = Bsdf::with_fresnel(model, fresnel);
                let n = input.len();
                let (mut light, mut weight, mut pdf) = (Soa3Buf::zeros(n), Soa3Buf::zeros(n), vec![0.0; n]);
                let out = SampleOut { light: light.as_soa_mut(), pdf: &mut pdf, weight: weight.as_soa_mut() };
                bsdf.sample_batch(&samples, out).unwrap();
                let reference: Vec<_> = (0..n)
                    .map(|i| {
                        bsdf.sample(normal.get(i), tangent.get(i), view.get(i), u1[i], u2[i]).map(|s| (s.light, s.pdf))
                    })
                    .collect();
                ((0..n).map(|i| light.get(i)).collect::<Vec<_>>(), pdf, reference)
            })
            .collect();
        for run in &runs[1..] {
            assert!(run == &runs[0], "{model:?}: the samples depend on the Fresnel kind");
        }
    }
}

/// `int f |cos| dw` per channel by adaptive cubature from 16 x 64 cells (fine enough for the
/// sharpest lobe at normal incidence), tangent `x`.
fn albedo(bsdf: &Bsdf, view: Vec3) -> DVec3 {
    let accept = |value: f64| 1e-7f64.max(1e-6 * value.abs());
    let channel = |c: usize| -> f64 {
        let integrand = |cos: f64, az: f64| {
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let light = Vec3::new((sin * az.cos()) as f32, (sin * az.sin()) as f32, cos as f32);
            f64::from(bsdf.eval(Vec3::Z, Vec3::X, light, view)[c]) * cos
        };
        over_cells(&integrand, 16, 64, &accept).iter().sum()
    };
    DVec3::new(channel(0), channel(1), channel(2))
}

#[test]
fn the_mean_sample_weight_of_every_kind_is_its_albedo() {
    let mut rng = Pcg64::seed_from_u64(8);
    for model in models().into_iter().step_by(3) {
        for fresnel in fresnel_kinds() {
            let bsdf = Bsdf::with_fresnel(model, fresnel);
            for degrees in [0.0f32, 60.0, 85.0] {
                let view = Vec3::new(degrees.to_radians().sin(), 0.0, degrees.to_radians().cos());
                let albedo = albedo(&bsdf, view);
                let n = 100_000;
                let (mut sum, mut sum2) = (DVec3::ZERO, DVec3::ZERO);
                for _ in 0..n {
                    if let Some(s) = bsdf.sample(Vec3::Z, Vec3::X, view, rng.random(), rng.random()) {
                        let w = s.weight.as_dvec3();
                        (sum, sum2) = (sum + w, sum2 + w * w);
                    }
                }
                let mean = sum / n as f64;
                let error = ((sum2 / n as f64 - mean * mean).max(DVec3::ZERO) / n as f64).powf(0.5);
                for c in 0..3 {
                    assert!(
                        (mean[c] - albedo[c]).abs() <= 4.0 * error[c] + 2e-4,
                        "{model:?} {} at {degrees}°: channel {c} MC {} +- {} vs quadrature {}",
                        fresnel.kind().name(),
                        mean[c],
                        error[c],
                        albedo[c]
                    );
                }
            }
        }
    }
}

#[test]
fn a_white_f82_tint_is_the_white_furnace_of_schlick() {
    let white: Fresnel = F82Tint::new(Vec3::ONE, Vec3::ONE).unwrap().into();
    let schlick: Fresnel = Schlick::new(Vec3::ONE).unwrap().into();
    let input = points(256, 9);
    let n = input.len();
    for model in models() {
        let (a, b) = (Bsdf::with_fresnel(model, white), Bsdf::with_fresnel(model, schlick));
        let (mut fa, mut fb) = (Soa3Buf::zeros(n), Soa3Buf::zeros(n));
        a.eval_batch(&input.batch(), fa.as_soa_mut()).unwrap();
        b.eval_batch(&input.batch(), fb.as_soa_mut()).unwrap();
        for i in 0..n {
            let (got, want) = (fa.get(i), fb.get(i));
            assert!((got - want).abs().max_element() <= 1e-6 * want.max_element(), "{model:?}: {got} vs {want}");
        }
    }
}
