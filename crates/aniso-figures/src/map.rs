//! Figure 26: `phi(H)` over the cylinder's top and side for `a = 1, b = 4, c = 40` and the
//! default scene's fixed `H`, as a false-colour map (viridis) with a colour bar.
//!
//! Left: the top seen from above (`x` right, `z` down). Right: the side unrolled, `theta` from
//! 0 to 360° left to right, `y` from 0 (top) to -1. Black: `phi = 0`.

use std::path::Path;

use aniso::cylinder::{self, Face};
use aniso::glam::Vec3;
use aniso_render::description;
use aniso_render::output::draw_text;
use image::{Rgb, RgbImage};
use plotters::style::colors::colormaps::{ColorMap, ViridisRGB};

use crate::plots::light_eye;
use crate::{Figure, FigureError, FigureFile, Options, file_path};

fn colour(value: f32, peak: f32) -> Rgb<u8> {
    if value <= 0.0 {
        return Rgb([0, 0, 0]);
    }
    let c = ViridisRGB.get_color((value / peak).clamp(0.0, 1.0));
    Rgb([c.0, c.1, c.2])
}

/// Writes the map; returns its figure.
pub fn figure_26(out: &Path, options: &Options) -> Result<Vec<Figure>, FigureError> {
    let microfacet = description::default_scene().settings.models.microfacet();
    let (light, eye) = light_eye();
    let h = (light + eye).normalize();
    let disk = options.size.max(64) as u32;
    let (margin, bar) = (16u32, 70u32);
    let (width, height) = (margin * 3 + disk * 3, margin * 2 + disk + bar);
    let mut map = RgbImage::from_pixel(width, height, Rgb([255, 255, 255]));
    // The largest phi on either face sets the scale.
    let samples = options.samples.max(360);
    let peak = (0..samples)
        .flat_map(|i| {
            [Face::Top, Face::Side].map(|f| microfacet.phi(h, &cylinder::frame(f, cylinder::sample_angle(i, samples))))
        })
        .fold(0.0f32, f32::max)
        .max(1e-6);
    for py in 0..disk {
        for px in 0..disk {
            let x = 2.0 * (px as f32 + 0.5) / disk as f32 - 1.0;
            let z = 2.0 * (py as f32 + 0.5) / disk as f32 - 1.0;
            if x * x + z * z <= 1.0 && (x, z) != (0.0, 0.0) {
                let phi = microfacet.phi(h, &cylinder::frame(Face::Top, z.atan2(x)));
                map.put_pixel(margin + px, margin + py, colour(phi, peak));
            }
        }
    }
    let side_width = 2 * disk;
    for px in 0..side_width {
        let theta = std::f32::consts::TAU * (px as f32 + 0.5) / side_width as f32;
        let value = colour(microfacet.phi(h, &cylinder::frame(Face::Side, theta)), peak);
        for py in 0..disk / 2 {
            map.put_pixel(2 * margin + disk + px, margin + disk / 4 + py, value);
        }
    }
    let ink = [20, 20, 20];
    draw_text(&mut map, "top", margin, margin / 4, 1, ink);
    draw_text(&mut map, "side, theta 0..360 deg", 2 * margin + disk, margin + disk / 4 - 12, 1, ink);
    // The colour bar with its ticks: 0, peak/2, peak.
    let (bar_x, bar_y, bar_w) = (margin, margin * 2 + disk, width - 2 * margin);
    for px in 0..bar_w {
        let value = peak * (px as f32 + 0.5) / bar_w as f32;
        for py in 0..16 {
            map.put_pixel(bar_x + px, bar_y + py, colour(value, peak));
        }
    }
    for (fraction, label) in [(0.0, "0".to_owned()), (0.5, format!("{:.2}", peak / 2.0)), (1.0, format!("{peak:.2}"))] {
        let x = bar_x + ((bar_w - 1) as f32 * fraction) as u32;
        for py in 16..22 {
            map.put_pixel(x, bar_y + py, Rgb(ink));
        }
        let text_width = 8 * label.len() as u32;
        let left = x.saturating_sub(text_width / 2).clamp(bar_x, bar_x + bar_w - text_width);
        draw_text(&mut map, &label, left, bar_y + 24, 1, ink);
    }
    draw_text(&mut map, "phi(H), eq. 9 (black: 0)", bar_x + bar_w / 2 - 96, bar_y + 44, 1, ink);
    let name = "fig26_phi_map.png";
    map.save(file_path(out, name))
        .map_err(|source| aniso_render::output::WriteError { path: name.to_owned(), source })?;
    let lit: Vec<f32> = (0..samples).map(|i| cylinder::sample_angle(i, samples)).collect();
    let argmax = |face: Face| {
        lit.iter().copied().fold((0.0, f32::MIN), |best, t| {
            let v = microfacet.phi(h, &cylinder::frame(face, t));
            if v > best.1 { (t, v) } else { best }
        })
    };
    let (top, side) = (argmax(Face::Top), argmax(Face::Side));
    Ok(vec![Figure {
        number: "26".into(),
        title: "phi(H) over the cylinder's top and side".into(),
        caption: format!(
            "Microfacet model, a = 1, b = 4, c = 40; fixed H = normalize(L + E) = {} from the default light and eye. \
             Colour scale 0 to {peak:.2} (viridis); black where phi = 0 (h_w <= 0, eq. 32-33). Measured maxima: \
             top {:.1}° (and +180°), side {:.1}°; alpha = {:.1}°.",
            fmt(h),
            top.0.to_degrees(),
            side.0.to_degrees(),
            cylinder::alpha(h).to_degrees()
        ),
        files: vec![FigureFile { path: name.into(), width, height }],
    }])
}

fn fmt(v: Vec3) -> String {
    format!("({:.3}, {:.3}, {:.3})", v.x, v.y, v.z)
}
