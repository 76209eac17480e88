//! Figures 22, 24 and 25: the specular factor against `theta` on the cylinder's top and side
//! for a fixed light and eye (so a fixed `H`), with `alpha` and `alpha + 180°` marked. One plot
//! per model, as SVG and PNG, drawn with plotters.

use std::path::Path;
use std::sync::OnceLock;

use aniso::cylinder::{self, Face};
use aniso::glam::Vec3;
use aniso::{ModelKind, Specular};
use aniso_render::description;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::{Figure, FigureError, FigureFile, Options, file_path};

/// Plot size in pixels.
pub const SIZE: (u32, u32) = (880, 520);

/// The default scene's distant light and eye, unit length.
pub fn light_eye() -> (Vec3, Vec3) {
    let settings = description::default_scene().settings;
    let light = match settings.light {
        aniso_render::Light::Directional(d) => d.normalize(),
        aniso_render::Light::Point(p) => p.normalize(),
    };
    (light, settings.camera.direction.normalize())
}

/// The data behind a plot: `(theta in degrees, value)` over `samples` steps of a turn, on a face.
/// No hemisphere masking: the models' own values (eq. 9 is 0 where `h_w <= 0`, eq. 32-33).
pub fn curve(model: ModelKind, face: Face, samples: usize) -> Vec<(f32, f32)> {
    let settings = description::default_scene().settings;
    let (light, eye) = light_eye();
    let h = (light + eye).normalize();
    let specular = settings.models.get(model);
    (0..samples)
        .map(|i| {
            let theta = cylinder::sample_angle(i, samples);
            let frame = cylinder::frame(face, theta);
            // The textbook forms: eq. 9 of the half vector, eq. 5 in Ohira's lobe frame.
            let value = match specular {
                Specular::Takagi(microfacet) => microfacet.phi(h, &frame),
                other => other.eval_in_frame(&frame, light, eye),
            };
            (theta.to_degrees(), value)
        })
        .collect()
}

/// `theta` (degrees) of a curve's largest value.
pub fn argmax(curve: &[(f32, f32)]) -> f32 {
    curve.iter().fold((0.0, f32::MIN), |best, &(t, v)| if v > best.1 { (t, v) } else { best }).0
}

static FONT: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers DejaVu Sans (Debian's fonts-dejavu-core) as plotters' "sans-serif".
fn font() -> Result<(), String> {
    FONT.get_or_init(|| {
        const PATHS: [&str; 3] = [
            "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/TTF/DejaVuSans.ttf",
            "/usr/local/share/fonts/DejaVuSans.ttf",
        ];
        let bytes = PATHS.iter().find_map(|p| std::fs::read(p).ok()).ok_or_else(|| {
            "no DejaVu Sans font found (install Debian's fonts-dejavu-core; make setup does)".to_owned()
        })?;
        plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(bytes.into_boxed_slice()))
            .map_err(|_| "DejaVu Sans could not be read".to_owned())
    })
    .clone()
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, model: ModelKind, samples: usize) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (light, eye) = light_eye();
    let alpha = cylinder::alpha((light + eye).normalize()).to_degrees().rem_euclid(360.0);
    let top = curve(model, Face::Top, samples);
    let side = curve(model, Face::Side, samples);
    let peak = top.iter().chain(&side).map(|&(_, v)| v).fold(0.0f32, f32::max).max(1e-6) * 1.1;
    let (name, symbol) = match model {
        ModelKind::Takagi => ("microfacet model, a=1, b=4, c=40", "phi(H), eq. 9"),
        ModelKind::Ohira => ("Ohira's model, p=1, q=4, r=20", "chord along E, eq. 5"),
        other => (other.info().title, other.equation()),
    };
    let error = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(error)?;
    let mut chart = ChartBuilder::on(root)
        .caption(format!("{symbol} on the cylinder, {name}"), ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(0f32..360f32, 0f32..peak)
        .map_err(error)?;
    chart
        .configure_mesh()
        .x_desc("theta (degrees, from x towards z)")
        .y_desc(symbol)
        .axis_desc_style(("sans-serif", 16))
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(error)?;
    let blue = RGBColor(31, 90, 200);
    let red = RGBColor(200, 50, 40);
    chart
        .draw_series(LineSeries::new(top.iter().copied(), blue.stroke_width(2)))
        .map_err(error)?
        .label(format!("top (max at {:.1}°)", argmax(&top)))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], blue.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(side.iter().copied(), red.stroke_width(2)))
        .map_err(error)?
        .label(format!("side (max at {:.1}°)", argmax(&side)))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], red.stroke_width(2)));
    for (label, at) in [("alpha", alpha), ("alpha + 180°", (alpha + 180.0).rem_euclid(360.0))] {
        let grey = RGBColor(90, 90, 90);
        chart
            .draw_series(DashedLineSeries::new(vec![(at, 0.0), (at, peak)], 6, 4, grey.stroke_width(1)))
            .map_err(error)?
            .label(format!("{label} = {at:.1}°"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], grey));
    }
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(error)?;
    root.present().map_err(error)
}

