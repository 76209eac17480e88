//! The path tracer against independent values: the three estimators of direct light agree
//! tile by tile, a white furnace equals the BSDF's directional albedo by quadrature, and the
//! image does not depend on the thread count.

use aniso::glam::Vec3;
use aniso::{BsdfOptions, Microfacet, Ohira, Scattering, Specular};
use aniso_render::environment::Environment;
use aniso_render::integrator::path::{PathOutput, PathSettings, Strategy};
use aniso_render::{ModelKind, Renderer, SceneDescription, SceneKind, Settings, description};

fn settings(size: usize, models: &[Specular]) -> Settings {
    let mut settings = description::default_scene().settings;
    settings.width = size;
    settings.height = size;
    for &model in models {
        settings.models.set(model);
    }
    settings
}

/// Both models with the default parameters and with a sharp lobe (`a = 0.1`).
fn parameter_sets() -> Vec<(&'static str, Vec<Specular>)> {
    let sharp = Microfacet::new(0.1, 4.0, 40.0).unwrap();
    vec![
        ("default", vec![]),
        ("sharp", vec![Specular::Takagi(sharp), Specular::Ohira(Ohira::matched_to(&sharp).unwrap())]),
    ]
}

fn render(
    renderer: &Renderer,
    model: ModelKind,
    settings: &Settings,
    path: &PathSettings,
    env: &Environment,
) -> PathOutput {
    renderer.render_path(model, settings, path, env, &|| {}).unwrap()
}

/// Per tile: the mean over its pixels of each channel and its standard error.
fn tile_means(output: &PathOutput) -> Vec<([f64; 3], [f64; 3])> {
    output.tiles().iter().map(|tile| (tile.mean, tile.error)).collect()
}

#[test]
fn bsdf_sampling_light_sampling_and_mis_agree_in_every_tile() {
    let environment = Environment::studio();
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).unwrap();
    for (name, models) in parameter_sets() {
        let settings = settings(32, &models);
        for model in [ModelKind::Takagi, ModelKind::Ohira] {
            let run = |strategy, spp| {
                let path = PathSettings { spp, max_depth: 1, strategy, ground: false, ..Default::default() };
                tile_means(&render(&renderer, model, &settings, &path, &environment))
            };
            let (mis, light, bsdf) = (run(Strategy::Mis, 64), run(Strategy::Light, 64), run(Strategy::Bsdf, 256));
            for (label, other) in [("light", &light), ("bsdf", &bsdf)] {
                for (tile, ((a, ea), (b, eb))) in mis.iter().zip(other.iter()).enumerate() {
                    for k in 0..3 {
                        let bound = 4.0 * (ea[k] * ea[k] + eb[k] * eb[k]).sqrt();
                        assert!(
                            (a[k] - b[k]).abs() <= bound,
                            "{name} {model:?} tile {tile} channel {k}: MIS {} vs {label} {} (4 SE = {bound})",
                            a[k],
                            b[k]
                        );
                    }
                }
            }
        }
    }
}

/// The furnace test's bounds, Sidak-corrected for a 1% chance of a false alarm in the whole
/// test: per pixel over about 150 pixels (two-sided `z` 3.9; a plain 3 SE per pixel fails
/// by chance for about one seed in three), per case for the sum over the pixels (6 cases:
/// 3.2).
const PIXEL_Z: f64 = 4.0;
const SUM_Z: f64 = 3.2;

