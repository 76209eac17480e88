//! The Embree 4 renderer of aniso: the paper's brushed cylinder (figure 9) and other brushed
//! scenes, shaded with eq. 7 through the core's SIMD batch kernels, written to PNG and EXR.
//!
//! Layers, each using only those above it: `embree` (safe wrappers); `scene` (analytic
//! surfaces, tessellated for Embree) and `settings` (camera, light, models); `render` (the
//! [`Renderer`]: a scene built into Embree, its materials, the image and the errors);
//! `sampling` (random numbers, distributions, MIS weights) and `environment` (the path
//! tracer's lat-long light, over `latlong`); `integrator` (what renders an image:
//! `integrator::direct`, the paper's eq. 7 under the scene's light, and `integrator::path`,
//! the path tracer, in `wavefront`, `lights` and `statistics`; the tile grid, thread pool and
//! camera rays both use are in `integrator` itself); `output` (PNG, EXR, HDR);
//! `description` (the scene-file parser, on top: it builds scenes and settings).

pub mod description;
pub mod embree;
pub mod environment;
pub mod integrator;
mod latlong;
pub mod output;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod settings;

pub use aniso::ModelKind;
pub use integrator::direct::{Highlight, Output};
pub use render::{Image, RenderError, Renderer};
pub use scene::{Face, SceneDescription, SceneKind};
pub use settings::{Camera, Light, Settings};
