//! The rendered figures: 10 (the cylinder under both models), 15-16 (the grazing case),
//! 17 (plastic, parameter strips and a turning object) and 18-20 (metal examples); and,
//! beyond the paper, path-traced renders with the BSDFs in the studio environment.

use std::path::Path;

use aniso::glam::{Quat, Vec3};
use aniso::{Microfacet, ModelSet};
use aniso_render::integrator::path::PathSettings;
use aniso_render::output::{side_by_side, write_exr, write_png};
use aniso_render::scene::Finish;
use aniso_render::{Image, Light, ModelKind, Output, Renderer, SceneDescription, SceneKind, Settings, description};

use crate::{Figure, FigureError, FigureFile, Options, file_path};

/// The default settings at the figures' size.
pub(crate) fn settings(options: &Options) -> Settings {
    let mut settings = description::default_scene().settings;
    settings.width = options.size;
    settings.height = options.size;
    settings
}

fn save(out: &Path, name: &str, image: &Image, options: &Options) -> Result<FigureFile, FigureError> {
    write_png(image, &file_path(out, &format!("{name}.png")))?;
    if options.exr {
        write_exr(image, &file_path(out, &format!("{name}.exr")))?;
    }
    Ok(FigureFile { path: format!("{name}.png"), width: image.width as u32, height: image.height as u32 })
}

pub(crate) fn save_strip(out: &Path, name: &str, images: &[(String, Image)]) -> Result<FigureFile, FigureError> {
    let labelled: Vec<(&str, &Image)> = images.iter().map(|(label, image)| (label.as_str(), image)).collect();
    let strip = side_by_side(&labelled);
    let path = file_path(out, &format!("{name}.png"));
    strip
        .save(&path)
        .map_err(|source| aniso_render::output::WriteError { path: path.display().to_string(), source })?;
    Ok(FigureFile { path: format!("{name}.png"), width: strip.width(), height: strip.height() })
}

fn vector(v: Vec3) -> String {
    format!("({:.2}, {:.2}, {:.2})", v.x, v.y, v.z)
}

fn light_eye(settings: &Settings) -> String {
    let light = match settings.light {
        Light::Directional(d) => format!("distant light towards {}", vector(d)),
        Light::Point(p) => format!("point light at {}", vector(p)),
    };
    format!("{light}, distant eye towards {}", vector(settings.camera.direction))
}

fn parameters(settings: &Settings) -> String {
    let (m, o) = (settings.models.microfacet(), settings.models.ohira());
    format!("microfacet a={}, b={}, c={}; Ohira p={}, q={}, r={}", m.a(), m.b(), m.c(), o.p(), o.q(), o.r())
}

fn centres(output: &Output, alpha: f32) -> String {
    let (top, side) = output.highlight.degrees(alpha);
    let degrees = |t: Option<f32>| t.map_or("none".to_owned(), |t| format!("{t:.1}°"));
    format!("top {}, side {}", degrees(top), degrees(side))
}

/// Figure 10: the brushed cylinder under Ohira's model (a) and the microfacet model (b).
pub fn figure_10(out: &Path, options: &Options) -> Result<Vec<Figure>, FigureError> {
    let settings = settings(options);
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder))?;
    let ohira = renderer.render(ModelKind::Ohira, &settings, true)?;
    let microfacet = renderer.render(ModelKind::Takagi, &settings, true)?;
    let alpha = settings.alpha().unwrap_or(0.0);
    let files = vec![
        save_strip(
            out,
            "fig10",
            &[("(a) Ohira".into(), ohira.image.clone()), ("(b) microfacet".into(), microfacet.image.clone())],
        )?,
        save(out, "fig10a_ohira", &ohira.image, options)?,
        save(out, "fig10b_microfacet", &microfacet.image, options)?,
    ];
    Ok(vec![Figure {
        number: "10".into(),
        title: "The brushed cylinder: (a) Ohira's model, (b) the microfacet model".into(),
        caption: format!(
            "Brushed aluminium cylinder (figure 9), concentric on the top, around the side. {}; {}. \
             Measured highlight centres (theta of the largest specular factor): microfacet {}; Ohira {}; \
             theory alpha = {:.1}°. The microfacet centres line up at alpha (eq. 18, 22); Ohira's part (eq. 23-25).",
            parameters(&settings),
            light_eye(&settings),
            centres(&microfacet, alpha),
            centres(&ohira, alpha),
            alpha.to_degrees()
        ),
        files,
    }])
}

/// One render of a strip: its label, the model, and how far the object is turned (degrees).
type StripEntry = (String, Microfacet, f32);

