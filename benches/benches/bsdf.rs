//! Throughput of the BSDFs: `eval`, `pdf` and `sample` over batches of 1024 points, and the
//! cost of creating one (its tables included). The batches run at the scalar level (no SIMD
//! backend yet), so there is one function per operation.

use aniso::bsdf::{SampleBatch, SampleOut};
use aniso::glam::Vec3;
use aniso::{Bsdf, Microfacet, Ohira, Soa3Buf, Specular};
use aniso_benches::Points;
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

fn bsdf(c: &mut Criterion) {
    let microfacet = Microfacet::default();
    let models = [
        ("takagi", Specular::Microfacet(microfacet)),
        ("ohira", Specular::Ohira(Ohira::matched_to(&microfacet).expect("valid"))),
    ];
    let length = 1024;
    let points = Points::realistic(length, 0x5eed);
    let batch = points.batch();
    let u1: Vec<f32> = (0..length).map(|i| (i as f32 * 0.618_034) % 1.0).collect();
    let u2: Vec<f32> = (0..length).map(|i| (i as f32 * 0.754_877_7) % 1.0).collect();
    let mut group = c.benchmark_group("bsdf");
    for (name, model) in models {
        group.throughput(Throughput::Elements(1));
        group.bench_function(BenchmarkId::new(format!("{name}_new"), 1), |b| {
            b.iter(|| Bsdf::conductor(std::hint::black_box(model), Vec3::ONE).expect("valid"))
        });
        let bsdf = Bsdf::conductor(model, Vec3::new(0.95, 0.64, 0.54)).expect("valid");
        group.throughput(Throughput::Elements(length as u64));
        let mut value = Soa3Buf::zeros(length);
        group.bench_function(BenchmarkId::new(format!("{name}_eval"), length), |b| {
            b.iter(|| bsdf.eval_batch(std::hint::black_box(&batch), value.as_soa_mut()).expect("well formed"))
        });
        let mut pdf = vec![0.0f32; length];
        group.bench_function(BenchmarkId::new(format!("{name}_pdf"), length), |b| {
            b.iter(|| bsdf.pdf_batch(std::hint::black_box(&batch), &mut pdf).expect("well formed"))
        });
        let (mut light, mut weight) = (Soa3Buf::zeros(length), Soa3Buf::zeros(length));
        let input = SampleBatch { normal: batch.normal, tangent: batch.tangent, view: batch.view, u1: &u1, u2: &u2 };
        group.bench_function(BenchmarkId::new(format!("{name}_sample"), length), |b| {
            b.iter(|| {
                let out = SampleOut { light: light.as_soa_mut(), pdf: &mut pdf, weight: weight.as_soa_mut() };
                bsdf.sample_batch(std::hint::black_box(&input), out).expect("well formed")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bsdf);
criterion_main!(benches);
