//! The fit between the models: known answers (a model fitted to itself from a far start),
//! independence of the start, and the fitted point as the minimum of the test's own `f64` error
//! (textbook GGX, eq. 9 with PAPER.md's normalization, another quadrature).

use aniso::fit::{VIEWS, fit, fit_from, widths, with_widths};
use aniso::glam::DVec3;
use aniso::microfacet::TakagiNdf;
use aniso::{Ggx, Microfacet, ModelKind, Specular};

fn relative(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn each_model_fitted_to_itself_from_a_far_start_finds_itself() {
    for kind in ModelKind::ALL {
        let source = with_widths(kind, (0.03, 0.12));
        for start in [(0.075, 0.048), (0.012, 0.3)] {
            let fitted = fit_from(&source, &with_widths(kind, start));
            let (along, across) = widths(&fitted.model);
            assert!(fitted.converged && !fitted.at_range_end(), "{kind:?} from {start:?}: {fitted:?}");
            assert!(
                relative(along, 0.03) < 5e-3 && relative(across, 0.12) < 5e-3,
                "{kind:?} from {start:?}: {fitted:?}"
            );
            assert!(fitted.residual < 5e-3, "{kind:?} from {start:?}: {fitted:?}");
        }
    }
}

#[test]
fn fits_between_models_do_not_depend_on_the_start() {
    let ggx = Specular::Ggx(Ggx::new(0.1, 0.3).unwrap());
    let takagi = Specular::Takagi(Microfacet::default());
    for (source, to) in [(ggx, ModelKind::Takagi), (ggx, ModelKind::Ohira), (takagi, ModelKind::Ggx)] {
        let reference = fit(&source, to);
        assert!(reference.converged && reference.model.kind() == to, "{reference:?}");
        let (along, across) = widths(&reference.model);
        for scale in [0.4, 2.5] {
            // Far in both widths, and with the anisotropy the other way round.
            for start in [(along * scale, across * scale), (along * scale, across / scale)] {
                let other = fit_from(&source, &with_widths(to, start));
                let (a, b) = widths(&other.model);
                assert!(other.converged, "{source:?} -> {to:?} from {start:?}: {other:?}");
                assert!(
                    relative(a, along) < 1e-2 && relative(b, across) < 1e-2,
                    "{source:?} -> {to:?} from {start:?}: {other:?} against {reference:?}"
                );
                assert!(relative(other.residual, reference.residual) < 1e-3);
            }
        }
    }
}

/// The test's own error of GGX `(alpha_u, alpha_v)` against Takagi's `(1, 4, 40)`: the module's
/// definition (relative L2 of `f cos`, `F = 1`, per view, averaged over [`VIEWS`]), integrated
/// over `L` in polar coordinates about the mirror direction, logarithmic in the angle.
struct IndependentError {
    views: Vec<View>,
}

/// One view of [`IndependentError`]: the eye, the quadrature's `(L, weight, f_S cos)`, and
/// `int (f_S cos)^2`.
struct View {
    e: DVec3,
    points: Vec<(DVec3, f64, f64)>,
    norm: f64,
}

/// Textbook Smith `Lambda` of GGX.
fn ggx_lambda(alpha: (f64, f64), w: DVec3) -> f64 {
    let t = ((alpha.0 * w.x).powi(2) + (alpha.1 * w.y).powi(2)) / (w.z * w.z);
    0.5 * ((1.0 + t).sqrt() - 1.0)
}

/// Textbook GGX `f cos(theta_L)` with height-correlated `G2`, `F = 1`.
fn ggx_f_cos(alpha: (f64, f64), l: DVec3, e: DVec3) -> f64 {
    let h = (l + e).normalize();
    let q = (h.x / alpha.0).powi(2) + (h.y / alpha.1).powi(2) + h.z * h.z;
    let d = 1.0 / (std::f64::consts::PI * alpha.0 * alpha.1 * q * q);
    d / (4.0 * e.z * (1.0 + ggx_lambda(alpha, l) + ggx_lambda(alpha, e)))
}

impl IndependentError {
    fn new() -> Self {
        // Eq. 9 for (a, b, c) = (1, 4, 40), normalized by PAPER.md's Z = 3.1225; Smith's
        // Lambda by the crate's f64 quadrature (not the table the fit reads).
        let ndf = TakagiNdf::new(&Microfacet::default());
        let takagi_f_cos = |l: DVec3, e: DVec3| {
            let h = (l + e).normalize();
            let phi = 80.0 * h.z / (h.z * h.z + 1600.0 * h.x * h.x + 100.0 * h.y * h.y);
            let lambda = |w: DVec3| aniso::smith::cos_lambda(&ndf, w) / w.z;
            phi / 3.1225 / (4.0 * e.z * (1.0 + lambda(l) + lambda(e)))
        };
        let (angles, azimuths) = (240, 96);
        let (low, high) = (1e-4f64.ln(), std::f64::consts::PI.ln());
        let mut views = Vec::new();
        for &(theta, azimuth) in &VIEWS {
            let (st, ct) = f64::from(theta).to_radians().sin_cos();
            let (sa, ca) = f64::from(azimuth).to_radians().sin_cos();
            let e = DVec3::new(st * ca, st * sa, ct);
            let mirror = DVec3::new(-e.x, -e.y, e.z);
            let t1 = if theta == 0.0 { DVec3::X } else { DVec3::Z.cross(mirror).normalize() };
            let t2 = mirror.cross(t1);
            let mut points = Vec::new();
            let mut norm = 0.0;
            for i in 0..angles {
                // Midpoints in u = ln(beta), d beta = beta du; d w = sin(beta) d beta d gamma.
                let du = (high - low) / angles as f64;
                let beta = (low + (i as f64 + 0.5) * du).exp();
                for j in 0..azimuths {
                    let dg = std::f64::consts::TAU / azimuths as f64;
                    let gamma = (j as f64 + 0.5) * dg;
                    let l = mirror * beta.cos() + (t1 * gamma.cos() + t2 * gamma.sin()) * beta.sin();
                    if l.z <= 1e-9 {
                        continue;
                    }
                    let weight = beta.sin() * beta * du * dg;
                    let source = takagi_f_cos(l, e);
                    norm += weight * source * source;
                    points.push((l, weight, source));
                }
            }
            views.push(View { e, points, norm });
        }
        Self { views }
    }

    fn error(&self, alpha: (f64, f64)) -> f64 {
        let per_view = self.views.iter().map(|view| {
            view.points.iter().map(|&(l, w, s)| w * (s - ggx_f_cos(alpha, l, view.e)).powi(2)).sum::<f64>() / view.norm
        });
        per_view.sum::<f64>() / VIEWS.len() as f64
    }
}

#[test]
fn the_fitted_ggx_minimizes_the_tests_own_error() {
    let fitted = fit(&Specular::Takagi(Microfacet::default()), ModelKind::Ggx);
    let Specular::Ggx(ggx) = fitted.model else { panic!("{fitted:?}") };
    let alpha = (f64::from(ggx.alpha_u()), f64::from(ggx.alpha_v()));
    let independent = IndependentError::new();
    let at_fit = independent.error(alpha);
    // The same error by the other quadrature.
    assert!(relative(at_fit.sqrt(), fitted.residual) < 2e-2, "{} against {}", at_fit.sqrt(), fitted.residual);
    for (du, dv) in [(1.05, 1.0), (0.95, 1.0), (1.0, 1.05), (1.0, 0.95)] {
        let moved = independent.error((alpha.0 * du, alpha.1 * dv));
        assert!(moved > at_fit, "alpha {alpha:?} scaled by ({du}, {dv}): {moved} <= {at_fit}");
    }
}
