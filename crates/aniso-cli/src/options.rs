//! The option values the commands parse: typed choices (clap value enums, the lists of models,
//! scenes and metals taken from the core's own lists) and the `x,y,z` vector parser.

use std::sync::LazyLock;

use aniso::glam::Vec3;
use aniso_render::{ModelKind, SceneKind};
use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};

/// The models `--model` chose.
#[derive(Debug, Clone)]
pub(crate) struct ModelChoice(pub(crate) Vec<ModelKind>);

/// `--model`: a model's name (`ModelKind::name`) or `both`, from the core's one list.
pub(crate) fn model_parser() -> impl TypedValueParser<Value = ModelChoice> {
    let names = ModelKind::ALL.map(ModelKind::name).into_iter().chain(["both"]);
    PossibleValuesParser::new(names)
        .map(|name| ModelChoice(ModelKind::from_name(&name).map_or_else(|| ModelKind::ALL.to_vec(), |kind| vec![kind])))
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

/// A vector `x,y,z`: three finite numbers, not all zero.
pub(crate) fn vector(text: &str) -> Result<Vec3, String> {
    let parts: Result<Vec<f32>, _> = text.split(',').map(|p| p.trim().parse::<f32>()).collect();
    match parts {
        Ok(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) && v.iter().any(|&x| x != 0.0) => {
            Ok(Vec3::new(v[0], v[1], v[2]))
        }
        _ => Err(format!("expected three finite numbers x,y,z not all zero, got `{text}`")),
    }
}
