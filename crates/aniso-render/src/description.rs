//! The scene file shared by `aniso render` and the C++ host: `key = value ...` lines.
//! `scenes/default.scene` documents every key.

use std::collections::HashMap;

use aniso::glam::Vec3;
use aniso::{Brush, Microfacet, Ohira, Spun};

use crate::render::{Camera, Light, Settings};
use crate::scene::{Constants, Face, Finish, SceneDescription, SceneKind, revolved};

/// The repository's default scene file, built in.
pub const DEFAULT: &str = include_str!("../../../scenes/default.scene");

/// A parsed scene file.
#[derive(Debug, Clone)]
pub struct SceneFile {
    /// The scene.
    pub scene: SceneDescription,
    /// The render settings.
    pub settings: Settings,
}

struct Entries(HashMap<String, String>);

impl Entries {
    fn get(&self, key: &str) -> Result<&str, String> {
        self.0.get(key).map(String::as_str).ok_or_else(|| format!("missing key `{key}`"))
    }

    fn numbers(&self, key: &str) -> Result<Vec<f32>, String> {
        let value = self.get(key)?;
        let parsed: Result<Vec<f32>, _> = value.split_whitespace().map(str::parse::<f32>).collect();
        match parsed {
            Ok(values) if values.iter().all(|v| v.is_finite()) => Ok(values),
            _ => Err(format!("`{key}` needs finite numbers, got `{value}`")),
        }
    }

    fn fixed<const N: usize>(&self, key: &str) -> Result<[f32; N], String> {
        let values = self.numbers(key)?;
        <[f32; N]>::try_from(values.as_slice())
            .map_err(|_| format!("`{key}` needs {N} number(s), got {}", values.len()))
    }

    fn vector(&self, key: &str) -> Result<Vec3, String> {
        self.fixed::<3>(key).map(Vec3::from_array)
    }

    fn scalar(&self, key: &str) -> Result<f32, String> {
        self.fixed::<1>(key).map(|[v]| v)
    }

    fn count(&self, key: &str, max: f32) -> Result<usize, String> {
        let v = self.scalar(key)?;
        if (1.0..=max).contains(&v) && v.fract() == 0.0 {
            Ok(v as usize)
        } else {
            Err(format!("`{key}` must be a whole number from 1 to {max}"))
        }
    }

    fn positive(&self, key: &str) -> Result<f32, String> {
        let v = self.scalar(key)?;
        if v > 0.0 { Ok(v) } else { Err(format!("`{key}` must be > 0")) }
    }
}

/// Parses a scene file; every key is required.
pub fn parse(text: &str) -> Result<SceneFile, String> {
    let mut map = HashMap::new();
    for (index, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let (key, value) = line.split_once('=').ok_or_else(|| format!("line {}: expected `key = value`", index + 1))?;
        map.insert(key.trim().to_owned(), value.trim().to_owned());
    }
    let entries = Entries(map);
    let kind = SceneKind::from_name(entries.get("scene")?).ok_or_else(|| "unknown `scene`".to_owned())?;
    let profile = entries.numbers("profile")?;
    if profile.len() < 4 || profile.len() % 2 != 0 {
        return Err("`profile` needs at least two (r, y) points".to_owned());
    }
    let points: Vec<[f32; 2]> = profile.chunks(2).map(|p| [p[0], p[1]]).collect();
    let faces: Result<Vec<Face>, String> = entries
        .get("faces")?
        .split_whitespace()
        .map(|word| match word {
            "top" => Ok(Face::Top),
            "side" => Ok(Face::Side),
            "other" => Ok(Face::Other),
            _ => Err(format!("unknown face `{word}`")),
        })
        .collect();
    let faces = faces?;
    if faces.len() != points.len() - 1 {
        return Err("`faces` needs one word per profile segment".to_owned());
    }
    let brush = entries.get("brush")?;
    let brush = match brush.split_whitespace().collect::<Vec<_>>().as_slice() {
        ["spun", numbers @ ..] if numbers.len() == 6 => {
            let v: Result<Vec<f32>, _> = numbers.iter().map(|n| n.parse::<f32>()).collect();
            let v = v.map_err(|_| "`brush` numbers".to_owned())?;
            Brush::Spun(Spun::new(Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5])).map_err(|e| e.to_string())?)
        }
        _ => return Err(format!("`brush` must be `spun cx cy cz ax ay az`, got `{brush}`")),
    };
    let finish = entries.get("finish")?;
    let words: Vec<&str> = finish.split_whitespace().collect();
    let colour = |numbers: &[&str]| -> Result<Vec3, String> {
        let v: Result<Vec<f32>, _> = numbers.iter().map(|n| n.parse::<f32>()).collect();
        match v {
            Ok(v) if v.len() == 3 && v.iter().all(|c| c.is_finite() && *c >= 0.0) => Ok(Vec3::new(v[0], v[1], v[2])),
            _ => Err(format!("`finish` needs three colour components >= 0, got `{finish}`")),
        }
    };
    let finish = match words.split_first() {
        Some((&"metal", rest)) => Finish::Metal(colour(rest)?),
        Some((&"plastic", rest)) => Finish::Plastic(colour(rest)?),
        _ => return Err(format!("`finish` must be `metal r g b` or `plastic r g b`, got `{finish}`")),
    };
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
        finish,
        centre: entries.vector("centre")?,
        radius: entries.positive("radius")?,
        exposure,
        constants,
    };
    let [a, b, c] = entries.fixed("microfacet")?;
    let [p, q, r] = entries.fixed("ohira")?;
    let settings = Settings {
        width: entries.count("width", 32768.0)?,
        height: entries.count("height", 32768.0)?,
        camera: Camera {
            direction: entries.vector("eye")?,
            distance: entries.positive("distance")?,
            fov_degrees: None,
        },
        light: Light::Directional(entries.vector("light")?),
        microfacet: Microfacet::new(a, b, c).map_err(|e| e.to_string())?,
        ohira: Ohira::new(p, q, r).map_err(|e| e.to_string())?,
        threads: None,
        exposure,
    };
    Ok(SceneFile { scene, settings })
}

/// The built-in default scene, parsed once.
pub fn default_scene() -> SceneFile {
    static PARSED: std::sync::OnceLock<SceneFile> = std::sync::OnceLock::new();
    PARSED.get_or_init(|| parse(DEFAULT).expect("scenes/default.scene parses")).clone()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_parses_and_bad_files_are_errors() {
        let file = default_scene();
        assert_eq!(file.scene.kind, SceneKind::Cylinder);
        assert_eq!(file.scene.surfaces.len(), 3);
        assert_eq!((file.settings.width, file.settings.height), (512, 512));
        assert!(parse("scene = cylinder").unwrap_err().contains("missing key"));
        assert!(parse(&DEFAULT.replace("eye = 0.2 0.9 1.0", "eye = 0.2 nan 1.0")).unwrap_err().contains("eye"));
        assert!(parse(&DEFAULT.replace("microfacet = 1 4 40", "microfacet = 0 4 40")).is_err());
        assert!(parse(&DEFAULT.replace("faces = top side other", "faces = top side")).is_err());
        assert!(parse(&DEFAULT.replace("brush = spun  0 0 0  0 1 0", "brush = spun 0 0 0 0 0 0")).is_err());
    }
}
