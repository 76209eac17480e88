//! Raw bytes to the harnesses' inputs: floats, shading columns, models, and their C views.

use arbitrary::{Result, Unstructured};

use aniso::glam::Vec3;
use aniso::{Microfacet, Ohira, ParamError, ShadingBuf, Soa3Buf, Specular};
use capi::material::AnisoSpecular;
use capi::models::{AnisoMicrofacetParams, AnisoOhiraParams};
use capi::registry::AnisoModel;
use capi::soa::{AnisoShadingSoa, AnisoSoa3, AnisoSoa3Mut, AnisoVec3};

/// `n` arbitrary floats.
pub(crate) fn floats(u: &mut Unstructured<'_>, n: usize) -> Result<Vec<f32>> {
    (0..n).map(|_| u.arbitrary::<f32>()).collect()
}

/// Twelve columns of `n` arbitrary floats, read column after column.
pub(crate) fn columns(u: &mut Unstructured<'_>, n: usize) -> Result<ShadingBuf> {
    let mut buf = ShadingBuf::default();
    for column in buf.columns_mut() {
        *column = floats(u, n)?;
    }
    Ok(buf)
}

/// Ohira's model (p, q, r) if `ohira`, else the microfacet model (a, b, c), from the same
/// three raw parameters.
pub(crate) fn specular(ohira: bool, [a, b, c]: [f32; 3]) -> Result<Specular, ParamError> {
    if ohira { Ohira::new(a, b, c).map(Specular::Ohira) } else { Microfacet::new(a, b, c).map(Specular::Takagi) }
}

/// The C model of kind `model` with both parameter sets from the same three raw parameters.
pub(crate) fn c_specular(model: AnisoModel, [a, b, c]: [f32; 3]) -> AnisoSpecular {
    AnisoSpecular { model, microfacet: AnisoMicrofacetParams { a, b, c }, ohira: AnisoOhiraParams { p: a, q: b, r: c } }
}

pub(crate) fn c_vec3([x, y, z]: [f32; 3]) -> AnisoVec3 {
    AnisoVec3 { x, y, z }
}

pub(crate) fn soa3(columns: &Soa3Buf) -> AnisoSoa3 {
    AnisoSoa3 { x: columns.x.as_ptr(), y: columns.y.as_ptr(), z: columns.z.as_ptr() }
}

pub(crate) fn soa3_mut(columns: &mut Soa3Buf) -> AnisoSoa3Mut {
    AnisoSoa3Mut { x: columns.x.as_mut_ptr(), y: columns.y.as_mut_ptr(), z: columns.z.as_mut_ptr() }
}

pub(crate) fn c_batch(columns: &ShadingBuf) -> AnisoShadingSoa {
    AnisoShadingSoa {
        normal: soa3(&columns.normal),
        tangent: soa3(&columns.tangent),
        light: soa3(&columns.light),
        view: soa3(&columns.view),
    }
}

/// Point `i`'s normal, tangent, light and view.
pub(crate) fn point(columns: &ShadingBuf, i: usize) -> [Vec3; 4] {
    [columns.normal.get(i), columns.tangent.get(i), columns.light.get(i), columns.view.get(i)]
}
