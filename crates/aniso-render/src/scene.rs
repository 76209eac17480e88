//! The scenes: bodies of revolution about `y` described by a profile (the paper's cylinder,
//! a knob with a bevel, a record) and a flat plate. Shading normals and brush frames come from
//! the analytic surface; the triangles only find the hits.

use std::f32::consts::TAU;

use aniso::glam::Vec3;
use aniso::{Brush, Linear, Rotation, Spiral, Spun, TangentField};

use crate::embree::TriangleMesh;

/// Which scene to render.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SceneKind {
    /// Figure 9: radius 1, height 1, top at `y = 0`, spun brushing about `y`, with a bottom cap.
    Cylinder,
    /// A disk with spiral grooves, in dark plastic.
    Record,
    /// A short cylinder with a bevel, spun brushing.
    Knob,
    /// A square plate brushed along `x`.
    Plate,
}

impl SceneKind {
    /// Every scene.
    pub const ALL: [SceneKind; 4] = [SceneKind::Cylinder, SceneKind::Record, SceneKind::Knob, SceneKind::Plate];

    /// The scene's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Cylinder => "cylinder",
            Self::Record => "record",
            Self::Knob => "knob",
            Self::Plate => "plate",
        }
    }

    /// The scene named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|kind| kind.name() == name)
    }
}

/// Which face of the cylinder a surface is (for the highlight measurement of section 4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    /// The top, `y = 0`.
    Top,
    /// The side.
    Side,
    /// Anything else.
    Other,
}

/// One analytic surface: a segment of a profile revolved about `y`, or a plane.
#[derive(Debug, Clone, Copy)]
pub enum Surface {
    /// The profile segment from `(r0, y0)` to `(r1, y1)` revolved about `y`: a disk, a
    /// cylinder or a cone frustum. Its outward normal is `(-dy, dr)` in the `(r, y)` plane.
    Revolved {
        /// `(r, y)` where the segment starts.
        start: [f32; 2],
        /// `(r, y)` where it ends.
        end: [f32; 2],
    },
    /// The square `|x|, |z| <= half` at `y = 0`, normal `+y`.
    Plane {
        /// Half the edge length.
        half: f32,
    },
}

impl Surface {
    /// The analytic unit normal at a point on the surface.
    #[inline]
    pub fn normal(&self, p: Vec3) -> Vec3 {
        match *self {
            Self::Revolved { start, end } => {
                let (dr, dy) = (end[0] - start[0], end[1] - start[1]);
                let length = (dr * dr + dy * dy).sqrt();
                let (radial, up) = (-dy / length, dr / length);
                let r = (p.x * p.x + p.z * p.z).sqrt();
                if r > 0.0 {
                    Vec3::new(radial * p.x / r, up, radial * p.z / r)
                } else {
                    Vec3::new(0.0, up.signum(), 0.0)
                }
            }
            Self::Plane { .. } => Vec3::Y,
        }
    }

    fn mesh(&self, constants: &Constants) -> TriangleMesh {
        let segments = constants.segments;
        match *self {
            Self::Revolved { start, end } => {
                // Rings along the profile too, so that no triangle is a long sliver (a fan of
                // slivers from a disk's centre makes a poor BVH).
                let length = ((end[0] - start[0]).powi(2) + (end[1] - start[1]).powi(2)).sqrt();
                let rings = ((length * constants.rings_per_unit).ceil() as usize).clamp(1, 256);
                let mut positions = Vec::with_capacity((rings + 1) * segments);
                for k in 0..=rings {
                    let f = k as f32 / rings as f32;
                    let (r, y) = (start[0] + f * (end[0] - start[0]), start[1] + f * (end[1] - start[1]));
                    for i in 0..segments {
                        let (sin, cos) = (TAU * i as f32 / segments as f32).sin_cos();
                        positions.push([r * cos, y, r * sin]);
                    }
                }
                let mut triangles = Vec::with_capacity(2 * rings * segments);
                let index = |k: usize, i: usize| (k * segments + i % segments) as u32;
                for k in 0..rings {
                    for i in 0..segments {
                        triangles.push([index(k, i), index(k + 1, i), index(k + 1, i + 1)]);
                        triangles.push([index(k, i), index(k + 1, i + 1), index(k, i + 1)]);
                    }
                }
                TriangleMesh { positions, triangles }
            }
            Self::Plane { half } => TriangleMesh {
                positions: vec![[-half, 0.0, -half], [half, 0.0, -half], [half, 0.0, half], [-half, 0.0, half]],
                triangles: vec![[0, 2, 1], [0, 3, 2]],
            },
        }
    }
}

/// What the material of a scene is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Finish {
    /// Eq. 7's metal preset with this specular colour.
    Metal(Vec3),
    /// Eq. 7's plastic preset with this object colour.
    Plastic(Vec3),
}

/// How a scene is turned into triangles and rays: shared by every scene, read from the
/// default scene file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constants {
    /// Steps around the axis of a body of revolution.
    pub segments: usize,
    /// Rings per unit of profile length.
    pub rings_per_unit: f32,
    /// Linear background colour.
    pub background: f32,
    /// Shadow rays start this far along the normal.
    pub shadow_offset: f32,
    /// The fitted field of view shows this many times the scene's radius.
    pub fit: f32,
}

