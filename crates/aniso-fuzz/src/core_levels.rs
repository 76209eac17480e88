//! The `core_levels` harness.

use arbitrary::{Result, Unstructured};

use aniso::glam::Vec3;
use aniso::{Level, Material, Microfacet, Ohira, Soa3Mut, Specular};

use crate::check::{bits, check_value};
use crate::decode::{columns, point};

/// The core crate's batch functions at every SIMD level this CPU has, against the scalar level.
pub fn core_levels(data: &[u8]) {
    let _ = core_levels_inner(&mut Unstructured::new(data));
}

fn core_levels_inner(u: &mut Unstructured<'_>) -> Result<()> {
    let [a, b, c]: [f32; 3] = u.arbitrary()?;
    let Ok(microfacet) = Microfacet::new(a, b, c) else { return Ok(()) };
    let n = u.int_in_range(0..=70usize)?;
    let columns = columns(u, n)?;
    let input = columns.batch();
    let mut models = vec![Specular::Takagi(microfacet)];
    models.extend(Ohira::matched_to(&microfacet).ok().map(Specular::Ohira));
    for model in models {
        let mut reference = vec![0.0; n];
        model.eval_batch_at(Level::Scalar, &input, &mut reference).expect("equal lengths");
        // The plastic preset scales k by 1/peak, which is refused for extreme parameters.
        let material = Material::plastic(Vec3::new(0.7, 0.2, 0.1), model).ok();
        let mut shaded = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let [r, g, bl] = &mut shaded;
        if let Some(material) = &material {
            material.shade_batch_at(Level::Scalar, &input, Soa3Mut::new(r, g, bl)).expect("equal lengths");
        }
        for level in Level::supported() {
            let mut got = vec![f32::NAN; n];
            model.eval_batch_at(level, &input, &mut got).expect("equal lengths");
            for (i, (&g, &w)) in got.iter().zip(&reference).enumerate() {
                check_value(g, w);
                let [nn, t, l, v] = point(&columns, i);
                assert_eq!(w.to_bits(), model.eval(nn, t, l, v).to_bits());
            }
            if let Some(material) = &material {
                let mut rgb = [vec![f32::NAN; n], vec![f32::NAN; n], vec![f32::NAN; n]];
                let [r, g, bl] = &mut rgb;
                material.shade_batch_at(level, &input, Soa3Mut::new(r, g, bl)).expect("equal lengths");
                assert!(rgb.iter().flatten().all(|v| v.is_finite() && *v >= 0.0), "{level} shade is finite");
                assert_eq!(bits(&rgb.concat()), bits(&shaded.concat()), "{level} shade");
            }
        }
    }
    Ok(())
}
