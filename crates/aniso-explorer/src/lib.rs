//! The explorer: a self-contained page (`index.html`, `explorer.js` and `data.js`, no network
//! and no build step at view time) that rasterizes the renderer's scenes with WebGL2 and
//! shades them with `include/aniso.glsl`, with sliders for every model's parameters.
//!
//! `data.js` carries what the page must not know by itself: the shader source, the model
//! registry (names, parameters, typical ranges and defaults, forms), and per scene the
//! renderer's tessellation with each surface's analytic normal, its face, the brush field and
//! the default scene's light, eye and material constants. The page computes no model by
//! itself: every value it shows comes from the shader.

use std::path::Path;

use aniso::glam::Vec3;
use aniso::{Brush, MODELS, Material};
use aniso_render::scene::{Face, Finish, Surface};
use aniso_render::{SceneDescription, SceneKind, description};
use serde_json::{Value, json};

/// The page.
const INDEX_HTML: &str = include_str!("../web/index.html");
/// Its script.
const EXPLORER_JS: &str = include_str!("../web/explorer.js");
/// The models in GLSL.
const SHADER: &str = include_str!("../../../include/aniso.glsl");
/// A PNG of the page in headless Chromium (`docs/images/explorer.png`), for pages that link
/// the explorer.
pub const SCREENSHOT: &[u8] = include_bytes!("../../../docs/images/explorer.png");

/// The scenes the explorer shows, side by side.
pub const SCENES: [SceneKind; 2] = [SceneKind::Cylinder, SceneKind::Knob];

/// Errors while writing the page.
#[derive(Debug, thiserror::Error)]
pub enum ExplorerError {
    /// A scene has a brush or surface the page cannot draw.
    #[error("scene {scene}: {message}")]
    Scene {
        /// The scene.
        scene: &'static str,
        /// Why.
        message: String,
    },
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
}

/// What [`write()`] wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Written {
    /// The files, relative to the output folder.
    pub files: Vec<&'static str>,
    /// Triangles over every scene.
    pub triangles: usize,
}

/// `x` as the shortest decimal that reads back as the same `f32` (JSON numbers are `f64`:
/// `0.9f32` would print as `0.8999999761581421`).
fn short(x: f32) -> f64 {
    x.to_string().parse().expect("a float's decimal parses")
}

fn vec3(v: Vec3) -> Value {
    json!([short(v.x), short(v.y), short(v.z)])
}

fn face_name(face: Face) -> &'static str {
    match face {
        Face::Top => "top",
        Face::Side => "side",
        Face::Other => "other",
    }
}

/// A surface's analytic normal as the shader rebuilds it from the interpolated position:
/// a revolved segment's `(radial, up)` components (`Surface::normal`).
fn normal_components(surface: &Surface) -> [f32; 2] {
    match *surface {
        Surface::Revolved { start, end } => {
            let (dr, dy) = (end[0] - start[0], end[1] - start[1]);
            let length = (dr * dr + dy * dy).sqrt();
            [-dy / length, dr / length]
        }
        Surface::Plane { .. } => [0.0, 1.0],
    }
}

/// One scene: its surfaces' triangles, analytic normals and faces, its brush, camera framing
/// and finish.
fn scene(kind: SceneKind) -> Result<(Value, usize), ExplorerError> {
    let description = SceneDescription::new(kind);
    let error = |message: &str| ExplorerError::Scene { scene: kind.name(), message: message.to_owned() };
    let Brush::Spun(spun) = description.brush else {
        return Err(error("only brushes spun about an axis are drawn"));
    };
    let (finish, colour) = match description.finish {
        Finish::Metal(colour) => ("metal", colour),
        Finish::Plastic(colour) => ("plastic", colour),
    };
    let mut triangles = 0;
    let surfaces: Vec<Value> = description
        .surfaces
        .iter()
        .zip(description.meshes())
        .map(|((surface, face), mesh)| {
            triangles += mesh.triangles.len();
            json!({
                "face": face_name(*face),
                "normal": normal_components(surface).map(short),
                "positions": mesh.positions.iter().flatten().map(|&x| short(x)).collect::<Vec<_>>(),
                "indices": mesh.triangles.iter().flatten().collect::<Vec<_>>(),
            })
        })
        .collect();
    let scene = json!({
        "name": kind.name(),
        "centre": vec3(description.centre),
        "radius": short(description.radius),
        "fit": short(description.constants.fit),
        "exposure": short(description.exposure),
        "background": short(description.constants.background),
        "finish": finish,
        "colour": vec3(colour),
        "brush": { "kind": "spun", "centre": vec3(spun.centre()), "axis": vec3(spun.axis()) },
        "surfaces": surfaces,
    });
    Ok((scene, triangles))
}

/// The registry as the sliders need it.
fn models() -> Value {
    let models: Vec<Value> = MODELS
        .iter()
        .map(|info| {
            let parameters: Vec<Value> = info
                .parameters
                .iter()
                .map(|p| {
                    json!({
                        "name": p.name,
                        "meaning": p.meaning,
                        "typical": [short(p.typical.0), short(p.typical.1)],
                        "default": short(p.default),
                    })
                })
                .collect();
            json!({
                "name": info.name,
                "label": info.label,
                "title": info.title,
                "equation": info.equation,
                "glsl": format!("ANISO_MODEL_{}", info.name.to_uppercase()),
                "local_shading": info.forms.local_shading,
                "parameters": parameters,
            })
        })
        .collect();
    Value::Array(models)
}

/// The contents of `data.js`.
pub fn data() -> Result<(String, usize), ExplorerError> {
    let default = description::default_scene();
    let settings = default.settings;
    let light = match settings.light {
        aniso_render::Light::Directional(direction) => direction.normalize(),
        aniso_render::Light::Point(position) => (position - default.scene.centre).normalize(),
    };
    let mut scenes = Vec::new();
    let mut triangles = 0;
    for kind in SCENES {
        let (scene, count) = scene(kind)?;
        scenes.push(scene);
        triangles += count;
    }
    let data = json!({
        "shader": SHADER,
        "models": models(),
        "scenes": scenes,
        "light": vec3(light),
        "eye": vec3(settings.camera.direction.normalize()),
        // Eq. 7's presets: `k = specular_per_peak / peak` (`Material::metal`, `plastic`).
        "material": {
            "ambient": short(Material::PLASTIC_AMBIENT),
            "diffuse": short(Material::DIFFUSE),
            "specular_per_peak": short(Material::SPECULAR_PER_PEAK),
        },
        "version": env!("CARGO_PKG_VERSION"),
    });
    Ok((format!("// Written by `aniso explorer`: the data the page draws.\nwindow.ANISO_DATA = {data};\n"), triangles))
}

/// Writes the page into `out` (created if missing).
pub fn write(out: &Path) -> Result<Written, ExplorerError> {
    let io = |path: &Path| {
        let path = path.display().to_string();
        move |source| ExplorerError::Io { path, source }
    };
    std::fs::create_dir_all(out).map_err(io(out))?;
    let (data, triangles) = data()?;
    let files = [("index.html", INDEX_HTML), ("explorer.js", EXPLORER_JS), ("data.js", data.as_str())];
    for (name, contents) in files {
        let path = out.join(name);
        std::fs::write(&path, contents).map_err(io(&path))?;
    }
    Ok(Written { files: files.iter().map(|(name, _)| *name).collect(), triangles })
}
