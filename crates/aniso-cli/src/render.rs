//! `aniso render`: the options, the scene and settings they give, and the two integrators'
//! runs (direct shading with the highlight centres, or path tracing with its tile statistics).

use std::path::PathBuf;

use aniso::fit::openpbr;
use aniso::glam::Vec3;
use aniso::{ModelSet, Ohira, Rotation, Scattering, Specular};
use aniso_render::environment::Environment;
use aniso_render::integrator::TILE;
use aniso_render::integrator::path::PathSettings;
use aniso_render::output::{write_exr, write_png, write_side_by_side};
use aniso_render::{Image, Light, ModelKind, Output, Renderer, SceneDescription, SceneKind, Settings, description};

use crate::options::{
    FacetSamplingChoice, FresnelArgs, Ground, Integrator, ModelChoice, ModelParameters, model_parser, scene_parser,
    vector,
};

/// The options of `aniso render`.
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct RenderArgs {
    /// Which model shades the image: takagi (alias microfacet, eq. 9), ohira (eq. 5), ggx (the
    /// path integrator only), both (the paper's two, side by side) or all.
    #[arg(long, value_parser = model_parser(), default_value = "both")]
    model: ModelChoice,
    /// Which scene: the paper's brushed cylinder (figure 9), a record with spiral grooves, a
    /// knob with a bevel, or a plate brushed in straight lines.
    #[arg(long, value_parser = scene_parser(), default_value = "cylinder")]
    scene: SceneKind,
    /// Image width in pixels [default: from scenes/default.scene].
    #[arg(long)]
    width: Option<usize>,
    /// Image height in pixels [default: from scenes/default.scene].
    #[arg(long)]
    height: Option<usize>,
    /// The models' parameters; Ohira's default to the lobe matched to Takagi's `(a, b, c/2)`
    /// when only Takagi's are given.
    #[command(flatten)]
    parameters: ModelParameters,
    /// Every model from OpenPBR's `specular_roughness` in [0, 1] (and --anisotropy): GGX by
    /// OpenPBR's mapping, Takagi and Ohira by their fit to it (docs/fit.md).
    #[arg(long)]
    roughness: Option<f32>,
    /// OpenPBR's `specular_roughness_anisotropy` in [0, 1], with --roughness [default: 0].
    #[arg(long, requires = "roughness")]
    anisotropy: Option<f32>,
    /// Turn the brush direction about the normal by this many degrees (OpenPBR's `rotation`).
    #[arg(long)]
    rotation: Option<f32>,
    /// Direction towards a distant light, x,y,z.
    #[arg(long, value_parser = vector, allow_hyphen_values = true)]
    light: Option<Vec3>,
    /// A point light at x,y,z instead of the distant light.
    #[arg(long, value_parser = vector, allow_hyphen_values = true, conflicts_with = "light")]
    point_light: Option<Vec3>,
    /// Direction from the scene's centre towards the eye, x,y,z.
    #[arg(long, value_parser = vector, allow_hyphen_values = true)]
    eye: Option<Vec3>,
    /// Eye distance in scene radii (large: the paper's distant eye).
    #[arg(long)]
    distance: Option<f32>,
    /// Vertical field of view in degrees [default: fit the scene].
    #[arg(long)]
    fov: Option<f32>,
    /// Scale of the shaded colour [default: the scene file's, or the scene's own].
    #[arg(long)]
    exposure: Option<f32>,
    /// Output folder.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Also write linear float EXR next to each PNG.
    #[arg(long)]
    exr: bool,
    /// Worker threads [default: all cores].
    #[arg(long)]
    threads: Option<usize>,
    /// `direct`: the paper's local shading (eq. 7) under the light; `path`: path tracing with
    /// the BSDFs (beyond the paper).
    #[arg(long, value_enum, default_value_t = Integrator::Direct)]
    integrator: Integrator,
    /// Path tracing: samples per pixel.
    #[arg(long, default_value_t = 64)]
    spp: u32,
    /// Path tracing: bounces at most (1: direct light only).
    #[arg(long, default_value_t = 5)]
    max_depth: u32,
    /// Path tracing: the conductor's Fresnel term [default: the scene file's `fresnel`, else
    /// Schlick's of aluminium's F0].
    #[command(flatten)]
    fresnel: FresnelArgs,
    /// Path tracing: `studio` (built in) or a lat-long Radiance .hdr or OpenEXR file.
    #[arg(long, default_value = "studio")]
    env: String,
    /// Path tracing: a diffuse ground under the object.
    #[arg(long, value_enum, default_value_t = Ground::On)]
    ground: Ground,
    /// Path tracing: how Takagi's facet normals are drawn (`distribution`: the paper-exact
    /// `D cos` sampler).
    #[arg(long, value_enum, default_value_t = FacetSamplingChoice::Visible)]
    facet_sampling: FacetSamplingChoice,
    /// Path tracing: keep the energy of multiple scattering between the facets (Takagi and
    /// GGX; the paper's model is single scattering).
    #[arg(long)]
    energy_compensation: bool,
    /// Path tracing: radiance of the scene's distant or point light (0: the environment only).
    #[arg(long, default_value_t = 0.0)]
    light_intensity: f32,
}

