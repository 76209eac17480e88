//! The same suite, once per SIMD level: every level against the scalar reference.

use aniso::glam::Vec3;
use aniso::simd::TOLERANCE;
use aniso::{
    BatchError, Level, Material, Microfacet, Ohira, ShadingBatch, ShadingBuf, SimdError, Soa3Mut, Specular, Spun,
    TangentField,
};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// The test points, owned.
type Columns = ShadingBuf;

/// Appends one point.
fn push(columns: &mut Columns, [normal, tangent, light, view]: [Vec3; 4]) {
    columns.push(normal, tangent, light, view);
}

/// Realistic points: unit normals, spun tangents, lights and eyes mostly above the surface.
fn realistic(count: usize, seed: u64) -> Columns {
    let mut rng = Pcg64::seed_from_u64(seed);
    let field = Spun::new(Vec3::ZERO, Vec3::Y).unwrap();
    let mut columns = Columns::default();
    let unit = |rng: &mut Pcg64| loop {
        let v = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        if v.length_squared() > 1e-2 && v.length_squared() <= 1.0 {
            break v.normalize();
        }
    };
    for _ in 0..count {
        let normal = unit(&mut rng);
        let position = unit(&mut rng) * rng.random_range(0.1..2.0);
        let mut light = unit(&mut rng);
        if rng.random_bool(0.85) && light.dot(normal) < 0.0 {
            light = -light;
        }
        let mut view = unit(&mut rng);
        if view.dot(normal) < 0.0 {
            view = -view;
        }
        push(&mut columns, [normal, field.tangent(position, normal), light, view]);
    }
    columns
}

/// Unnormalized, arbitrary-direction points.
fn wild(count: usize, seed: u64) -> Columns {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut columns = Columns::default();
    for _ in 0..count {
        let mut v =
            || Vec3::new(rng.random_range(-10.0..10.0), rng.random_range(-10.0..10.0), rng.random_range(-10.0..10.0));
        push(&mut columns, [v(), v(), v(), v()]);
    }
    columns
}

/// Degenerate and awkward points: zero, NaN, infinite, huge, tiny, subnormal, parallel.
fn awkward() -> Columns {
    let specials =
        [0.0, -0.0, f32::NAN, f32::INFINITY, f32::NEG_INFINITY, f32::MAX, 1e30, 1e-40, f32::MIN_POSITIVE, 1.0, -0.5];
    let mut columns = Columns::default();
    let good = [Vec3::Y, Vec3::X, Vec3::new(0.3, 1.0, 0.2), Vec3::new(-0.2, 1.0, 0.4)];
    for (slot, which) in (0..4).flat_map(|slot| (0..3).map(move |c| (slot, c))) {
        for &value in &specials {
            let mut vectors = good;
            vectors[slot][which] = value;
            push(&mut columns, vectors);
        }
    }
    // Tangent along the normal; light opposite the eye; grazing light along the scratches.
    push(&mut columns, [Vec3::Y, Vec3::new(0.0, 3.0, 0.0), Vec3::Y, Vec3::Y]);
    push(&mut columns, [Vec3::Y, Vec3::X, Vec3::new(0.3, 1.0, 0.0), Vec3::new(-0.3, -1.0, 0.0)]);
    push(&mut columns, [Vec3::Y, Vec3::X, Vec3::X, -Vec3::X]);
    push(&mut columns, [Vec3::ZERO; 4]);
    columns
}

fn models() -> Vec<Specular> {
    let mut out = Vec::new();
    for (a, b, c) in [(1.0, 4.0, 40.0), (0.1, 5.0, 40.0), (1.0, 10.0, 120.0), (0.5, 2.0, 60.0), (1.0, 1.0, 1.0)] {
        let m = Microfacet::new(a, b, c).unwrap();
        out.push(Specular::Takagi(m));
        out.push(Specular::Ohira(Ohira::matched_to(&m).unwrap()));
    }
    out
}

fn eval_batch(model: &Specular, level: Level, batch: &ShadingBatch<'_>, out: &mut [f32]) -> Result<(), BatchError> {
    match model {
        Specular::Takagi(m) => m.eval_batch_at(level, batch, out),
        Specular::Ohira(m) => m.eval_batch_at(level, batch, out),
        Specular::Ggx(_) => unreachable!("GGX has no local-shading form"),
    }
}

/// The stated bound: `TOLERANCE` relative, or `TOLERANCE` of the lobe's peak near zero.
fn assert_close(level: Level, what: &str, i: usize, got: f32, want: f32, scale: f32) {
    assert!(got.is_finite() && got >= 0.0, "{level} {what}[{i}]: {got}");
    let bound = TOLERANCE * want.abs().max(scale);
    assert!((got - want).abs() <= bound, "{level} {what}[{i}]: {got} vs scalar {want} (bound {bound})");
    if want == 0.0 {
        assert_eq!(got, 0.0, "{level} {what}[{i}]: degenerate points give exactly 0");
    }
    // Stronger than the contract: the backends round exactly as the reference does.
    assert_eq!(got.to_bits(), want.to_bits(), "{level} {what}[{i}]: {got} is not bit-identical to {want}");
}

