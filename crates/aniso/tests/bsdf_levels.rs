//! The BSDF batches (the `f32` lane form) at every SIMD level this CPU supports, the same
//! suite for each: agreement with the `f64` reference within `aniso::bsdf::TOLERANCE`,
//! agreement between levels (to 1e-3), samples consistent with the `eval` and `pdf` batches of their
//! level, every tail length, and degenerate input.

use std::sync::OnceLock;

use aniso::bsdf::{SampleBatch, SampleOut, TOLERANCE};
use aniso::glam::Vec3;
use aniso::{Bsdf, BsdfOptions, Level, Scattering, ShadingBuf, Soa3Buf, Specular};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

mod bsdf_cases;
use bsdf_cases::{fresnel_kinds, models};

/// Every model, with the Fresnel kinds in turn, then Takagi's and GGX's first parameter sets
/// with their multiple scattering compensated. Built once for every test (their tables are slow
/// under valgrind).
fn bsdfs() -> &'static [Bsdf] {
    static BSDFS: OnceLock<Vec<Bsdf>> = OnceLock::new();
    BSDFS.get_or_init(build_bsdfs)
}

fn build_bsdfs() -> Vec<Bsdf> {
    let kinds = fresnel_kinds();
    let compensated = BsdfOptions::default().with_scattering(Scattering::Compensated);
    let single = models().into_iter().enumerate().map(|(i, model)| Bsdf::with_fresnel(model, kinds[i % kinds.len()]));
    // The brushed Takagi lobe and the brushed GGX one (their tables are slow under valgrind).
    let facets = models().into_iter().filter(|model| !matches!(model, Specular::Ohira(_))).step_by(5);
    let compensated =
        facets.enumerate().map(|(i, model)| Bsdf::with_options(model, kinds[(i + 1) % kinds.len()], compensated));
    single.chain(compensated).collect()
}

fn hemisphere(rng: &mut Pcg64) -> Vec3 {
    let (cos, az) = (rng.random_range(0.0f32..1.0), rng.random_range(0.0..std::f32::consts::TAU));
    let sin = (1.0 - cos * cos).sqrt();
    Vec3::new(sin * az.cos(), sin * az.sin(), cos)
}

/// Random points, unnormalized, with tilted normals; half the lights near the eye's mirror
/// direction (the lobes' peaks).
fn points(n: usize, seed: u64) -> ShadingBuf {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut input = ShadingBuf::with_capacity(n);
    for _ in 0..n {
        let normal = Vec3::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3), 1.0);
        let frame = aniso::Frame::new(normal, Vec3::X).unwrap();
        let world = |d: Vec3| frame.u * d.x + frame.v * d.y + frame.w * d.z;
        let e = hemisphere(&mut rng);
        let l = if rng.random_bool(0.5) {
            (Vec3::new(-e.x, -e.y, e.z) + 0.02 * hemisphere(&mut rng)).normalize()
        } else {
            hemisphere(&mut rng)
        };
        let tangent = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let scale = rng.random_range(0.1f32..10.0);
        input.push(normal * scale, tangent, world(l) * scale, world(e) / scale);
    }
    input
}

/// `(f, pdf)` of every point at `level`.
fn eval_pdf(bsdf: &Bsdf, level: Level, input: &ShadingBuf) -> (Soa3Buf, Vec<f32>) {
    let (mut f, mut pdf) = (Soa3Buf::zeros(input.len()), vec![0.0; input.len()]);
    bsdf.eval_batch_at(level, &input.batch(), f.as_soa_mut()).unwrap();
    bsdf.pdf_batch_at(level, &input.batch(), &mut pdf).unwrap();
    (f, pdf)
}

/// Below this `|L + E|` (unit vectors) the tolerance does not apply.
const OPPOSITE: f32 = 0.05;

/// `|got - want| <= TOLERANCE (|want| + 1e-4 peak)`.
fn close(got: f32, want: f32, peak: f32) -> bool {
    (got - want).abs() <= TOLERANCE * (want.abs() + 1e-4 * peak)
}

