//! The renderer: a scene built into Embree once and rendered many times by the integrators of
//! [`crate::integrator`]. Here are what they render into and report (the image, the errors),
//! the scene's material under each model and its Embree geometry (with the path tracer's
//! ground).

use aniso::{Material, ModelKind};

use crate::embree::{Device, EmbreeError, Scene, TriangleMesh};
use crate::scene::{Finish, SceneDescription};
use crate::settings::Settings;

/// A linear RGB image, row-major, top row first.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `3 * width * height` linear values.
    pub rgb: Vec<f32>,
}

/// Errors of the renderer.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// Embree failed.
    #[error(transparent)]
    Embree(#[from] EmbreeError),
    /// The thread pool could not start.
    #[error("thread pool: {0}")]
    Threads(String),
    /// A setting is out of range.
    #[error("invalid setting: {0}")]
    Setting(String),
    /// `ANISO_SIMD` names no SIMD level this CPU can run.
    #[error(transparent)]
    Simd(#[from] aniso::SimdError),
}

/// A scene built into Embree, ready to render many times.
pub struct Renderer {
    description: SceneDescription,
    scene: Scene,
    device: Device,
}

impl Renderer {
    /// Builds the scene in a new Embree device.
    pub fn new(description: SceneDescription) -> Result<Self, RenderError> {
        let device = Device::new()?;
        let scene = Scene::new(&device, &description.meshes())?;
        Ok(Self { description, scene, device })
    }

    /// Whether the direct integrator traces its camera and shadow rays as 16-ray packets
    /// (blocks of 4x4 pixels): the default where Embree has native 16-ray packets. `false`
    /// traces one ray at a time (the `render` benchmark's baseline). The image is the same
    /// either way.
    pub fn with_packets(mut self, packets: bool) -> Self {
        self.scene.set_packets(&self.device, packets);
        self
    }

    /// The scene.
    pub fn description(&self) -> &SceneDescription {
        &self.description
    }

    /// The scene's Embree geometry.
    pub(crate) fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scene's meshes in a new Embree scene, with (when `ground`) a large square just
    /// below the object last; returns the scene and the ground's geometry ID.
    pub(crate) fn scene_with_ground(&self, ground: bool) -> Result<(Scene, Option<u32>), RenderError> {
        let description = self.description();
        let mut meshes = description.meshes();
        let lowest = meshes.iter().flat_map(|m| m.positions.iter().map(|p| p[1])).fold(f32::INFINITY, f32::min);
        let height = lowest - 1e-3 * description.radius;
        let ground_id = ground.then(|| {
            let half = 50.0 * description.radius;
            let (cx, cz) = (description.centre.x, description.centre.z);
            meshes.push(TriangleMesh {
                positions: vec![
                    [cx - half, height, cz - half],
                    [cx + half, height, cz - half],
                    [cx + half, height, cz + half],
                    [cx - half, height, cz + half],
                ],
                triangles: vec![[0, 2, 1], [0, 3, 2]],
            });
            (meshes.len() - 1) as u32
        });
        Ok((Scene::new(&self.device, &meshes)?, ground_id))
    }

    /// The material of the scene under `model`. The Ohira material's `k` is scaled so that its
    /// peak `2r` gives the same brightest highlight as the microfacet peak `2c`.
    pub fn material(&self, model: ModelKind, settings: &Settings) -> Result<Material, RenderError> {
        let microfacet = settings.models.get(ModelKind::Takagi);
        let base = match self.description.finish {
            Finish::Metal(colour) => Material::metal(colour, microfacet),
            Finish::Plastic(colour) => Material::plastic(colour, microfacet),
        };
        // Every other model gets the microfacet material's brightest highlight.
        match model {
            ModelKind::Takagi => base,
            other => base.and_then(|base| base.with_model_matched_peak(settings.models.get(other))),
        }
        .map_err(|e| RenderError::Setting(e.to_string()))
    }
}
