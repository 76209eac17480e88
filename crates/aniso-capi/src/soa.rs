//! Structure-of-arrays layouts: one `float` array per component.

/// A 3-vector by value.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AnisoVec3 {
    /// x component.
    pub x: f32,
    /// y component.
    pub y: f32,
    /// z component.
    pub z: f32,
}

impl From<AnisoVec3> for aniso_core::glam::Vec3 {
    fn from(v: AnisoVec3) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

impl From<aniso_core::glam::Vec3> for AnisoVec3 {
    fn from(v: aniso_core::glam::Vec3) -> Self {
        Self { x: v.x, y: v.y, z: v.z }
    }
}

/// `n` read-only 3-vectors: `x[i]`, `y[i]`, `z[i]`. Each array holds `n` floats, 4-byte aligned.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoSoa3 {
    /// x components.
    pub x: *const f32,
    /// y components.
    pub y: *const f32,
    /// z components.
    pub z: *const f32,
}

/// `n` writable 3-vectors (or RGB colours: x red, y green, z blue).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoSoa3Mut {
    /// x (red) components.
    pub x: *mut f32,
    /// y (green) components.
    pub y: *mut f32,
    /// z (blue) components.
    pub z: *mut f32,
}

/// A batch of shading points. None of the vectors needs unit length.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoShadingSoa {
    /// Surface normals N.
    pub normal: AnisoSoa3,
    /// Brush tangents, along the scratches (projected into the tangent plane by the models).
    pub tangent: AnisoSoa3,
    /// Directions from the point to the light, L.
    pub light: AnisoSoa3,
    /// Directions from the point to the eye, E.
    pub view: AnisoSoa3,
}
