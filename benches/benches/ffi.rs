//! The C ABI call against the direct Rust call, microfacet model, in one run.

use aniso::Microfacet;
use aniso_benches::Points;
use capi::models::{AnisoMicrofacetParams, aniso_microfacet_eval};
use capi::soa::{AnisoShadingSoa, AnisoSoa3};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

fn ffi(c: &mut Criterion) {
    let model = Microfacet::default();
    let params = AnisoMicrofacetParams { a: model.a(), b: model.b(), c: model.c() };
    let mut group = c.benchmark_group("ffi");
    for length in [1usize, 64, 1024] {
        let points = Points::realistic(length, 0x5eed);
        let columns = points.columns();
        let soa =
            |i: usize| AnisoSoa3 { x: columns[i].as_ptr(), y: columns[i + 1].as_ptr(), z: columns[i + 2].as_ptr() };
        let input = AnisoShadingSoa { normal: soa(0), tangent: soa(3), light: soa(6), view: soa(9) };
        let batch = points.batch();
        let mut out = vec![0.0f32; length];
        group.throughput(Throughput::Elements(length as u64));
        group.bench_with_input(BenchmarkId::new("direct", length), &length, |b, _| {
            b.iter(|| model.eval_batch(std::hint::black_box(&batch), &mut out).expect("well formed"))
        });
        group.bench_with_input(BenchmarkId::new("c_abi", length), &length, |b, _| {
            b.iter(|| {
                // SAFETY: every array holds `length` floats and `out` overlaps none of them.
                let status =
                    unsafe { aniso_microfacet_eval(&params, std::hint::black_box(&input), length, out.as_mut_ptr()) };
                assert_eq!(status, 0);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, ffi);
criterion_main!(benches);