/// Figure 17: plastic, five renders per strip: `a`, `b`, `c` varied, and the object turning.
pub fn figure_17(out: &Path, options: &Options) -> Result<Vec<Figure>, FigureError> {
    let mut description = SceneDescription::new(SceneKind::Cylinder);
    description.finish = Finish::Plastic(Vec3::new(0.55, 0.08, 0.06));
    let renderer = Renderer::new(description)?;
    let mut base = settings(options);
    // The light behind and above, so that H lies near the top's normal and the top shows the
    // lobe's shape; the side facing the eye keeps only the ambient term.
    base.light = Light::Directional(Vec3::new(-0.1, 1.0, -0.25));
    base.exposure = 1.0;
    let strips: [(&str, &str, Vec<StripEntry>); 4] = [
        (
            "a",
            "a = 0.1 … 0.9, b = 5, c = 40",
            [0.1f32, 0.3, 0.5, 0.7, 0.9].map(|a| (format!("a={a}"), m(a, 5.0, 40.0), 0.0)).to_vec(),
        ),
        (
            "b",
            "b = 2 … 10, a = 1, c = 40",
            [2.0f32, 4.0, 6.0, 8.0, 10.0].map(|b| (format!("b={b}"), m(1.0, b, 40.0), 0.0)).to_vec(),
        ),
        (
            "c",
            "c = 40 … 120, a = 1, b = 5",
            [40.0f32, 60.0, 80.0, 100.0, 120.0].map(|c| (format!("c={c}"), m(1.0, 5.0, c), 0.0)).to_vec(),
        ),
        (
            "d",
            "the object turning, a = 1, b = 5, c = 60",
            [0.0f32, 15.0, 30.0, 45.0, 60.0].map(|t| (format!("{t} deg"), m(1.0, 5.0, 60.0), t)).to_vec(),
        ),
    ];
    let mut figures = Vec::new();
    for (letter, what, renders) in strips {
        let mut images = Vec::new();
        for (label, microfacet, turn) in renders {
            let mut settings = base;
            settings.models = ModelSet::matched(microfacet).expect("the paper's parameters match");
            // Turning the object about x by `turn` = turning the light and the eye by -`turn`.
            let rotation = Quat::from_rotation_x(-turn.to_radians());
            settings.camera.direction = rotation * settings.camera.direction;
            if let Light::Directional(d) = settings.light {
                settings.light = Light::Directional(rotation * d);
            }
            images.push((label, renderer.render(ModelKind::Takagi, &settings, true)?.image));
        }
        figures.push(Figure {
            number: format!("17{letter}"),
            title: format!("Plastic, microfacet model: {what}"),
            caption: format!(
                "Red plastic cylinder (eq. 7's plastic preset: C_s white), microfacet model, {what}. {}. \
                 Turning (d) tilts the object about x by 0-60° towards the eye.",
                light_eye(&base)
            ),
            files: vec![save_strip(out, &format!("fig17{letter}"), &images)?],
        });
    }
    Ok(figures)
}

fn m(a: f32, b: f32, c: f32) -> Microfacet {
    Microfacet::new(a, b, c).expect("the paper's parameters are valid")
}

/// Figures 18-20: metal examples, microfacet model: the cylinder, a spun knob, a record.
pub fn figures_18_to_20(out: &Path, options: &Options) -> Result<Vec<Figure>, FigureError> {
    let mut figures = Vec::new();
    let mut record = SceneDescription::new(SceneKind::Record);
    record.finish = Finish::Metal(Vec3::new(0.93, 0.78, 0.45));
    record.exposure = 24.0;
    let cases = [
        ("18", "Metal cylinder, concentric and around-the-side brushing", SceneDescription::new(SceneKind::Cylinder)),
        ("19", "Metal knob with a bevel, spun brushing", SceneDescription::new(SceneKind::Knob)),
        ("20", "Metal record with spiral grooves (pitch 0.02)", record),
    ];
    for (number, title, description) in cases {
        let mut settings = settings(options);
        settings.exposure = description.exposure;
        let renderer = Renderer::new(description)?;
        let output = renderer.render(ModelKind::Takagi, &settings, true)?;
        figures.push(Figure {
            number: number.into(),
            title: title.into(),
            caption: format!("{title}; microfacet model, {}; {}.", parameters(&settings), light_eye(&settings)),
            files: vec![save(out, &format!("fig{number}_metal"), &output.image, options)?],
        });
    }
    Ok(figures)
}

