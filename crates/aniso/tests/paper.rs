//! The paper's results, asserted in its own coordinates (section 4, appendix).

use std::f32::consts::{FRAC_PI_2, PI, TAU};

use aniso::cylinder::{self, Face, angle_difference};
use aniso::glam::Vec3;
use aniso::{Frame, Linear, Microfacet, Ohira, Specular, TangentField};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

mod common;
use aniso::glam::DVec3;

const SAMPLES: usize = 3600;
const STEP: f32 = TAU / SAMPLES as f32;

/// Random `H` with positive parts and parameters in the paper's ranges (figure 17):
/// `a` in [0.1, 1], `b` in [2, 10], `c` in [40, 120], so `a <= b <= c`.
fn cases(count: usize, seed: u64) -> Vec<(Vec3, Microfacet)> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let h = Vec3::new(rng.random_range(0.05..1.0), rng.random_range(0.05..1.0), rng.random_range(0.05..1.0));
            let model =
                Microfacet::new(rng.random_range(0.1..1.0), rng.random_range(2.0..10.0), rng.random_range(40.0..120.0))
                    .unwrap();
            (h, model)
        })
        .collect()
}

fn argmax(face: Face, model: &Microfacet, h: Vec3) -> f32 {
    let mut best = (0.0, f32::MIN);
    for i in 0..SAMPLES {
        let theta = cylinder::sample_angle(i, SAMPLES);
        let value = model.phi(h, &cylinder::frame(face, theta));
        if value > best.1 {
            best = (theta, value);
        }
    }
    best.0
}

#[test]
fn top_maximum_is_at_alpha_or_alpha_plus_pi() {
    // Eq. 18, appendix eq. 26-29.
    for (h, model) in cases(300, 1) {
        let alpha = cylinder::alpha(h);
        let found = argmax(Face::Top, &model, h);
        let off = angle_difference(found, alpha).abs().min(angle_difference(found, alpha + PI).abs());
        assert!(off <= STEP, "H = {h}, {model:?}: max at {found}, alpha = {alpha}");
    }
}

#[test]
fn top_has_maxima_at_both_alpha_and_alpha_plus_pi() {
    // Eq. 18: both, with equal values (the top frame at theta + pi is the frame at theta with
    // u and v reversed, and eq. 9 is even in h_u and h_v).
    for (h, model) in cases(300, 4) {
        let alpha = cylinder::alpha(h);
        let mut peaks = Vec::new();
        for centre in [alpha, alpha + PI] {
            // The largest value over the half-turn about `centre`.
            let (mut best_theta, mut best) = (0.0, f32::MIN);
            for i in 0..SAMPLES / 2 {
                let theta = centre - FRAC_PI_2 + (i as f32 + 0.5) * STEP;
                let value = model.phi(h, &cylinder::frame(Face::Top, theta));
                if value > best {
                    (best_theta, best) = (theta, value);
                }
            }
            assert!(angle_difference(best_theta, centre).abs() <= STEP, "H = {h}, {model:?}: max at {best_theta}");
            peaks.push(model.phi(h, &cylinder::frame(Face::Top, centre)));
        }
        assert!((peaks[0] - peaks[1]).abs() <= 1e-5 * peaks[0].max(1e-3), "H = {h}: {peaks:?}");
    }
}

#[test]
fn side_maximum_is_at_alpha() {
    // Eq. 22, appendix eq. 30-31.
    for (h, model) in cases(300, 2) {
        let alpha = cylinder::alpha(h);
        let found = argmax(Face::Side, &model, h);
        assert!(angle_difference(found, alpha).abs() <= STEP, "H = {h}, {model:?}: max at {found}, alpha = {alpha}");
    }
}

#[test]
fn side_is_dark_more_than_a_right_angle_from_alpha() {
    // Eq. 32-33: no facet faces H where the normal and H are more than 90 degrees apart.
    for (h, model) in cases(300, 3) {
        let alpha = cylinder::alpha(h);
        let mut lit_inside = 0;
        for i in 0..SAMPLES {
            let theta = cylinder::sample_angle(i, SAMPLES);
            let from_alpha = angle_difference(theta, alpha).abs();
            let value = model.phi(h, &cylinder::frame(Face::Side, theta));
            if from_alpha > FRAC_PI_2 + 1e-3 {
                assert_eq!(value, 0.0, "H = {h}: phi({theta}) = {value}");
            } else if from_alpha < FRAC_PI_2 - 1e-3 {
                assert!(value > 0.0);
                lit_inside += 1;
            }
        }
        assert!(lit_inside > SAMPLES / 3);
    }
}

