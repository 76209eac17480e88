//! The option values the commands parse: typed choices (clap value enums, the lists of models,
//! scenes and metals taken from the core's own lists) and the `x,y,z` vector parser.

use std::sync::LazyLock;

use aniso::bsdf::{ComplexIor, F82Tint, Schlick};
use aniso::glam::Vec3;
use aniso::{Fresnel, Metal, Specular};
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

    /// `model` with the parameters of its kind that were given.
    pub(crate) fn applied_to(&self, model: Specular) -> Result<Specular, String> {
        let mut parameters = model.parameters().to_vec();
        for (index, value) in self.of(model.kind()) {
            parameters[index] = value;
        }
        model.kind().with_parameters(&parameters).map_err(|e| e.to_string())
    }

    /// The one model that `option` (`--from`, `--model`) chose, `default` without it, with
    /// the parameters given; parameters of another model are an error.
    pub(crate) fn one_model(
        &self,
        choice: Option<&ModelChoice>,
        default: ModelKind,
        option: &str,
    ) -> Result<Specular, String> {
        let kind = match choice {
            None => default,
            Some(ModelChoice(kinds, _)) if kinds.len() == 1 => kinds[0],
            Some(_) => return Err(format!("{option} takes one model")),
        };
        if let Some(other) = ModelKind::ALL.into_iter().find(|&other| other != kind && self.any(other)) {
            return Err(format!("parameters of {other} given, but {option} is {kind}"));
        }
        self.applied_to(kind.paper_model())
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

/// The options that give a conductor's Fresnel term (`aniso::bsdf::Fresnel`).
#[derive(Debug, Clone, Default, clap::Args)]
pub(crate) struct FresnelArgs {
    /// The conductor's Fresnel term: `conductor`, exact, of --eta and --k or of --metal;
    /// `f82-tint`, of --f0 and --tint or fitted to --metal at 0° and 82°; `schlick`, of --f0
    /// or of --metal's F0 [default: conductor with --metal or --eta, schlick with --f0,
    /// f82-tint with --tint].
    #[arg(long, value_enum)]
    fresnel: Option<FresnelChoice>,
    /// A measured metal (its complex index of refraction).
    #[arg(long, value_enum, conflicts_with_all = ["eta", "f0", "tint"])]
    metal: Option<MetalChoice>,
    /// The conductor's index of refraction eta as R,G,B (each > 0).
    #[arg(long, value_parser = colour, requires = "k", conflicts_with_all = ["f0", "tint"])]
    eta: Option<Vec3>,
    /// The conductor's extinction coefficient k as R,G,B (each >= 0).
    #[arg(long, value_parser = colour, requires = "eta")]
    k: Option<Vec3>,
    /// F0 as R,G,B for `schlick` and `f82-tint` (each in [0, 1]).
    #[arg(long, value_parser = colour)]
    f0: Option<Vec3>,
    /// The tint at 82° as R,G,B for `f82-tint` (each in [0, 1]) [default: 1,1,1].
    #[arg(long, value_parser = colour)]
    tint: Option<Vec3>,
}

impl FresnelArgs {
    /// The Fresnel term the options give, or `None` when they name none.
    pub(crate) fn fresnel(&self) -> Result<Option<Fresnel>, String> {
        let ior = match (self.metal, self.eta, self.k) {
            (Some(MetalChoice(metal)), ..) => Some(metal.conductor()),
            (None, Some(eta), Some(k)) => Some(ComplexIor::new(eta, k).map_err(|e| format!("--eta, --k: {e}"))?),
            _ => None,
        };
        let kind = match self.fresnel {
            Some(kind) => kind,
            None if ior.is_some() => FresnelChoice::Conductor,
            None if self.tint.is_some() => FresnelChoice::F82Tint,
            None if self.f0.is_some() => FresnelChoice::Schlick,
            None => return Ok(None),
        };
        let f0 = self.f0.or(ior.map(|ior| ior.f0())).unwrap_or(Metal::Aluminium.f0());
        let fresnel: Fresnel = match (kind, ior) {
            (FresnelChoice::Conductor, Some(ior)) => ior.into(),
            (FresnelChoice::Conductor, None) => {
                return Err("--fresnel conductor needs --metal, or --eta and --k".into());
            }
            (FresnelChoice::F82Tint, Some(ior)) => F82Tint::matching(&ior).into(),
            (FresnelChoice::F82Tint, None) => {
                F82Tint::new(f0, self.tint.unwrap_or(Vec3::ONE)).map_err(|e| format!("--f0, --tint: {e}"))?.into()
            }
            (FresnelChoice::Schlick, _) if self.tint.is_some() => return Err("--tint needs --fresnel f82-tint".into()),
            (FresnelChoice::Schlick, _) => Schlick::new(f0).map_err(|e| format!("--f0: {e}"))?.into(),
        };
        Ok(Some(fresnel))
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