/// The grazing configuration of section 4.3: light and eye low over a plate from the same side
/// (+z): a point light just above the plate's near edge, so that the highlight has a shape.
pub fn grazing_settings(options: &Options) -> Settings {
    let mut settings = settings(options);
    settings.light = Light::Point(Vec3::new(0.0, 0.2, 2.2));
    settings.camera.direction = Vec3::new(0.25, 0.36, 1.0);
    settings.models = ModelSet::matched(m(1.0, 10.0, 40.0)).expect("valid");
    settings
}

/// Figures 15-16: the grazing case under both models, with the same exposure.
pub fn figures_15_16(out: &Path, options: &Options) -> Result<Vec<Figure>, FigureError> {
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Plate))?;
    let mut settings = grazing_settings(options);
    // Expose so that the microfacet image's brightest point is 0.9; Ohira's gets the same.
    settings.exposure = 1.0;
    let probe = renderer.render(ModelKind::Takagi, &settings, true)?;
    let material = renderer.material(ModelKind::Takagi, &settings)?;
    let background = renderer.description().constants.background;
    let brightest = probe.image.rgb.iter().copied().filter(|&v| v != background).fold(0.0f32, f32::max).max(1e-12);
    settings.exposure = (0.9 / brightest).min(1e6);
    let microfacet = renderer.render(ModelKind::Takagi, &settings, true)?;
    let ohira = renderer.render(ModelKind::Ohira, &settings, true)?;
    let common = format!(
        "Brushed aluminium plate (2 x 2 at y = 0), scratches along x; a point light at (0, 0.2, 2.2), 5° above the \
         plate's centre, and a distant eye {}° above it, both from +z. a=1, b=10, c=40 (Ohira p=1, q=10, r=20); \
         exposure {:.0} for both (k = {:.4}).",
        (0.36f32 / (1.0f32 + 0.0625).sqrt()).atan().to_degrees().round(),
        settings.exposure,
        material.specular()
    );
    Ok(vec![
        Figure {
            number: "15".into(),
            title: "Grazing light and eye on the same side: the microfacet model".into(),
            caption: format!(
                "{common} H still meets its facet ellipsoid: the largest phi(H) on the plate is {:.4} (of 2c = 80), so a highlight shows.",
                microfacet.highlight.peak
            ),
            files: vec![save(out, "fig15_microfacet_grazing", &microfacet.image, options)?],
        },
        Figure {
            number: "16".into(),
            title: "Grazing light and eye on the same side: Ohira's model".into(),
            caption: format!(
                "{common} The eye misses every ellipsoid around R: the largest chord is {:.4}, and the plate is black.",
                ohira.highlight.peak
            ),
            files: vec![save(out, "fig16_ohira_grazing", &ohira.image, options)?],
        },
    ])
}

/// Beyond the paper: the cylinder, the knob and the record path-traced with both models as
/// conductors (aluminium; the record gold), in the built-in studio on a grey ground.
pub fn path_traced(out: &Path, options: &Options) -> Result<Vec<Figure>, FigureError> {
    let environment = aniso_render::environment::Environment::studio();
    let cases = [
        ("cylinder", SceneKind::Cylinder, aniso::Metal::Aluminium),
        ("knob", SceneKind::Knob, aniso::Metal::Aluminium),
        ("record", SceneKind::Record, aniso::Metal::Gold),
    ];
    let mut figures = Vec::new();
    for (index, (name, kind, metal)) in cases.into_iter().enumerate() {
        let renderer = Renderer::new(SceneDescription::new(kind))?;
        let settings = settings(options);
        let path = PathSettings { spp: options.path_spp, fresnel: metal.conductor().into(), ..Default::default() };
        let mut images = Vec::new();
        for model in ModelKind::ALL {
            let output = renderer.render_path(model, &settings, &path, &environment, &|| {})?;
            images.push((model.label().to_owned(), aniso_render::output::tone_mapped(&output.image, 1.0)));
        }
        figures.push(Figure {
            number: format!("P{}", index + 1),
            title: format!("Beyond the paper: the {name} path-traced, every model as a BSDF"),
            caption: format!(
                "Beyond the paper: the {name} as a {} conductor (the exact Fresnel of its measured n + ik), the \
                 Takagi BSDF (left) and Ohira's lobe (right), {}; lit by the built-in studio \
                 (a dim dome and three softboxes) on a diffuse ground of albedo {}, {} samples per \
                 pixel, {} bounces, MIS of environment and BSDF sampling, ACES tone mapping.",
                metal.name(),
                parameters(&settings),
                path.ground_albedo,
                path.spp,
                path.max_depth
            ),
            files: vec![save_strip(out, &format!("path_{name}"), &images)?],
        });
    }
    Ok(figures)
}
