//! Instruction counts under callgrind (gungraun): the same count for the same binary and
//! inputs, whatever else the machine is doing. The local-shading kernels, the BSDF batches
//! (`eval`, `pdf`, `sample`) at the scalar level and at AVX2, both over 1024 points, and one
//! small path-traced image. Valgrind has no AVX-512, so AVX2 is the widest level it runs;
//! the benchmarks name their level and run only where the CPU has it.
//!
//! `make bench-instructions` runs them and compares the counts with
//! `benches/instructions.json` (`scripts/compare-instructions.py`).

// gungraun's macros generate modules without documentation.
#![allow(missing_docs)]

use std::hint::black_box;

use aniso::bsdf::{SampleBatch, SampleOut, Schlick};
use aniso::glam::Vec3;
use aniso::{Bsdf, BsdfOptions, Level, Material, ModelKind, Scattering, Soa3Mut, Specular};
use aniso_benches::Points;
use aniso_render::environment::Environment;
use aniso_render::integrator::path::PathSettings;
use aniso_render::{Renderer, SceneDescription, SceneKind, description};
use gungraun::{library_benchmark, library_benchmark_group, main};

/// The points of every batch benchmark.
const LENGTH: usize = 1024;

/// A batch's inputs, their outputs and what runs over them.
struct Batch<T> {
    runner: T,
    level: Level,
    points: Points,
    u1: Vec<f32>,
    u2: Vec<f32>,
    out: [Vec<f32>; 7],
}

impl<T> Batch<T> {
    fn new(runner: T, level: Level) -> Self {
        assert!(level.is_supported(), "this CPU has no {level}");
        Self {
            runner,
            level,
            points: Points::realistic(LENGTH, 0x5eed),
            u1: (0..LENGTH).map(|i| (i as f32 * 0.618_034) % 1.0).collect(),
            u2: (0..LENGTH).map(|i| (i as f32 * 0.754_877_7) % 1.0).collect(),
            out: std::array::from_fn(|_| vec![0.0; LENGTH]),
        }
    }
}

fn local_shading(model: ModelKind, level: Level) -> Batch<Specular> {
    Batch::new(model.paper_model(), level)
}

fn plastic(model: ModelKind, level: Level) -> Batch<Material> {
    let material = Material::plastic(Vec3::new(0.8, 0.25, 0.1), model.paper_model()).expect("a valid material");
    Batch::new(material, level)
}

/// Copper-coloured Schlick Fresnel, as in the criterion benchmarks.
fn copper() -> Schlick {
    Schlick::new(Vec3::new(0.95, 0.64, 0.54)).expect("a valid F0")
}

/// A BSDF batch operation.
#[derive(Clone, Copy)]
enum Operation {
    Eval,
    Pdf,
    Sample,
}

/// The BSDF of `model` with `scattering`, and the batch operation to run.
fn conductor(operation: Operation, model: ModelKind, scattering: Scattering, level: Level) -> Batch<(Bsdf, Operation)> {
    let options = BsdfOptions::default().with_scattering(scattering);
    Batch::new((Bsdf::with_options(model.paper_model(), copper(), options), operation), level)
}

#[library_benchmark]
#[bench::takagi_scalar(args = (ModelKind::Takagi, Level::Scalar), setup = local_shading)]
#[bench::takagi_avx2(args = (ModelKind::Takagi, Level::Avx2), setup = local_shading)]
#[bench::ohira_scalar(args = (ModelKind::Ohira, Level::Scalar), setup = local_shading)]
#[bench::ohira_avx2(args = (ModelKind::Ohira, Level::Avx2), setup = local_shading)]
fn eval_batch(mut batch: Batch<Specular>) -> f32 {
    let [out, ..] = &mut batch.out;
    batch.runner.eval_batch_at(batch.level, black_box(&batch.points.batch()), out).expect("a well-formed batch");
    out[LENGTH / 2]
}

#[library_benchmark]
#[bench::takagi_scalar(args = (ModelKind::Takagi, Level::Scalar), setup = plastic)]
#[bench::takagi_avx2(args = (ModelKind::Takagi, Level::Avx2), setup = plastic)]
fn shade_batch(mut batch: Batch<Material>) -> f32 {
    let [r, g, b, ..] = &mut batch.out;
    let points = batch.points.batch();
    batch.runner.shade_batch_at(batch.level, black_box(&points), Soa3Mut::new(r, g, b)).expect("a well-formed batch");
    r[LENGTH / 2]
}

