//! Beyond the paper: the three BSDF lobes at matched widths, `f cos(theta_L)` with `F = 1` in
//! the planes along and across the scratches, for one eye direction. Takagi at the paper's
//! `(a, b, c)`, Ohira's lobe matched to it (`Ohira::matched_to`) and GGX matched by the
//! half-width of `D` (`Ggx::matched_to`): equal widths, so the plot shows where the tails part.

use std::path::Path;

use aniso::glam::Vec3;
use aniso::{Bsdf, Ggx, Microfacet, Ohira, Specular};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plots::write_svg_and_png;
use crate::{Figure, FigureError, Options};

/// Plot size in pixels: two panels side by side.
const SIZE: (u32, u32) = (1200, 480);

/// The eye's angle from the normal, in the plane of each panel.
const VIEW_DEGREES: f32 = 30.0;

/// The three BSDFs, by their labels, with `F = 1`.
fn lobes() -> Result<Vec<(&'static str, Bsdf)>, aniso::ParamError> {
    let takagi = Microfacet::default();
    let white = aniso::bsdf::Schlick::new(Vec3::ONE)?;
    Ok(vec![
        ("Takagi (1, 4, 40)", Bsdf::with_fresnel(Specular::Takagi(takagi), white)),
        ("Ohira (1, 4, 20)", Bsdf::with_fresnel(Specular::Ohira(Ohira::matched_to(&takagi)?), white)),
        ("GGX matched", Bsdf::with_fresnel(Specular::Ggx(Ggx::matched_to(&takagi)?), white)),
    ])
}

/// `(theta_L in degrees, f cos theta_L)` with the eye and the light in the plane through the
/// normal `z` and `axis` (the scratches run along `x`): the eye at `-VIEW_DEGREES`.
fn curve(bsdf: &Bsdf, axis: Vec3, samples: usize) -> Vec<(f32, f32)> {
    let direction = |degrees: f32| {
        let t = degrees.to_radians();
        axis * t.sin() + Vec3::Z * t.cos()
    };
    let view = direction(-VIEW_DEGREES);
    (0..=samples)
        .map(|i| {
            let degrees = -89.0 + 178.0 * i as f32 / samples as f32;
            let light = direction(degrees);
            (degrees, bsdf.eval(Vec3::Z, Vec3::X, light, view).x * light.z)
        })
        .collect()
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, samples: usize) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let error = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let lobes = lobes().map_err(|e| e.to_string())?;
    root.fill(&WHITE).map_err(error)?;
    let colours = [RGBColor(31, 90, 200), RGBColor(200, 50, 40), RGBColor(30, 150, 60)];
    let panels = root.split_evenly((1, 2));
    for (panel, (axis, plane)) in
        panels.iter().zip([(Vec3::X, "along the scratches"), (Vec3::Y, "across the scratches")])
    {
        let curves: Vec<Vec<(f32, f32)>> = lobes.iter().map(|(_, bsdf)| curve(bsdf, axis, samples)).collect();
        let peak = curves.iter().flatten().map(|&(_, v)| v).fold(0.0f32, f32::max).max(1e-6);
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("f cos, F = 1, plane {plane}, eye at {VIEW_DEGREES}°"), ("sans-serif", 20))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(-90f32..90f32, (peak * 1e-5..peak * 2.0).log_scale())
            .map_err(error)?;
        chart
            .configure_mesh()
            .x_desc("theta_L (degrees)")
            .y_desc("f cos theta_L (per sr)")
            .axis_desc_style(("sans-serif", 15))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(error)?;
        for ((label, _), (points, colour)) in lobes.iter().zip(curves.iter().zip(colours)) {
            let floor = peak * 1e-5;
            let visible = points.iter().map(move |&(t, v)| (t, v.max(floor)));
            chart
                .draw_series(LineSeries::new(visible, colour.stroke_width(2)))
                .map_err(error)?
                .label(*label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 13))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(error)?;
    }
    root.present().map_err(error)
}

/// Writes the figure as SVG and PNG.
pub fn figure(out: &Path, options: &Options) -> Result<Vec<Figure>, FigureError> {
    let samples = options.samples.min(3600);
    let files = write_svg_and_png(out, "lobes_matched", SIZE, |root| draw(root, samples), |root| draw(root, samples))?;
    let ggx = Ggx::matched_to(&Microfacet::default())
        .map_err(|e| FigureError::Plot { path: "lobes_matched".into(), message: e.to_string() })?;
    Ok(vec![Figure {
        number: "L1".into(),
        title: "Beyond the paper: the three BSDF lobes at matched widths".into(),
        caption: format!(
            "f cos(theta_L) with F = 1 (log scale) for the eye {VIEW_DEGREES}° from the normal, light and eye in \
             the plane along (left) and across (right) the scratches. Takagi's NDF (eq. 9) at (a, b, c) = (1, 4, \
             40); Ohira's lobe matched to it, (p, q, r) = (1, 4, 20); GGX with the half-widths of eq. 9's D in \
             facet slope, alpha_u = {:.4}, alpha_v = {:.4}. At equal widths eq. 9 falls as the slope to the power \
             -2 and GGX as -4: Takagi's lobe keeps a far heavier tail.",
            ggx.alpha_u(),
            ggx.alpha_v()
        ),
        files,
    }])
}
