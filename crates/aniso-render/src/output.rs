//! Writing images: 8-bit sRGB PNG, linear float EXR, and a labelled side-by-side comparison.

use std::path::Path;

use font8x8::UnicodeFonts;
use image::{ImageBuffer, Rgb, RgbImage};

use crate::render::Image;

/// Errors writing images.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {source}")]
pub struct WriteError {
    /// The file.
    pub path: String,
    /// Why.
    #[source]
    pub source: image::ImageError,
}

/// The sRGB transfer function of a linear value, as 8 bits.
pub fn srgb8(linear: f32) -> u8 {
    let v = if linear.is_nan() { 0.0 } else { linear.clamp(0.0, 1.0) };
    let encoded = if v <= 0.003_130_8 { 12.92 * v } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
    (encoded * 255.0 + 0.5) as u8
}

/// The image in 8-bit sRGB.
pub fn to_srgb(image: &Image) -> RgbImage {
    let bytes = image.rgb.iter().map(|&v| srgb8(v)).collect();
    RgbImage::from_raw(image.width as u32, image.height as u32, bytes).expect("3 values per pixel")
}

fn write_error(path: &Path) -> impl FnOnce(image::ImageError) -> WriteError + '_ {
    move |source| WriteError { path: path.display().to_string(), source }
}

/// Writes an 8-bit sRGB PNG.
pub fn write_png(image: &Image, path: &Path) -> Result<(), WriteError> {
    to_srgb(image).save_with_format(path, image::ImageFormat::Png).map_err(write_error(path))
}

/// A filmic curve for path-traced images: Narkowicz's fit of the ACES reference rendering
/// transform, `x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14)` clamped to `[0, 1]`, applied to
/// `exposure` times the linear value (a display value, to be sRGB-encoded).
pub fn aces(linear: f32, exposure: f32) -> f32 {
    let x = (linear * exposure).max(0.0);
    if !x.is_finite() {
        return if x.is_nan() { 0.0 } else { 1.0 };
    }
    (x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)
}

/// The image through [`aces`] (still linear, ready for [`write_png`]).
pub fn tone_mapped(image: &Image, exposure: f32) -> Image {
    Image { width: image.width, height: image.height, rgb: image.rgb.iter().map(|&v| aces(v, exposure)).collect() }
}

/// Writes a linear float EXR.
pub fn write_exr(image: &Image, path: &Path) -> Result<(), WriteError> {
    write_linear(image, path, image::ImageFormat::OpenExr)
}

/// Writes a linear Radiance `.hdr` (RGBE: 8-bit mantissas, a shared exponent).
pub fn write_hdr(image: &Image, path: &Path) -> Result<(), WriteError> {
    write_linear(image, path, image::ImageFormat::Hdr)
}

fn write_linear(image: &Image, path: &Path, format: image::ImageFormat) -> Result<(), WriteError> {
    let buffer: ImageBuffer<Rgb<f32>, Vec<f32>> =
        ImageBuffer::from_raw(image.width as u32, image.height as u32, image.rgb.clone()).expect("3 values per pixel");
    buffer.save_with_format(path, format).map_err(write_error(path))
}

/// Draws `text` with the 8x8 public-domain font, `scale` pixels per font pixel.
pub fn draw_text(target: &mut RgbImage, text: &str, x: u32, y: u32, scale: u32, colour: [u8; 3]) {
    for (index, character) in text.chars().enumerate() {
        let Some(glyph) = font8x8::BASIC_FONTS.get(character) else { continue };
        for (row, bits) in glyph.iter().enumerate() {
            for column in 0..8 {
                if bits & (1 << column) == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let px = x + (index as u32 * 8 + column) * scale + dx;
                        let py = y + row as u32 * scale + dy;
                        if px < target.width() && py < target.height() {
                            target.put_pixel(px, py, Rgb(colour));
                        }
                    }
                }
            }
        }
    }
}

/// The images side by side, each labelled in its top-left corner.
pub fn side_by_side(images: &[(&str, &Image)]) -> RgbImage {
    let height = images.iter().map(|(_, image)| image.height).max().unwrap_or(0) as u32;
    let width: u32 = images.iter().map(|(_, image)| image.width as u32).sum();
    let mut target = RgbImage::new(width, height);
    let mut x0 = 0;
    for (label, image) in images {
        let tile = to_srgb(image);
        image::imageops::replace(&mut target, &tile, x0 as i64, 0);
        let scale = (image.width as u32 / 256).max(1);
        draw_text(&mut target, label, x0 + 4 * scale, 4 * scale, scale, [255, 255, 255]);
        x0 += image.width as u32;
    }
    target
}

/// Writes [`side_by_side`] as PNG.
pub fn write_side_by_side(images: &[(&str, &Image)], path: &Path) -> Result<(), WriteError> {
    side_by_side(images).save_with_format(path, image::ImageFormat::Png).map_err(write_error(path))
}

/// Reads an image as 8-bit RGB.
pub fn open_rgb8(path: &Path) -> Result<RgbImage, image::ImageError> {
    Ok(image::open(path)?.to_rgb8())
}

/// How two 8-bit images differ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Difference {
    /// Mean absolute difference per channel, in 1/255.
    pub mean: f64,
    /// Largest difference of any channel, in 1/255.
    pub max: u8,
    /// Share of pixels with a channel off by more than the threshold.
    pub share_off: f64,
}

/// Compares two images of the same size.
pub fn difference(a: &RgbImage, b: &RgbImage, threshold: u8) -> Result<Difference, String> {
    if a.dimensions() != b.dimensions() {
        return Err(format!("sizes differ: {:?} and {:?}", a.dimensions(), b.dimensions()));
    }
    let (mut sum, mut max, mut off) = (0u64, 0u8, 0usize);
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        let d = pa.0.iter().zip(pb.0).map(|(&x, y)| x.abs_diff(y)).max().unwrap_or(0);
        sum += pa.0.iter().zip(pb.0).map(|(&x, y)| x.abs_diff(y) as u64).sum::<u64>();
        max = max.max(d);
        off += usize::from(d > threshold);
    }
    let pixels = (a.width() as usize * a.height() as usize).max(1);
    Ok(Difference { mean: sum as f64 / (3 * pixels) as f64, max, share_off: off as f64 / pixels as f64 })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_endpoints_and_midtone() {
        assert_eq!(srgb8(0.0), 0);
        assert_eq!(srgb8(1.0), 255);
        assert_eq!(srgb8(2.0), 255);
        assert_eq!(srgb8(f32::NAN), 0);
        assert_eq!(srgb8(0.5), 188);
    }
}
