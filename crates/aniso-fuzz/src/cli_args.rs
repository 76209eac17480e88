//! The `cli_args` harness.

use arbitrary::Unstructured;

/// The command line's option parsing and checks, on arbitrary words (nothing is rendered).
pub fn cli_args(data: &[u8]) {
    use clap::Parser as _;
    let mut u = Unstructured::new(data);
    let Ok(words) = u.arbitrary::<Vec<String>>() else { return };
    let words = std::iter::once("aniso".to_owned()).chain(words.into_iter().take(16));
    if let Ok(aniso_cli::Cli { command: aniso_cli::Command::Render(args) }) = aniso_cli::Cli::try_parse_from(words)
        && let Ok((_, settings)) = aniso_cli::render_settings(&args)
    {
        assert!(settings.exposure.is_finite() && settings.exposure > 0.0);
    }
}
