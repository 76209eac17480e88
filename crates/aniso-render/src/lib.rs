//! The Embree 4 renderer of aniso: the paper's brushed cylinder (figure 9) and other brushed
//! scenes, shaded with eq. 7 through the core's SIMD batch kernels, written to PNG and EXR.
//!
//! Layers, each using only those above it: `scene` (analytic surfaces, tessellation) and
//! `settings` (camera, light, models); `embree` (safe wrappers); `render`; `output`;
//! `description` (the scene-file parser, on top: it builds scenes and settings).

pub mod description;
pub mod embree;
pub mod environment;
mod latlong;
pub mod output;
pub mod path;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod settings;

pub use aniso::ModelKind;
pub use render::{Highlight, Image, Output, RenderError, Renderer};
pub use scene::{Face, SceneDescription, SceneKind};
pub use settings::{Camera, Light, Settings};
