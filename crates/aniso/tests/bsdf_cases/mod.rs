//! The BSDF issue's parameter sets, shared by the BSDF test suites.

use aniso::bsdf::{F82Tint, Fresnel, Schlick};
use aniso::glam::Vec3;
use aniso::{Ggx, Metal, Microfacet, Ohira, Specular};

/// Takagi `(a, b, c)`; Ohira gets `(a, b, c/2)` of each.
pub const PARAMETERS: [(f32, f32, f32); 5] =
    [(1.0, 4.0, 40.0), (0.1, 4.0, 40.0), (4.0, 4.0, 40.0), (1.0, 1.0, 1.0), (20.0, 30.0, 40.0)];

/// GGX `(alpha_u, alpha_v)`: brushed (sharp along, rough across), the reverse, isotropic,
/// the sharpest accepted range and a rough lobe.
pub const GGX_PARAMETERS: [(f32, f32); 5] = [(0.05, 0.3), (0.3, 0.05), (0.5, 0.5), (0.01, 0.2), (1.0, 0.6)];

/// Takagi and Ohira for every parameter set (Takagi first), then GGX.
pub fn models() -> Vec<Specular> {
    let paper = PARAMETERS.iter().flat_map(|&(a, b, c)| {
        let m = Microfacet::new(a, b, c).unwrap();
        [Specular::Takagi(m), Specular::Ohira(Ohira::matched_to(&m).unwrap())]
    });
    paper.chain(GGX_PARAMETERS.iter().map(|&(u, v)| Specular::Ggx(Ggx::new(u, v).unwrap()))).collect()
}

/// One coloured Fresnel term of each kind: Schlick, a measured conductor (gold), F82-tint.
pub fn fresnel_kinds() -> [Fresnel; 3] {
    [
        Schlick::new(Vec3::new(0.9, 0.6, 0.3)).unwrap().into(),
        Metal::Gold.conductor().into(),
        F82Tint::new(Vec3::new(0.9, 0.7, 0.5), Vec3::new(0.8, 0.9, 0.6)).unwrap().into(),
    ]
}