fn check_specular(level: Level, columns: &Columns, offset: usize) {
    let batch = columns.batch().skip(offset);
    let n = batch.checked_len().unwrap();
    for model in models() {
        let mut got = vec![f32::NAN; n];
        let mut want = vec![f32::NAN; n];
        eval_batch(&model, level, &batch, &mut got).unwrap();
        eval_batch(&model, Level::Scalar, &batch, &mut want).unwrap();
        for i in 0..n {
            assert_eq!(
                want[i],
                model.eval(batch.normal.get(i), batch.tangent.get(i), batch.light.get(i), batch.view.get(i))
            );
            assert_close(level, &format!("{model:?}"), i, got[i], want[i], model.peak());
        }
    }
}

fn check_shade(level: Level, columns: &Columns) {
    let batch = columns.batch();
    let n = batch.checked_len().unwrap();
    for model in models() {
        for material in [
            Material::plastic(Vec3::new(0.8, 0.3, 0.1), model).unwrap(),
            Material::metal(Vec3::new(0.9, 0.8, 0.6), model).unwrap(),
        ] {
            let brightest = (material.ambient() + material.diffuse())
                * (material.colour().max_element()
                    + material.specular() * model.peak() * material.specular_colour().max_element());
            let mut got = [vec![f32::NAN; n], vec![f32::NAN; n], vec![f32::NAN; n]];
            let [r, g, b] = &mut got;
            material.shade_batch_at(level, &batch, Soa3Mut::new(r, g, b)).unwrap();
            for i in 0..n {
                let want =
                    material.shade(batch.normal.get(i), batch.tangent.get(i), batch.light.get(i), batch.view.get(i));
                for (channel, values) in got.iter().enumerate() {
                    assert_close(level, "shade", i, values[i], want[channel], brightest);
                }
            }
        }
    }
}

fn suite(level: Level) {
    if !level.is_supported() {
        eprintln!("SIMD level {level} is not supported on this machine: its suite is skipped");
        assert!(matches!(level.checked(), Err(SimdError::Unsupported(_))));
        let columns = realistic(8, 0);
        let mut out = vec![7.0; 8];
        let err = Microfacet::default().eval_batch_at(level, &columns.batch(), &mut out).unwrap_err();
        assert_eq!(err, BatchError::Simd(SimdError::Unsupported(level.name())));
        assert!(out.iter().all(|&x| x == 7.0));
        return;
    }
    check_specular(level, &realistic(4096, 10), 0);
    check_specular(level, &wild(4096, 11), 0);
    check_specular(level, &awkward(), 0);
    check_shade(level, &realistic(2048, 12));
    check_shade(level, &awkward());
    // Every tail length, from unaligned starts.
    let columns = realistic(64, 13);
    for offset in 0..3 {
        for length in 0..=40 {
            let mut trimmed = Columns::default();
            for (target, source) in trimmed.columns_mut().into_iter().zip(columns.columns()) {
                target.extend_from_slice(&source[..offset + length]);
            }
            check_specular(level, &trimmed, offset);
        }
    }
    // Unequal lengths: an error naming the slice, and nothing written.
    let mut short = realistic(33, 14);
    short.light.y.pop();
    let mut out = vec![-1.0f32; 33];
    let err = Microfacet::default().eval_batch_at(level, &short.batch(), &mut out).unwrap_err();
    assert_eq!(err, BatchError::LengthMismatch { name: "light.y", expected: 33, found: 32 });
    let good = realistic(33, 15);
    let mut long = vec![-1.0f32; 34];
    assert!(Ohira::default().eval_batch_at(level, &good.batch(), &mut long).is_err());
    let (mut r, mut g, mut b) = (vec![-1.0f32; 33], vec![-1.0f32; 32], vec![-1.0f32; 33]);
    let material = Material::plastic(Vec3::ONE, Specular::Takagi(Microfacet::default())).unwrap();
    assert!(material.shade_batch_at(level, &good.batch(), Soa3Mut::new(&mut r, &mut g, &mut b)).is_err());
    assert!(out.iter().chain(&long).chain(&r).chain(&g).chain(&b).all(|&x| x == -1.0));
}

macro_rules! level_suites {
    ($($name:ident => $level:expr),* $(,)?) => {$(
        #[test]
        fn $name() {
            suite($level);
        }
    )*};
}

level_suites! {
    scalar => Level::Scalar,
    sse2 => Level::Sse2,
    avx2 => Level::Avx2,
    avx512 => Level::Avx512,
    neon => Level::Neon,
}

#[test]
fn dispatch_picks_a_supported_level_and_parses_names() {
    assert!(Level::best().is_supported());
    assert_eq!(Level::parse_choice("auto").unwrap(), None);
    assert_eq!(Level::parse_choice("AVX2").unwrap(), Some(Level::Avx2));
    assert!(matches!(Level::parse_choice("avx1024"), Err(SimdError::UnknownName(_))));
    for level in Level::ALL {
        assert_eq!(Level::parse_choice(level.name()).unwrap(), Some(level));
    }
    #[cfg(target_arch = "x86_64")]
    assert!(Level::Sse2.is_supported() && !Level::Neon.is_supported());
}