/// The path tracer's settings and environment from `aniso render`'s options.
pub fn path_settings(args: &RenderArgs) -> Result<(PathSettings, Environment), String> {
    let mut path = PathSettings {
        spp: args.spp,
        max_depth: args.max_depth,
        ground: args.ground == Ground::On,
        sampling: args.facet_sampling.into(),
        scattering: if args.energy_compensation { Scattering::Compensated } else { Scattering::Single },
        ..Default::default()
    };
    if path.spp == 0 || path.max_depth == 0 {
        return Err(format!("--spp and --max-depth must be at least 1, got {} and {}", args.spp, args.max_depth));
    }
    if let Some(fresnel) = args.fresnel.fresnel()?.or(description::default_scene().fresnel) {
        path.fresnel = fresnel;
    }
    if !(args.light_intensity.is_finite() && args.light_intensity >= 0.0) {
        return Err(format!("--light-intensity must be finite and >= 0, got {}", args.light_intensity));
    }
    path.light_intensity = args.light_intensity;
    let environment = match args.env.as_str() {
        "studio" => Environment::studio(),
        file => Environment::from_file(std::path::Path::new(file)).map_err(|e| e.to_string())?,
    };
    Ok((path, environment))
}

/// The scene and settings `aniso render` would use, after every check on the options.
pub fn render_settings(args: &RenderArgs) -> Result<(SceneKind, Settings), String> {
    let defaults = description::default_scene();
    let mut settings = defaults.settings;
    let kind = args.scene;
    settings.width = args.width.unwrap_or(settings.width);
    settings.height = args.height.unwrap_or(settings.height);
    apply_parameters(&args.parameters, &mut settings.models)?;
    if let Some(roughness) = args.roughness {
        if args.parameters.any_model() {
            return Err("--roughness and --anisotropy set every model; drop the models' own parameters".into());
        }
        for kind in ModelKind::ALL {
            let fitted = openpbr(kind, roughness, args.anisotropy.unwrap_or(0.0));
            settings.models.set(fitted.map_err(|e| format!("--roughness, --anisotropy: {e}"))?.model);
        }
    }
    if let Some(light) = args.light {
        settings.light = Light::Directional(light);
    }
    if let Some(position) = args.point_light {
        settings.light = Light::Point(position);
    }
    settings.camera.direction = args.eye.unwrap_or(settings.camera.direction);
    if let Some(distance) = args.distance {
        if !(distance.is_finite() && distance > 1.0) {
            return Err(format!("--distance must be a finite number of scene radii > 1, got {distance}"));
        }
        settings.camera.distance = distance;
    }
    if let Some(fov) = args.fov {
        if !(fov.is_finite() && fov > 0.0 && fov < 170.0) {
            return Err(format!("--fov must be between 0 and 170 degrees, got {fov}"));
        }
        settings.camera.fov_degrees = Some(fov);
    }
    if kind != defaults.scene.kind {
        settings.exposure = SceneDescription::new(kind).exposure;
    }
    if let Some(exposure) = args.exposure {
        if !(exposure.is_finite() && exposure > 0.0) {
            return Err(format!("--exposure must be finite and > 0, got {exposure}"));
        }
        settings.exposure = exposure;
    }
    if args.threads == Some(0) {
        return Err("--threads must be at least 1".to_owned());
    }
    settings.threads = args.threads;
    Ok((kind, settings))
}