#[test]
fn every_level_agrees_with_the_f64_reference() {
    let input = points(4096, 1);
    let batch = input.batch();
    for bsdf in bsdfs() {
        let reference: Vec<(Vec3, f32)> = (0..input.len())
            .map(|i| bsdf.eval_pdf(batch.normal.get(i), batch.tangent.get(i), batch.light.get(i), batch.view.get(i)))
            .collect();
        let peak_f = reference.iter().map(|(f, _)| f.max_element()).fold(0.0, f32::max);
        let peak_pdf = reference.iter().map(|&(_, p)| p).fold(0.0, f32::max);
        for level in Level::supported() {
            let (f, pdf) = eval_pdf(bsdf, level, &input);
            for (i, &(want_f, want_pdf)) in reference.iter().enumerate() {
                let got = f.get(i);
                // The stated domain: directions not nearly opposite (their half vector is
                // ill-conditioned in f32); elsewhere only finite, non-negative values.
                let (l, e) = (batch.light.get(i).normalize(), batch.view.get(i).normalize());
                if (l + e).length() < OPPOSITE {
                    assert!(got.is_finite() && got.min_element() >= 0.0 && pdf[i].is_finite() && pdf[i] >= 0.0);
                    continue;
                }
                for k in 0..3 {
                    assert!(
                        close(got[k], want_f[k], peak_f),
                        "{:?} {level} point {i}: f {got} vs {want_f}",
                        bsdf.model()
                    );
                }
                // The azimuth density is piecewise constant: where rounding moves the half
                // vector across a bin edge (its azimuth is ill-conditioned next to the normal),
                // the reference at a direction 1e-6 to 1e-3 away agrees.
                let (n, t, l, e) = (batch.normal.get(i), batch.tangent.get(i), batch.light.get(i), batch.view.get(i));
                let nearby = || {
                    let steps = [-1e-3f32, -1e-4, -1e-5, -1e-6, 1e-6, 1e-5, 1e-4, 1e-3]
                        .into_iter()
                        .flat_map(|s| [Vec3::X * s, Vec3::Y * s, Vec3::Z * s]);
                    steps.map(|step| bsdf.pdf(n, t, l + step * l.length(), e)).any(|p| close(pdf[i], p, peak_pdf))
                };
                assert!(
                    close(pdf[i], want_pdf, peak_pdf) || nearby(),
                    "{:?} {level} point {i}: pdf {} vs {want_pdf}",
                    bsdf.model(),
                    pdf[i]
                );
            }
        }
    }
}

#[test]
fn the_fused_eval_pdf_batch_equals_the_eval_and_pdf_batches() {
    let input = points(1000, 5);
    for bsdf in bsdfs() {
        for level in Level::supported() {
            let (f, pdf) = eval_pdf(bsdf, level, &input);
            let (mut fused_f, mut fused_pdf) = (Soa3Buf::zeros(input.len()), vec![0.0; input.len()]);
            bsdf.eval_pdf_batch_at(level, &input.batch(), fused_f.as_soa_mut(), &mut fused_pdf).unwrap();
            for i in 0..input.len() {
                assert_eq!(fused_pdf[i].to_bits(), pdf[i].to_bits(), "{level} point {i}");
                assert_eq!(fused_f.get(i).to_array().map(f32::to_bits), f.get(i).to_array().map(f32::to_bits));
            }
            let short = &mut fused_pdf[..input.len() - 1];
            let error = bsdf.eval_pdf_batch_at(level, &input.batch(), fused_f.as_soa_mut(), short).unwrap_err();
            assert!(error.to_string().contains("pdf"), "{error}");
        }
    }
}

#[test]
fn levels_agree_with_the_scalar_level() {
    let input = points(1000, 2);
    for bsdf in bsdfs() {
        let (scalar_f, scalar_pdf) = eval_pdf(bsdf, Level::Scalar, &input);
        let peak = (0..input.len()).map(|i| scalar_f.get(i).max_element()).fold(0.0, f32::max);
        for level in Level::supported() {
            let (f, pdf) = eval_pdf(bsdf, level, &input);
            // The levels differ by their estimates of 1/sqrt and 1/x (one Newton step each, about
            // 2e-7), which the sharpest lobe (A = c/a = 400) amplifies up to 400 times; and so,
            // at the edges of the azimuth bins, in `pdf`.
            let mut pdf_apart = 0;
            for i in 0..input.len() {
                let (a, b) = (f.get(i), scalar_f.get(i));
                let bound = 1e-3 * (b.max_element() + 1e-3 * peak);
                assert!((a - b).abs().max_element() <= bound, "{level} point {i}: {a} vs {b}");
                if (pdf[i] - scalar_pdf[i]).abs() > 1e-3 * scalar_pdf[i] {
                    pdf_apart += 1;
                }
            }
            assert!(
                pdf_apart <= input.len() / 100,
                "{level}: {pdf_apart} of {} pdfs differ by more than 1e-3",
                input.len()
            );
        }
    }
}

