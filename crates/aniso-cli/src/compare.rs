//! `aniso compare`: whether two images of the same size agree within tolerances.

use std::path::PathBuf;

/// The options of `aniso compare`.
#[derive(clap::Args)]
pub struct CompareArgs {
    /// The reference image.
    reference: PathBuf,
    /// The image to check.
    candidate: PathBuf,
    /// Largest mean absolute difference per channel, in 1/255.
    #[arg(long, default_value_t = 0.5)]
    max_mean: f64,
    /// A channel is "off" when it differs by more than this many 1/255.
    #[arg(long, default_value_t = 2)]
    threshold: u8,
    /// Largest share of pixels with a channel off.
    #[arg(long, default_value_t = 0.01)]
    max_share: f64,
    /// Largest difference of any channel of any pixel, in 1/255.
    #[arg(long, default_value_t = 8)]
    max_diff: u8,
}

/// Whether the images agree; the statistics line is printed either way.
pub(crate) fn compare(args: CompareArgs) -> Result<bool, String> {
    let open = |path: &PathBuf| {
        aniso_render::output::open_rgb8(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let (reference, candidate) = (open(&args.reference)?, open(&args.candidate)?);
    let stats = aniso_render::output::difference(&reference, &candidate, args.threshold).map_err(|e| e.to_string())?;
    say!(
        "compare: mean {:.3}/255, max {}/255, {:.3}% of pixels off by more than {}/255",
        stats.mean,
        stats.max,
        100.0 * stats.share_off,
        args.threshold
    );
    Ok(stats.mean <= args.max_mean && stats.share_off <= args.max_share && stats.max <= args.max_diff)
}
