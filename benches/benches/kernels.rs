//! Throughput of the models' batch kernels: scalar reference, dispatched SIMD, and each level.

use aniso::glam::Vec3;
use aniso::{
    Brush, Frame, Level, Material, Microfacet, Ohira, ShadingBatch, Soa3Buf, Soa3Mut, Specular, Spun, TangentField,
};
use aniso_benches::{LENGTHS, Points};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

type EvalFn = fn(&Specular, Level, &ShadingBatch<'_>, &mut [f32]);

fn eval(model: &Specular, level: Level, batch: &ShadingBatch<'_>, out: &mut [f32]) {
    model.eval_batch_at(level, batch, out).expect("benchmark batches are well formed");
}

/// `scalar`, `simd` (the dispatched level) and one function per SIMD level this CPU has.
fn functions() -> Vec<(String, Level)> {
    let mut out = vec![
        ("scalar".to_owned(), Level::Scalar),
        ("simd".to_owned(), aniso::simd::active_level().expect("valid ANISO_SIMD")),
    ];
    out.extend(Level::supported().filter(|l| *l != Level::Scalar).map(|l| (l.name().to_owned(), l)));
    out
}

/// The plain glam loop of `benches/src/textbook.rs`: the baseline a user would write.
fn textbook(model: &Specular, batch: &ShadingBatch<'_>, out: &mut [f32]) {
    match model {
        Specular::Takagi(m) => {
            aniso_benches::textbook::each(batch, out, |n, t, l, v| aniso_benches::textbook::microfacet(m, n, t, l, v))
        }
        Specular::Ohira(m) => {
            aniso_benches::textbook::each(batch, out, |n, t, l, v| aniso_benches::textbook::ohira(m, n, t, l, v))
        }
        Specular::Ggx(_) => unreachable!("the groups list the local-shading models"),
    }
}

fn model_group(c: &mut Criterion, group_name: &str, model: Specular, run: EvalFn) {
    let mut group = c.benchmark_group(group_name);
    for length in LENGTHS {
        let points = Points::realistic(length, 0x5eed);
        let batch = points.batch();
        let mut out = vec![0.0f32; length];
        group.throughput(Throughput::Elements(length as u64));
        group.bench_with_input(BenchmarkId::new("textbook", length), &length, |b, _| {
            b.iter(|| textbook(&model, std::hint::black_box(&batch), &mut out))
        });
        for (name, level) in functions() {
            group.bench_with_input(BenchmarkId::new(name, length), &length, |b, _| {
                b.iter(|| run(&model, level, std::hint::black_box(&batch), &mut out))
            });
        }
    }
    group.finish();
}

fn microfacet(c: &mut Criterion) {
    model_group(c, "microfacet", Specular::Takagi(Microfacet::default()), eval);
}

fn ohira(c: &mut Criterion) {
    model_group(c, "ohira", Specular::Ohira(Ohira::default()), eval);
}

fn shade(c: &mut Criterion) {
    let microfacet = Microfacet::default();
    let plastic = Material::plastic(Vec3::new(0.8, 0.25, 0.1), Specular::Takagi(microfacet)).expect("valid material");
    let materials = [
        ("microfacet", plastic),
        (
            "ohira",
            plastic
                .with_model_matched_peak(Specular::Ohira(Ohira::matched_to(&microfacet).expect("valid")))
                .expect("valid material"),
        ),
    ];
    let mut group = c.benchmark_group("shade");
    for length in [1024, 262144] {
        let points = Points::realistic(length, 0x5eed);
        let batch = points.batch();
        let (mut r, mut g, mut b) = (vec![0.0f32; length], vec![0.0f32; length], vec![0.0f32; length]);
        group.throughput(Throughput::Elements(length as u64));
        for (model, material) in &materials {
            group.bench_with_input(BenchmarkId::new(format!("{model}_textbook"), length), &length, |bench, _| {
                bench.iter(|| {
                    aniso_benches::textbook::shade_each(
                        material,
                        std::hint::black_box(&batch),
                        Soa3Mut::new(&mut r, &mut g, &mut b),
                    )
                })
            });
            for (kind, level) in
                [("scalar", Level::Scalar), ("simd", aniso::simd::active_level().expect("valid ANISO_SIMD"))]
            {
                group.bench_with_input(BenchmarkId::new(format!("{model}_{kind}"), length), &length, |bench, _| {
                    bench.iter(|| {
                        material
                            .shade_batch_at(level, std::hint::black_box(&batch), Soa3Mut::new(&mut r, &mut g, &mut b))
                            .expect("well formed")
                    })
                });
            }
        }
    }
    group.finish();
}

/// Unit brush tangents (what `aniso_tangents_*` return): the plain per-point loop over
/// `Frame::new` (`frame_loop`, what a C host would write) against the batch.
fn tangents(c: &mut Criterion) {
    let field = Brush::Spun(Spun::new(Vec3::ZERO, Vec3::Y).expect("valid field"));
    let mut group = c.benchmark_group("tangents");
    for length in [1024, 262144] {
        let points = Points::realistic(length, 0x5eed);
        let batch = points.batch();
        let (position, normal) = (batch.light, batch.normal);
        let mut out = Soa3Buf::zeros(length);
        group.throughput(Throughput::Elements(length as u64));
        group.bench_with_input(BenchmarkId::new("frame_loop", length), &length, |b, _| {
            b.iter(|| {
                let mut out = out.as_soa_mut();
                for i in 0..length {
                    let (p, n) = (position.get(i), normal.get(i));
                    out.set(i, Frame::new(n, field.tangent(p, n)).map_or(Vec3::ZERO, |frame| frame.u));
                }
            })
        });
        for (name, level) in
            [("scalar", Level::Scalar), ("simd", aniso::simd::active_level().expect("valid ANISO_SIMD"))]
        {
            group.bench_with_input(BenchmarkId::new(name, length), &length, |b, _| {
                b.iter(|| {
                    aniso::unit_tangents_batch_at(level, &field, position, normal, out.as_soa_mut())
                        .expect("well formed")
                })
            });
        }
    }
    group.finish();
}

criterion_group!(kernels, microfacet, ohira, shade, tangents);
criterion_main!(kernels);
