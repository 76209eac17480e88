//! The `capi_tangents` harness.

use arbitrary::{Result, Unstructured};

use aniso::glam::Vec3;
use aniso::{Linear, Spiral, Spun};
use capi::soa::{AnisoSoa3, AnisoSoa3Mut};
use capi::status::*;
use capi::tangent::{
    AnisoLinearField, AnisoSpiralField, AnisoSpunField, aniso_tangents_linear, aniso_tangents_spiral,
    aniso_tangents_spun,
};

use crate::check::{UNWRITTEN, slots_out, unwritten3};
use crate::decode::{c_vec3, floats};

/// The tangent-field helpers with raw field parameters, positions and normals.
pub fn capi_tangents(data: &[u8]) {
    let _ = capi_tangents_inner(&mut Unstructured::new(data));
}

fn capi_tangents_inner(u: &mut Unstructured<'_>) -> Result<()> {
    let kind = u.int_in_range(0..=2u8)?;
    let (centre, axis, pitch): ([f32; 3], [f32; 3], f32) = (u.arbitrary()?, u.arbitrary()?, u.arbitrary()?);
    let n = u.int_in_range(0..=24usize)?;
    let inputs: Vec<Vec<f32>> = (0..6).map(|_| floats(u, n)).collect::<Result<_>>()?;
    let soa = |k: usize| AnisoSoa3 { x: inputs[k].as_ptr(), y: inputs[k + 1].as_ptr(), z: inputs[k + 2].as_ptr() };
    let (positions, normals) = (soa(0), soa(3));
    let mut out = unwritten3(n);
    let out_soa = slots_out(&mut out);
    let (c, a) = (Vec3::from(centre), Vec3::from(axis));
    // Which pointer, if any, is NULL: none, the field, positions, normals, out, or one array.
    let hole = u.int_in_range(0..=5u8)?;
    let mut positions = positions;
    if hole == 5 {
        positions.y = std::ptr::null();
    }
    let null_if = |k: u8, p: *const AnisoSoa3| if hole == k { std::ptr::null() } else { p };
    let (positions, normals) = (null_if(2, &positions), null_if(3, &normals));
    let out_ptr: *const AnisoSoa3Mut = if hole == 4 { std::ptr::null() } else { &out_soa };
    let field_ptr = |field: *const u8| if hole == 1 { std::ptr::null() } else { field };
    let (spun, spiral, linear) = (
        AnisoSpunField { centre: c_vec3(centre), axis: c_vec3(axis) },
        AnisoSpiralField { centre: c_vec3(centre), axis: c_vec3(axis), pitch },
        AnisoLinearField { direction: c_vec3(axis) },
    );
    // SAFETY: each pointer is NULL or points to a valid field struct or arrays of n floats.
    let (status, valid) = unsafe {
        match kind {
            0 => (
                aniso_tangents_spun(field_ptr((&raw const spun).cast()).cast(), positions, normals, n, out_ptr),
                Spun::new(c, a).is_ok(),
            ),
            1 => (
                aniso_tangents_spiral(field_ptr((&raw const spiral).cast()).cast(), positions, normals, n, out_ptr),
                Spiral::new(c, a, pitch).is_ok(),
            ),
            _ => (
                aniso_tangents_linear(field_ptr((&raw const linear).cast()).cast(), positions, normals, n, out_ptr),
                Linear::new(a).is_ok(),
            ),
        }
    };
    // The documented order: NULL pointers before the field's parameters.
    let expected = match (n, hole, valid) {
        (0, ..) => ANISO_STATUS_OK,
        (_, 1..=5, _) => ANISO_STATUS_NULL_POINTER,
        (_, _, true) => ANISO_STATUS_OK,
        _ => ANISO_STATUS_INVALID_ARGUMENT,
    };
    assert_eq!(status, expected, "hole {hole}, valid field {valid}");
    if status != ANISO_STATUS_OK || n == 0 {
        assert!(out.iter().flatten().all(|&w| w == UNWRITTEN));
        return Ok(());
    }
    for i in 0..n {
        let t = Vec3::new(f32::from_bits(out[0][i]), f32::from_bits(out[1][i]), f32::from_bits(out[2][i]));
        assert!(t.is_finite(), "tangent {t} is not finite");
        if t != Vec3::ZERO {
            assert!((t.length() - 1.0).abs() <= 1e-5, "tangent {t} is not unit length");
            let normal = aniso::frame::direction(Vec3::new(inputs[3][i], inputs[4][i], inputs[5][i]))
                .expect("a tangent needs a normal");
            assert!(t.dot(normal).abs() <= 1e-5, "tangent {t} is not in the tangent plane of {normal}");
        }
    }
    Ok(())
}
