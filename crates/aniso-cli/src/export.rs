//! `aniso export`: the parameters of `include/aniso.glsl`'s `AnisoBsdf` for a model and a
//! Fresnel term, as JSON, and Takagi's Smith table as an OpenEXR texture.

use std::path::PathBuf;

use aniso::bsdf::Schlick;
use aniso::shader::ShaderBsdf;
use aniso::{Bsdf, Metal, ModelKind};
use aniso_render::Image;
use aniso_render::output::write_exr;

use crate::options::{FresnelArgs, ModelChoice, ModelParameters, model_parser};

/// The options of `aniso export`.
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct ExportArgs {
    /// The model [default: takagi].
    #[arg(long, value_parser = model_parser())]
    model: Option<ModelChoice>,
    /// The model's parameters [default: the model's own defaults].
    #[command(flatten)]
    parameters: ModelParameters,
    /// The conductor's Fresnel term [default: Schlick's of aluminium's F0].
    #[command(flatten)]
    fresnel: FresnelArgs,
    /// Write Takagi's Smith table here, an OpenEXR file of 32-bit floats (`T` in R, G and B),
    /// for `aniso_bsdf_eval_smith_table`.
    #[arg(long)]
    smith_table: Option<PathBuf>,
    /// Write the JSON here instead of to standard output.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// The BSDF the options give.
fn bsdf(args: &ExportArgs) -> Result<Bsdf, String> {
    let model = args.parameters.one_model(args.model.as_ref(), ModelKind::Takagi, "--model")?;
    let fresnel = match args.fresnel.fresnel()? {
        Some(fresnel) => fresnel,
        None => Schlick::new(Metal::Aluminium.f0()).map_err(|e| e.to_string())?.into(),
    };
    Ok(Bsdf::with_fresnel(model, fresnel))
}

/// The JSON: `AnisoBsdf`'s fields by their names and in their order, the constants by name.
#[derive(serde::Serialize)]
struct Uniforms {
    model: String,
    params: [f32; 3],
    normalization: f32,
    lambda_alpha: [f32; 2],
    smith_ratio: f32,
    smith_swapped: bool,
    fresnel: FresnelUniforms,
    #[serde(skip_serializing_if = "Option::is_none")]
    smith_table: Option<SmithTableFile>,
}

/// `AnisoFresnel`'s fields.
#[derive(serde::Serialize)]
struct FresnelUniforms {
    kind: String,
    first: [f32; 3],
    second: [f32; 3],
}

/// Where the Smith table went, and its size in texels.
#[derive(serde::Serialize)]
struct SmithTableFile {
    file: String,
    width: usize,
    height: usize,
}

impl Uniforms {
    fn new(shader: &ShaderBsdf, smith_table: Option<&PathBuf>) -> Self {
        Self {
            model: shader.model_constant(),
            params: shader.params,
            normalization: shader.normalization,
            lambda_alpha: shader.lambda_alpha,
            smith_ratio: shader.smith_ratio,
            smith_swapped: shader.smith_swapped,
            fresnel: FresnelUniforms {
                kind: shader.fresnel_constant(),
                first: shader.fresnel_first,
                second: shader.fresnel_second,
            },
            smith_table: smith_table.map(|path| SmithTableFile {
                file: path.display().to_string(),
                width: shader.smith_width,
                height: shader.smith_height,
            }),
        }
    }
}

/// Prints or writes the JSON, and writes the Smith table when asked.
pub(crate) fn export(args: ExportArgs) -> Result<(), String> {
    let shader = ShaderBsdf::new(&bsdf(&args)?);
    if let Some(path) = &args.smith_table {
        if shader.smith_texels.is_empty() {
            return Err(format!("--smith-table: {} has no Smith table (only takagi has one)", shader.model.name()));
        }
        let image = Image {
            width: shader.smith_width,
            height: shader.smith_height,
            rgb: shader.smith_texels.iter().flat_map(|&t| [t; 3]).collect(),
        };
        write_exr(&image, path).map_err(|e| e.to_string())?;
    }
    let text =
        serde_json::to_string_pretty(&Uniforms::new(&shader, args.smith_table.as_ref())).map_err(|e| e.to_string())?;
    match &args.out {
        Some(path) => {
            std::fs::write(path, format!("{text}\n")).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            say!("wrote {}", path.display());
        }
        None => say!("{text}"),
    }
    if let Some(path) = &args.smith_table {
        eprintln!("wrote {} ({}x{} texels)", path.display(), shader.smith_width, shader.smith_height);
    }
    Ok(())
}
