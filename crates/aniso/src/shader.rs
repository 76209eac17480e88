//! The parameters of `include/aniso.glsl`'s BSDF form: the fields of its `AnisoBsdf` and
//! Takagi's Smith table as a texture, from the library's own normalizations and tables.

use crate::bsdf::{Bsdf, Fresnel, FresnelKind};
use crate::microfacet::TakagiNdf;
use crate::model::{ModelKind, Specular};
use crate::ohira::OhiraLobe;

/// What a shader needs to evaluate a [`Bsdf`] as the library does (single scattering).
#[derive(Debug, Clone, PartialEq)]
pub struct ShaderBsdf {
    /// The model (`ANISO_MODEL_*`, [`ShaderBsdf::model_constant`]).
    pub model: ModelKind,
    /// Its parameters in the registry's order, 0 past the model's count.
    pub params: [f32; 3],
    /// Takagi's `Z` (`D = phi / Z`, eq. 9) or Ohira's `Z_psi` (eq. 5); 1 for GGX.
    pub normalization: f32,
    /// Takagi's approximate `Lambda`: the GGX roughness `(alpha_x, alpha_y)` with the same
    /// grazing limit along each axis ([`crate::smith::SmithTable::grazing_alpha`]); 1 for
    /// the others.
    pub lambda_alpha: [f32; 2],
    /// The column coordinate's ratio of Takagi's Smith table; 1 for the others.
    pub smith_ratio: f32,
    /// Whether the table's columns run from `y`.
    pub smith_swapped: bool,
    /// The Fresnel term's kind (`ANISO_FRESNEL_*`, [`ShaderBsdf::fresnel_constant`]).
    pub fresnel: FresnelKind,
    /// Its first colour: F0 (Schlick, F82-tint) or eta (conductor).
    pub fresnel_first: [f32; 3],
    /// Its second: the tint (F82-tint) or k (conductor); 0 for Schlick.
    pub fresnel_second: [f32; 3],
    /// Takagi's Smith table, `T = mu Lambda` row by row, `smith_width` by `smith_height`
    /// texels (the layout of [`crate::smith::SmithTexture`]); empty for the others.
    pub smith_texels: Vec<f32>,
    /// Texels per row of the table.
    pub smith_width: usize,
    /// Rows of the table.
    pub smith_height: usize,
}

impl ShaderBsdf {
    /// The parameters of `bsdf`'s model and Fresnel term.
    pub fn new(bsdf: &Bsdf) -> Self {
        let model = bsdf.model();
        let mut params = [0.0; 3];
        for (slot, value) in params.iter_mut().zip(model.parameters().iter()) {
            *slot = *value;
        }
        let fresnel = bsdf.fresnel();
        let colours = fresnel_colours(fresnel);
        let mut shader = Self {
            model: model.kind(),
            params,
            normalization: 1.0,
            lambda_alpha: [1.0; 2],
            smith_ratio: 1.0,
            smith_swapped: false,
            fresnel: fresnel.kind(),
            fresnel_first: colours[0],
            fresnel_second: colours[1],
            smith_texels: Vec::new(),
            smith_width: 0,
            smith_height: 0,
        };
        match model {
            Specular::Takagi(microfacet) => {
                let ndf = TakagiNdf::new(microfacet);
                let table = ndf.smith_table();
                let texture = table.texture();
                let (alpha_x, alpha_y) = table.grazing_alpha();
                shader.normalization = ndf.normalization() as f32;
                shader.lambda_alpha = [alpha_x as f32, alpha_y as f32];
                shader.smith_ratio = texture.column_ratio as f32;
                shader.smith_swapped = texture.swapped;
                shader.smith_texels = texture.texels.iter().map(|&t| t as f32).collect();
                shader.smith_width = texture.width;
                shader.smith_height = texture.height;
            }
            Specular::Ohira(ohira) => shader.normalization = OhiraLobe::new(ohira).normalization() as f32,
            Specular::Ggx(_) => {}
        }
        shader
    }

    /// The shader's name for the model: `ANISO_MODEL_TAKAGI`, ...
    pub fn model_constant(&self) -> String {
        format!("ANISO_MODEL_{}", self.model.name().to_uppercase())
    }

    /// The shader's name for the Fresnel kind: `ANISO_FRESNEL_SCHLICK`, ...
    pub fn fresnel_constant(&self) -> String {
        format!("ANISO_FRESNEL_{}", self.fresnel.name().replace('-', "_").to_uppercase())
    }
}

/// A Fresnel term's parameters as its two colours (the second 0 when it has one).
fn fresnel_colours(fresnel: &Fresnel) -> [[f32; 3]; 2] {
    let parameters = fresnel.parameters();
    let mut colours = [[0.0; 3]; 2];
    for (colour, chunk) in colours.iter_mut().zip(parameters.chunks_exact(3)) {
        colour.copy_from_slice(chunk);
    }
    colours
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::bsdf::{ComplexIor, Schlick};
    use crate::{Ggx, Microfacet, Ohira};

    #[test]
    fn takagi_carries_its_normalization_and_its_smith_table() {
        let microfacet = Microfacet::new(1.0, 4.0, 40.0).unwrap();
        let bsdf = Bsdf::with_fresnel(Specular::Takagi(microfacet), Schlick::new(Vec3::splat(0.9)).unwrap());
        let shader = ShaderBsdf::new(&bsdf);
        // Z of PAPER.md, "Towards a BSDF", to its five digits.
        assert!((shader.normalization - 3.1225).abs() < 1e-4, "{}", shader.normalization);
        assert_eq!(shader.params, [1.0, 4.0, 40.0]);
        assert_eq!(shader.smith_texels.len(), shader.smith_width * shader.smith_height);
        assert!(shader.smith_texels.iter().all(|t| t.is_finite() && *t > 0.0));
        // b > a: the facets spread more along y, so grazing along y is masked more.
        assert!(shader.lambda_alpha[1] > shader.lambda_alpha[0] && shader.lambda_alpha[0] > 0.0);
        assert_eq!(shader.model_constant(), "ANISO_MODEL_TAKAGI");
        assert_eq!(shader.fresnel_constant(), "ANISO_FRESNEL_SCHLICK");
        assert_eq!((shader.fresnel_first, shader.fresnel_second), ([0.9; 3], [0.0; 3]));
    }

    #[test]
    fn ohira_and_ggx_need_no_table() {
        let gold = ComplexIor::new(Vec3::new(0.18, 0.42, 1.37), Vec3::new(3.42, 2.35, 1.77)).unwrap();
        let ohira = ShaderBsdf::new(&Bsdf::with_fresnel(Specular::Ohira(Ohira::default()), gold));
        assert!(ohira.smith_texels.is_empty() && ohira.normalization > 0.0 && ohira.normalization != 1.0);
        assert_eq!(ohira.fresnel_constant(), "ANISO_FRESNEL_CONDUCTOR");
        assert_eq!(ohira.fresnel_second, [3.42, 2.35, 1.77]);
        let ggx = ShaderBsdf::new(&Bsdf::with_fresnel(Specular::Ggx(Ggx::new(0.1, 0.3).unwrap()), gold));
        assert_eq!((ggx.params, ggx.normalization), ([0.1, 0.3, 0.0], 1.0));
        assert_eq!(ggx.model_constant(), "ANISO_MODEL_GGX");
    }
}