/// Draws a plot of `size` pixels twice, into `<name>.png` and `<name>.svg` in `out`, and
/// returns the two files (PNG first).
pub(crate) fn write_svg_and_png(
    out: &Path,
    name: &str,
    size: (u32, u32),
    draw_svg: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), String>,
    draw_png: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<Vec<FigureFile>, FigureError> {
    let plot_error = |path: &str, message: String| FigureError::Plot { path: path.to_owned(), message };
    font().map_err(|m| plot_error(name, m))?;
    let svg = format!("{name}.svg");
    draw_svg(&SVGBackend::new(&file_path(out, &svg), size).into_drawing_area()).map_err(|m| plot_error(&svg, m))?;
    let png = format!("{name}.png");
    let mut pixels = vec![0u8; (size.0 * size.1 * 3) as usize];
    draw_png(&BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area()).map_err(|m| plot_error(&png, m))?;
    image::RgbImage::from_raw(size.0, size.1, pixels)
        .expect("3 bytes per pixel")
        .save(file_path(out, &png))
        .map_err(|e| plot_error(&png, e.to_string()))?;
    let file = |path: String| FigureFile { path, width: size.0, height: size.1 };
    Ok(vec![file(png), file(svg)])
}

/// Writes the plot of one model as SVG and PNG.
pub fn figure(out: &Path, options: &Options, model: ModelKind) -> Result<Vec<Figure>, FigureError> {
    let name = format!("fig22_24_25_{}", model.label());
    let samples = options.samples;
    let files =
        write_svg_and_png(out, &name, SIZE, |root| draw(root, model, samples), |root| draw(root, model, samples))?;
    let (light, eye) = light_eye();
    let alpha = cylinder::alpha((light + eye).normalize()).to_degrees().rem_euclid(360.0);
    let (top, side) =
        (argmax(&curve(model, Face::Top, options.samples)), argmax(&curve(model, Face::Side, options.samples)));
    let (title, finding) = match model {
        ModelKind::Takagi => (
            "phi(H) against theta, microfacet model",
            "Both maxima sit at alpha (top also at alpha + 180°): eq. 18, eq. 22 and the appendix (eq. 26-31); \
             the side is 0 more than 90° from alpha (eq. 32-33).",
        ),
        ModelKind::Ohira => (
            "Ohira's chord against theta",
            "R is fixed on the top (eq. 24) but turns on the side (eq. 25), so the maxima leave alpha and part.",
        ),
        other => (other.info().title, ""),
    };
    Ok(vec![Figure {
        number: "22, 24, 25".into(),
        title: title.into(),
        caption: format!(
            "Fixed H = normalize(L + E), L = ({:.2}, {:.2}, {:.2}), E = ({:.2}, {:.2}, {:.2}), {} samples of theta. \
             Measured maxima: top {top:.1}°, side {side:.1}°; alpha = {alpha:.1}°. {finding}",
            light.x, light.y, light.z, eye.x, eye.y, eye.z, options.samples
        ),
        files,
    }])
}
