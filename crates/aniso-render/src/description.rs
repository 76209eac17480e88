//! The scene file shared by `aniso render` and the C++ host: `key = value ...` lines.

use aniso::glam::Vec3;
use aniso::{Microfacet, Ohira};

use crate::render::{Camera, Light, Settings};
use crate::scene::SceneKind;

/// The repository's default scene file, built in.
pub const DEFAULT: &str = include_str!("../../../scenes/default.scene");

/// A parsed scene file.
#[derive(Debug, Clone, Copy)]
pub struct SceneFile {
    /// The scene.
    pub scene: SceneKind,
    /// The render settings.
    pub settings: Settings,
}

fn numbers<const N: usize>(key: &str, value: &str) -> Result<[f32; N], String> {
    let parsed: Result<Vec<f32>, _> = value.split_whitespace().map(str::parse::<f32>).collect();
    match parsed {
        Ok(values) if values.len() == N && values.iter().all(|v| v.is_finite()) => {
            Ok(std::array::from_fn(|i| values[i]))
        }
        _ => Err(format!("`{key}` needs {N} finite number(s), got `{value}`")),
    }
}

/// Parses a scene file; every key is required.
pub fn parse(text: &str) -> Result<SceneFile, String> {
    let mut entries = std::collections::HashMap::new();
    for (index, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let (key, value) = line.split_once('=').ok_or_else(|| format!("line {}: expected `key = value`", index + 1))?;
        entries.insert(key.trim().to_owned(), value.trim().to_owned());
    }
    let get = |key: &str| entries.get(key).map(String::as_str).ok_or_else(|| format!("missing key `{key}`"));
    let scene =
        SceneKind::from_name(get("scene")?).ok_or_else(|| format!("unknown scene `{}`", get("scene").unwrap_or("")))?;
    let [width] = numbers::<1>("width", get("width")?)?;
    let [height] = numbers::<1>("height", get("height")?)?;
    let [distance] = numbers::<1>("distance", get("distance")?)?;
    let [exposure] = numbers::<1>("exposure", get("exposure")?)?;
    let eye = Vec3::from_array(numbers("eye", get("eye")?)?);
    let light = Vec3::from_array(numbers("light", get("light")?)?);
    let [a, b, c] = numbers("microfacet", get("microfacet")?)?;
    let [p, q, r] = numbers("ohira", get("ohira")?)?;
    let size = |v: f32, key: &str| {
        if (1.0..=32768.0).contains(&v) && v.fract() == 0.0 {
            Ok(v as usize)
        } else {
            Err(format!("`{key}` must be a whole number of pixels"))
        }
    };
    Ok(SceneFile {
        scene,
        settings: Settings {
            width: size(width, "width")?,
            height: size(height, "height")?,
            camera: Camera { direction: eye, distance, fov_degrees: None },
            light: Light::Directional(light),
            microfacet: Microfacet::new(a, b, c).map_err(|e| e.to_string())?,
            ohira: Ohira::new(p, q, r).map_err(|e| e.to_string())?,
            threads: None,
            exposure,
        },
    })
}

/// The built-in default scene.
pub fn default_scene() -> SceneFile {
    parse(DEFAULT).expect("scenes/default.scene parses")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scene_parses_and_bad_files_are_errors() {
        let file = default_scene();
        assert_eq!(file.scene, SceneKind::Cylinder);
        assert_eq!((file.settings.width, file.settings.height), (512, 512));
        assert!(parse("scene = cylinder").unwrap_err().contains("missing key"));
        assert!(parse(&DEFAULT.replace("eye = 0.2 0.9 1.0", "eye = 0.2 nan 1.0")).unwrap_err().contains("eye"));
        assert!(parse(&DEFAULT.replace("microfacet = 1 4 40", "microfacet = 0 4 40")).is_err());
    }
}
