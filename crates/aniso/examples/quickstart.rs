//! The README's Rust quick start: `cargo run -p aniso --example quickstart`.
use aniso::glam::Vec3;
use aniso::{Bsdf, Material, Metal, Microfacet, Ohira, ShadingBuf, Specular, Spun, TangentField};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let takagi = Microfacet::new(1.0, 4.0, 40.0)?; // the paper's model: a, b, c of eq. 6
    let ohira = Ohira::matched_to(&takagi)?; // eq. 5 with (p, q, r) = (a, b, c/2)
    // A point on the top of the brushed cylinder, scratches in circles about the y axis.
    let (point, normal) = (Vec3::new(0.4, 0.0, 0.3), Vec3::Y);
    let tangent = Spun::new(Vec3::ZERO, Vec3::Y)?.tangent(point, normal);
    let (light, eye) = (Vec3::new(1.0, 1.2, 0.4), Vec3::new(0.2, 0.9, 1.0)); // any length
    let (phi, chord) = (takagi.eval(normal, tangent, light, eye), ohira.eval(normal, tangent, light, eye));
    println!("phi(H) = {phi} (eq. 9), Ohira's chord = {chord} (eq. 5)");
    let steel = Material::metal(Vec3::new(0.9, 0.9, 0.95), Specular::Takagi(takagi))?; // eq. 7
    println!("colour = {}", steel.shade(normal, tangent, light, eye));

    // Batches: structure-of-arrays columns, run at the best SIMD level of the CPU.
    let mut batch = ShadingBuf::with_capacity(1024);
    (0..1024).for_each(|i| batch.push(normal, tangent, Vec3::new(i as f32 / 1024.0, 1.0, 0.4), eye));
    let mut out = vec![0.0; batch.len()];
    takagi.eval_batch(&batch.batch(), &mut out)?;

    // The same model as a BSDF: f (RGB per steradian, no cosine), pdf, importance sampling.
    let bsdf = Bsdf::metal(Specular::Takagi(takagi), Metal::Aluminium);
    let sample = bsdf.sample(normal, tangent, eye, 0.3, 0.7).expect("above the surface");
    println!("L = {}, pdf = {}, f = {}", sample.light, sample.pdf, bsdf.eval(normal, tangent, sample.light, eye));
    Ok(())
}
