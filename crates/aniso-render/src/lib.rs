//! The Embree 4 renderer of aniso: the paper's brushed cylinder (figure 9) and other brushed
//! scenes, shaded with eq. 7 through the core's SIMD batch kernels, written to PNG and EXR.

pub mod description;
pub mod embree;
pub mod output;
pub mod render;
pub mod scene;

pub use render::{Camera, Highlight, Image, Light, ModelKind, Output, RenderError, Renderer, Settings};
pub use scene::{Face, SceneDescription, SceneKind};