/// Samples at every level for the points of [`points`] (their lights unused).
fn samples(bsdf: &Bsdf, level: Level, input: &ShadingBuf, seed: u64) -> (Soa3Buf, Vec<f32>, Soa3Buf) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let n = input.len();
    let (u1, u2): (Vec<f32>, Vec<f32>) = (0..n).map(|_| (rng.random::<f32>(), rng.random::<f32>())).unzip();
    let batch = input.batch();
    let sample_input = SampleBatch { normal: batch.normal, tangent: batch.tangent, view: batch.view, u1: &u1, u2: &u2 };
    let (mut light, mut pdf, mut weight) = (Soa3Buf::zeros(n), vec![0.0; n], Soa3Buf::zeros(n));
    let out = SampleOut { light: light.as_soa_mut(), pdf: &mut pdf, weight: weight.as_soa_mut() };
    bsdf.sample_batch_at(level, &sample_input, out).unwrap();
    (light, pdf, weight)
}

#[test]
fn samples_are_consistent_with_the_eval_and_pdf_batches() {
    let input = points(2000, 3);
    for bsdf in bsdfs() {
        for level in Level::supported() {
            let (light, pdf, weight) = samples(bsdf, level, &input, 4);
            // The eval and pdf batches at the drawn lights.
            let mut at_lights = ShadingBuf::with_capacity(input.len());
            let batch = input.batch();
            for i in 0..input.len() {
                at_lights.push(batch.normal.get(i), batch.tangent.get(i), light.get(i), batch.view.get(i));
            }
            let (f, batch_pdf) = eval_pdf(bsdf, level, &at_lights);
            let mut drawn = 0;
            for i in 0..input.len() {
                let (l, w) = (light.get(i), weight.get(i));
                if pdf[i] == 0.0 {
                    assert_eq!((l, w), (Vec3::ZERO, Vec3::ZERO), "{level} point {i}: a failed sample writes zeros");
                    continue;
                }
                drawn += 1;
                let normal = batch.normal.get(i).normalize();
                assert!((l.length() - 1.0).abs() < 1e-5 && l.dot(normal) > 0.0, "{level} point {i}: light {l}");
                assert_eq!(
                    pdf[i].to_bits(),
                    batch_pdf[i].to_bits(),
                    "{level} point {i}: pdf {} vs batch {}",
                    pdf[i],
                    batch_pdf[i]
                );
                let cos = l.dot(normal);
                let want = f.get(i) * cos / pdf[i];
                // The kernel's cosine is the light's local z in its own frame: the two roundings
                // differ by a few 1e-8 absolute, which matters for grazing lights.
                assert!(
                    (w - want).abs().max_element() <= (1e-4 + 1e-7 / cos) * want.max_element(),
                    "{level} point {i}: {w} vs {want}"
                );
            }
            assert!(drawn > input.len() / 2, "{:?} {level}: only {drawn} samples drawn", bsdf.model());
        }
    }
}

#[test]
fn every_tail_length_gives_the_values_of_the_full_batch() {
    let input = points(48, 5);
    let bsdf = &bsdfs()[0];
    for level in Level::supported() {
        let (full_f, full_pdf) = eval_pdf(bsdf, level, &input);
        let (full_light, full_sample_pdf, _) = samples(bsdf, level, &input, 6);
        for start in [0, 1, 3] {
            for n in 0..=40 {
                let mut part = ShadingBuf::with_capacity(n);
                let batch = input.batch();
                for i in start..start + n {
                    part.push(batch.normal.get(i), batch.tangent.get(i), batch.light.get(i), batch.view.get(i));
                }
                let (f, pdf) = eval_pdf(bsdf, level, &part);
                for i in 0..n {
                    assert_eq!(f.get(i), full_f.get(start + i), "{level} start {start} length {n}");
                    assert_eq!(pdf[i], full_pdf[start + i]);
                }
                if start == 0 {
                    let (light, sample_pdf, _) = samples(bsdf, level, &part, 6);
                    for i in 0..n {
                        assert_eq!(light.get(i), full_light.get(i), "{level} length {n}");
                        assert_eq!(sample_pdf[i], full_sample_pdf[i]);
                    }
                }
            }
        }
    }
}

