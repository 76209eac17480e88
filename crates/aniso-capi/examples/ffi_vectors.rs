//! Writes the C test's reference data: inputs and the values the Rust core computes for them,
//! as raw `f32` bit patterns (hex), one point per line.
//!
//! `cargo run -p aniso-capi --example ffi_vectors -- OUT`
//!
//! Line: 12 inputs (normal, tangent, light, view; x y z each), then microfacet `phi`, Ohira
//! `rho`, plastic and metal RGB. The models are those the C test builds: microfacet
//! `(1, 4, 40)`, Ohira `(1, 4, 20)`, plastic `(0.8, 0.3, 0.1)`, metal `(0.9, 0.8, 0.6)`.

use std::io::Write;

use aniso_core::glam::Vec3;
use aniso_core::{Material, Microfacet, Ohira, Specular, Spun, TangentField};

fn main() -> std::io::Result<()> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "ffi_vectors.txt".to_owned());
    let microfacet = Microfacet::new(1.0, 4.0, 40.0).expect("valid");
    let ohira = Ohira::new(1.0, 4.0, 20.0).expect("valid");
    let plastic = Material::plastic(Vec3::new(0.8, 0.3, 0.1), Specular::Microfacet(microfacet)).expect("valid");
    let metal = Material::metal(Vec3::new(0.9, 0.8, 0.6), Specular::Ohira(ohira)).expect("valid");
    let field = Spun::new(Vec3::ZERO, Vec3::Y).expect("valid");
    let mut points = Vec::new();
    // The cylinder's top and side (section 4.2) under one distant light and eye.
    let (light, eye) = (Vec3::new(1.0, 1.2, 0.4), Vec3::new(0.2, 0.9, 1.0));
    for i in 0..61 {
        let theta = i as f32 * 0.1031;
        let (s, c) = theta.sin_cos();
        for (position, normal) in
            [(Vec3::new(0.5 * c, 0.0, 0.5 * s), Vec3::Y), (Vec3::new(c, -0.5, s), Vec3::new(c, 0.0, s))]
        {
            points.push([normal, field.tangent(position, normal), light, eye * 3.0]);
        }
    }
    // Degenerate points: zero, NaN, infinite, parallel.
    points.push([Vec3::ZERO, Vec3::X, light, eye]);
    points.push([Vec3::Y, Vec3::new(f32::NAN, 0.0, 1.0), light, eye]);
    points.push([Vec3::Y, Vec3::X, Vec3::new(f32::INFINITY, 1.0, 0.0), eye]);
    points.push([Vec3::Y, Vec3::new(0.0, 2.0, 0.0), light, eye]);
    points.push([Vec3::Y, Vec3::X, Vec3::new(0.0, -1.0, 0.3), eye]);
    let mut file = std::io::BufWriter::new(std::fs::File::create(&path)?);
    writeln!(file, "{}", points.len())?;
    for [n, t, l, v] in points {
        let mut values: Vec<f32> = [n, t, l, v].iter().flat_map(|v| v.to_array()).collect();
        values.push(microfacet.eval(n, t, l, v));
        values.push(ohira.eval(n, t, l, v));
        values.extend(plastic.shade(n, t, l, v).to_array());
        values.extend(metal.shade(n, t, l, v).to_array());
        let line: Vec<String> = values.iter().map(|x| format!("{:08x}", x.to_bits())).collect();
        writeln!(file, "{}", line.join(" "))?;
    }
    Ok(())
}
