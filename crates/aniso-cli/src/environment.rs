//! `aniso environment`: writes the path tracer's built-in studio as a lat-long image.

use std::path::PathBuf;

use aniso_render::environment::Environment;
use aniso_render::output::{write_exr, write_hdr};

/// The options of `aniso environment`.
#[derive(clap::Args)]
pub struct EnvironmentArgs {
    /// The file to write: Radiance RGBE (`.hdr`) or OpenEXR (`.exr`), by its extension.
    #[arg(long)]
    out: PathBuf,
}

/// Writes the built-in studio.
pub(crate) fn environment(args: EnvironmentArgs) -> Result<(), String> {
    let image = Environment::studio().to_image();
    let extension = args.out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let written = match extension.as_deref() {
        Some("hdr") => write_hdr(&image, &args.out),
        Some("exr") => write_exr(&image, &args.out),
        _ => return Err(format!("--out {}: the file must end in .hdr or .exr", args.out.display())),
    };
    written.map_err(|e| e.to_string())?;
    say!("wrote {} ({}x{} texels, the studio of --env studio)", args.out.display(), image.width, image.height);
    Ok(())
}
