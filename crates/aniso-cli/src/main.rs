//! `aniso`: renders the paper's brushed cylinder (and other brushed scenes) with the microfacet
//! model and Ohira's model, regenerates the paper's figures, compares images.

fn main() -> std::process::ExitCode {
    aniso_cli::run(std::env::args_os())
}