/// A scene: analytic surfaces (geometry ID = index), their faces, the brush and the finish.
#[derive(Debug, Clone)]
pub struct SceneDescription {
    /// Which scene.
    pub kind: SceneKind,
    /// The surfaces, in geometry-ID order.
    pub surfaces: Vec<(Surface, Face)>,
    /// The brush pattern of every surface.
    pub brush: Brush,
    /// A rotation of the brush direction about the normal (OpenPBR's tangent `rotation`).
    pub rotation: Rotation,
    /// The material.
    pub finish: Finish,
    /// The point the camera looks at.
    pub centre: Vec3,
    /// A radius that bounds the scene about `centre`.
    pub radius: f32,
    /// The exposure that suits the finish: metal shows only its (dim, sharp) specular lobe.
    pub exposure: f32,
    /// Tessellation and ray constants.
    pub constants: Constants,
}

/// Brushed aluminium.
pub const ALUMINIUM: Vec3 = Vec3::new(0.91, 0.92, 0.92);

/// The surfaces of a profile revolved about `y`, one per segment.
pub fn revolved(profile: &[[f32; 2]], faces: &[Face]) -> Vec<(Surface, Face)> {
    profile
        .windows(2)
        .zip(faces)
        .map(|(pair, &face)| (Surface::Revolved { start: pair[0], end: pair[1] }, face))
        .collect()
}

impl SceneDescription {
    /// A built-in scene with these tessellation and ray constants: the knob, the record and
    /// the plate. `None` for the cylinder, which `scenes/default.scene` describes (the parser,
    /// [`crate::description`], builds it; `SceneDescription::new` gives any scene).
    pub fn built_in(kind: SceneKind, constants: Constants) -> Option<Self> {
        let spun = Brush::Spun(Spun::new(Vec3::ZERO, Vec3::Y).expect("valid axis"));
        Some(match kind {
            SceneKind::Cylinder => return None,
            SceneKind::Knob => Self {
                kind,
                surfaces: revolved(
                    &[[0.0, 0.0], [0.85, 0.0], [1.0, -0.15], [1.0, -0.6], [0.0, -0.6]],
                    &[Face::Top, Face::Other, Face::Side, Face::Other],
                ),
                brush: spun,
                rotation: Rotation::NONE,
                finish: Finish::Metal(ALUMINIUM),
                centre: Vec3::new(0.0, -0.3, 0.0),
                radius: 1.05,
                exposure: 24.0,
                constants,
            },
            SceneKind::Record => Self {
                kind,
                surfaces: revolved(
                    &[[0.0, 0.0], [1.5, 0.0], [1.5, -0.03], [0.0, -0.03]],
                    &[Face::Top, Face::Side, Face::Other],
                ),
                brush: Brush::Spiral(Spiral::new(Vec3::ZERO, Vec3::Y, 0.02).expect("valid spiral")),
                rotation: Rotation::NONE,
                finish: Finish::Plastic(Vec3::new(0.035, 0.035, 0.04)),
                centre: Vec3::ZERO,
                radius: 1.51,
                exposure: 6.0,
                constants,
            },
            SceneKind::Plate => Self {
                kind,
                surfaces: vec![(Surface::Plane { half: 1.0 }, Face::Top)],
                brush: Brush::Linear(Linear::new(Vec3::X).expect("valid direction")),
                rotation: Rotation::NONE,
                finish: Finish::Metal(ALUMINIUM),
                centre: Vec3::ZERO,
                radius: 1.42,
                exposure: 24.0,
                constants,
            },
        })
    }

    /// Triangle meshes, one per surface (see [`Constants`]).
    pub fn meshes(&self) -> Vec<TriangleMesh> {
        self.surfaces.iter().map(|(surface, _)| surface.mesh(&self.constants)).collect()
    }

    /// The brush tangent at a surface point, rotated by [`Self::rotation`].
    #[inline]
    pub fn tangent(&self, p: Vec3, normal: Vec3) -> Vec3 {
        self.rotation.apply(self.brush.tangent(p, normal), normal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_normals_point_outward() {
        let cylinder = SceneDescription::new(SceneKind::Cylinder);
        let [(top, _), (side, _), (bottom, _)] = [cylinder.surfaces[0], cylinder.surfaces[1], cylinder.surfaces[2]];
        assert_eq!(top.normal(Vec3::new(0.3, 0.0, 0.2)), Vec3::Y);
        assert!((side.normal(Vec3::new(0.6, -0.5, 0.8)) - Vec3::new(0.6, 0.0, 0.8)).length() < 1e-6);
        assert_eq!(bottom.normal(Vec3::new(0.3, -1.0, 0.2)), -Vec3::Y);
        let knob = SceneDescription::new(SceneKind::Knob);
        let bevel = knob.surfaces[1].0.normal(Vec3::new(0.9, -0.05, 0.0));
        assert!((bevel - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-6);
    }
}
