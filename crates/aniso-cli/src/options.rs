//! The option values the commands parse: typed choices (clap value enums, the lists of models,
//! scenes and metals taken from the core's own lists) and the `x,y,z` vector parser.

use std::sync::LazyLock;

use aniso::glam::Vec3;
use aniso_render::{ModelKind, SceneKind};
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};

/// The models `--model` chose, and whether they were named one by one (`all` and `both` are
/// not: `all` keeps, for the direct integrator, the models it can shade).
#[derive(Debug, Clone)]
pub(crate) struct ModelChoice(pub(crate) Vec<ModelKind>, pub(crate) bool);

/// `--model`: a model's name or alias (from the core's registry), `both` (the paper's two
/// models, the models with eq. 7's local shading) or `all`.
pub(crate) fn model_parser() -> impl TypedValueParser<Value = ModelChoice> {
    let names = aniso::MODELS.iter().flat_map(|info| std::iter::once(info.name).chain(info.aliases.iter().copied()));
    PossibleValuesParser::new(names.chain(["both", "all"])).map(|name| match name.as_str() {
        "both" => ModelChoice(ModelKind::local_shading().collect(), false),
        "all" => ModelChoice(ModelKind::ALL.to_vec(), false),
        name => ModelChoice(vec![ModelKind::from_name(name).expect("a listed model")], true),
    })
}

/// One option per model parameter, from the registry: `--a`, `--b`, `--c` (Takagi), `--p`,
/// `--q`, `--r` (Ohira), `--alpha-u`, `--alpha-v` (GGX), and those of any model added to it.
#[derive(Debug, Clone, Default)]
pub(crate) struct ModelParameters {
    given: Vec<(ModelKind, usize, f32)>,
}

/// A parameter's option name: its registry name with `-` for `_`.
fn option_id(name: &str) -> String {
    name.replace('_', "-")
}

impl ModelParameters {
    /// The parameters of `kind` given on the command line, by index.
    pub(crate) fn of(&self, kind: ModelKind) -> impl Iterator<Item = (usize, f32)> + '_ {
        self.given.iter().filter(move |(k, _, _)| *k == kind).map(|&(_, index, value)| (index, value))
    }

    /// Whether any parameter of `kind` was given.
    pub(crate) fn any(&self, kind: ModelKind) -> bool {
        self.of(kind).next().is_some()
    }

    /// Whether any parameter of any model was given.
    pub(crate) fn any_model(&self) -> bool {
        !self.given.is_empty()
    }
}

impl clap::FromArgMatches for ModelParameters {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut parameters = Self::default();
        parameters.update_from_arg_matches(matches)?;
        Ok(parameters)
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        for info in &aniso::MODELS {
            for (index, parameter) in info.parameters.iter().enumerate() {
                if let Some(&value) = matches.get_one::<f32>(&option_id(parameter.name)) {
                    self.given.retain(|&(k, i, _)| (k, i) != (info.kind, index));
                    self.given.push((info.kind, index, value));
                }
            }
        }
        Ok(())
    }
}

impl clap::Args for ModelParameters {
    fn augment_args(mut command: clap::Command) -> clap::Command {
        for info in &aniso::MODELS {
            for parameter in info.parameters {
                let id = option_id(parameter.name);
                let help = format!(
                    "{} parameter {}: {} ({}) [default: the scene file's, {}]",
                    info.name, parameter.name, parameter.meaning, info.equation, parameter.default
                );
                command = command.arg(
                    clap::Arg::new(id.clone())
                        .long(id)
                        .value_name("VALUE")
                        .value_parser(clap::value_parser!(f32))
                        .allow_negative_numbers(true)
                        .help(help),
                );
            }
        }
        command
    }

    fn augment_args_for_update(command: clap::Command) -> clap::Command {
        Self::augment_args(command)
    }
}

/// `--scene`: a scene's name (`SceneKind::name`).
pub(crate) fn scene_parser() -> impl TypedValueParser<Value = SceneKind> {
    PossibleValuesParser::new(SceneKind::ALL.map(SceneKind::name))
        .map(|name| SceneKind::from_name(&name).expect("a listed scene"))
}

/// `--integrator` (the option's help describes each).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Integrator {
    Direct,
    Path,
}

/// `--ground`: whether the path tracer puts a diffuse ground under the object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Ground {
    On,
    Off,
}

/// `--facet-sampling`: how the path tracer draws Takagi's facet normals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum FacetSamplingChoice {
    /// From the visible normals (bounded weights).
    Visible,
    /// With density `D cos`, the paper-exact sampler.
    Distribution,
}

impl From<FacetSamplingChoice> for aniso::FacetSampling {
    fn from(choice: FacetSamplingChoice) -> Self {
        match choice {
            FacetSamplingChoice::Visible => Self::VisibleNormals,
            FacetSamplingChoice::Distribution => Self::Distribution,
        }
    }
}

/// `--fresnel`: the kinds of `aniso::bsdf::FresnelKind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum FresnelChoice {
    Conductor,
    #[value(name = "f82-tint")]
    F82Tint,
    Schlick,
}

/// `--metal`: a measured metal, by its name (`aniso::Metal::name`), from the core's one list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct MetalChoice(pub(crate) aniso::Metal);

impl clap::ValueEnum for MetalChoice {
    fn value_variants<'a>() -> &'a [Self] {
        static ALL: LazyLock<Vec<MetalChoice>> = LazyLock::new(|| aniso::Metal::ALL.map(MetalChoice).to_vec());
        &ALL
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(PossibleValue::new(self.0.name()))
    }
}

/// A colour or an index per channel, `r,g,b`: three finite numbers (their domain is the
/// Fresnel term's to check).
pub(crate) fn colour(text: &str) -> Result<Vec3, String> {
    let parts: Result<Vec<f32>, _> = text.split(',').map(|p| p.trim().parse::<f32>()).collect();
    match parts {
        Ok(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => Ok(Vec3::new(v[0], v[1], v[2])),
        _ => Err(format!("expected three finite numbers r,g,b, got `{text}`")),
    }
}

/// A vector `x,y,z`: three finite numbers, not all zero.
pub(crate) fn vector(text: &str) -> Result<Vec3, String> {
    match colour(text) {
        Ok(v) if v != Vec3::ZERO => Ok(v),
        _ => Err(format!("expected three finite numbers x,y,z not all zero, got `{text}`")),
    }
}
