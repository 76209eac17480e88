//! What a render needs besides the scene: the camera, the light, the models' parameters and
//! the image settings.

use aniso::ModelSet;
use aniso::glam::Vec3;

/// The light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Light {
    /// A distant light: the direction towards it (any length).
    Directional(Vec3),
    /// A point light at a position.
    Point(Vec3),
}

impl Light {
    /// The same light with a distant light's direction made unit length (once per render,
    /// not per pixel).
    pub(crate) fn normalized(self) -> Self {
        match self {
            Self::Directional(direction) => Self::Directional(direction.normalize()),
            point => point,
        }
    }

    /// The unit direction from `p` towards the light and the distance to it (a directional
    /// light must be [`Self::normalized`] first).
    #[inline]
    pub(crate) fn towards(&self, p: Vec3) -> (Vec3, f32) {
        match *self {
            Self::Directional(direction) => (direction, f32::INFINITY),
            Self::Point(position) => {
                let d = position - p;
                let length = d.length();
                (d / length, length)
            }
        }
    }
}

/// The camera: it looks at the scene's centre from `direction`, `distance` away.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// From the scene's centre towards the eye (any length).
    pub direction: Vec3,
    /// Distance in units of the scene's radius. Large values give the paper's distant eye.
    pub distance: f32,
    /// Vertical field of view in degrees; `None` fits the scene.
    pub fov_degrees: Option<f32>,
}

/// Everything a render needs besides the scene.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Image width in pixels.
    pub width: usize,
    /// Image height in pixels.
    pub height: usize,
    /// The camera.
    pub camera: Camera,
    /// The light.
    pub light: Light,
    /// The parameters of every model (eq. 6 for the microfacet model, eq. 5 for Ohira's).
    pub models: ModelSet,
    /// Threads; `None` uses rayon's default.
    pub threads: Option<usize>,
    /// Scale of the shaded colour (a camera exposure; eq. 7's `k` is fixed by the preset).
    pub exposure: f32,
}

impl Settings {
    /// `alpha` of eq. 18 and eq. 22 for the distant light and eye: `tan(alpha) = h_z / h_x`
    /// with `H = normalize(L + E)`; `None` for a point light.
    pub fn alpha(&self) -> Option<f32> {
        match self.light {
            Light::Directional(light) => {
                Some(aniso::cylinder::alpha((light.normalize() + self.camera.direction.normalize()).normalize()))
            }
            Light::Point(_) => None,
        }
    }
}
