//! The scene file shared by `aniso render` and the C++ host: `key = value ...` lines.
//! `scenes/default.scene` documents every key. This is the top layer of the renderer: it
//! builds a [`SceneDescription`] and [`Settings`] from a file; neither needs it.

use std::collections::HashMap;

use aniso::bsdf::FresnelKind;
use aniso::glam::Vec3;
use aniso::{Brush, Fresnel, Metal, ModelKind, ModelSet, Spun};

use crate::scene::{Constants, Face, Finish, SceneDescription, SceneKind, revolved};
use crate::settings::{Camera, Light, Settings};

/// The repository's default scene file, built in.
pub const DEFAULT: &str = include_str!("../../../scenes/default.scene");

/// A parsed scene file.
#[derive(Debug, Clone)]
pub struct SceneFile {
    /// The scene.
    pub scene: SceneDescription,
    /// The render settings.
    pub settings: Settings,
    /// The path tracer's conductor, from the optional `fresnel` key.
    pub fresnel: Option<Fresnel>,
}

/// What is wrong with a scene file: the key (or `None` for a line that is not `key = value`),
/// the line it is on (`None` for a missing key), and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("scene file{}{}: {message}", line.map(|l| format!(", line {l}")).unwrap_or_default(), key.as_ref().map(|k| format!(", `{k}`")).unwrap_or_default())]
pub struct SceneFileError {
    /// The key concerned.
    pub key: Option<String>,
    /// The 1-based line number.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

/// The file's entries with the line each is on.
struct Entries(HashMap<String, (usize, String)>);

impl Entries {
    fn error(&self, key: &str, message: impl Into<String>) -> SceneFileError {
        SceneFileError {
            key: Some(key.to_owned()),
            line: self.0.get(key).map(|(line, _)| *line),
            message: message.into(),
        }
    }

    fn optional(&self, key: &str) -> Option<&str> {
        self.0.get(key).map(|(_, value)| value.as_str())
    }

    fn get(&self, key: &str) -> Result<&str, SceneFileError> {
        self.optional(key).ok_or_else(|| self.error(key, "missing key"))
    }

    fn numbers(&self, key: &str) -> Result<Vec<f32>, SceneFileError> {
        let value = self.get(key)?;
        let parsed: Result<Vec<f32>, _> = value.split_whitespace().map(str::parse::<f32>).collect();
        match parsed {
            Ok(values) if values.iter().all(|v| v.is_finite()) => Ok(values),
            _ => Err(self.error(key, format!("needs finite numbers, got `{value}`"))),
        }
    }

    fn fixed<const N: usize>(&self, key: &str) -> Result<[f32; N], SceneFileError> {
        let values = self.numbers(key)?;
        <[f32; N]>::try_from(values.as_slice())
            .map_err(|_| self.error(key, format!("needs {N} number(s), got {}", values.len())))
    }

    fn vector(&self, key: &str) -> Result<Vec3, SceneFileError> {
        self.fixed::<3>(key).map(Vec3::from_array)
    }

    fn scalar(&self, key: &str) -> Result<f32, SceneFileError> {
        self.fixed::<1>(key).map(|[v]| v)
    }

    fn count(&self, key: &str, max: f32) -> Result<usize, SceneFileError> {
        let v = self.scalar(key)?;
        if (1.0..=max).contains(&v) && v.fract() == 0.0 {
            Ok(v as usize)
        } else {
            Err(self.error(key, format!("must be a whole number from 1 to {max}")))
        }
    }

    fn positive(&self, key: &str) -> Result<f32, SceneFileError> {
        let v = self.scalar(key)?;
        if v > 0.0 { Ok(v) } else { Err(self.error(key, "must be > 0")) }
    }

