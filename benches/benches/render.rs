//! The cylinder at 512x512: `trace_only` (one primary and one shadow ray per pixel, no
//! shading: the Embree limit) against `full` (the same rays, shaded), at 1 and 2 threads.

use aniso_render::{ModelKind, Renderer, SceneDescription, SceneKind, description};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

fn render(c: &mut Criterion) {
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).expect("Embree builds the scene");
    let mut group = c.benchmark_group("render");
    group.sample_size(20);
    for threads in [1usize, 2] {
        let mut settings = description::default_scene().settings;
        settings.width = 512;
        settings.height = 512;
        settings.threads = Some(threads);
        group.throughput(Throughput::Elements((settings.width * settings.height) as u64));
        for (name, shade) in [("trace_only", false), ("full", true)] {
            group.bench_with_input(BenchmarkId::new(name, format!("{threads}threads")), &threads, |b, _| {
                b.iter(|| renderer.render(ModelKind::Microfacet, &settings, shade).expect("renders"))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, render);
criterion_main!(benches);