#[test]
fn a_white_furnace_gives_the_directional_albedo() {
    let environment = Environment::uniform(Vec3::ONE);
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).unwrap();
    for (name, models) in parameter_sets() {
        let settings = settings(24, &models);
        // The paper's single scattering, whose albedo is below 1, and Takagi's with the energy
        // compensation, whose albedo is 1 (within the 2e-3 of its table, 3e-3 at grazing).
        let cases = [
            (ModelKind::Takagi, Scattering::Single),
            (ModelKind::Ohira, Scattering::Single),
            (ModelKind::Takagi, Scattering::Compensated),
        ];
        for (model, scattering) in cases {
            let fresnel = aniso::bsdf::Schlick::new(Vec3::ONE).unwrap();
            let path = PathSettings {
                spp: 256,
                max_depth: 1,
                ground: false,
                fresnel: fresnel.into(),
                scattering,
                jitter: false,
                ..Default::default()
            };
            let output = render(&renderer, model, &settings, &path, &environment);
            let options = BsdfOptions::default().with_scattering(scattering);
            let bsdf = aniso::Bsdf::with_options(settings.models.get(model), fresnel, options);
            let (mut checked, mut sum, mut variance) = (0, 0.0, 0.0);
            for y in (1..settings.height).step_by(3) {
                for x in (1..settings.width).step_by(3) {
                    let Some([normal, tangent, view]) = renderer.shading_point(&settings, x, y).unwrap() else {
                        continue;
                    };
                    let albedo = bsdf.albedo(normal, tangent, view).x;
                    let at = 3 * (y * settings.width + x);
                    let (value, error) = (f64::from(output.image.rgb[at]), f64::from(output.variance.rgb[at]).sqrt());
                    assert!(
                        value <= 1.0 + PIXEL_Z * error,
                        "{name} {model:?} pixel ({x}, {y}): {value} > 1 + {PIXEL_Z} SE"
                    );
                    assert!(
                        (value - albedo).abs() <= PIXEL_Z * error + 1e-4,
                        "{name} {model:?} {scattering:?} pixel ({x}, {y}): furnace {value} +- {error} vs albedo {albedo}"
                    );
                    if scattering == Scattering::Compensated {
                        assert!(
                            (value - 1.0).abs() <= PIXEL_Z * error + 3e-3,
                            "{name} {model:?} compensated pixel ({x}, {y}): furnace {value} +- {error}, not 1"
                        );
                    }
                    (checked, sum, variance) = (checked + 1, sum + value - albedo, variance + error * error);
                }
            }
            // A bias too small for one pixel shows in the sum over all of them.
            let z = sum / variance.sqrt();
            assert!(z.abs() <= SUM_Z, "{name} {model:?} {scattering:?}: the pixels' differences sum to {z} SE");
            assert!(checked > 20, "{name} {model:?}: only {checked} pixels on the object");
        }
    }
}

#[test]
fn path_traced_images_do_not_depend_on_the_thread_count() {
    let environment = Environment::studio();
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).unwrap();
    let path = PathSettings { spp: 4, light_intensity: 2.0, ..Default::default() };
    let mut images = Vec::new();
    for threads in [Some(1), Some(2), Some(3)] {
        let mut settings = settings(40, &[]);
        settings.threads = threads;
        images.push(render(&renderer, ModelKind::Takagi, &settings, &path, &environment));
    }
    for other in &images[1..] {
        assert!(images[0].image.rgb.iter().zip(&other.image.rgb).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_eq!(images[0].rays, other.rays);
    }
}

/// A 64 px path-traced golden image of each model (the cylinder on the ground in the studio,
/// 16 spp, tone-mapped): compared by statistics, every 16 px tile's mean per channel within
/// 3/255 and the whole image's within 1/255, which absorbs the last bits that differ between
/// SIMD levels but not a change of the integrator. A regression guard, not evidence (the
/// estimator and furnace tests are). Regenerate with
/// `ANISO_BLESS=1 cargo test -p aniso-render --test path golden`.
#[test]
fn golden_path_traced_images() {
    let environment = Environment::studio();
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).unwrap();
    let path = PathSettings { spp: 16, ..Default::default() };
    for model in [ModelKind::Takagi, ModelKind::Ohira] {
        let output = render(&renderer, model, &settings(64, &[]), &path, &environment);
        let got = aniso_render::output::to_srgb(&aniso_render::output::tone_mapped(&output.image, 1.0));
        let name = format!("cylinder_{}_path_64", model.label());
        let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/golden/{name}.png"));
        if std::env::var_os("ANISO_BLESS").is_some() {
            got.save(&file).unwrap();
            continue;
        }
        let want = image::open(&file).expect("golden image exists (ANISO_BLESS=1 writes it)").to_rgb8();
        assert_eq!(got.dimensions(), want.dimensions(), "{name}");
        let mean = |image: &image::RgbImage, x0: u32, y0: u32, size: u32, k: usize| {
            let mut sum = 0.0;
            for y in y0..y0 + size {
                for x in x0..x0 + size {
                    sum += f64::from(image.get_pixel(x, y)[k]);
                }
            }
            sum / f64::from(size * size)
        };
        for k in 0..3 {
            let (a, b) = (mean(&got, 0, 0, 64, k), mean(&want, 0, 0, 64, k));
            assert!((a - b).abs() <= 1.0, "{name} channel {k}: image mean {a:.2} vs golden {b:.2}");
            for (x0, y0) in (0..4).flat_map(|ty| (0..4).map(move |tx| (16 * tx, 16 * ty))) {
                let (a, b) = (mean(&got, x0, y0, 16, k), mean(&want, x0, y0, 16, k));
                assert!((a - b).abs() <= 3.0, "{name} tile ({x0}, {y0}) channel {k}: mean {a:.2} vs golden {b:.2}");
            }
        }
        assert!(got.as_raw().iter().any(|&v| v > 150), "{name} shows no highlight");
    }
}
