//! Throughput of the BSDFs: `eval`, `pdf` and `sample` over batches of 1024 points, and the
//! cost of creating one (its tables included). Each operation runs as `reference` (the `f64`
//! single-point functions in a loop, the plain alternative), `scalar` (the lane form at one
//! lane) and `simd` (the lane form at the best level of this CPU).

use aniso::bsdf::{F82Tint, Fresnel, SampleBatch, SampleOut, Schlick};
use aniso::glam::Vec3;
use aniso::{Bsdf, BsdfOptions, FacetSampling, Level, ModelKind, Scattering, Soa3Buf};
use aniso_benches::Points;
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

/// The batch levels measured, by the name the README uses.
fn levels() -> [(&'static str, Level); 2] {
    [("scalar", Level::Scalar), ("simd", Level::best())]
}

fn bsdf(c: &mut Criterion) {
    // Every registered model with its default parameters (the paper's, and Ohira's lobe
    // matched to Takagi's).
    let models = ModelKind::ALL.map(|kind| (kind.name(), kind.paper_model()));
    let length = 1024;
    let points = Points::realistic(length, 0x5eed);
    let batch = points.batch();
    let u1: Vec<f32> = (0..length).map(|i| (i as f32 * 0.618_034) % 1.0).collect();
    let u2: Vec<f32> = (0..length).map(|i| (i as f32 * 0.754_877_7) % 1.0).collect();
    let input = SampleBatch { normal: batch.normal, tangent: batch.tangent, view: batch.view, u1: &u1, u2: &u2 };
    let mut group = c.benchmark_group("bsdf");
    for (name, model) in models {
        group.throughput(Throughput::Elements(1));
        group.bench_function(BenchmarkId::new(format!("{name}_new"), 1), |b| {
            b.iter(|| Bsdf::conductor(std::hint::black_box(model), Vec3::ONE).expect("valid"))
        });
        let bsdf = Bsdf::conductor(model, Vec3::new(0.95, 0.64, 0.54)).expect("valid");
        group.throughput(Throughput::Elements(length as u64));
        let (mut value, mut pdf) = (Soa3Buf::zeros(length), vec![0.0f32; length]);
        let (mut light, mut weight) = (Soa3Buf::zeros(length), Soa3Buf::zeros(length));
        let at = |i: usize| (batch.normal.get(i), batch.tangent.get(i), batch.light.get(i), batch.view.get(i));
        group.bench_function(BenchmarkId::new(format!("{name}_eval"), "reference"), |b| {
            b.iter(|| {
                for i in 0..length {
                    let (n, t, l, e) = at(i);
                    value.as_soa_mut().set(i, bsdf.eval(n, t, l, e));
                }
            })
        });
        group.bench_function(BenchmarkId::new(format!("{name}_pdf"), "reference"), |b| {
            b.iter(|| {
                for (i, slot) in pdf.iter_mut().enumerate() {
                    let (n, t, l, e) = at(i);
                    *slot = bsdf.pdf(n, t, l, e);
                }
            })
        });
        group.bench_function(BenchmarkId::new(format!("{name}_sample"), "reference"), |b| {
            b.iter(|| {
                for (i, slot) in pdf.iter_mut().enumerate() {
                    let (n, t, _, e) = at(i);
                    *slot = bsdf.sample(n, t, e, u1[i], u2[i]).map_or(0.0, |s| s.pdf);
                }
            })
        });
        for (level_name, level) in levels() {
            group.bench_function(BenchmarkId::new(format!("{name}_eval"), level_name), |b| {
                b.iter(|| bsdf.eval_batch_at(level, std::hint::black_box(&batch), value.as_soa_mut()).expect("ok"))
            });
            group.bench_function(BenchmarkId::new(format!("{name}_pdf"), level_name), |b| {
                b.iter(|| bsdf.pdf_batch_at(level, std::hint::black_box(&batch), &mut pdf).expect("ok"))
            });
            group.bench_function(BenchmarkId::new(format!("{name}_sample"), level_name), |b| {
                b.iter(|| {
                    let out = SampleOut { light: light.as_soa_mut(), pdf: &mut pdf, weight: weight.as_soa_mut() };
                    bsdf.sample_batch_at(level, std::hint::black_box(&input), out).expect("ok")
                })
            });
        }
    }
    // Takagi's paper-exact D cos sampler beside its default visible normals: no tables to build,
    // a cheaper draw, unbounded weights.
    let takagi = ModelKind::Takagi.paper_model();
    let options = BsdfOptions::default().with_sampling(FacetSampling::Distribution);
    group.throughput(Throughput::Elements(1));
    group.bench_function(BenchmarkId::new("takagi_distribution_new", 1), |b| {
        b.iter(|| Bsdf::with_options(std::hint::black_box(takagi), Schlick::new(Vec3::ONE).expect("valid"), options))
    });
    let paper = Bsdf::with_options(takagi, Schlick::new(Vec3::new(0.95, 0.64, 0.54)).expect("valid"), options);
    group.throughput(Throughput::Elements(length as u64));
    let (mut light, mut weight, mut pdf) = (Soa3Buf::zeros(length), Soa3Buf::zeros(length), vec![0.0f32; length]);
    group.bench_function(BenchmarkId::new("takagi_distribution_pdf", "simd"), |b| {
        b.iter(|| paper.pdf_batch_at(Level::best(), std::hint::black_box(&batch), &mut pdf).expect("ok"))
    });
    group.bench_function(BenchmarkId::new("takagi_distribution_sample", "simd"), |b| {
        b.iter(|| {
            let out = SampleOut { light: light.as_soa_mut(), pdf: &mut pdf, weight: weight.as_soa_mut() };
            paper.sample_batch_at(Level::best(), std::hint::black_box(&input), out).expect("ok")
        })
    });
    // The energy compensation of Takagi and GGX: its albedo table at creation, then the mixture.
    let compensated = BsdfOptions::default().with_scattering(Scattering::Compensated);
    for kind in [ModelKind::Takagi, ModelKind::Ggx] {
        let (name, model) = (kind.name(), kind.paper_model());
        group.throughput(Throughput::Elements(1));
        group.bench_function(BenchmarkId::new(format!("{name}_compensated_new"), 1), |b| {
            b.iter(|| {
                Bsdf::with_options(std::hint::black_box(model), Schlick::new(Vec3::ONE).expect("valid"), compensated)
            })
        });
        let bsdf = Bsdf::with_options(model, Schlick::new(Vec3::new(0.95, 0.64, 0.54)).expect("valid"), compensated);
        group.throughput(Throughput::Elements(length as u64));
        let mut value = Soa3Buf::zeros(length);
        group.bench_function(BenchmarkId::new(format!("{name}_compensated_eval"), "simd"), |b| {
            b.iter(|| bsdf.eval_batch_at(Level::best(), std::hint::black_box(&batch), value.as_soa_mut()).expect("ok"))
        });
        group.bench_function(BenchmarkId::new(format!("{name}_compensated_pdf"), "simd"), |b| {
            b.iter(|| bsdf.pdf_batch_at(Level::best(), std::hint::black_box(&batch), &mut pdf).expect("ok"))
        });
        group.bench_function(BenchmarkId::new(format!("{name}_compensated_sample"), "simd"), |b| {
            b.iter(|| {
                let out = SampleOut { light: light.as_soa_mut(), pdf: &mut pdf, weight: weight.as_soa_mut() };
                bsdf.sample_batch_at(Level::best(), std::hint::black_box(&input), out).expect("ok")
            })
        });
    }
    // The exact conductor and F82-tint in place of Schlick: the Fresnel term's own cost.
    let gold = aniso::Metal::Gold.conductor();
    let fresnels: [(&str, Fresnel); 2] = [("conductor", gold.into()), ("f82", F82Tint::matching(&gold).into())];
    for (name, model) in models {
        for (fresnel_name, fresnel) in fresnels {
            let bsdf = Bsdf::with_fresnel(model, fresnel);
            let mut value = Soa3Buf::zeros(length);
            group.throughput(Throughput::Elements(length as u64));
            group.bench_function(BenchmarkId::new(format!("{name}_eval_{fresnel_name}"), "simd"), |b| {
                b.iter(|| {
                    bsdf.eval_batch_at(Level::best(), std::hint::black_box(&batch), value.as_soa_mut()).expect("ok")
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bsdf);
criterion_main!(benches);
