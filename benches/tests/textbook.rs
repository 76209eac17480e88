//! The benchmarks' `textbook` baseline computes what the library computes: within 1e-5 of the
//! lobe's peak (eq. 9: `2c`; eq. 5: `2r`; eq. 7: the brightest colour) on the benchmark inputs.

use aniso::glam::Vec3;
use aniso::{Material, Microfacet, Ohira, Soa3Mut, Specular};
use aniso_benches::{Points, textbook};

#[test]
fn textbook_loops_agree_with_the_library() {
    let points = Points::realistic(4096, 0x5eed);
    let batch = points.batch();
    let n = points.len();
    let microfacet = Microfacet::default();
    let ohira = Ohira::matched_to(&microfacet).unwrap();
    for (model, peak) in [(Specular::Takagi(microfacet), 80.0), (Specular::Ohira(ohira), 40.0)] {
        let (mut library, mut plain) = (vec![0.0; n], vec![0.0; n]);
        model.eval_batch(&batch, &mut library).unwrap();
        match model {
            Specular::Takagi(m) => {
                textbook::each(&batch, &mut plain, |n, t, l, v| textbook::microfacet(&m, n, t, l, v))
            }
            Specular::Ohira(m) => textbook::each(&batch, &mut plain, |n, t, l, v| textbook::ohira(&m, n, t, l, v)),
            Specular::Ggx(_) => unreachable!("the loop lists the local-shading models"),
        }
        let worst = library.iter().zip(&plain).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        assert!(worst <= 1e-5 * peak, "{model:?}: largest difference {worst}");
        assert!(plain.iter().filter(|&&x| x > 0.01 * peak).count() > n / 100, "the inputs reach the highlight");

        let material = Material::plastic(Vec3::new(0.8, 0.25, 0.1), model).unwrap();
        let (mut r, mut g, mut b) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut pr, mut pg, mut pb) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        material.shade_batch(&batch, Soa3Mut::new(&mut r, &mut g, &mut b)).unwrap();
        textbook::shade_each(&material, &batch, Soa3Mut::new(&mut pr, &mut pg, &mut pb));
        for (library, plain) in [(&r, &pr), (&g, &pg), (&b, &pb)] {
            let worst = library.iter().zip(plain).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
            assert!(worst <= 1e-5 * 2.0, "{model:?} shade: largest difference {worst}");
        }
    }
}