/// The models with the parameters given on the command line; Ohira's lobe follows Takagi's
/// (`Ohira::matched_to`) when only Takagi's are given.
fn apply_parameters(given: &ModelParameters, models: &mut ModelSet) -> Result<(), String> {
    if given.any(ModelKind::Takagi) && !given.any(ModelKind::Ohira) {
        let microfacet = given.applied_to(models.get(ModelKind::Takagi))?;
        models.set(microfacet);
        if let Specular::Takagi(microfacet) = microfacet {
            models.set(Specular::Ohira(Ohira::matched_to(&microfacet).map_err(|e| e.to_string())?));
        }
    }
    for kind in ModelKind::ALL {
        if given.any(kind) {
            models.set(given.applied_to(models.get(kind))?);
        }
    }
    Ok(())
}

/// Creates the output folder and builds the scene `kind` into a renderer.
fn prepare(args: &RenderArgs, kind: SceneKind) -> Result<Renderer, String> {
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create output folder {}: {e}", args.out.display()))?;
    let mut description = SceneDescription::new(kind);
    if let Some(degrees) = args.rotation {
        description.rotation = Rotation::degrees(degrees).map_err(|e| format!("--rotation: {e}"))?;
    }
    Renderer::new(description).map_err(|e| e.to_string())
}

/// Writes `display` as `<stem>.png` and, with `--exr`, `linear` as `<stem>.exr`.
fn write_images(args: &RenderArgs, stem: &str, display: &Image, linear: &Image) -> Result<(), String> {
    let png = args.out.join(format!("{stem}.png"));
    write_png(display, &png).map_err(|e| e.to_string())?;
    say!("wrote {}", png.display());
    if args.exr {
        let exr = args.out.join(format!("{stem}.exr"));
        write_exr(linear, &exr).map_err(|e| e.to_string())?;
        say!("wrote {}", exr.display());
    }
    Ok(())
}

/// Writes the models' images side by side as `<stem>.png` (nothing for one model).
fn write_comparison(args: &RenderArgs, stem: &str, images: &[(ModelKind, &Image)]) -> Result<(), String> {
    if images.len() < 2 {
        return Ok(());
    }
    let labelled: Vec<_> = images.iter().map(|&(model, image)| (model.label(), image)).collect();
    let compare = args.out.join(format!("{stem}.png"));
    write_side_by_side(&labelled, &compare).map_err(|e| e.to_string())?;
    say!("wrote {}", compare.display());
    Ok(())
}

/// Renders with the integrator `--integrator` chose.
pub(crate) fn render(args: RenderArgs) -> Result<(), String> {
    match args.integrator {
        Integrator::Direct => render_direct(args),
        Integrator::Path => render_path(args),
    }
}

/// Renders with the direct integrator and prints the highlight centres of the cylinder.
fn render_direct(args: RenderArgs) -> Result<(), String> {
    let (kind, settings) = render_settings(&args)?;
    let ModelChoice(models, named) = &args.model;
    if let Some(model) = models.iter().find(|model| *named && !model.has_local_shading()) {
        return Err(format!("{model} has no local-shading form (eq. 7): render it with --integrator path"));
    }
    let renderer = prepare(&args, kind)?;
    let mut outputs = Vec::new();
    for &model in models.iter().filter(|model| model.has_local_shading()) {
        let output = renderer.render(model, &settings, true).map_err(|e| e.to_string())?;
        let seconds = output.elapsed.as_secs_f64();
        say!(
            "rendered {}x{} in {:.1} ms ({:.2} Mrays/s)",
            settings.width,
            settings.height,
            seconds * 1e3,
            output.rays as f64 / seconds / 1e6
        );
        let stem = format!("{}_{}", kind.name(), model.label());
        write_images(&args, &stem, &output.image, &output.image)?;
        outputs.push((model, output));
    }
    if kind == SceneKind::Cylinder
        && let Some(alpha) = settings.alpha()
    {
        print_highlights(&outputs, alpha);
    }
    let images: Vec<_> = outputs.iter().map(|(model, output)| (*model, &output.image)).collect();
    write_comparison(&args, &format!("{}_compare", kind.name()), &images)
}

