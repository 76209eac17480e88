//! The explorer: a self-contained page (`index.html`, `explorer.js` and `data.js`, no network
//! and no build step at view time) that rasterizes the renderer's scenes with WebGL2 and
//! shades them with `include/aniso.glsl`, with sliders for every model's parameters.
//!
//! `data.js` carries what the page must not know by itself: the shader source, the model
//! registry (names, parameters, typical ranges and defaults, forms), and per scene the
//! renderer's tessellation with each surface's analytic normal, its face, the brush field and
//! the default scene's light, eye and material constants, and the BSDF form's constants (see
//! [`bsdf_constants`]). The page computes no model by itself: every value it shows comes from
//! the shader.

use std::path::Path;

use aniso::glam::Vec3;
use aniso::microfacet::TakagiNdf;
use aniso::ohira::OhiraLobe;
use aniso::shader::ShaderBsdf;
use aniso::{Brush, Bsdf, Ggx, MODELS, Material, Metal, Microfacet, ModelKind, Ohira, Specular};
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

/// Grid points per axis of the BSDF constants' tables.
pub const BSDF_TABLE_SIZE: usize = 65;

/// The constants of a model's BSDF form (`AnisoBsdf` of `aniso.glsl`) that the page cannot
/// compute: Takagi's `Z` and approximate-Lambda roughness, Ohira's `Z_psi`.
///
/// Eq. 9 and eq. 5 are homogeneous of degree 1 in the three semi-axes, and so are `Z` and
/// `Z_psi`: the BSDF of `(s a, s b, s c)` is that of `(a, b, c)`. The constants therefore
/// depend on the two ratios `c / a`, `c / b` (`r / p`, `r / q`), and are tabulated over their
/// logarithms on a [`BSDF_TABLE_SIZE`]² grid spanning the sliders' ranges, as
/// `ln(normalization / c)` and `ln(lambda_alpha)`, for the page to interpolate bilinearly.
/// `None` for a model whose BSDF needs no constant beyond its parameters (GGX).
pub fn bsdf_constants(kind: ModelKind) -> Option<Value> {
    let info = &MODELS[kind.index()];
    let [first, second, scale] = info.parameters else { return None };
    let range = |p: &aniso::ParameterInfo| (p.typical.0.min(p.default), p.typical.1.max(p.default));
    let log_range = |axis: &aniso::ParameterInfo| {
        let ((lo, hi), (scale_lo, scale_hi)) = (range(axis), range(scale));
        [f64::from(scale_lo / hi).ln(), f64::from(scale_hi / lo).ln()]
    };
    let ranges = [log_range(first), log_range(second)];
    const VALID: &str = "the grid's semi-axes are finite and positive";
    let at = |axis: usize, k: usize| {
        let [lo, hi] = ranges[axis];
        lo + (hi - lo) * k as f64 / (BSDF_TABLE_SIZE - 1) as f64
    };
    let (mut log_normalization, mut log_lambda_alpha) = (Vec::new(), Vec::new());
    for i in 0..BSDF_TABLE_SIZE {
        for j in 0..BSDF_TABLE_SIZE {
            // Semi-axes with the scale 1 and the ratios at the grid point.
            let (along, across) = ((-at(0, i)).exp() as f32, (-at(1, j)).exp() as f32);
            match kind {
                ModelKind::Takagi => {
                    let ndf = TakagiNdf::new(&Microfacet::new(along, across, 1.0).expect(VALID));
                    let (alpha_x, alpha_y) = ndf.smith_table().grazing_alpha();
                    log_normalization.push(ndf.normalization().ln());
                    log_lambda_alpha.extend([alpha_x.ln(), alpha_y.ln()]);
                }
                ModelKind::Ohira => log_normalization
                    .push(OhiraLobe::new(&Ohira::new(along, across, 1.0).expect(VALID)).normalization().ln()),
                ModelKind::Ggx => return None,
            }
        }
    }
    let round = |values: Vec<f64>| values.into_iter().map(|v| short(v as f32)).collect::<Vec<_>>();
    Some(json!({
        "scale": 2,
        "size": BSDF_TABLE_SIZE,
        "log_ratio_ranges": ranges.map(|r| r.map(|x| short(x as f32))),
        "log_normalization": round(log_normalization),
        "log_lambda_alpha": if log_lambda_alpha.is_empty() { Value::Null } else { json!(round(log_lambda_alpha)) },
    }))
}

/// The conductors the page offers: each measured metal's Fresnel term as `AnisoFresnel`.
fn metals() -> Value {
    let metals: Vec<Value> = Metal::ALL
        .iter()
        .map(|&metal| {
            // The Fresnel fields do not depend on the model.
            let shader = ShaderBsdf::new(&Bsdf::metal(Specular::Ggx(Ggx::default()), metal));
            json!({
                "name": metal.name(),
                "glsl": shader.fresnel_constant(),
                "first": shader.fresnel_first.map(short),
                "second": shader.fresnel_second.map(short),
            })
        })
        .collect();
    Value::Array(metals)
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
                "bsdf": info.forms.bsdf,
                "bsdf_constants": bsdf_constants(info.kind),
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
        "metals": metals(),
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