/// The default-scene style configuration of section 4.2: light from the upper right front,
/// eye from the upper front.
fn cylinder_light_eye() -> (Vec3, Vec3) {
    (Vec3::new(1.0, 1.2, 0.4), Vec3::new(0.2, 0.9, 1.0))
}

#[test]
fn microfacet_highlights_on_top_and_side_line_up() {
    // Figure 10b: both centres at alpha.
    let (light, eye) = cylinder_light_eye();
    let model = Specular::Takagi(Microfacet::new(1.0, 4.0, 40.0).unwrap());
    let alpha = cylinder::alpha(light.normalize() + eye.normalize());
    let side = cylinder::highlight_centre(&model, Face::Side, light, eye, SAMPLES).unwrap();
    let top = cylinder::highlight_centre(&model, Face::Top, light, eye, SAMPLES).unwrap();
    assert!(angle_difference(side, alpha).abs() <= STEP);
    assert!(angle_difference(cylinder::fold_half_turn(top, side), alpha).abs() <= STEP);
}

#[test]
fn ohira_highlights_on_top_and_side_differ() {
    // Eq. 23-25, figure 10a: R is constant on the top and varies on the side, so the two
    // centres part. L = (1, 1.2, 0.4), E = (0.2, 0.9, 1), (p, q, r) = (1, 4, 20): the top's
    // centre is near 70 degrees, the side's near 51.
    let (light, eye) = cylinder_light_eye();
    let model = Specular::Ohira(Ohira::matched_to(&Microfacet::new(1.0, 4.0, 40.0).unwrap()).unwrap());
    let side = cylinder::highlight_centre(&model, Face::Side, light, eye, SAMPLES).unwrap();
    let top = cylinder::highlight_centre(&model, Face::Top, light, eye, SAMPLES).unwrap();
    let apart = angle_difference(cylinder::fold_half_turn(top, side), side).abs().to_degrees();
    assert!(apart > 10.0, "top {top}, side {side}: only {apart} degrees apart");
}

/// The highlight centre of Ohira's model (eq. 1-5, `M = (sin t, 0, -cos t)` of eq. 23 on both
/// faces) by an argmax over `theta` in steps of 0.01 degrees of the `f64` textbook formula,
/// where the light and the eye are above the surface.
fn ohira_centre_f64(face: Face, (p, q, r): (f64, f64, f64), light: Vec3, eye: Vec3) -> Option<f64> {
    let (l, e) = (light.as_dvec3().normalize(), eye.as_dvec3().normalize());
    let mut best: Option<(f64, f64)> = None;
    for i in 0..36000 {
        let theta = (i as f64 / 100.0).to_radians();
        let n = match face {
            Face::Top => DVec3::Y,
            Face::Side => DVec3::new(theta.cos(), 0.0, theta.sin()),
        };
        if n.dot(l) <= 0.0 || n.dot(e) <= 0.0 {
            continue;
        }
        let m = DVec3::new(theta.sin(), 0.0, -theta.cos());
        let value = common::ohira_f64(p, q, r, n, m, l, e);
        if value > 0.0 && best.is_none_or(|(_, top)| value > top) {
            best = Some((theta, value));
        }
    }
    best.map(|(theta, _)| theta)
}

#[test]
fn ohira_centres_of_the_default_scene_match_an_f64_argmax() {
    // The default scene (scenes/default.scene): L = (1, 1.2, 0.4), E = (0.2, 0.9, 1),
    // (p, q, r) = (1, 4, 20). The library's centres within 0.5 degrees of the textbook's.
    let (light, eye) = cylinder_light_eye();
    let model = Specular::Ohira(Ohira::new(1.0, 4.0, 20.0).unwrap());
    let mut centres = Vec::new();
    for face in [Face::Top, Face::Side] {
        let want = ohira_centre_f64(face, (1.0, 4.0, 20.0), light, eye).expect("both faces have a highlight");
        let got = cylinder::highlight_centre(&model, face, light, eye, SAMPLES).unwrap();
        let off = match face {
            // The top is symmetric under theta + pi.
            Face::Top => angle_difference(cylinder::fold_half_turn(got, want as f32), want as f32),
            Face::Side => angle_difference(got, want as f32),
        };
        assert!(off.abs().to_degrees() <= 0.5, "{face:?}: library {got}, textbook {want}");
        centres.push(want);
    }
    // And they part (figure 10a): the textbook's own centres more than 10 degrees apart.
    let top = cylinder::fold_half_turn(centres[0] as f32, centres[1] as f32);
    assert!(angle_difference(top, centres[1] as f32).abs().to_degrees() > 10.0, "{centres:?}");
}

