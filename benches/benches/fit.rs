//! The cost of a fit between the models (`aniso::fit`): from GGX to each paper model, and from
//! Takagi's paper parameters to GGX, at the default start (the half-width match). Each fit
//! evaluates the error 10-25 times and each evaluation builds the target's tables (Takagi's
//! Smith table dominates).

use aniso::fit::{fit, openpbr};
use aniso::{Ggx, ModelKind, Specular};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

fn fits(c: &mut Criterion) {
    let ggx = Specular::Ggx(Ggx::new(0.1, 0.3).expect("valid"));
    let takagi = ModelKind::Takagi.paper_model();
    let mut group = c.benchmark_group("fit");
    group.sample_size(20);
    for (name, source, to) in [
        ("ggx_to_takagi", ggx, ModelKind::Takagi),
        ("ggx_to_ohira", ggx, ModelKind::Ohira),
        ("takagi_to_ggx", takagi, ModelKind::Ggx),
    ] {
        group.bench_function(BenchmarkId::new(name, "default_start"), |b| {
            b.iter(|| fit(std::hint::black_box(&source), to))
        });
    }
    group.bench_function(BenchmarkId::new("openpbr_to_takagi", "r0.3_a0.6"), |b| {
        b.iter(|| openpbr(ModelKind::Takagi, std::hint::black_box(0.3), 0.6).expect("valid"))
    });
    group.finish();
}

criterion_group!(benches, fits);
criterion_main!(benches);
