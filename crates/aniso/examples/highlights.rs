//! Prints the brushed cylinder's highlight centres (section 4.2) for both models, beside the
//! theory's `alpha`, for a few distant light and eye directions.
//!
//! `cargo run -p aniso --example highlights`

use aniso::cylinder::{self, Face};
use aniso::glam::Vec3;
use aniso::{Microfacet, Ohira, Specular};

fn degrees(theta: Option<f32>) -> String {
    theta.map_or_else(|| "  none".to_owned(), |t| format!("{:6.1}", t.to_degrees()))
}

fn main() {
    let microfacet = Microfacet::new(1.0, 4.0, 40.0).expect("valid parameters");
    let models = [
        ("microfacet", Specular::Takagi(microfacet)),
        ("ohira", Specular::Ohira(Ohira::matched_to(&microfacet).expect("valid"))),
    ];
    let cases = [
        (Vec3::new(1.0, 1.2, 0.4), Vec3::new(0.2, 0.9, 1.0)),
        (Vec3::new(0.6, 1.0, 0.9), Vec3::new(1.0, 0.5, 0.2)),
        (Vec3::new(1.0, 0.3, 0.3), Vec3::new(0.4, 0.3, 1.0)),
        (Vec3::new(0.2, 1.0, 0.1), Vec3::new(0.3, 0.8, 0.9)),
    ];
    const SAMPLES: usize = 3600;
    println!("The brushed cylinder of section 4.2, a = 1, b = 4, c = 40; Ohira (p, q, r) = (1, 4, 20).");
    println!("Highlight centres in degrees (theta of the largest specular factor); alpha = atan2(h_z, h_x).\n");
    for (light, eye) in cases {
        let h = (light.normalize() + eye.normalize()).normalize();
        let alpha = cylinder::alpha(h);
        println!("L = {light}, E = {eye}: alpha = {:.1}", alpha.to_degrees());
        for (name, model) in &models {
            let side = cylinder::highlight_centre(model, Face::Side, light, eye, SAMPLES);
            let top = cylinder::highlight_centre(model, Face::Top, light, eye, SAMPLES)
                .map(|top| cylinder::fold_half_turn(top, side.unwrap_or(alpha)));
            println!("  {name:<10} top {}  side {}", degrees(top), degrees(side));
        }
    }
}
