//! The `aniso` command line: renders the paper's brushed cylinder (and other brushed scenes) with the microfacet
//! model and Ohira's model. Errors are messages with exit code 2.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use aniso::glam::Vec3;
use aniso::{Microfacet, Ohira, Specular};
use aniso_render::environment::Environment;
use aniso_render::integrator::path::PathSettings;
use aniso_render::output::{write_exr, write_hdr, write_png, write_side_by_side};
use aniso_render::{Light, ModelKind, Renderer, SceneDescription, SceneKind, Settings, description};
use clap::builder::TypedValueParser;
use clap::{Parser, Subcommand};

/// Prints a line to standard output; a closed pipe (`aniso render | head`) is not an error.
macro_rules! say {
    ($($arg:tt)*) => {
        let _ = writeln!(std::io::stdout(), $($arg)*);
    };
}

/// The command line.
#[derive(Parser)]
#[command(name = "aniso", version, about = "Anisotropic reflection of brushed surfaces (Takagi et al.)")]
pub struct Cli {
    #[command(subcommand)]
    /// The subcommand.
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand)]
pub enum Command {
    /// Render a brushed scene with one or both models (default: the paper's cylinder, both).
    #[command(after_help = "Examples:
  aniso render                                  # out/cylinder_{microfacet,ohira,compare}.png
  aniso render --scene knob --model microfacet --width 1024 --height 1024
  aniso render --a 0.5 --b 8 --c 60 --light 1,0.3,0.2 --eye 0.3,0.4,1 --exr
  aniso render --scene record --point-light 2,3,1 --fov 35 --distance 4 --out renders")]
    Render(Box<RenderArgs>),
    /// Regenerate every figure of the paper into a folder with an index.html.
    #[command(after_help = "Examples:
  aniso figures                       # figures/index.html and its images
  aniso figures --out /tmp/figs --size 160 --exr")]
    Figures(FiguresArgs),
    /// Compare two images of the same size; exit 1 when they differ beyond the tolerance.
    #[command(after_help = "Example:
  aniso compare out/cylinder_microfacet.png out/cpp_host_microfacet.png")]
    Compare(CompareArgs),
    /// Write the path tracer's built-in studio environment as a lat-long `.hdr` or `.exr` file
    /// (to edit, or to give another renderer the same light).
    #[command(after_help = "Example:
  aniso environment --out studio.exr && aniso render --integrator path --env studio.exr")]
    Environment(EnvironmentArgs),
}

/// The options of `aniso environment`.
#[derive(clap::Args)]
pub struct EnvironmentArgs {
    /// The file to write: Radiance RGBE (`.hdr`) or OpenEXR (`.exr`), by its extension.
    #[arg(long)]
    out: PathBuf,
}

/// Writes the built-in studio.
fn environment(args: EnvironmentArgs) -> Result<(), String> {
    let image = Environment::studio().to_image();
    let extension = args.out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let written = match extension.as_deref() {
        Some("hdr") => write_hdr(&image, &args.out),
        Some("exr") => write_exr(&image, &args.out),
        _ => return Err(format!("--out {}: the file must end in .hdr or .exr", args.out.display())),
    };
    written.map_err(|e| e.to_string())?;
    say!("wrote {} ({}x{} texels, the studio of --env studio)", args.out.display(), image.width, image.height);
    Ok(())
}

/// The options of `aniso figures`.
#[derive(clap::Args)]
pub struct FiguresArgs {
    /// Output folder.
    #[arg(long, default_value = "figures")]
    out: PathBuf,
    /// Edge of each render in pixels.
    #[arg(long, default_value_t = 320)]
    size: usize,
    /// Also write linear EXR next to each rendered PNG.
    #[arg(long)]
    exr: bool,
    /// Samples per pixel of the path-traced renders.
    #[arg(long, default_value_t = 64)]
    path_spp: u32,
}