#[test]
fn ohira_highlight_can_vanish_from_one_face() {
    // Figure 10a's other failure: L = (0.6, 1, 0.9), E = (1, 0.5, 0.2) lights the side but
    // the eye misses every ellipsoid on the top.
    let (light, eye) = (Vec3::new(0.6, 1.0, 0.9), Vec3::new(1.0, 0.5, 0.2));
    let microfacet = Microfacet::new(1.0, 4.0, 40.0).unwrap();
    let ohira = Specular::Ohira(Ohira::matched_to(&microfacet).unwrap());
    assert!(cylinder::highlight_centre(&ohira, Face::Top, light, eye, SAMPLES).is_none());
    assert!(cylinder::highlight_centre(&ohira, Face::Side, light, eye, SAMPLES).is_some());
    let microfacet = Specular::Takagi(microfacet);
    assert!(cylinder::highlight_centre(&microfacet, Face::Top, light, eye, SAMPLES).is_some());
}

#[test]
fn grazing_light_and_eye_on_the_same_side() {
    // Section 4.3, figures 15-16: a plate brushed along z, light and eye low from +x.
    let microfacet = Microfacet::new(1.0, 4.0, 40.0).unwrap();
    let ohira = Ohira::matched_to(&microfacet).unwrap();
    let normal = Vec3::Y;
    let tangent = Linear::new(Vec3::Z).unwrap().tangent(Vec3::ZERO, normal);
    for (light_deg, eye_deg, eye_side) in [(5.0f32, 10.0f32, 0.1f32), (3.0, 3.0, 0.0), (8.0, 15.0, -0.2)] {
        let light = Vec3::new(light_deg.to_radians().cos(), light_deg.to_radians().sin(), 0.0);
        let eye = Vec3::new(eye_deg.to_radians().cos(), eye_deg.to_radians().sin(), eye_side);
        let phi = microfacet.eval(normal, tangent, light, eye);
        let rho = ohira.eval(normal, tangent, light, eye);
        assert!(phi > 0.0, "microfacet must still give a highlight");
        assert_eq!(rho, 0.0, "the eye misses Ohira's ellipsoid around R");
    }
}

#[test]
fn grazing_highlight_is_a_real_highlight() {
    // Section 4.3 with figure 15's plate (scratches along x, a = 1, b = 10, c = 40): light 5
    // degrees above the plate from +z, the eye from the same side at 3 to 30 degrees and up to
    // 20 degrees to either side. The microfacet peak over these is at least 1% of 2c and at
    // least 10 times Ohira's (which is 0: the eye misses every ellipsoid about R); both from
    // the f64 textbook formulas.
    let microfacet = Specular::Takagi(Microfacet::new(1.0, 10.0, 40.0).unwrap());
    let ohira = Specular::Ohira(Ohira::new(1.0, 10.0, 20.0).unwrap());
    let (normal, tangent) = (Vec3::Y, Vec3::X);
    let light = Vec3::new(0.0, 5f32.to_radians().sin(), 5f32.to_radians().cos());
    let (mut phi_peak, mut rho_peak) = (0.0f64, 0.0f64);
    for elevation in 3..=30 {
        for azimuth in -20..=20 {
            let (el, az) = ((elevation as f32).to_radians(), (azimuth as f32).to_radians());
            let eye = Vec3::new(el.cos() * az.sin(), el.sin(), el.cos() * az.cos());
            phi_peak = phi_peak.max(common::truth(&microfacet, normal, tangent, light, eye));
            rho_peak = rho_peak.max(common::truth(&ohira, normal, tangent, light, eye));
            let library = microfacet.eval(normal, tangent, light, eye) as f64;
            let exact = common::truth(&microfacet, normal, tangent, light, eye);
            assert!((library - exact).abs() <= 1e-5 * 80.0, "library {library} vs {exact}");
        }
    }
    assert!(phi_peak >= 0.01 * 80.0, "microfacet peak {phi_peak}");
    assert!(phi_peak >= 10.0 * rho_peak, "microfacet {phi_peak} vs Ohira {rho_peak}");
    assert_eq!(rho_peak, 0.0);
}

