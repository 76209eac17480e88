//! The renderer's images: thread-count independence and a golden image.

use aniso::glam::DVec3;
use aniso_render::output::to_srgb;
use aniso_render::{ModelKind, Renderer, SceneDescription, SceneKind, description};

fn small_settings(size: usize, threads: Option<usize>) -> aniso_render::Settings {
    let mut settings = description::default_scene().settings;
    settings.width = size;
    settings.height = size;
    settings.threads = threads;
    settings
}

#[test]
fn images_do_not_depend_on_the_thread_count() {
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).unwrap();
    for model in [ModelKind::Takagi, ModelKind::Ohira] {
        let one = renderer.render(model, &small_settings(96, Some(1)), true).unwrap();
        let two = renderer.render(model, &small_settings(96, Some(2)), true).unwrap();
        let three = renderer.render(model, &small_settings(96, Some(3)), true).unwrap();
        assert!(one.image.rgb.iter().zip(&two.image.rgb).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(one.image.rgb.iter().zip(&three.image.rgb).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_eq!(one.highlight, two.highlight);
        assert_eq!(one.rays, three.rays);
    }
}

/// Golden images, 64x64: the default cylinder under both models, a plastic finish, and a
/// point light. Tolerance: at most 2/255 on any channel of any pixel and 0.5/255 on average,
/// which absorbs a last-bit change in the sRGB rounding or Embree's traversal order at a
/// silhouette but not a change of shading. They guard against regressions; they are not
/// evidence of correctness (the paper's tests are). Regenerate after an intended change with
/// `ANISO_BLESS=1 cargo test -p aniso-render --test render golden`.
#[test]
fn golden_images() {
    let cylinder = SceneDescription::new(SceneKind::Cylinder);
    let mut plastic = SceneDescription::new(SceneKind::Cylinder);
    plastic.finish = aniso_render::scene::Finish::Plastic(aniso::glam::Vec3::new(0.7, 0.15, 0.1));
    let mut point = small_settings(64, None);
    point.light = aniso_render::Light::Point(aniso::glam::Vec3::new(1.5, 2.5, 1.0));
    point.camera.fov_degrees = Some(40.0);
    point.camera.distance = 4.0;
    let cases = [
        ("cylinder_microfacet_64", &cylinder, ModelKind::Takagi, small_settings(64, None)),
        ("cylinder_ohira_64", &cylinder, ModelKind::Ohira, small_settings(64, None)),
        ("cylinder_plastic_microfacet_64", &plastic, ModelKind::Takagi, small_settings(64, None)),
        ("cylinder_point_light_microfacet_64", &cylinder, ModelKind::Takagi, point),
    ];
    for (name, description, model, settings) in cases {
        let renderer = Renderer::new(description.clone()).unwrap();
        let output = renderer.render(model, &settings, true).unwrap();
        let got = to_srgb(&output.image);
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/golden/{name}.png"));
        if std::env::var_os("ANISO_BLESS").is_some() {
            got.save(&path).unwrap();
            continue;
        }
        let want = image::open(&path).expect("golden image exists (ANISO_BLESS=1 writes it)").to_rgb8();
        assert_eq!(got.dimensions(), want.dimensions(), "{name}");
        let diffs: Vec<i32> =
            got.as_raw().iter().zip(want.as_raw()).map(|(&a, &b)| (a as i32 - b as i32).abs()).collect();
        let max = diffs.iter().copied().max().unwrap_or(0);
        let mean = diffs.iter().sum::<i32>() as f64 / diffs.len() as f64;
        assert!(max <= 2 && mean <= 0.5, "{name} differs from its golden image: max {max}/255, mean {mean:.3}/255");
        // The image is not blank: a highlight is there.
        assert!(got.as_raw().iter().any(|&v| v > 100), "{name} has no highlight");
    }
}

/// Ohira's eq. 1-5 in `f64` on the cylinder (`M = (sin t, 0, -cos t)`, eq. 23): the `theta`,
/// in steps of 0.01 degrees, of the largest chord where the light and the eye are above.
fn ohira_centre_f64(side: bool, (p, q, r): (f64, f64, f64), light: DVec3, eye: DVec3) -> Option<f64> {
    let (l, e) = (light.normalize(), eye.normalize());
    let mut best: Option<(f64, f64)> = None;
    for i in 0..36000 {
        let theta = (i as f64 / 100.0).to_radians();
        let n = if side { DVec3::new(theta.cos(), 0.0, theta.sin()) } else { DVec3::Y };
        if n.dot(l) <= 0.0 || n.dot(e) <= 0.0 {
            continue;
        }
        let w = (n * (2.0 * n.dot(l)) - l).normalize();
        let v = w.cross(DVec3::new(theta.sin(), 0.0, -theta.cos())).normalize();
        let x = DVec3::new(e.dot(v.cross(w)), e.dot(v), e.dot(w));
        let chord =
            if x.z > 0.0 { 2.0 * (x.z / r) / ((x.x / p).powi(2) + (x.y / q).powi(2) + (x.z / r).powi(2)) } else { 0.0 };
        if chord > 0.0 && best.is_none_or(|(_, top)| chord > top) {
            best = Some((theta, chord));
        }
    }
    best.map(|(theta, _)| theta.to_degrees())
}

#[test]
fn rendered_ohira_centres_match_an_f64_argmax() {
    // The default render's highlight centres, as `aniso render` prints them, within 0.5
    // degrees of the textbook's (the top folded into the half-turn nearest the side).
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).unwrap();
    let settings = description::default_scene().settings;
    let output = renderer.render(ModelKind::Ohira, &settings, true).unwrap();
    let (top, side) = output.highlight.degrees(settings.alpha().unwrap());
    let aniso_render::Light::Directional(light) = settings.light else { panic!("the default light is distant") };
    let (light, eye) = (light.as_dvec3(), settings.camera.direction.as_dvec3());
    let o = settings.models.ohira();
    let params = (o.p() as f64, o.q() as f64, o.r() as f64);
    let want_side = ohira_centre_f64(true, params, light, eye).unwrap();
    let want_top = ohira_centre_f64(false, params, light, eye).unwrap();
    let (top, side) = (top.unwrap() as f64, side.unwrap() as f64);
    let turn = |d: f64| (d + 540.0).rem_euclid(360.0) - 180.0;
    let top_off = turn(top - want_top).abs().min(turn(top - want_top - 180.0).abs());
    assert!(turn(side - want_side).abs() <= 0.5, "side: rendered {side}, textbook {want_side}");
    assert!(top_off <= 0.5, "top: rendered {top}, textbook {want_top}");
}
