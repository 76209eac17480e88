//! `aniso fit`: the parameters of one model closest to another's BSDF (`aniso::fit`), and the
//! table of fits over OpenPBR's roughness and anisotropy.

use std::time::Instant;

use aniso::fit::{Fit, OHIRA_R, TAKAGI_C, fit, openpbr};
use aniso::{Ggx, ModelKind, Specular};

use crate::options::{ModelChoice, ModelParameters, model_parser};

/// The options of `aniso fit`.
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct FitArgs {
    /// The model to fit to, with its parameters from the options below [default: ggx].
    #[arg(long, value_parser = model_parser())]
    from: Option<ModelChoice>,
    /// The source model's parameters [default: the model's own defaults].
    #[command(flatten)]
    parameters: ModelParameters,
    /// The source is GGX of OpenPBR's `specular_roughness` in [0, 1] (and --anisotropy).
    #[arg(long, conflicts_with = "from")]
    roughness: Option<f32>,
    /// OpenPBR's `specular_roughness_anisotropy` in [0, 1], with --roughness [default: 0].
    #[arg(long, requires = "roughness")]
    anisotropy: Option<f32>,
    /// The model (or `all`, `both`) to fit [default: every model but the source's].
    #[arg(long, value_parser = model_parser())]
    to: Option<ModelChoice>,
    /// Print the Markdown table of Takagi's and Ohira's fits to GGX over a grid of OpenPBR
    /// roughness and anisotropy (docs/fit.md) instead.
    #[arg(long, conflicts_with_all = ["from", "roughness", "to"])]
    table: bool,
}

/// The source model the options give.
fn source(args: &FitArgs) -> Result<Specular, String> {
    if let Some(roughness) = args.roughness {
        if args.parameters.any_model() {
            return Err("--roughness and --anisotropy give the source; drop the model parameters".into());
        }
        let ggx = Ggx::from_openpbr(roughness, args.anisotropy.unwrap_or(0.0));
        return Ok(Specular::Ggx(ggx.map_err(|e| format!("--roughness, --anisotropy: {e}"))?));
    }
    args.parameters.one_model(args.from.as_ref(), ModelKind::Ggx, "--from")
}

/// A model's parameters as `name=value` pairs, with the convention for the fixed one.
fn describe(model: &Specular) -> String {
    let pairs: Vec<String> = model
        .kind()
        .parameter_names()
        .zip(model.parameters().iter())
        .map(|(name, value)| format!("{name}={value:.4}"))
        .collect();
    pairs.join(" ")
}

/// What the fitted model's fixed parameter is, and why.
fn convention(kind: ModelKind) -> String {
    match kind {
        ModelKind::Takagi => format!("c={TAKAGI_C} fixed: Takagi's normalized NDF depends only on c/a and c/b"),
        ModelKind::Ohira => format!("r={OHIRA_R} fixed: Ohira's normalized lobe depends only on r/p and r/q"),
        ModelKind::Ggx => "no parameter fixed".into(),
    }
}

/// One fit's line: the model, the convention, the residual and how the optimizer ended.
fn report(fitted: &Fit, milliseconds: f64) {
    let ending = match (fitted.converged, fitted.at_range_end()) {
        (true, false) => "converged",
        (true, true) => "converged at the end of the width range",
        (false, _) => "did NOT converge (best point shown)",
    };
    say!(
        "{} {} ({}) residual={:.4} {} after {} evaluations in {:.1} ms",
        fitted.model.kind(),
        describe(&fitted.model),
        convention(fitted.model.kind()),
        fitted.residual,
        ending,
        fitted.evaluations,
        milliseconds
    );
}

/// The roughness and anisotropy of the documented table.
const TABLE_ROUGHNESS: [f32; 4] = [0.2, 0.3, 0.5, 0.7];
const TABLE_ANISOTROPY: [f32; 4] = [0.0, 0.3, 0.6, 0.9];

