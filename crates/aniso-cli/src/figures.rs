//! `aniso figures`: regenerates every figure of the paper into a folder with an index.html.

use std::path::PathBuf;

/// The options of `aniso figures`.
#[derive(clap::Args)]
pub struct FiguresArgs {
    /// Output folder.
    #[arg(long, default_value = "figures")]
    out: PathBuf,
    /// Edge of each render in pixels.
    #[arg(long, default_value_t = 320)]
    size: usize,
    /// Also write linear EXR next to each rendered PNG.
    #[arg(long)]
    exr: bool,
    /// Samples per pixel of the path-traced renders.
    #[arg(long, default_value_t = 64)]
    path_spp: u32,
}

/// Writes the figures and their index, with a progress bar on a terminal.
pub(crate) fn figures(args: FiguresArgs) -> Result<(), String> {
    if !(16..=4096).contains(&args.size) {
        return Err(format!("--size must be from 16 to 4096 pixels, got {}", args.size));
    }
    if args.path_spp == 0 {
        return Err("--path-spp must be at least 1".to_owned());
    }
    let options =
        aniso_figures::Options { size: args.size, exr: args.exr, path_spp: args.path_spp, ..Default::default() };
    // Drawn on standard error, and hidden when that is not a terminal.
    let bar = indicatif::ProgressBar::new(aniso_figures::STEPS);
    bar.set_style(indicatif::ProgressStyle::with_template("{bar:32} {pos}/{len} {msg}").map_err(|e| e.to_string())?);
    let start = std::time::Instant::now();
    let made = aniso_figures::generate(&args.out, &options, &mut |step| {
        bar.set_message(step.to_owned());
        bar.inc(1);
    })
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let files: usize = made.iter().map(|f| f.files.len()).sum();
    say!(
        "wrote {} figures ({files} files) and {} in {:.1} s",
        made.len(),
        args.out.join("index.html").display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