    /// The words of `key` after its first word `head`, as numbers.
    fn tagged_numbers<const N: usize>(&self, key: &str, head: &str, usage: &str) -> Result<[f32; N], SceneFileError> {
        let value = self.get(key)?;
        let words: Vec<&str> = value.split_whitespace().collect();
        let numbers: Option<Vec<f32>> = match words.split_first() {
            Some((first, rest)) if *first == head => rest.iter().map(|n| n.parse::<f32>().ok()).collect(),
            _ => None,
        };
        numbers
            .and_then(|v| <[f32; N]>::try_from(v.as_slice()).ok())
            .filter(|v| v.iter().all(|x| x.is_finite()))
            .ok_or_else(|| self.error(key, format!("must be `{usage}`, got `{value}`")))
    }
}

fn entries(text: &str) -> Result<Entries, SceneFileError> {
    let mut map = HashMap::new();
    for (index, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let (key, value) = line.split_once('=').ok_or_else(|| SceneFileError {
            key: None,
            line: Some(index + 1),
            message: "expected `key = value`".to_owned(),
        })?;
        map.insert(key.trim().to_owned(), (index + 1, value.trim().to_owned()));
    }
    Ok(Entries(map))
}

fn faces(entries: &Entries) -> Result<Vec<Face>, SceneFileError> {
    entries
        .get("faces")?
        .split_whitespace()
        .map(|word| match word {
            "top" => Ok(Face::Top),
            "side" => Ok(Face::Side),
            "other" => Ok(Face::Other),
            _ => Err(entries.error("faces", format!("unknown face `{word}`"))),
        })
        .collect()
}

fn finish(entries: &Entries) -> Result<Finish, SceneFileError> {
    let usage = "metal r g b` or `plastic r g b";
    let value = entries.get("finish")?;
    let colour = |head| entries.tagged_numbers::<3>("finish", head, usage).map(Vec3::from_array);
    let finish = match value.split_whitespace().next() {
        Some("metal") => Finish::Metal(colour("metal")?),
        Some("plastic") => Finish::Plastic(colour("plastic")?),
        _ => return Err(entries.error("finish", format!("must be `{usage}`, got `{value}`"))),
    };
    let (Finish::Metal(c) | Finish::Plastic(c)) = finish;
    if c.min_element() < 0.0 {
        return Err(entries.error("finish", "colour components must be >= 0"));
    }
    Ok(finish)
}

/// The path tracer's conductor: the optional key `fresnel`, `metal NAME` (its measured
/// conductor) or a kind of [`FresnelKind`] with its parameters: `schlick r g b`,
/// `conductor eta_r eta_g eta_b k_r k_g k_b`, `f82-tint r g b tint_r tint_g tint_b`.
fn fresnel(entries: &Entries) -> Result<Option<Fresnel>, SceneFileError> {
    let Some(value) = entries.optional("fresnel") else { return Ok(None) };
    let usage = "metal NAME`, `schlick r g b`, `conductor eta_r eta_g eta_b k_r k_g k_b` or `f82-tint r g b tint_r tint_g tint_b";
    let error = |message: String| entries.error("fresnel", message);
    let words: Vec<&str> = value.split_whitespace().collect();
    match words[..] {
        ["metal", name] => {
            let metal = Metal::from_name(name).ok_or_else(|| error(format!("unknown metal `{name}`")))?;
            Ok(Some(metal.conductor().into()))
        }
        [head, ..] if FresnelKind::from_name(head).is_some() => {
            let kind = FresnelKind::from_name(head).expect("checked");
            let numbers: Result<Vec<f32>, _> = words[1..].iter().map(|w| w.parse::<f32>()).collect();
            let numbers = numbers.map_err(|_| error(format!("must be `{usage}`, got `{value}`")))?;
            Fresnel::with_parameters(kind, &numbers).map(Some).map_err(|e| error(e.to_string()))
        }
        _ => Err(error(format!("must be `{usage}`, got `{value}`"))),
    }
}

/// The models' parameters: one optional key per model, its name or an alias
/// ([`ModelKind::info`]: `takagi` or `microfacet`), with the model's parameters in order; a
/// missing key keeps the model's defaults, two keys for one model are an error.
fn models(entries: &Entries) -> Result<ModelSet, SceneFileError> {
    let mut models = ModelSet::paper();
    for kind in ModelKind::ALL {
        let info = kind.info();
        let keys: Vec<&str> = std::iter::once(info.name)
            .chain(info.aliases.iter().copied())
            .filter(|key| entries.optional(key).is_some())
            .collect();
        match keys[..] {
            [] => {}
            [key] => {
                let parameters = entries.numbers(key)?;
                if parameters.len() != info.parameters.len() {
                    let message = format!("needs {} number(s), got {}", info.parameters.len(), parameters.len());
                    return Err(entries.error(key, message));
                }
                models.set(kind.with_parameters(&parameters).map_err(|e| entries.error(key, e.to_string()))?);
            }
            [first, second, ..] => return Err(entries.error(second, format!("{first} and {second} name one model"))),
        }
    }
    Ok(models)
}

/// Parses a scene file. Every key is required except the models' (see `models`).
pub fn parse(text: &str) -> Result<SceneFile, SceneFileError> {
    let entries = entries(text)?;
    let kind = SceneKind::from_name(entries.get("scene")?).ok_or_else(|| entries.error("scene", "unknown scene"))?;
    let profile = entries.numbers("profile")?;
    if profile.len() < 4 || profile.len() % 2 != 0 {
        return Err(entries.error("profile", "needs at least two (r, y) points"));
    }
    let points: Vec<[f32; 2]> = profile.chunks(2).map(|p| [p[0], p[1]]).collect();
    let faces = faces(&entries)?;
    if faces.len() != points.len() - 1 {
        return Err(entries.error("faces", "needs one word per profile segment"));
    }
    let [cx, cy, cz, ax, ay, az] = entries.tagged_numbers::<6>("brush", "spun", "spun cx cy cz ax ay az")?;
    let brush = Brush::Spun(
        Spun::new(Vec3::new(cx, cy, cz), Vec3::new(ax, ay, az)).map_err(|e| entries.error("brush", e.to_string()))?,
    );
    let exposure = entries.positive("exposure")?;
    let constants = Constants {
        segments: entries.count("segments", 65536.0)?,
        rings_per_unit: entries.positive("rings")?,
        background: entries.scalar("background")?,
        shadow_offset: entries.positive("shadow_offset")?,
        fit: entries.positive("fit")?,
    };
    let scene = SceneDescription {
        kind,
        surfaces: revolved(&points, &faces),
        brush,
        rotation: aniso::Rotation::NONE,
        finish: finish(&entries)?,
        centre: entries.vector("centre")?,
        radius: entries.positive("radius")?,
        exposure,
        constants,
    };
    let settings = Settings {
        width: entries.count("width", 32768.0)?,
        height: entries.count("height", 32768.0)?,
        camera: Camera {
            direction: entries.vector("eye")?,
            distance: entries.positive("distance")?,
            fov_degrees: None,
        },
        light: Light::Directional(entries.vector("light")?),
        models: models(&entries)?,
        threads: None,
        exposure,
    };
    Ok(SceneFile { scene, settings, fresnel: fresnel(&entries)? })
}

/// The built-in default scene, parsed once.
pub fn default_scene() -> SceneFile {
    static PARSED: std::sync::OnceLock<SceneFile> = std::sync::OnceLock::new();
    PARSED.get_or_init(|| parse(DEFAULT).expect("scenes/default.scene parses")).clone()
}

impl SceneDescription {
    /// The scene of `kind`: the cylinder of `scenes/default.scene`, or a built-in scene with
    /// its constants ([`SceneDescription::built_in`]).
    pub fn new(kind: SceneKind) -> Self {
        let default = default_scene().scene;
        let constants = default.constants;
        SceneDescription::built_in(kind, constants).unwrap_or(default)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_parses_and_bad_files_are_errors_naming_key_and_line() {
        let file = default_scene();
        assert_eq!(file.scene.kind, SceneKind::Cylinder);
        assert_eq!(file.scene.surfaces.len(), 3);
        assert_eq!((file.settings.width, file.settings.height), (512, 512));
        let missing = parse("scene = cylinder").unwrap_err();
        assert_eq!(
            (missing.key.as_deref(), missing.line, missing.message.as_str()),
            (Some("profile"), None, "missing key")
        );
        let line_of = |key: &str| DEFAULT.lines().position(|l| l.starts_with(key)).unwrap() + 1;
        for (from, to, key) in [
            ("eye = 0.2 0.9 1.0", "eye = 0.2 nan 1.0", "eye"),
            ("microfacet = 1 4 40", "microfacet = 0 4 40", "microfacet"),
            ("faces = top side other", "faces = top side", "faces"),
            ("brush = spun  0 0 0  0 1 0", "brush = spun 0 0 0 0 0 0", "brush"),
            ("finish = metal  0.91 0.92 0.92", "finish = metal 1 -1 1", "finish"),
        ] {
            let error = parse(&DEFAULT.replace(from, to)).unwrap_err();
            assert_eq!((error.key.as_deref(), error.line), (Some(key), Some(line_of(key))), "{error}");
            let text = error.to_string();
            assert!(text.contains(&format!("line {}", line_of(key))) && text.contains(&format!("`{key}`")), "{text}");
        }
        let not_an_entry = parse("scene = cylinder\nnonsense\n").unwrap_err();
        assert_eq!((not_an_entry.key, not_an_entry.line), (None, Some(2)));
    }

    #[test]
    fn model_keys_are_optional() {
        let without: String = DEFAULT
            .lines()
            .filter(|l| !l.starts_with("microfacet") && !l.starts_with("ohira"))
            .map(|l| format!("{l}\n"))
            .collect();
        assert_eq!(parse(&without).unwrap().settings.models, ModelSet::paper());
        let changed = parse(&DEFAULT.replace("ohira = 1 4 20", "ohira = 2 3 10")).unwrap();
        assert_eq!(&*changed.settings.models.get(ModelKind::Ohira).parameters(), &[2.0, 3.0, 10.0]);
    }

    #[test]
    fn the_fresnel_key_is_optional_and_checked() {
        assert_eq!(default_scene().fresnel, None);
        let with = |value: &str| parse(&format!("{DEFAULT}\nfresnel = {value}\n"));
        assert_eq!(with("metal gold").unwrap().fresnel, Some(Metal::Gold.conductor().into()));
        let f82 = with("f82-tint 0.9 0.8 0.7 1 0.9 0.8").unwrap().fresnel.unwrap();
        assert_eq!(f82.kind(), FresnelKind::F82Tint);
        assert_eq!(f82.parameters(), [0.9, 0.8, 0.7, 1.0, 0.9, 0.8]);
        for bad in ["metal unobtainium", "conductor 1 1 1 1 1", "conductor 1 0 1 1 1 1", "schlick 1.2 1 1", "glass 1.5"]
        {
            let error = with(bad).unwrap_err();
            assert_eq!(error.key.as_deref(), Some("fresnel"), "{bad}: {error}");
        }
    }
}
