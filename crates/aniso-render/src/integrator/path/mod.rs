//! Unidirectional path tracing with the core's BSDFs (`aniso::Bsdf`): the environment light
//! and the scene's light sampled directly, the environment's samples and the BSDF's combined
//! by multiple importance sampling (power heuristic), a diffuse ground, Russian roulette.
//!
//! Each tile traces its paths as a wavefront, one sample of every pixel at a time
//! (`wavefront`): the object hits of a bounce are shaded as SoA batches through the SIMD
//! BSDF (`eval_pdf_batch` for the light samples of `lights`, `sample_batch` for the
//! continuations). Random numbers come from a counter keyed by pixel, sample and dimension,
//! so the image does not depend on the thread count. `statistics` turns the tiles' sums
//! into the images and the figures a render reports.

mod lights;
mod statistics;
mod wavefront;

use std::time::{Duration, Instant};

use aniso::bsdf::Schlick;
use aniso::{Bsdf, BsdfOptions, FacetSampling, Fresnel, Metal, ModelKind, Scattering};
use rayon::prelude::*;

pub use self::statistics::TileStatistics;
use self::wavefront::Wavefront;
use super::{PrimaryRays, Tile};
use crate::embree::Scene;
use crate::environment::Environment;
use crate::render::{Image, RenderError, Renderer};
use crate::settings::Settings;

/// Which estimator of direct light from the environment a render uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// Light sampling and BSDF sampling, weighted by the power heuristic.
    Mis,
    /// BSDF sampling only: the environment counts where a path escapes.
    Bsdf,
    /// Light sampling only: escaping paths after a bounce count nothing.
    Light,
}

/// The settings of a path-traced render besides [`Settings`].
#[derive(Debug, Clone, Copy)]
pub struct PathSettings {
    /// Samples per pixel.
    pub spp: u32,
    /// Bounces at most (1: direct light only).
    pub max_depth: u32,
    /// Russian roulette from this bounce on.
    pub roulette_depth: u32,
    /// The estimator of direct light.
    pub strategy: Strategy,
    /// A diffuse ground under the object.
    pub ground: bool,
    /// The ground's albedo.
    pub ground_albedo: f32,
    /// The conductor's Fresnel term (default: Schlick's of aluminium's `F0`).
    pub fresnel: Fresnel,
    /// How the conductor draws its facet normals (default: its visible normals).
    pub sampling: FacetSampling,
    /// Whether the conductor keeps the energy of multiple scattering between its facets
    /// (default: the paper's single scattering).
    pub scattering: Scattering,
    /// Radiance scale of the scene's distant or point light (0: the environment alone).
    pub light_intensity: f32,
    /// The seed of the random numbers.
    pub seed: u64,
    /// Camera rays through random points of each pixel (a box filter); `false` sends them
    /// through the pixel centres (for tests that compare pixels with a value at the centre).
    pub jitter: bool,
}

impl Default for PathSettings {
    fn default() -> Self {
        Self {
            spp: 64,
            max_depth: 5,
            roulette_depth: 3,
            strategy: Strategy::Mis,
            ground: true,
            ground_albedo: 0.18,
            fresnel: Schlick::new(Metal::Aluminium.f0()).expect("a measured F0 lies in [0, 1]").into(),
            sampling: FacetSampling::VisibleNormals,
            scattering: Scattering::Single,
            light_intensity: 0.0,
            seed: 0x0061_6e69_736f,
            jitter: true,
        }
    }
}

/// A finished path-traced render.
#[derive(Debug, Clone)]
pub struct PathOutput {
    /// The mean radiance per pixel (linear).
    pub image: Image,
    /// The variance of that mean per pixel and channel (sample variance / spp).
    pub variance: Image,
    /// Rays traced: path segments and shadow rays.
    pub rays: u64,
    /// Time of the render alone.
    pub elapsed: Duration,
    /// Time spent inside Embree, summed over threads.
    pub embree: Duration,
    /// Thread time of the tiles, summed (for the share of time in Embree).
    pub busy: Duration,
}

/// What every tile of one path-traced render shares.
struct PathRender<'a> {
    renderer: &'a Renderer,
    /// The scene with the ground, if any.
    scene: &'a Scene,
    /// The ground's geometry ID in `scene`.
    ground: Option<u32>,
    bsdf: &'a Bsdf,
    environment: &'a Environment,
    camera: &'a PrimaryRays,
    /// The render's settings, the light normalized.
    settings: &'a Settings,
    path: &'a PathSettings,
}

impl Renderer {
    /// Path-traces the scene with `model` as a conductor, lit by `environment` (and the
    /// scene's light, scaled by `path.light_intensity`); `on_tile` runs after each tile.
    pub fn render_path(
        &self,
        model: ModelKind,
        settings: &Settings,
        path: &PathSettings,
        environment: &Environment,
        on_tile: &(dyn Fn() + Sync),
    ) -> Result<PathOutput, RenderError> {
        self.check_size(settings)?;
        aniso::simd::active_level()?;
        if path.spp == 0 || path.max_depth == 0 {
            return Err(RenderError::Setting(format!(
                "spp {} and max depth {} must be >= 1",
                path.spp, path.max_depth
            )));
        }
        let options = BsdfOptions::default().with_sampling(path.sampling).with_scattering(path.scattering);
        let bsdf = Bsdf::with_options(settings.models.get(model), path.fresnel, options);
        let camera = self.camera(settings)?;
        let (scene, ground) = self.scene_with_ground(path.ground)?;
        let settings = &Settings { light: settings.light.normalized(), ..*settings };
        let render = PathRender {
            renderer: self,
            scene: &scene,
            ground,
            bsdf: &bsdf,
            environment,
            camera: &camera,
            settings,
            path,
        };
        let tiles: Vec<Tile> = Tile::grid(settings.width, settings.height).collect();
        let start = Instant::now();
        let run = || -> Vec<_> {
            tiles
                .par_iter()
                .map_init(Wavefront::default, |wavefront, &tile| {
                    let sums = render.tile(tile, wavefront);
                    on_tile();
                    sums
                })
                .collect()
        };
        let sums = self.run_in_pool(settings, run)?;
        Ok(PathOutput::from_tile_sums(&sums, settings, path.spp, start.elapsed()))
    }
}
