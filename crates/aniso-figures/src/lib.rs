//! Every figure of the paper, regenerated with its own parameters (the figures themselves no
//! longer survive; their captions do, see PAPER.md), into a folder with an `index.html`.
//!
//! - [`renders`]: figures 10, 15-16, 17 (a-d) and 18-20, rendered with Embree;
//! - [`plots`]: figures 22, 24 and 25, `phi` against `theta` on the cylinder (plotters);
//! - [`lobes`]: beyond the paper, the three BSDF lobes at matched widths;
//! - [`map`]: figure 26, `phi(H)` over the top and the side as a false-colour map;
//! - [`scattering`]: beyond the paper, Takagi's facet samplers and energy compensation;
//! - [`html`]: the index page.

pub mod html;
pub mod lobes;
pub mod map;
pub mod plots;
pub mod renders;
pub mod scattering;

use std::path::{Path, PathBuf};

/// An image file of a figure, as the index shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct FigureFile {
    /// Path relative to the output folder.
    pub path: String,
    /// Width in pixels (for SVG: its nominal size).
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

/// One figure of the paper.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The paper's figure number(s), such as "10" or "22, 24, 25".
    pub number: String,
    /// A short title.
    pub title: String,
    /// The caption: model, parameters, light and eye, measured values.
    pub caption: String,
    /// Its files.
    pub files: Vec<FigureFile>,
}

/// What `aniso figures` writes.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    /// Edge of each render in pixels.
    pub size: usize,
    /// Also write linear EXR next to each rendered PNG.
    pub exr: bool,
    /// Samples of `theta` over a turn in the plots and the map.
    pub samples: usize,
    /// Samples per pixel of the path-traced renders.
    pub path_spp: u32,
}

impl Default for Options {
    fn default() -> Self {
        Self { size: 320, exr: false, samples: 3600, path_spp: 64 }
    }
}

/// Errors while making figures.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// Rendering failed.
    #[error(transparent)]
    Render(#[from] aniso_render::RenderError),
    /// Writing an image failed.
    #[error(transparent)]
    Write(#[from] aniso_render::output::WriteError),
    /// Writing the explorer failed.
    #[error(transparent)]
    Explorer(#[from] aniso_explorer::ExplorerError),
    /// Plotting failed.
    #[error("plot {path}: {message}")]
    Plot {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}

/// The number of steps [`generate`] reports through its progress callback.
pub const STEPS: u64 = 13;

/// The folder of the interactive explorer (`aniso explorer`) beside the figures; the index
/// links its page.
pub const EXPLORER: &str = "explorer";

/// Writes every figure, the explorer and `index.html` into `out`; `progress` is called once
/// per step.
pub fn generate(out: &Path, options: &Options, progress: &mut dyn FnMut(&str)) -> Result<Vec<Figure>, FigureError> {
    std::fs::create_dir_all(out).map_err(|source| FigureError::Io { path: out.display().to_string(), source })?;
    let mut figures = Vec::new();
    let mut step = |name: &str, figures: &mut Vec<Figure>, made: Result<Vec<Figure>, FigureError>| {
        progress(name);
        made.map(|mut made| figures.append(&mut made))
    };
    step("figure 10", &mut figures, renders::figure_10(out, options))?;
    step("figure 17", &mut figures, renders::figure_17(out, options))?;
    step("figures 18-20", &mut figures, renders::figures_18_to_20(out, options))?;
    step("figures 15-16", &mut figures, renders::figures_15_16(out, options))?;
    step("figure 26", &mut figures, map::figure_26(out, options))?;
    step("figures 22, 24, 25 (microfacet)", &mut figures, plots::figure(out, options, aniso::ModelKind::Takagi))?;
    step("figures 22, 24, 25 (Ohira)", &mut figures, plots::figure(out, options, aniso::ModelKind::Ohira))?;
    step("lobes at matched widths", &mut figures, lobes::figure(out, options))?;
    step("path-traced renders", &mut figures, renders::path_traced(out, options))?;
    step("samplers and energy compensation", &mut figures, scattering::figure(out, options))?;
    step("checks", &mut figures, Ok(Vec::new()))?;
    progress("explorer");
    aniso_explorer::write(&out.join(EXPLORER))?;
    let screenshot = file_path(out, html::EXPLORER_SCREENSHOT);
    std::fs::write(&screenshot, aniso_explorer::SCREENSHOT)
        .map_err(|source| FigureError::Io { path: screenshot.display().to_string(), source })?;
    progress("index.html");
    html::write(out, &figures)?;
    Ok(figures)
}

pub(crate) fn file_path(out: &Path, name: &str) -> PathBuf {
    out.join(name)
}
