//! The cylinder at 512x512, at 1 and 2 threads: `trace_only` (one primary and one shadow ray
//! per pixel in 16-ray packets, no shading: the Embree limit) against `full` (the same rays,
//! shaded), `full_single_rays` (one ray at a time), and `single_rays_2048_segments`: one ray
//! at a time through a finer tessellation (2048 steps around, 16 rings per unit).
//! And the group `path`: the cylinder on the ground in the studio, path-traced at 128x128,
//! 4 spp, 5 bounces, at 1 and 2 threads (throughput in samples).

use aniso_render::environment::Environment;
use aniso_render::integrator::path::PathSettings;
use aniso_render::{ModelKind, Renderer, SceneDescription, SceneKind, description};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

fn render(c: &mut Criterion) {
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).expect("Embree builds the scene");
    let single = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).expect("Embree builds the scene");
    let single = single.with_packets(false);
    let mut fine = SceneDescription::new(SceneKind::Cylinder);
    fine.constants.segments = 2048;
    fine.constants.rings_per_unit = 16.0;
    let fine_single = Renderer::new(fine).expect("Embree builds the scene").with_packets(false);
    let mut group = c.benchmark_group("render");
    group.sample_size(20);
    for threads in [1usize, 2] {
        let mut settings = description::default_scene().settings;
        settings.width = 512;
        settings.height = 512;
        settings.threads = Some(threads);
        group.throughput(Throughput::Elements((settings.width * settings.height) as u64));
        for (name, renderer, shade) in [
            ("trace_only", &renderer, false),
            ("full", &renderer, true),
            ("full_single_rays", &single, true),
            ("single_rays_2048_segments", &fine_single, true),
        ] {
            group.bench_with_input(BenchmarkId::new(name, format!("{threads}threads")), &threads, |b, _| {
                b.iter(|| renderer.render(ModelKind::Takagi, &settings, shade).expect("renders"))
            });
        }
    }
    group.finish();
}

fn path(c: &mut Criterion) {
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).expect("Embree builds the scene");
    let environment = Environment::studio();
    let path = PathSettings { spp: 4, ..Default::default() };
    let mut group = c.benchmark_group("path");
    group.sample_size(10);
    for threads in [1usize, 2] {
        let mut settings = description::default_scene().settings;
        settings.width = 128;
        settings.height = 128;
        settings.threads = Some(threads);
        group.throughput(Throughput::Elements((settings.width * settings.height) as u64 * u64::from(path.spp)));
        let render = || renderer.render_path(ModelKind::Takagi, &settings, &path, &environment, &|| {});
        group.bench_with_input(BenchmarkId::new("cylinder", format!("{threads}threads")), &threads, |b, _| {
            b.iter(|| render().expect("renders"))
        });
        // What criterion does not report: rays per second and the share inside Embree, from
        // ten more renders of the same run.
        let outputs: Vec<_> = (0..10).map(|_| render().expect("renders")).collect();
        let median = |mut values: Vec<f64>| {
            values.sort_by(f64::total_cmp);
            values[values.len() / 2]
        };
        let elapsed = median(outputs.iter().map(|o| o.elapsed.as_secs_f64()).collect());
        println!(
            "path/cylinder/{threads}threads: {:.2} Mrays/s, {:.0}% of the time in Embree, {:.2} M samples/s (medians of 10 renders)",
            median(outputs.iter().map(|o| o.mrays_per_second()).collect()),
            median(outputs.iter().map(|o| o.embree_percent()).collect()),
            (settings.width * settings.height) as f64 * f64::from(path.spp) / elapsed / 1e6
        );
    }
    group.finish();
}

criterion_group!(benches, render, path);
criterion_main!(benches);
