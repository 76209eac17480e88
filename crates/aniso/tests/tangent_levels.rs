//! The unit-tangent batch (`unit_tangents_batch`) at every SIMD level this CPU supports, the
//! same suite for each: agreement with the scalar `Frame::new(normal, field.tangent(..)).u`,
//! every tail length, degenerate input and length errors.

use aniso::glam::Vec3;
use aniso::{Brush, Frame, Level, Linear, Soa3Buf, Spiral, Spun, TangentField, unit_tangents_batch_at};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn brushes() -> Vec<Brush> {
    vec![
        Brush::Spun(Spun::new(Vec3::new(0.1, -0.2, 0.3), Vec3::new(0.0, 2.0, 0.1)).unwrap()),
        Brush::Spiral(Spiral::new(Vec3::new(-0.3, 0.0, 0.2), Vec3::new(0.2, 1.0, -0.1), 0.05).unwrap()),
        Brush::Linear(Linear::new(Vec3::new(1.0, 0.2, -0.4)).unwrap()),
    ]
}

/// `Frame::new(normal, field.tangent(position, normal)).u`, or zero.
fn reference(field: &Brush, position: Vec3, normal: Vec3) -> Vec3 {
    Frame::new(normal, field.tangent(position, normal)).map_or(Vec3::ZERO, |frame| frame.u)
}

fn batch(level: Level, field: &Brush, positions: &Soa3Buf, normals: &Soa3Buf) -> Soa3Buf {
    let mut out = Soa3Buf::zeros(positions.len());
    unit_tangents_batch_at(level, field, positions.as_soa(), normals.as_soa(), out.as_soa_mut()).unwrap();
    out
}

#[test]
fn every_level_agrees_with_the_scalar_frame() {
    let mut rng = Pcg64::seed_from_u64(3);
    let n = 4099;
    let mut positions = Soa3Buf::default();
    let mut normals = Soa3Buf::default();
    for _ in 0..n {
        let v = |rng: &mut Pcg64, r: f32| {
            Vec3::new(rng.random_range(-r..r), rng.random_range(-r..r), rng.random_range(-r..r))
        };
        positions.push(v(&mut rng, 2.0));
        normals.push(v(&mut rng, 1.0) * rng.random_range(0.01f32..100.0));
    }
    for field in brushes() {
        for level in Level::supported() {
            let out = batch(level, &field, &positions, &normals);
            for i in 0..n {
                let want = reference(&field, positions.get(i), normals.get(i));
                let got = out.get(i);
                assert!((got - want).abs().max_element() <= 2e-6, "{field:?} {level} point {i}: {got} vs {want}");
                if got != Vec3::ZERO {
                    assert!((got.length() - 1.0).abs() <= 2e-6 && got.dot(normals.get(i).normalize()).abs() <= 2e-6);
                }
            }
        }
    }
}

#[test]
fn degenerate_points_give_zero_and_every_tail_length_is_written() {
    let spun = Brush::Spun(Spun::new(Vec3::ZERO, Vec3::Y).unwrap());
    let linear = Brush::Linear(Linear::new(Vec3::Y).unwrap());
    let cases = [
        (spun, Vec3::new(1.0, 0.0, 0.0), Vec3::ZERO),               // no normal
        (spun, Vec3::new(f32::NAN, 0.0, 1.0), Vec3::X),             // NaN position
        (spun, Vec3::new(f32::INFINITY, 0.0, 1.0), Vec3::X),        // infinite position
        (spun, Vec3::new(0.0, 0.5, 0.0), Vec3::Y),                  // on the axis
        (spun, Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 1.0)), // tangent along the normal
        (linear, Vec3::ONE, Vec3::new(0.0, 3.0, 0.0)),              // direction along the normal
        (linear, Vec3::ONE, Vec3::new(f32::NAN, 1.0, 0.0)),         // NaN normal
    ];
    for level in Level::supported() {
        for (field, position, normal) in cases {
            assert_eq!(reference(&field, position, normal), Vec3::ZERO, "{position} {normal}");
            // Each degenerate point among ordinary ones, at every tail length.
            for n in 1..=40 {
                let mut positions: Soa3Buf = (0..n).map(|i| Vec3::new(1.0 + i as f32, 0.3, 0.2)).collect();
                let mut normals: Soa3Buf = (0..n).map(|_| Vec3::new(0.1, 1.0, 0.0)).collect();
                let at = n / 2;
                (positions.x[at], positions.y[at], positions.z[at]) = (position.x, position.y, position.z);
                (normals.x[at], normals.y[at], normals.z[at]) = (normal.x, normal.y, normal.z);
                let out = batch(level, &field, &positions, &normals);
                for i in 0..n {
                    let want = reference(&field, positions.get(i), normals.get(i));
                    assert!((out.get(i) - want).abs().max_element() <= 2e-6, "{level} n {n} point {i}");
                }
                assert_eq!(out.get(at), Vec3::ZERO, "{level} {position} {normal}");
            }
        }
    }
}

#[test]
fn short_buffers_are_errors_that_write_nothing() {
    let field = brushes()[0];
    let positions: Soa3Buf = (0..8).map(|i| Vec3::new(i as f32, 1.0, 0.5)).collect();
    let normals: Soa3Buf = (0..8).map(|_| Vec3::Y).collect();
    let mut out = Soa3Buf::zeros(8);
    out.z.pop();
    out.x.fill(7.0);
    let error = unit_tangents_batch_at(Level::Scalar, &field, positions.as_soa(), normals.as_soa(), out.as_soa_mut())
        .unwrap_err();
    assert!(error.to_string().contains("out.z"), "{error}");
    assert!(out.x.iter().all(|&x| x == 7.0));
}
