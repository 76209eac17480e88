//! Properties of eq. 9 and eq. 5 that hold for every input.

use aniso::glam::{Quat, Vec3};
use aniso::{Frame, Material, Microfacet, Ohira, Specular};
use proptest::prelude::*;

mod common;
use common::truth;

fn finite_vector() -> impl Strategy<Value = Vec3> {
    let component = prop_oneof![-1e3f32..1e3, proptest::num::f32::NORMAL | proptest::num::f32::ZERO];
    (component.clone(), component.clone(), component).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn unit_vector() -> impl Strategy<Value = Vec3> {
    (-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)
        .prop_filter("not near zero", |(x, y, z)| x * x + y * y + z * z > 1e-2)
        .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
}

/// Every kind of awkward value: zeros of both signs, NaN, infinities, huge, tiny, subnormal.
fn special_component() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0f32),
        Just(-0.0f32),
        Just(f32::NAN),
        Just(f32::INFINITY),
        Just(f32::NEG_INFINITY),
        Just(f32::MAX),
        Just(-f32::MAX),
        Just(f32::MIN_POSITIVE),
        Just(1e-40f32),
        Just(-1e-45f32),
        Just(1e30f32),
        Just(1.0f32),
        -1.0f32..1.0,
        proptest::num::f32::ANY,
    ]
}

