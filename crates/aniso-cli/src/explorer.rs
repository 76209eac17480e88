//! `aniso explorer`: writes the interactive page of `aniso-explorer` into a folder.

use std::path::PathBuf;

/// The options of `aniso explorer`.
#[derive(clap::Args)]
pub struct ExplorerArgs {
    /// Output folder.
    #[arg(long, default_value = "explorer")]
    out: PathBuf,
}

/// Writes `index.html`, `explorer.js` and `data.js`.
pub(crate) fn explorer(args: ExplorerArgs) -> Result<(), String> {
    let written = aniso_explorer::write(&args.out).map_err(|e| e.to_string())?;
    say!(
        "wrote {} ({} files, {} triangles); open it in a browser with WebGL2",
        args.out.join("index.html").display(),
        written.files.len(),
        written.triangles
    );
    Ok(())
}