fn figures(args: FiguresArgs) -> Result<(), String> {
    if !(16..=4096).contains(&args.size) {
        return Err(format!("--size must be from 16 to 4096 pixels, got {}", args.size));
    }
    if args.path_spp == 0 {
        return Err("--path-spp must be at least 1".to_owned());
    }
    let options =
        aniso_figures::Options { size: args.size, exr: args.exr, path_spp: args.path_spp, ..Default::default() };
    // Drawn on standard error, and hidden when that is not a terminal.
    let bar = indicatif::ProgressBar::new(aniso_figures::STEPS);
    bar.set_style(indicatif::ProgressStyle::with_template("{bar:32} {pos}/{len} {msg}").map_err(|e| e.to_string())?);
    let start = std::time::Instant::now();
    let made = aniso_figures::generate(&args.out, &options, &mut |step| {
        bar.set_message(step.to_owned());
        bar.inc(1);
    })
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let files: usize = made.iter().map(|f| f.files.len()).sum();
    say!(
        "wrote {} figures ({files} files) and {} in {:.1} s",
        made.len(),
        args.out.join("index.html").display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The options of `aniso compare`.
#[derive(clap::Args)]
pub struct CompareArgs {
    /// The reference image.
    reference: PathBuf,
    /// The image to check.
    candidate: PathBuf,
    /// Largest mean absolute difference per channel, in 1/255.
    #[arg(long, default_value_t = 0.5)]
    max_mean: f64,
    /// A channel is "off" when it differs by more than this many 1/255.
    #[arg(long, default_value_t = 2)]
    threshold: u8,
    /// Largest share of pixels with a channel off.
    #[arg(long, default_value_t = 0.01)]
    max_share: f64,
    /// Largest difference of any channel of any pixel, in 1/255.
    #[arg(long, default_value_t = 8)]
    max_diff: u8,
}

/// Whether the images agree; the statistics line is printed either way.
fn compare(args: CompareArgs) -> Result<bool, String> {
    let open = |path: &PathBuf| {
        aniso_render::output::open_rgb8(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let (reference, candidate) = (open(&args.reference)?, open(&args.candidate)?);
    let stats = aniso_render::output::difference(&reference, &candidate, args.threshold).map_err(|e| e.to_string())?;
    say!(
        "compare: mean {:.3}/255, max {}/255, {:.3}% of pixels off by more than {}/255",
        stats.mean,
        stats.max,
        100.0 * stats.share_off,
        args.threshold
    );
    Ok(stats.mean <= args.max_mean && stats.share_off <= args.max_share && stats.max <= args.max_diff)
}

/// The models `--model` chose.
#[derive(Debug, Clone)]
pub struct ModelChoice(Vec<ModelKind>);

/// `--model`: a model's name (`ModelKind::name`) or `both`, from the core's one list.
fn model_parser() -> impl clap::builder::TypedValueParser<Value = ModelChoice> {
    let names = ModelKind::ALL.map(ModelKind::name).into_iter().chain(["both"]);
    clap::builder::PossibleValuesParser::new(names)
        .map(|name| ModelChoice(ModelKind::from_name(&name).map_or_else(|| ModelKind::ALL.to_vec(), |kind| vec![kind])))
}

/// `--scene`: a scene's name (`SceneKind::name`).
fn scene_parser() -> impl clap::builder::TypedValueParser<Value = SceneKind> {
    clap::builder::PossibleValuesParser::new(SceneKind::ALL.map(SceneKind::name))
        .map(|name| SceneKind::from_name(&name).expect("a listed scene"))
}

fn vector(text: &str) -> Result<Vec3, String> {
    let parts: Result<Vec<f32>, _> = text.split(',').map(|p| p.trim().parse::<f32>()).collect();
    match parts {
        Ok(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) && v.iter().any(|&x| x != 0.0) => {
            Ok(Vec3::new(v[0], v[1], v[2]))
        }
        _ => Err(format!("expected three finite numbers x,y,z not all zero, got `{text}`")),
    }
}

/// The options of `aniso render`.
#[derive(clap::Args)]
#[command(allow_negative_numbers = true)]
pub struct RenderArgs {
    /// Which model shades the image (microfacet: eq. 9; ohira: eq. 5), or both side by side.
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
    /// Microfacet semi-axis along the scratches (eq. 6).
    #[arg(long)]
    a: Option<f32>,
    /// Microfacet semi-axis across the scratches.
    #[arg(long)]
    b: Option<f32>,
    /// Microfacet semi-axis along the normal.
    #[arg(long)]
    c: Option<f32>,
    /// Ohira's semi-axis along U (eq. 5) [default: a].
    #[arg(long)]
    p: Option<f32>,
    /// Ohira's semi-axis along V [default: b].
    #[arg(long)]
    q: Option<f32>,
    /// Ohira's semi-axis along R [default: c/2].
    #[arg(long)]
    r: Option<f32>,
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
    #[arg(long, value_parser = ["direct", "path"], default_value = "direct")]
    integrator: String,
    /// Path tracing: samples per pixel.
    #[arg(long, default_value_t = 64)]
    spp: u32,
    /// Path tracing: bounces at most (1: direct light only).
    #[arg(long, default_value_t = 5)]
    max_depth: u32,
    /// Path tracing: the conductor's Schlick F0 as R,G,B [default: aluminium].
    #[arg(long, value_parser = vector, conflicts_with = "metal")]
    f0: Option<Vec3>,
    /// Path tracing: a measured metal for F0.
    #[arg(long, value_parser = ["aluminium", "steel", "chrome", "gold", "copper"])]
    metal: Option<String>,
    /// Path tracing: `studio` (built in) or a lat-long Radiance .hdr or OpenEXR file.
    #[arg(long, default_value = "studio")]
    env: String,
    /// Path tracing: a diffuse ground under the object.
    #[arg(long, value_parser = ["on", "off"], default_value = "on")]
    ground: String,
    /// Path tracing: radiance of the scene's distant or point light (0: the environment only).
    #[arg(long, default_value_t = 0.0)]
    light_intensity: f32,
}

/// The path tracer's settings and environment from `aniso render`'s options.
pub fn path_settings(args: &RenderArgs) -> Result<(PathSettings, Environment), String> {
    let mut path =
        PathSettings { spp: args.spp, max_depth: args.max_depth, ground: args.ground == "on", ..Default::default() };
    if path.spp == 0 || path.max_depth == 0 {
        return Err(format!("--spp and --max-depth must be at least 1, got {} and {}", args.spp, args.max_depth));
    }
    if let Some(f0) = args.f0 {
        path.f0 = f0;
    }
    if let Some(name) = &args.metal {
        path.f0 = aniso::Metal::from_name(name).ok_or_else(|| format!("unknown metal {name}"))?.f0();
    }
    aniso::bsdf::Schlick::new(path.f0).map_err(|e| format!("--f0: {e}"))?;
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
    let file = settings.models.microfacet();
    let microfacet =
        Microfacet::new(args.a.unwrap_or(file.a()), args.b.unwrap_or(file.b()), args.c.unwrap_or(file.c()))
            .map_err(|e| e.to_string())?;
    let matched = if args.a.is_some() || args.b.is_some() || args.c.is_some() {
        Ohira::matched_to(&microfacet).map_err(|e| e.to_string())?
    } else {
        settings.models.ohira()
    };
    let ohira = Ohira::new(args.p.unwrap_or(matched.p()), args.q.unwrap_or(matched.q()), args.r.unwrap_or(matched.r()))
        .map_err(|e| e.to_string())?;
    settings.models.set(Specular::Takagi(microfacet));
    settings.models.set(Specular::Ohira(ohira));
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

/// Writes `display` as `<stem>.png` and, with `--exr`, `linear` as `<stem>.exr`.
fn write_images(
    args: &RenderArgs,
    stem: &str,
    display: &aniso_render::Image,
    linear: &aniso_render::Image,
) -> Result<(), String> {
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

/// Writes the labelled images side by side as `<stem>.png`.
fn write_comparison(args: &RenderArgs, stem: &str, labelled: &[(&str, &aniso_render::Image)]) -> Result<(), String> {
    let compare = args.out.join(format!("{stem}.png"));
    write_side_by_side(labelled, &compare).map_err(|e| e.to_string())?;
    say!("wrote {}", compare.display());
    Ok(())
}

fn render(args: RenderArgs) -> Result<(), String> {
    if args.integrator == "path" {
        return render_path(args);
    }
    let (kind, settings) = render_settings(&args)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create output folder {}: {e}", args.out.display()))?;

    let renderer = Renderer::new(SceneDescription::new(kind)).map_err(|e| e.to_string())?;
    let mut images = Vec::new();
    for &model in &args.model.0 {
        let output = renderer.render(model, &settings, true).map_err(|e| e.to_string())?;
        let seconds = output.elapsed.as_secs_f64();
        say!(
            "rendered {}x{} in {:.1} ms ({:.2} Mrays/s)",
            settings.width,
            settings.height,
            seconds * 1e3,
            output.rays as f64 / seconds / 1e6
        );
        let stem = format!("{}_{}", kind.name(), model.name());
        write_images(&args, &stem, &output.image, &output.image)?;
        images.push((model, output));
    }
    if kind == SceneKind::Cylinder
        && let Some(alpha) = settings.alpha()
    {
        let degrees = |theta: Option<f32>| theta.map_or("none".to_owned(), |t| format!("{t:.1}"));
        for (model, output) in &images {
            let (top, side) = output.highlight.degrees(alpha);
            say!(
                "highlight {}: top={} side={} alpha={:.1}",
                model.name(),
                degrees(top),
                degrees(side),
                alpha.to_degrees()
            );
        }
    }
    if images.len() == 2 {
        let labelled: Vec<_> = images.iter().map(|(model, output)| (model.name(), &output.image)).collect();
        write_comparison(&args, &format!("{}_compare", kind.name()), &labelled)?;
    }
    Ok(())
}

fn render_path(args: RenderArgs) -> Result<(), String> {
    let (kind, mut settings) = render_settings(&args)?;
    if args.exposure.is_none() {
        settings.exposure = 1.0;
    }
    let (path, environment) = path_settings(&args)?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create output folder {}: {e}", args.out.display()))?;
    let renderer = Renderer::new(SceneDescription::new(kind)).map_err(|e| e.to_string())?;
    let mut images = Vec::new();
    for &model in &args.model.0 {
        // Drawn on standard error, and hidden when that is not a terminal.
        let tiles = settings.width.div_ceil(aniso_render::integrator::TILE)
            * settings.height.div_ceil(aniso_render::integrator::TILE);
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
        let stem = format!("{}_{}_path", kind.name(), model.name());
        let display = aniso_render::output::tone_mapped(&output.image, settings.exposure);
        write_images(&args, &stem, &display, &output.image)?;
        let tiles = args.out.join(format!("{stem}_tiles.txt"));
        std::fs::write(&tiles, output.tile_statistics())
            .map_err(|e| format!("cannot write {}: {e}", tiles.display()))?;
        images.push((model, display));
    }
    if images.len() == 2 {
        let labelled: Vec<_> = images.iter().map(|(model, image)| (model.name(), image)).collect();
        write_comparison(&args, &format!("{}_path_compare", kind.name()), &labelled)?;
    }
    Ok(())
}

/// Runs the command line `args` (the first is the program name).
pub fn run<I, T>(args: I) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = Cli::parse_from(args);
    // A bad `ANISO_SIMD` is reported once, before any work.
    let result = aniso::simd::active_level().map_err(|e| e.to_string()).and_then(|_| match cli.command {
        Command::Render(args) => render(*args).map(|()| true),
        Command::Figures(args) => figures(args).map(|()| true),
        Command::Compare(args) => compare(args),
        Command::Environment(args) => environment(args).map(|()| true),
    });
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(message) => {
            eprintln!("aniso: error: {message}");
            ExitCode::from(2)
        }
    }
}