/// Prints `highlight <model>: top=<deg> side=<deg> alpha=<deg>` for each render.
fn print_highlights(outputs: &[(ModelKind, Output)], alpha: f32) {
    let degrees = |theta: Option<f32>| theta.map_or("none".to_owned(), |t| format!("{t:.1}"));
    for (model, output) in outputs {
        let (top, side) = output.highlight.degrees(alpha);
        say!(
            "highlight {}: top={} side={} alpha={:.1}",
            model.label(),
            degrees(top),
            degrees(side),
            alpha.to_degrees()
        );
    }
}

/// Renders with the path tracer: a tone-mapped PNG, the linear EXR with `--exr`, and the
/// tiles' statistics.
fn render_path(args: RenderArgs) -> Result<(), String> {
    let (kind, mut settings) = render_settings(&args)?;
    if args.exposure.is_none() {
        settings.exposure = 1.0;
    }
    let (path, environment) = path_settings(&args)?;
    let renderer = prepare(&args, kind)?;
    let mut images = Vec::new();
    for &model in &args.model.0 {
        // Drawn on standard error, and hidden when that is not a terminal.
        let tiles = settings.width.div_ceil(TILE) * settings.height.div_ceil(TILE);
        let bar = indicatif::ProgressBar::new((tiles as u64) * u64::from(path.spp));
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:32} {pos}/{len} samples of tiles, ETA {eta}")
                .map_err(|e| e.to_string())?,
        );
        let output = renderer
            .render_path(model, &settings, &path, &environment, &|| bar.inc(u64::from(path.spp)))
            .map_err(|e| e.to_string())?;
        bar.finish_and_clear();
        say!(
            "rendered {}x{}, {} spp in {:.2} s ({:.2} Mrays/s, {:.0}% of the time in Embree)",
            settings.width,
            settings.height,
            path.spp,
            output.elapsed.as_secs_f64(),
            output.mrays_per_second(),
            output.embree_percent()
        );
        let stem = format!("{}_{}_path", kind.name(), model.label());
        let display = aniso_render::output::tone_mapped(&output.image, settings.exposure);
        write_images(&args, &stem, &display, &output.image)?;
        let tiles = args.out.join(format!("{stem}_tiles.txt"));
        std::fs::write(&tiles, output.tile_statistics())
            .map_err(|e| format!("cannot write {}: {e}", tiles.display()))?;
        images.push((model, display));
    }
    let images: Vec<_> = images.iter().map(|(model, image)| (*model, image)).collect();
    write_comparison(&args, &format!("{}_path_compare", kind.name()), &images)
}

#[cfg(test)]
mod tests {
    use aniso::bsdf::{F82Tint, FresnelKind, Schlick};
    use aniso::{Fresnel, Ggx, Metal};
    use clap::Parser;

    use super::*;
    use crate::{Cli, Command};

    fn args(words: &[&str]) -> RenderArgs {
        let line = ["aniso", "render", "--integrator", "path"].iter().chain(words);
        match Cli::try_parse_from(line).map(|cli| cli.command) {
            Ok(Command::Render(args)) => *args,
            Ok(_) => unreachable!("a render command"),
            Err(e) => panic!("{words:?}: {e}"),
        }
    }

    fn fresnel_of(words: &[&str]) -> Result<Fresnel, String> {
        path_settings(&args(words)).map(|(path, _)| path.fresnel)
    }