#[test]
fn degenerate_input_gives_zeros_and_extreme_input_stays_finite_at_every_level() {
    let (n, t, l, v) = (Vec3::Z, Vec3::X, Vec3::new(0.3, 0.1, 1.0), Vec3::new(-0.2, 0.0, 1.0));
    // Each point has one bad vector (normal, tangent, light or view), or a bad configuration.
    let mut degenerate = ShadingBuf::with_capacity(32);
    for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 0.0] {
        let w = Vec3::splat(x);
        degenerate.push(w, t, l, v);
        degenerate.push(n, w, l, v);
        degenerate.push(n, t, w, v);
        degenerate.push(n, t, l, w);
    }
    degenerate.push(n, Vec3::Z, l, v); // tangent along the normal
    degenerate.push(n, t, Vec3::new(0.3, 0.0, -1.0), v); // light below
    degenerate.push(n, t, l, Vec3::new(0.3, 0.0, -1.0)); // eye below
    // Uniform numbers that are not finite fail the sample.
    let mut good = ShadingBuf::with_capacity(4);
    for _ in 0..3 {
        good.push(n, t, l, v);
    }
    let batch = good.batch();
    let (u1, u2) = ([f32::NAN, 0.3, f32::INFINITY], [0.5, f32::NAN, 0.5]);
    let sample_input = SampleBatch { normal: batch.normal, tangent: batch.tangent, view: batch.view, u1: &u1, u2: &u2 };
    // Tiny and huge vectors are directions: finite, non-negative results.
    let mut extreme = ShadingBuf::with_capacity(8);
    for scale in [1e-40f32, 3e37] {
        extreme.push(n * scale, t, l, v);
        extreme.push(n, t * scale, l * scale, v);
        extreme.push(n, t, l, v * scale);
    }
    for bsdf in bsdfs() {
        for level in Level::supported() {
            let (f, pdf) = eval_pdf(bsdf, level, &degenerate);
            let (light, sample_pdf, weight) = samples(bsdf, level, &degenerate, 7);
            let (mut light3, mut pdf3, mut weight3) = (Soa3Buf::zeros(3), vec![1.0; 3], Soa3Buf::zeros(3));
            let out = SampleOut { light: light3.as_soa_mut(), pdf: &mut pdf3, weight: weight3.as_soa_mut() };
            bsdf.sample_batch_at(level, &sample_input, out).unwrap();
            assert_eq!(pdf3, vec![0.0; 3], "{level}: non-finite uniform numbers");
            for i in 0..degenerate.len() {
                assert_eq!((f.get(i), pdf[i]), (Vec3::ZERO, 0.0), "{:?} {level} point {i}", bsdf.model());
                // The light is not an input of sampling: points whose only bad vector is the light
                // may draw a sample.
                if i % 4 != 2 && i < 16 || i == 16 || i == 18 {
                    assert_eq!(
                        (light.get(i), sample_pdf[i], weight.get(i)),
                        (Vec3::ZERO, 0.0, Vec3::ZERO),
                        "{level} point {i}"
                    );
                }
            }
            let (f, pdf) = eval_pdf(bsdf, level, &extreme);
            let (light, sample_pdf, weight) = samples(bsdf, level, &extreme, 8);
            for i in 0..extreme.len() {
                let values = [f.get(i), light.get(i).abs(), weight.get(i)].map(|v| v.to_array()).concat();
                let all = values.into_iter().chain([pdf[i], sample_pdf[i]]);
                assert!(all.into_iter().all(|x| x.is_finite() && x >= 0.0), "{level} point {i}");
            }
        }
    }
}