#[library_benchmark]
#[bench::eval_takagi_scalar(args = (Operation::Eval, ModelKind::Takagi, Scattering::Single, Level::Scalar), setup = conductor)]
#[bench::eval_takagi_avx2(args = (Operation::Eval, ModelKind::Takagi, Scattering::Single, Level::Avx2), setup = conductor)]
#[bench::eval_ohira_avx2(args = (Operation::Eval, ModelKind::Ohira, Scattering::Single, Level::Avx2), setup = conductor)]
#[bench::eval_ggx_avx2(args = (Operation::Eval, ModelKind::Ggx, Scattering::Single, Level::Avx2), setup = conductor)]
#[bench::eval_takagi_compensated_avx2(args = (Operation::Eval, ModelKind::Takagi, Scattering::Compensated, Level::Avx2), setup = conductor)]
#[bench::eval_ggx_compensated_avx2(args = (Operation::Eval, ModelKind::Ggx, Scattering::Compensated, Level::Avx2), setup = conductor)]
#[bench::pdf_takagi_scalar(args = (Operation::Pdf, ModelKind::Takagi, Scattering::Single, Level::Scalar), setup = conductor)]
#[bench::pdf_takagi_avx2(args = (Operation::Pdf, ModelKind::Takagi, Scattering::Single, Level::Avx2), setup = conductor)]
#[bench::pdf_ohira_avx2(args = (Operation::Pdf, ModelKind::Ohira, Scattering::Single, Level::Avx2), setup = conductor)]
#[bench::pdf_ggx_avx2(args = (Operation::Pdf, ModelKind::Ggx, Scattering::Single, Level::Avx2), setup = conductor)]
#[bench::pdf_takagi_compensated_avx2(args = (Operation::Pdf, ModelKind::Takagi, Scattering::Compensated, Level::Avx2), setup = conductor)]
#[bench::pdf_ggx_compensated_avx2(args = (Operation::Pdf, ModelKind::Ggx, Scattering::Compensated, Level::Avx2), setup = conductor)]
#[bench::sample_takagi_scalar(args = (Operation::Sample, ModelKind::Takagi, Scattering::Single, Level::Scalar), setup = conductor)]
#[bench::sample_takagi_avx2(args = (Operation::Sample, ModelKind::Takagi, Scattering::Single, Level::Avx2), setup = conductor)]
#[bench::sample_ohira_avx2(args = (Operation::Sample, ModelKind::Ohira, Scattering::Single, Level::Avx2), setup = conductor)]
#[bench::sample_ggx_avx2(args = (Operation::Sample, ModelKind::Ggx, Scattering::Single, Level::Avx2), setup = conductor)]
#[bench::sample_takagi_compensated_avx2(args = (Operation::Sample, ModelKind::Takagi, Scattering::Compensated, Level::Avx2), setup = conductor)]
#[bench::sample_ggx_compensated_avx2(args = (Operation::Sample, ModelKind::Ggx, Scattering::Compensated, Level::Avx2), setup = conductor)]
fn bsdf_batch(mut batch: Batch<(Bsdf, Operation)>) -> f32 {
    let points = batch.points.batch();
    let (bsdf, operation) = &batch.runner;
    let [o0, o1, o2, o3, o4, o5, o6] = &mut batch.out;
    match operation {
        Operation::Eval => bsdf.eval_batch_at(batch.level, black_box(&points), Soa3Mut::new(o0, o1, o2)),
        Operation::Pdf => bsdf.pdf_batch_at(batch.level, black_box(&points), o3),
        Operation::Sample => {
            let input = SampleBatch {
                normal: points.normal,
                tangent: points.tangent,
                view: points.view,
                u1: &batch.u1,
                u2: &batch.u2,
            };
            let out = SampleOut { light: Soa3Mut::new(o0, o1, o2), pdf: o3, weight: Soa3Mut::new(o4, o5, o6) };
            bsdf.sample_batch_at(batch.level, black_box(&input), out)
        }
    }
    .expect("a well-formed batch");
    o0[LENGTH / 2] + o3[LENGTH / 2]
}

/// The cylinder on the ground in the studio, path-traced at 32x32, 1 spp, 5 bounces, on one
/// thread: the scene (Embree's BVH) and the environment's tables are built outside the count.
struct PathImage {
    renderer: Renderer,
    environment: Environment,
}

fn path_image() -> PathImage {
    PathImage {
        renderer: Renderer::new(SceneDescription::new(SceneKind::Cylinder)).expect("Embree builds the scene"),
        environment: Environment::studio(),
    }
}

#[library_benchmark]
#[bench::cylinder_32x32_1spp(setup = path_image)]
fn path(scene: PathImage) -> f64 {
    let mut settings = description::default_scene().settings;
    settings.width = 32;
    settings.height = 32;
    settings.threads = Some(1);
    let path = PathSettings { spp: 1, ..Default::default() };
    let output =
        scene.renderer.render_path(ModelKind::Takagi, &settings, &path, &scene.environment, &|| {}).expect("renders");
    black_box(output.elapsed.as_secs_f64())
}

library_benchmark_group!(name = kernels; benchmarks = eval_batch, shade_batch);
library_benchmark_group!(name = bsdf; benchmarks = bsdf_batch);
library_benchmark_group!(name = path_tracer; benchmarks = path);

main!(library_benchmark_groups = kernels, bsdf, path_tracer);
