//! The renderer's images: thread-count independence and a golden image.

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
    for model in [ModelKind::Microfacet, ModelKind::Ohira] {
        let one = renderer.render(model, &small_settings(96, Some(1)), true).unwrap();
        let two = renderer.render(model, &small_settings(96, Some(2)), true).unwrap();
        let three = renderer.render(model, &small_settings(96, Some(3)), true).unwrap();
        assert!(one.image.rgb.iter().zip(&two.image.rgb).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(one.image.rgb.iter().zip(&three.image.rgb).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_eq!(one.highlight, two.highlight);
        assert_eq!(one.rays, three.rays);
    }
}

/// Golden image: the default cylinder, microfacet, 64x64. Tolerance: at most 2/255 on any
/// channel of any pixel and 0.5/255 on average, which absorbs a last-bit change in the
/// sRGB rounding or Embree's traversal order at a silhouette but not a change of shading.
/// Regenerate with `ANISO_BLESS=1 cargo test -p aniso-render --test render golden`.
#[test]
fn golden_cylinder() {
    let renderer = Renderer::new(SceneDescription::new(SceneKind::Cylinder)).unwrap();
    let output = renderer.render(ModelKind::Microfacet, &small_settings(64, None), true).unwrap();
    let got = to_srgb(&output.image);
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/cylinder_microfacet_64.png");
    if std::env::var_os("ANISO_BLESS").is_some() {
        got.save(&path).unwrap();
        return;
    }
    let want = image::open(&path).expect("golden image exists (ANISO_BLESS=1 writes it)").to_rgb8();
    assert_eq!(got.dimensions(), want.dimensions());
    let diffs: Vec<i32> = got.as_raw().iter().zip(want.as_raw()).map(|(&a, &b)| (a as i32 - b as i32).abs()).collect();
    let max = diffs.iter().copied().max().unwrap_or(0);
    let mean = diffs.iter().sum::<i32>() as f64 / diffs.len() as f64;
    assert!(max <= 2 && mean <= 0.5, "golden image differs: max {max}/255, mean {mean:.3}/255");
    // The image is not blank: the highlight is there.
    assert!(got.as_raw().iter().any(|&v| v > 100));
}