/// Prints the Markdown table of fits over OpenPBR's roughness and anisotropy.
fn table() -> Result<(), String> {
    say!(
        "| roughness | anisotropy | GGX alpha_u, alpha_v | Takagi a, b (c = {TAKAGI_C}) | residual | Ohira p, q (r = {OHIRA_R}) | residual |"
    );
    say!("| ---: | ---: | --- | --- | ---: | --- | ---: |");
    for roughness in TABLE_ROUGHNESS {
        for anisotropy in TABLE_ANISOTROPY {
            let fits: Result<Vec<Fit>, _> =
                ModelKind::ALL.into_iter().map(|kind| openpbr(kind, roughness, anisotropy)).collect();
            let fits = fits.map_err(|e| e.to_string())?;
            let pair = |fitted: &Fit| {
                let p = fitted.model.parameters();
                let mark = if !fitted.converged || fitted.at_range_end() { " *" } else { "" };
                format!("{:.4}, {:.4}{mark}", p[0], p[1])
            };
            let by_kind = |kind: ModelKind| &fits[kind.index()];
            say!(
                "| {roughness} | {anisotropy} | {} | {} | {:.3} | {} | {:.3} |",
                pair(by_kind(ModelKind::Ggx)),
                pair(by_kind(ModelKind::Takagi)),
                by_kind(ModelKind::Takagi).residual,
                pair(by_kind(ModelKind::Ohira)),
                by_kind(ModelKind::Ohira).residual
            );
        }
    }
    Ok(())
}

/// Runs `aniso fit`.
pub(crate) fn run(args: FitArgs) -> Result<(), String> {
    if args.table {
        return table();
    }
    let source = source(&args)?;
    let targets: Vec<ModelKind> = match &args.to {
        Some(ModelChoice(kinds, _)) => kinds.clone(),
        None => ModelKind::ALL.into_iter().filter(|&kind| kind != source.kind()).collect(),
    };
    say!("from {} {}", source.kind(), describe(&source));
    for kind in targets {
        let start = Instant::now();
        let fitted = fit(&source, kind);
        report(&fitted, start.elapsed().as_secs_f64() * 1e3);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::*;
    use crate::{Cli, Command};

    fn args(list: &[&str]) -> FitArgs {
        let full: Vec<&str> = ["aniso", "fit"].iter().chain(list).copied().collect();
        match Cli::try_parse_from(full).unwrap().command {
            Command::Fit(args) => args,
            _ => unreachable!(),
        }
    }

    #[test]
    fn the_source_comes_from_one_model_or_openpbr() {
        assert_eq!(
            source(&args(&["--alpha-u", "0.1", "--alpha-v", "0.3"])).unwrap(),
            Specular::Ggx(Ggx::new(0.1, 0.3).unwrap())
        );
        let takagi = source(&args(&["--from", "takagi", "--a", "2"])).unwrap();
        assert_eq!(&*takagi.parameters(), &[2.0, 4.0, 40.0]);
        let openpbr = source(&args(&["--roughness", "0.5", "--anisotropy", "0.5"])).unwrap();
        assert_eq!(openpbr, Specular::Ggx(Ggx::from_openpbr(0.5, 0.5).unwrap()));
        for (bad, needle) in [
            (&["--from", "takagi", "--alpha-u", "0.1"][..], "--from is takagi"),
            (&["--roughness", "0.5", "--alpha-u", "0.1"][..], "--roughness"),
            (&["--roughness", "2"][..], "roughness"),
            (&["--from", "all"][..], "one model"),
            (&["--alpha-u", "0"][..], "alpha_u"),
        ] {
            let error = source(&args(bad)).unwrap_err();
            assert!(error.contains(needle), "{bad:?}: {error}");
        }
        assert!(Cli::try_parse_from(["aniso", "fit", "--table", "--to", "ggx"]).is_err());
    }

    #[test]
    fn the_conventions_name_the_fixed_parameter() {
        assert!(convention(ModelKind::Takagi).starts_with("c=40 fixed"));
        assert!(convention(ModelKind::Ohira).starts_with("r=20 fixed"));
        assert_eq!(describe(&ModelKind::Ggx.paper_model()), "alpha_u=0.0500 alpha_v=0.3000");
    }
}