    #[test]
    fn the_fresnel_options_pick_the_kind_and_its_data() {
        let gold = Metal::Gold.conductor();
        assert_eq!(fresnel_of(&[]), Ok(PathSettings::default().fresnel));
        assert_eq!(fresnel_of(&["--metal", "gold"]), Ok(gold.into()));
        assert_eq!(
            fresnel_of(&["--metal", "gold", "--fresnel", "schlick"]),
            Ok(Schlick::new(gold.f0()).unwrap().into())
        );
        assert_eq!(fresnel_of(&["--metal", "gold", "--fresnel", "f82-tint"]), Ok(F82Tint::matching(&gold).into()));
        let conductor = fresnel_of(&["--eta", "1.5,1,0.5", "--k", "3,2,0"]).unwrap();
        assert_eq!(conductor.kind(), FresnelKind::Conductor);
        assert_eq!(conductor.parameters(), [1.5, 1.0, 0.5, 3.0, 2.0, 0.0]);
        let f82 = fresnel_of(&["--f0", "0.9,0.8,0.7", "--tint", "1,0.9,0.8"]).unwrap();
        assert_eq!(f82.parameters(), [0.9, 0.8, 0.7, 1.0, 0.9, 0.8]);
        assert_eq!(fresnel_of(&["--f0", "0.9,0.8,0.7"]).unwrap().kind(), FresnelKind::Schlick);
        for (bad, names) in [
            (&["--fresnel", "conductor"][..], "--metal"),
            (&["--eta", "0,1,1", "--k", "1,1,1"][..], "eta"),
            (&["--eta", "1,1,1", "--k", "1,-1,1"][..], "k"),
            (&["--f0", "1.5,0.5,0.5"][..], "F0"),
            (&["--fresnel", "schlick", "--tint", "1,1,1"][..], "--tint"),
            (&["--f0", "0.5,0.5,0.5", "--tint", "2,1,1"][..], "tint"),
        ] {
            let error = fresnel_of(bad).unwrap_err();
            assert!(error.contains(names), "{bad:?}: {error}");
        }
        for clash in [&["--metal", "gold", "--eta", "1,1,1", "--k", "1,1,1"][..], &["--eta", "1,1,1"][..]] {
            let line = ["aniso", "render"].iter().chain(clash);
            assert!(Cli::try_parse_from(line).is_err(), "{clash:?}");
        }
    }

    #[test]
    fn roughness_and_anisotropy_set_every_model_through_openpbr_and_the_fit() {
        let (_, settings) = render_settings(&args(&["--roughness", "0.5", "--anisotropy", "0.5"])).unwrap();
        let ggx = Specular::Ggx(Ggx::from_openpbr(0.5, 0.5).unwrap());
        assert_eq!(settings.models.get(ModelKind::Ggx), ggx);
        for kind in [ModelKind::Takagi, ModelKind::Ohira] {
            assert_eq!(settings.models.get(kind), aniso::fit::fit(&ggx, kind).model, "{kind:?}");
        }
        for (bad, needle) in [
            (&["--roughness", "1.5"][..], "roughness"),
            (&["--roughness", "0.5", "--anisotropy", "-0.1"][..], "anisotropy"),
            (&["--roughness", "0.5", "--alpha-u", "0.1"][..], "drop the models' own parameters"),
            (&["--roughness", "0.5", "--a", "2"][..], "drop the models' own parameters"),
        ] {
            let error = render_settings(&args(bad)).unwrap_err();
            assert!(error.contains(needle), "{bad:?}: {error}");
        }
        assert!(Cli::try_parse_from(["aniso", "render", "--anisotropy", "0.5"]).is_err());
    }

    #[test]
    fn rotation_turns_the_scene_s_brush() {
        let mut rotated = args(&["--rotation", "90", "--scene", "plate"]);
        rotated.out = std::env::temp_dir().join("aniso-cli-rotation-test");
        let renderer = prepare(&rotated, SceneKind::Plate).unwrap();
        // The plate is brushed along x; turned by 90 degrees about its normal +y (x towards y x x = -z).
        let tangent = renderer.description().tangent(Vec3::ZERO, Vec3::Y);
        assert!((tangent - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6, "{tangent}");
        rotated.rotation = Some(f32::INFINITY);
        assert!(prepare(&rotated, SceneKind::Plate).err().unwrap().contains("--rotation"));
    }
}