fn special_vector() -> impl Strategy<Value = Vec3> {
    (special_component(), special_component(), special_component()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn paper_microfacet() -> impl Strategy<Value = Microfacet> {
    (0.1f32..1.0, 2.0f32..10.0, 40.0f32..120.0).prop_map(|(a, b, c)| Microfacet::new(a, b, c).unwrap())
}

fn any_microfacet() -> impl Strategy<Value = Microfacet> {
    (1e-3f32..1e3, 1e-3f32..1e3, 1e-3f32..1e3).prop_map(|(a, b, c)| Microfacet::new(a, b, c).unwrap())
}

fn models() -> impl Strategy<Value = Specular> {
    prop_oneof![
        any_microfacet().prop_map(Specular::Takagi),
        any_microfacet().prop_map(|m| Specular::Ohira(Ohira::matched_to(&m).unwrap())),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn phi_is_non_negative_and_finite_for_finite_input(
        model in models(), n in finite_vector(), t in finite_vector(), l in finite_vector(), v in finite_vector()
    ) {
        let value = model.eval(n, t, l, v);
        prop_assert!(value.is_finite() && value >= 0.0, "{value}");
    }

    #[test]
    fn awkward_input_never_gives_nan(
        model in models(), n in special_vector(), t in special_vector(), l in special_vector(), v in special_vector()
    ) {
        let value = model.eval(n, t, l, v);
        prop_assert!(value.is_finite() && value >= 0.0, "{value}");
        let material = Material::plastic(Vec3::new(0.7, 0.3, 0.2), model).unwrap();
        let colour = material.shade(n, t, l, v);
        prop_assert!(colour.is_finite() && colour.min_element() >= 0.0, "{colour}");
    }

    #[test]
    fn phi_is_even_in_h_u_and_h_v(model in paper_microfacet(), n in unit_vector(), t in unit_vector(), h in unit_vector()) {
        let Some(frame) = Frame::new(n, t) else { return Ok(()) };
        let local = frame.to_local(h);
        let rebuild = |x: f32, y: f32| frame.u * x + frame.v * y + frame.w * local.z;
        let base = model.phi(rebuild(local.x, local.y), &frame);
        // Rebuilding H in a frame that is orthonormal only to rounding moves its components by
        // a few 1e-7, which moves phi by up to c/a times that, relative to its peak 2c. A
        // sign-dependent bug would move it by a large share of phi.
        let tolerance = 2.0 * model.c() * 2e-6 * (model.c() / model.a()) + 1e-5 * base;
        let flipped = model.phi(rebuild(-local.x, local.y), &frame);
        prop_assert!((flipped - base).abs() <= tolerance, "{flipped} vs {base}, local {local}, tolerance {tolerance}");
        let flipped = model.phi(rebuild(local.x, -local.y), &frame);
        prop_assert!((flipped - base).abs() <= tolerance, "{flipped} vs {base}, local {local}, tolerance {tolerance}");
    }

    #[test]
    fn phi_is_unchanged_by_scaling_h(model in any_microfacet(), h in unit_vector(), scale in 1e-3f32..1e3) {
        // Eq. 9 is homogeneous of degree 0 in H: its |h| factor cancels the scale.
        let frame = Frame { u: Vec3::X, v: Vec3::Y, w: Vec3::Z };
        let base = model.phi(h, &frame);
        let scaled = model.phi(h * scale, &frame);
        prop_assert!((scaled - base).abs() <= 1e-5 * base.max(1e-6 * model.c()), "{base} {scaled}");
    }

    #[test]
    fn a_common_rotation_changes_nothing(
        microfacet in paper_microfacet(), axis in unit_vector(), angle in -3.1f32..3.1,
        n in unit_vector(), t in unit_vector(), l in unit_vector(), v in unit_vector()
    ) {
        let turn = Quat::from_axis_angle(axis, angle);
        for model in [Specular::Takagi(microfacet), Specular::Ohira(Ohira::matched_to(&microfacet).unwrap())] {
            let before = model.eval(n, t, l, v);
            let after = model.eval(turn * n, turn * t, turn * l, turn * v);
            // Rounding of the rotated inputs (about 1e-7) is amplified at most c/a times, and by
            // the geometry (see `amplification`).
            let tolerance =
                2.0 * model.peak() * 2e-7 * (microfacet.c() / microfacet.a()) * amplification(n, t, l, v) + 1e-5 * before;
            prop_assert!((before - after).abs() <= tolerance, "{before} vs {after}");
        }
    }
}

/// How much the geometry amplifies a rounding of 1e-7 in the unit inputs: projecting a
/// tangent at angle `s` to the normal into the tangent plane turns the brush direction by
/// about `1e-7 / sin(s)`, and a light nearly opposite the eye turns `H = L + E` by about
/// `2e-7 / |L + E|`.
fn amplification(n: Vec3, t: Vec3, l: Vec3, v: Vec3) -> f32 {
    let sine = n.normalize().cross(t.normalize()).length();
    let half = (l.normalize() + v.normalize()).length();
    (1.0 / sine).max(2.0 / half).max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// The production form (squared lengths multiplied through, `eval`), the textbook form
    /// (`eval_in_frame`) and `f64` all agree, within what `f32` rounding allows: a rotation of
    /// about 1e-7 in `H` moves `phi` by up to `(c/a)` times that, relative to its peak, times
    /// the geometry's [`amplification`].
    #[test]
    fn production_form_matches_textbook_form_and_f64(
        microfacet in paper_microfacet(), n in unit_vector(), t in unit_vector(), l in unit_vector(), v in unit_vector(),
        scales in prop::array::uniform4(prop_oneof![Just(1.0f32), 1e-3f32..1e3, (-40i32..=37).prop_map(|e| 10f64.powi(e) as f32)])
    ) {
        // Each vector scaled on its own, from subnormal (1e-40) to huge (1e37) lengths.
        let Some(frame) = Frame::new(n, t) else { return Ok(()) };
        let [sn, st, sl, sv] = scales;
        for model in [Specular::Takagi(microfacet), Specular::Ohira(Ohira::matched_to(&microfacet).unwrap())] {
            // The scaled vectors are the input: their own f64 truth (a subnormal keeps few bits).
            let (ns, ts, ls, vs) = (n * sn, t * st, l * sl, v * sv);
            let production = model.eval(ns, ts, ls, vs);
            let textbook = model.eval_in_frame(&frame, l, v);
            let exact = truth(&model, n, t, l, v);
            let rounding = f64::from(model.peak() * 4e-7 * (microfacet.c() / microfacet.a()) * amplification(n, t, l, v));
            let tolerance = rounding + 1e-5 * exact;
            let scaled_exact = truth(&model, ns, ts, ls, vs);
            let scaled_tolerance = rounding + 1e-5 * scaled_exact;
            prop_assert!(
                (production as f64 - scaled_exact).abs() <= scaled_tolerance,
                "production {production} vs {scaled_exact} at scales {scales:?}"
            );
            prop_assert!((textbook as f64 - exact).abs() <= tolerance, "textbook {textbook} vs {exact}");
        }
    }
}

proptest! {
    /// Light opposite the eye: no half vector exists (eq. 14), so eq. 9 gives exactly 0 at
    /// every scale and every SIMD level; Ohira's eq. 5 needs only `E` and `R` and gives its
    /// textbook value.
    #[test]
    fn light_opposite_the_eye(
        microfacet in paper_microfacet(), n in unit_vector(), t in unit_vector(), l in unit_vector(), scale in 1e-3f32..1e3
    ) {
        prop_assume!(Frame::new(n, t).is_some());
        let model = Specular::Takagi(microfacet);
        prop_assert_eq!(model.eval(n, t, l, -l * scale), 0.0);
        let batch_in = [n, t, l, -l * scale].map(|v| v.to_array());
        let column = |k: usize, c: usize| [batch_in[k][c]];
        let (nx, ny, nz, tx, ty, tz) = (column(0, 0), column(0, 1), column(0, 2), column(1, 0), column(1, 1), column(1, 2));
        let (lx, ly, lz, vx, vy, vz) = (column(2, 0), column(2, 1), column(2, 2), column(3, 0), column(3, 1), column(3, 2));
        let batch = aniso::ShadingBatch {
            normal: aniso::Soa3::new(&nx, &ny, &nz),
            tangent: aniso::Soa3::new(&tx, &ty, &tz),
            light: aniso::Soa3::new(&lx, &ly, &lz),
            view: aniso::Soa3::new(&vx, &vy, &vz),
        };
        for level in aniso::Level::supported() {
            let mut out = [7.0f32];
            model.eval_batch_at(level, &batch, &mut out).unwrap();
            prop_assert_eq!(out[0], 0.0, "{}", level);
        }
        let ohira = Specular::Ohira(Ohira::matched_to(&microfacet).unwrap());
        let exact = truth(&ohira, n, t, l, -l);
        // Rounding as in `production_form_matches_textbook_form_and_f64`: amplified by the lobe's
        // sharpness and by a tangent nearly along the normal.
        let sine = n.as_dvec3().cross(t.as_dvec3()).length();
        let rounding = 4e-7 * f64::from(microfacet.c() / microfacet.a()) / sine.min(1.0);
        let got = f64::from(ohira.eval(n, t, l, -l * scale));
        prop_assert!((got - exact).abs() <= (1e-5 + rounding) * 2.0 * f64::from(ohira.peak()), "{got} vs {exact}");
    }
}