#[test]
fn straight_scratches_reflect_onto_a_cone() {
    // Section 4.1, eq. 10-13: scratches along z, facet normals in the xy plane; every mirror
    // vector of L has X^2 + Y^2 = l_x^2 + l_y^2 and Z = -l_z.
    let mut rng = Pcg64::seed_from_u64(4);
    for _ in 0..200 {
        let light =
            Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(0.1..1.0), rng.random_range(-1.0..1.0)).normalize();
        for _ in 0..20 {
            let tilt: f32 = rng.random_range(-1.2..1.2);
            let facet = Vec3::new(tilt.sin(), tilt.cos(), 0.0);
            let mirror = Ohira::mirror(facet, light);
            assert!((mirror.x * mirror.x + mirror.y * mirror.y - (light.x * light.x + light.y * light.y)).abs() < 1e-5);
            assert!((mirror.z + light.z).abs() < 1e-6);
        }
    }
}

#[test]
fn microfacet_reflection_follows_the_cone_and_ohira_does_not() {
    // The consequence of 4.1: along the cone the microfacet value has a ridge (h_u = 0), and it
    // stays bright far from R (0.7 rad along the cone: 15% of its peak), where Ohira's
    // ellipsoid around R has fallen to about 1%.
    let microfacet = Microfacet::new(0.2, 6.0, 40.0).unwrap();
    let ohira = Ohira::matched_to(&microfacet).unwrap();
    let frame = Frame::new(Vec3::Y, Vec3::Z).unwrap();
    let light = Vec3::new(0.5, 0.7, 0.3).normalize();
    let mirror = Ohira::mirror(Vec3::Y, light);
    let radius = (light.x * light.x + light.y * light.y).sqrt();
    let mirror_angle = mirror.y.atan2(mirror.x);
    let on_cone = |angle: f32| Vec3::new(radius * angle.cos(), radius * angle.sin(), -light.z);
    let at_r = microfacet.eval_in_frame(&frame, light, mirror);
    let away = on_cone(mirror_angle + 0.7);
    assert!(away.y > 0.0);
    let phi_away = microfacet.eval_in_frame(&frame, light, away);
    let rho_away = ohira.eval_in_frame(&frame, light, away);
    assert!(phi_away > 0.1 * at_r, "microfacet keeps {phi_away} of {at_r} along the cone");
    assert!(rho_away < 0.02 * ohira.eval_in_frame(&frame, light, mirror), "Ohira keeps {rho_away}");
    for dz in [-0.05f32, 0.05] {
        let off = (away + Vec3::new(0.0, 0.0, dz)).normalize();
        assert!(microfacet.eval_in_frame(&frame, light, off) < phi_away, "the cone is a ridge");
    }
}

#[test]
fn chord_formula_equals_a_numeric_ray_ellipsoid_intersection() {
    // Eq. 6 and eq. 9: the far intersection of the ray t*d with the ellipsoid, by bisection.
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..500 {
        let (a, b, c) =
            (rng.random_range(0.1..2.0f64), rng.random_range(0.5..10.0f64), rng.random_range(5.0..120.0f64));
        let model = Microfacet::new(a as f32, b as f32, c as f32).unwrap();
        let d = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(0.05..1.0))
            .normalize();
        let (dx, dy, dz) = (d.x as f64, d.y as f64, d.z as f64);
        let inside = |t: f64| (t * dx / a).powi(2) + (t * dy / b).powi(2) + ((t * dz - c) / c).powi(2) - 1.0;
        let (mut lo, mut hi) = (1e-9 * c, 4.0 * c);
        assert!(inside(lo) < 0.0 && inside(hi) > 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if inside(mid) < 0.0 { lo = mid } else { hi = mid }
        }
        let phi = model.phi(d, &Frame { u: Vec3::X, v: Vec3::Y, w: Vec3::Z }) as f64;
        assert!((phi - lo).abs() <= 1e-5 * (2.0 * c), "phi {phi}, numeric {lo}");
    }
}
