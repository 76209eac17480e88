//! Brush tangent fields over SoA positions and normals.
//!
//! Each helper writes, for every point, the unit tangent along the scratches in the point's
//! tangent plane (the field's direction projected along the normal and normalized), ready
//! for the `tangent` arrays of a shading batch. Where the field has no direction (on a spin
//! axis) or the normal is degenerate, the tangent is (0, 0, 0), which the models read as
//! "no specular term".

use aniso_core::{Brush, Linear, Spiral, Spun};

use crate::guard;
use crate::pointers::{self, components, components_mut, read};
use crate::soa::{AnisoSoa3, AnisoSoa3Mut, AnisoVec3};
use crate::status::{self, AnisoStatus};

/// Scratches in circles about the line through `centre` along `axis` (concentric on a face
/// across the axis, around the side of a body of revolution).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoSpunField {
    /// A point on the spin axis.
    pub centre: AnisoVec3,
    /// The axis direction (any non-zero length).
    pub axis: AnisoVec3,
}

/// Record grooves: an Archimedean spiral about an axis gaining `pitch` radius per turn.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoSpiralField {
    /// A point on the axis.
    pub centre: AnisoVec3,
    /// The axis direction (any non-zero length).
    pub axis: AnisoVec3,
    /// Radius gained per turn (finite; 0 gives the spun field).
    pub pitch: f32,
}

/// Straight scratches along `direction`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct AnisoLinearField {
    /// The scratch direction (any non-zero length).
    pub direction: AnisoVec3,
}

/// Checks the pointers and arrays, then builds the field (its parameters checked last), then
/// writes the unit tangents.
fn unit_tangents(
    field: impl FnOnce() -> Result<Brush, aniso_core::ParamError>,
    positions: *const AnisoSoa3,
    normals: *const AnisoSoa3,
    n: usize,
    out: *const AnisoSoa3Mut,
) -> Result<(), AnisoStatus> {
    // SAFETY: the callers' contract (each entry point's # Safety).
    let (positions, normals, out) = unsafe { (read(positions)?, read(normals)?, read(out)?) };
    let [p, q] = [components(&positions), components(&normals)];
    let inputs = [p[0], p[1], p[2], q[0], q[1], q[2]];
    // SAFETY: the callers' contract.
    let (inputs, [x, y, z]) = unsafe { pointers::arrays(inputs, components_mut(&out), n)? };
    let field = field().map_err(status::from_field)?;
    let soa3 = |i: usize| aniso_core::Soa3::new(inputs[i], inputs[i + 1], inputs[i + 2]);
    aniso_core::unit_tangents_batch(&field, soa3(0), soa3(3), aniso_core::Soa3Mut::new(x, y, z))
        .map_err(status::from_batch)
}

/// The shared body of the entry points: `n = 0` is OK; then, in this order, null pointers
/// (`NULL_POINTER`), the arrays' layout and the field's parameters (`INVALID_ARGUMENT`).
///
/// # Safety
/// As for each entry point.
unsafe fn field_entry<T: Copy + std::panic::RefUnwindSafe>(
    field: *const T,
    make: impl FnOnce(T) -> Result<Brush, aniso_core::ParamError> + std::panic::UnwindSafe,
    positions: *const AnisoSoa3,
    normals: *const AnisoSoa3,
    n: usize,
    out: *const AnisoSoa3Mut,
) -> AnisoStatus {
    guard::batch(n, || {
        // SAFETY: the caller's contract.
        let field = unsafe { read(field)? };
        unit_tangents(|| make(field), positions, normals, n, out)
    })
}

/// Unit tangents of a spun field at `n` points, at the dispatched SIMD level (unit and in the
/// tangent plane within 1e-6).
///
/// `n = 0` returns OK and touches nothing. Errors (nothing written): NULL pointers
/// `NULL_POINTER`; a degenerate axis or direction, a non-finite centre or pitch, misaligned or
/// overlapping arrays `INVALID_ARGUMENT`. Thread-safe.
///
/// # Safety
/// `field`, `positions`, `normals` and `out` must be NULL or valid; their arrays hold `n`
/// floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_tangents_spun(
    field: *const AnisoSpunField,
    positions: *const AnisoSoa3,
    normals: *const AnisoSoa3,
    n: usize,
    out: *const AnisoSoa3Mut,
) -> AnisoStatus {
    let make = |f: AnisoSpunField| Spun::new(f.centre.into(), f.axis.into()).map(Brush::Spun);
    // SAFETY: the caller's contract.
    unsafe { field_entry(field, make, positions, normals, n, out) }
}

/// Unit tangents of a spiral (record groove) field at `n` points; as [`aniso_tangents_spun`].
///
/// # Safety
/// As for [`aniso_tangents_spun`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_tangents_spiral(
    field: *const AnisoSpiralField,
    positions: *const AnisoSoa3,
    normals: *const AnisoSoa3,
    n: usize,
    out: *const AnisoSoa3Mut,
) -> AnisoStatus {
    let make = |f: AnisoSpiralField| Spiral::new(f.centre.into(), f.axis.into(), f.pitch).map(Brush::Spiral);
    // SAFETY: the caller's contract.
    unsafe { field_entry(field, make, positions, normals, n, out) }
}

/// Unit tangents of a linear field at `n` points; as [`aniso_tangents_spun`].
///
/// # Safety
/// As for [`aniso_tangents_spun`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn aniso_tangents_linear(
    field: *const AnisoLinearField,
    positions: *const AnisoSoa3,
    normals: *const AnisoSoa3,
    n: usize,
    out: *const AnisoSoa3Mut,
) -> AnisoStatus {
    let make = |f: AnisoLinearField| Linear::new(f.direction.into()).map(Brush::Linear);
    // SAFETY: the caller's contract.
    unsafe { field_entry(field, make, positions, normals, n, out) }
}
