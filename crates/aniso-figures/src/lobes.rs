//! Beyond the paper: the three BSDF lobes side by side, `f cos(theta_L)` with `F = 1` in the
//! planes along and across the scratches:
//! - at matched widths: Takagi at the paper's `(a, b, c)`, Ohira's lobe matched to it
//!   (`Ohira::matched_to`) and GGX matched by the half-width of `D` (`Ggx::matched_to`), so the
//!   plot shows where the tails part;
//! - at fitted equivalents: GGX of an OpenPBR roughness and anisotropy, and Takagi's and Ohira's
//!   models fitted to it (`aniso::fit`), at two views.

use std::path::Path;

use aniso::glam::Vec3;
use aniso::{Bsdf, Ggx, Microfacet, ModelKind, Ohira, Specular};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plots::write_svg_and_png;
use crate::{Figure, FigureError, Options};

/// Plot size in pixels of one row of two panels.
const ROW: (u32, u32) = (1200, 480);

/// The eye's angle from the normal at matched widths, in the plane of each panel.
const VIEW_DEGREES: f32 = 30.0;

/// The eye's angles of the fitted equivalents.
const FITTED_VIEWS: [f32; 2] = [30.0, 70.0];

/// OpenPBR's `(specular_roughness, specular_roughness_anisotropy)` of the fitted equivalents.
const FITTED: [(f32, f32); 2] = [(0.3, 0.6), (0.5, 0.0)];

/// A BSDF with `F = 1` and its label.
type Lobe = (String, Bsdf);

fn white(model: Specular) -> Bsdf {
    Bsdf::with_fresnel(model, aniso::bsdf::Schlick::new(Vec3::ONE).expect("F0 = 1 is valid"))
}

/// The three BSDFs at matched widths.
fn matched() -> Result<Vec<Lobe>, aniso::ParamError> {
    let takagi = Microfacet::default();
    Ok(vec![
        ("Takagi (1, 4, 40)".into(), white(Specular::Takagi(takagi))),
        ("Ohira (1, 4, 20)".into(), white(Specular::Ohira(Ohira::matched_to(&takagi)?))),
        ("GGX matched".into(), white(Specular::Ggx(Ggx::matched_to(&takagi)?))),
    ])
}

/// Takagi's and Ohira's models fitted to GGX of OpenPBR's `roughness` and `anisotropy`, and the
/// GGX, with their parameters and residuals in the labels.
fn fitted(roughness: f32, anisotropy: f32) -> Result<Vec<Lobe>, aniso::ParamError> {
    [ModelKind::Takagi, ModelKind::Ohira, ModelKind::Ggx]
        .into_iter()
        .map(|kind| {
            let fit = aniso::fit::openpbr(kind, roughness, anisotropy)?;
            let p = fit.model.parameters();
            let values: Vec<String> = p.iter().map(|v| format!("{v:.3}")).collect();
            let residual =
                if kind == ModelKind::Ggx { String::new() } else { format!(", residual {:.2}", fit.residual) };
            Ok((format!("{} ({}){residual}", fit.model.kind(), values.join(", ")), white(fit.model)))
        })
        .collect()
}

/// `(theta_L in degrees, f cos theta_L)` with the eye and the light in the plane through the
/// normal `z` and `axis` (the scratches run along `x`): the eye at `-view_degrees`.
fn curve(bsdf: &Bsdf, axis: Vec3, view_degrees: f32, samples: usize) -> Vec<(f32, f32)> {
    let direction = |degrees: f32| {
        let t = degrees.to_radians();
        axis * t.sin() + Vec3::Z * t.cos()
    };
    let view = direction(-view_degrees);
    (0..=samples)
        .map(|i| {
            let degrees = -89.0 + 178.0 * i as f32 / samples as f32;
            let light = direction(degrees);
            (degrees, bsdf.eval(Vec3::Z, Vec3::X, light, view).x * light.z)
        })
        .collect()
}

/// One row of two panels (along and across the scratches) per eye angle in `views`.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    lobes: &[Lobe],
    views: &[f32],
    samples: usize,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let error = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(error)?;
    let colours = [RGBColor(31, 90, 200), RGBColor(200, 50, 40), RGBColor(30, 150, 60)];
    let panels = root.split_evenly((views.len(), 2));
    let planes = [(Vec3::X, "along the scratches"), (Vec3::Y, "across the scratches")];
    let layout = views.iter().flat_map(|&view| planes.iter().map(move |&(axis, plane)| (view, axis, plane)));
    for (panel, (view, axis, plane)) in panels.iter().zip(layout) {
        let curves: Vec<Vec<(f32, f32)>> = lobes.iter().map(|(_, bsdf)| curve(bsdf, axis, view, samples)).collect();
        let peak = curves.iter().flatten().map(|&(_, v)| v).fold(0.0f32, f32::max).max(1e-6);
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("f cos, F = 1, plane {plane}, eye at {view}°"), ("sans-serif", 20))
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
                .label(label.as_str())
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

/// Writes the figures as SVG and PNG: the lobes at matched widths, then at the fitted
/// equivalents of each OpenPBR roughness and anisotropy of `FITTED`.
pub fn figure(out: &Path, options: &Options) -> Result<Vec<Figure>, FigureError> {
    let samples = options.samples.min(3600);
    fn failed(path: &str) -> impl Fn(aniso::ParamError) -> FigureError + '_ {
        move |e| FigureError::Plot { path: path.into(), message: e.to_string() }
    }
    let lobes = matched().map_err(failed("lobes_matched"))?;
    let views = [VIEW_DEGREES];
    let files = write_svg_and_png(
        out,
        "lobes_matched",
        ROW,
        |root| draw(root, &lobes, &views, samples),
        |root| draw(root, &lobes, &views, samples),
    )?;
    let ggx = Ggx::matched_to(&Microfacet::default()).map_err(failed("lobes_matched"))?;
    let mut figures = vec![Figure {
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
    }];
    for (number, (roughness, anisotropy)) in (2..).zip(FITTED) {
        let name = format!(
            "lobes_fitted_r{:02}_a{:02}",
            (roughness * 10.0).round() as u32,
            (anisotropy * 10.0).round() as u32
        );
        let lobes = fitted(roughness, anisotropy).map_err(failed(&name))?;
        let size = (ROW.0, ROW.1 * FITTED_VIEWS.len() as u32);
        let files = write_svg_and_png(
            out,
            &name,
            size,
            |root| draw(root, &lobes, &FITTED_VIEWS, samples),
            |root| draw(root, &lobes, &FITTED_VIEWS, samples),
        )?;
        figures.push(Figure {
            number: format!("L{number}"),
            title: format!(
                "Beyond the paper: the three lobes at fitted equivalents, OpenPBR roughness {roughness}, anisotropy {anisotropy}"
            ),
            caption: format!(
                "f cos(theta_L) with F = 1 (log scale), light and eye in the plane along (left) and across (right) \
                 the scratches, the eye {}° (top) and {}° (bottom) from the normal. GGX by OpenPBR's mapping; \
                 Takagi's (c = 40) and Ohira's (r = 20) models fitted to it by aniso fit (the relative L2 \
                 difference of f cos over 13 views, docs/fit.md), residuals in the legend.",
                FITTED_VIEWS[0], FITTED_VIEWS[1]
            ),
            files,
        });
    }
    Ok(figures)
}
