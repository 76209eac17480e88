//! The BSDF issue's parameter sets, shared by the BSDF test suites.

use aniso::{Microfacet, Ohira, Specular};

/// Takagi `(a, b, c)`; Ohira gets `(a, b, c/2)` of each.
pub const PARAMETERS: [(f32, f32, f32); 5] =
    [(1.0, 4.0, 40.0), (0.1, 4.0, 40.0), (4.0, 4.0, 40.0), (1.0, 1.0, 1.0), (20.0, 30.0, 40.0)];

/// Both models for every parameter set, Takagi first.
pub fn models() -> Vec<Specular> {
    PARAMETERS
        .iter()
        .flat_map(|&(a, b, c)| {
            let m = Microfacet::new(a, b, c).unwrap();
            [Specular::Takagi(m), Specular::Ohira(Ohira::matched_to(&m).unwrap())]
        })
        .collect()
}
