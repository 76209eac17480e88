//! The `aniso` command line: renders the paper's brushed cylinder (and other brushed scenes) with the microfacet
//! model and Ohira's model. Errors are messages with exit code 2.
//!
//! This file holds the clap top level and [`run`]; each subcommand is a module with its options
//! and its work (`render`, `figures`, `explorer`, `export`, `fit`, `compare`, `environment`),
//! and `options` holds the option values and parsers they share.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Prints a line to standard output; a closed pipe (`aniso render | head`) is not an error.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

mod compare;
mod environment;
mod explorer;
mod export;
mod figures;
mod fit;
mod options;
mod render;

pub use compare::CompareArgs;
pub use environment::EnvironmentArgs;
pub use explorer::ExplorerArgs;
pub use export::ExportArgs;
pub use figures::FiguresArgs;
pub use fit::FitArgs;
pub use render::{RenderArgs, path_settings, render_settings};

/// The command line.
#[derive(Parser)]
#[command(name = "aniso", version, about = "Anisotropic reflection of brushed surfaces (Takagi et al.)")]
pub struct Cli {
    #[command(subcommand)]
    /// The subcommand.
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand)]
pub enum Command {
    /// Render a brushed scene with one or both models (default: the paper's cylinder, both).
    #[command(after_help = "Examples:
  aniso render                                  # out/cylinder_{microfacet,ohira,compare}.png
  aniso render --scene knob --model microfacet --width 1024 --height 1024
  aniso render --a 0.5 --b 8 --c 60 --light 1,0.3,0.2 --eye 0.3,0.4,1 --exr
  aniso render --scene record --point-light 2,3,1 --fov 35 --distance 4 --out renders")]
    Render(Box<RenderArgs>),
    /// Regenerate every figure of the paper into a folder with an index.html.
    #[command(after_help = "Examples:
  aniso figures                       # figures/index.html and its images
  aniso figures --out /tmp/figs --size 160 --exr")]
    Figures(FiguresArgs),
    /// Write the interactive explorer: a self-contained page (no network) that renders the
    /// scenes under each model with WebGL2 and include/aniso.glsl, with a slider per parameter.
    #[command(after_help = "Example:
  aniso explorer --out explorer && chromium explorer/index.html")]
    Explorer(ExplorerArgs),
    /// Print the parameters of include/aniso.glsl's `AnisoBsdf` for a model and a Fresnel term
    /// as JSON, and write Takagi's Smith table as a texture (docs/realtime.md).
    #[command(after_help = "Examples:
  aniso export --model takagi --a 1 --b 4 --c 40 --metal gold --smith-table smith.exr
  aniso export --model ggx --alpha-u 0.1 --alpha-v 0.3 --f0 0.9,0.8,0.7 --out bsdf.json")]
    Export(ExportArgs),
    /// Fit one model to another: the parameters whose BSDF is closest (docs/fit.md).
    #[command(after_help = "Examples:
  aniso fit --from ggx --alpha-u 0.1 --alpha-v 0.3 --to takagi
  aniso fit --from takagi --a 1 --b 4 --c 40          # to Ohira and GGX
  aniso fit --roughness 0.3 --anisotropy 0.6          # OpenPBR's GGX to Takagi and Ohira
  aniso fit --table                                   # the table of docs/fit.md")]
    Fit(FitArgs),
    /// Compare two images of the same size; exit 1 when they differ beyond the tolerance.
    #[command(after_help = "Example:
  aniso compare out/cylinder_microfacet.png out/cpp_host_microfacet.png")]
    Compare(CompareArgs),
    /// Write the path tracer's built-in studio environment as a lat-long `.hdr` or `.exr` file
    /// (to edit, or to give another renderer the same light).
    #[command(after_help = "Example:
  aniso environment --out studio.exr && aniso render --integrator path --env studio.exr")]
    Environment(EnvironmentArgs),
}

/// Runs the command line `args` (the first is the program name).
pub fn run<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = Cli::parse_from(args);
    // A bad `ANISO_SIMD` is reported once, before any work.
    let result = aniso::simd::active_level().map_err(|e| e.to_string()).and_then(|_| match cli.command {
        Command::Render(args) => render::render(*args).map(|()| true),
        Command::Figures(args) => figures::figures(args).map(|()| true),
        Command::Explorer(args) => explorer::explorer(args).map(|()| true),
        Command::Export(args) => export::export(args).map(|()| true),
        Command::Fit(args) => fit::run(args).map(|()| true),
        Command::Compare(args) => compare::compare(args),
        Command::Environment(args) => environment::environment(args).map(|()| true),
    });
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(message) => {
            eprintln!("aniso: error: {message}");
            ExitCode::from(2)
        }
    }
}
