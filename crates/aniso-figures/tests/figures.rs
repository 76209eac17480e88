//! `aniso figures`' output: the index names real images of the stated sizes, every figure is
//! there, the grazing pair differs, and the plots' maxima sit at alpha.

use std::path::PathBuf;

use aniso::ModelKind;
use aniso::cylinder::{self, Face};
use aniso_figures::plots;
use aniso_figures::{Options, generate};

/// A fresh folder for one test (tests run in parallel threads of one process: each removes
/// only its own).
fn out_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("aniso-figures-test-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn index_names_every_figure_and_every_file_decodes_at_its_size() {
    let out = out_dir("index");
    let options = Options { size: 64, exr: true, samples: 720, path_spp: 2 };
    let mut steps = 0;
    let figures = generate(&out, &options, &mut |_| steps += 1).expect("figures are written");
    assert_eq!(steps as u64, aniso_figures::STEPS);
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    for number in [
        "10",
        "15",
        "16",
        "17a",
        "17b",
        "17c",
        "17d",
        "18",
        "19",
        "20",
        "22, 24, 25",
        "26",
        "L1",
        "L2",
        "L3",
        "P1",
        "P2",
        "P3",
        "P4",
    ] {
        assert!(html.contains(&format!("<h2>Figure {number}: ")), "figure {number} is missing from the index");
    }
    assert!(!html.contains("http://") && !html.contains("https://"), "no external resources");
    // The explorer beside the figures, linked from the index.
    assert!(html.contains("href=\"explorer/index.html\""), "the index links the explorer");
    for file in ["index.html", "explorer.js", "data.js"] {
        assert!(out.join("explorer").join(file).is_file(), "explorer/{file} is written");
    }
    // Every <img> of the page: the file exists and has the stated size.
    let mut images = 0;
    for tag in html.split("<img ").skip(1) {
        let attribute = |name: &str| -> String {
            let start = tag.find(&format!("{name}=\"")).expect("attribute") + name.len() + 2;
            tag[start..start + tag[start..].find('"').unwrap()].to_owned()
        };
        let (src, width, height) = (attribute("src"), attribute("width"), attribute("height"));
        let (width, height): (u32, u32) = (width.parse().unwrap(), height.parse().unwrap());
        let path = out.join(&src);
        if src.ends_with(".svg") {
            let svg = std::fs::read_to_string(&path).expect("the SVG exists");
            assert!(
                svg.contains(&format!("width=\"{width}\"")) && svg.contains(&format!("height=\"{height}\"")),
                "{src}"
            );
            assert!(svg.contains("<text"), "{src} has labels");
        } else {
            let image = image::open(&path).unwrap_or_else(|e| panic!("{src} decodes: {e}"));
            assert_eq!((image.width(), image.height()), (width, height), "{src}");
        }
        images += 1;
    }
    // Every figure's files and the explorer's screenshot.
    assert_eq!(images, figures.iter().map(|f| f.files.len()).sum::<usize>() + 1);
    // --exr writes linear EXR next to each rendered PNG.
    let exr = image::open(out.join("fig10a_ohira.exr")).expect("an EXR").to_rgb32f();
    assert_eq!(exr.dimensions(), (64, 64));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn grazing_pair_differs() {
    let out = out_dir("grazing");
    let options = Options { size: 96, exr: false, samples: 360, path_spp: 2 };
    std::fs::create_dir_all(&out).unwrap();
    let figures = aniso_figures::renders::figures_15_16(&out, &options).unwrap();
    assert!(figures[0].caption.contains("largest phi(H)") && figures[1].caption.contains("largest chord is 0.0000"));
    let count_bright = |name: &str| {
        let image = image::open(out.join(name)).unwrap().to_rgb8();
        image.pixels().filter(|p| p.0.iter().any(|&c| c > 60)).count()
    };
    let microfacet = count_bright("fig15_microfacet_grazing.png");
    let ohira = count_bright("fig16_ohira_grazing.png");
    assert!(microfacet > 100, "the microfacet image shows a highlight ({microfacet} bright pixels)");
    assert_eq!(ohira, 0, "the Ohira image has no specular pixel");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn plot_maxima_sit_at_alpha() {
    let samples = 3600;
    let step = 360.0 / samples as f32;
    let (light, eye) = plots::light_eye();
    let alpha = cylinder::alpha((light + eye).normalize()).to_degrees().rem_euclid(360.0);
    let distance = |a: f32, b: f32| ((a - b + 540.0).rem_euclid(360.0) - 180.0).abs();
    let top = plots::argmax(&plots::curve(ModelKind::Takagi, Face::Top, samples));
    let side = plots::argmax(&plots::curve(ModelKind::Takagi, Face::Side, samples));
    assert!(distance(top, alpha).min(distance(top, alpha + 180.0)) <= step, "top max {top}, alpha {alpha}");
    assert!(distance(side, alpha) <= step, "side max {side}, alpha {alpha}");
    // Ohira's maxima leave alpha (figures 22-25's point).
    let ohira_top = plots::argmax(&plots::curve(ModelKind::Ohira, Face::Top, samples));
    assert!(distance(ohira_top, alpha).min(distance(ohira_top, alpha + 180.0)) > 10.0, "Ohira top {ohira_top}");
}

/// Figure P4's numbers say what its images show: the `D cos` sampler's weights blow up at
/// grazing views and the visible normals' stay near 1; each sampler's mean weight is the
/// albedo by cubature; single scattering loses energy and the compensation returns it
/// (`F = 1`: albedo 1, the white furnace).
#[test]
fn scattering_figures_show_bounded_weights_and_the_white_furnace() {
    use aniso::{FacetSampling, Microfacet, Scattering, Specular};
    use aniso_figures::scattering::{VIEWS, view_figures};
    let model = Specular::Takagi(Microfacet::new(1.0, 4.0, 40.0).unwrap());
    let paper = view_figures(model, FacetSampling::Distribution, Scattering::Single);
    let visible = view_figures(model, FacetSampling::VisibleNormals, Scattering::Single);
    let compensated = view_figures(model, FacetSampling::VisibleNormals, Scattering::Compensated);
    assert_eq!(paper.len(), VIEWS.len());
    for rows in [&paper, &visible, &compensated] {
        for row in rows.iter() {
            // 65536 stratified samples: within 2% of the converged integral.
            assert!((row.mean_weight - row.albedo).abs() <= 0.02 * row.albedo, "{row:?}");
        }
    }
    let grazing = VIEWS.len() - 1;
    assert!(paper[grazing].largest_weight > 20.0, "D cos at 89°: {:?}", paper[grazing]);
    assert!(visible.iter().all(|row| row.largest_weight <= 1.35), "{visible:?}");
    assert!(visible[0].albedo < 0.95, "single scattering loses energy: {:?}", visible[0]);
    assert!(compensated.iter().all(|row| (row.albedo - 1.0).abs() <= 3e-3), "{compensated:?}");
    // The mixture of the two lobes keeps the weights bounded, though not by G2 / G1 alone.
    for (single, both) in visible.iter().zip(&compensated) {
        assert!(both.largest_weight <= 2.0 && both.albedo > single.albedo, "{single:?} {both:?}");
    }
}
