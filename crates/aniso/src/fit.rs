//! A fit between the models (beyond the paper): the parameters of one model whose BSDF is
//! closest to another's, so that a GGX roughness a user knows becomes Takagi's `(a, b, c)` or
//! Ohira's `(p, q, r)`, and back.
//!
//! The error is the relative L2 difference of the cosine-weighted BSDFs, `F = 1`, averaged over
//! the views of [`VIEWS`]:
//!
//! `E(S, T) = mean over views E of  int (f_S - f_T)^2 cos^2(theta_L) dw_L / int f_S^2 cos^2(theta_L) dw_L`,
//!
//! and the residual is `sqrt(E)`: 0 for the same lobe, about 1 for lobes that do not overlap.
//! The integral over `L` is taken in the facet slope `m` of the half vector `h = normalize(L + E)`
//! (`dw_L = 4 (E.h) cos^3(theta_h) d^2 m`), on a polar grid stretched by the source lobe's
//! widths, so that the sharpest lobe is resolved as well as the widest.
//!
//! Each model's free parameters are its two widths in facet slope (a lobe's half-width at half
//! maximum, see [`widths`]); the third parameter of the paper's models is fixed by convention:
//! Takagi's normalized NDF depends only on `c/a` and `c/b` (eq. 9 divided by its integral), Ohira's
//! normalized lobe only on `r/p` and `r/q`, so `c = ` [`TAKAGI_C`] and `r = ` [`OHIRA_R`] (the
//! paper's values). The minimum is found by Levenberg-Marquardt in the logarithms of the widths,
//! from the half-width match unless a start is given.

use glam::DVec3;

use crate::bsdf::FacetSampling;
use crate::ggx::Ggx;
use crate::lobe::gauss_legendre;
use crate::microfacet::Microfacet;
use crate::model::{ModelKind, Specular};
use crate::ohira::Ohira;

/// Takagi's `c` in every fitted model: the paper's value (figure 26).
pub const TAKAGI_C: f32 = 40.0;
/// Ohira's `r` in every fitted model: the paper's matched value, `c/2`.
pub const OHIRA_R: f32 = 20.0;

/// The views the error is averaged over, as (angle from the normal, azimuth from the scratches)
/// in degrees: five elevations up to grazing, along, diagonal to and across the scratches (every
/// model is symmetric under `u -> -u` and `v -> -v`, so one quadrant of azimuths covers all).
pub const VIEWS: [(f32, f32); 13] = [
    (0.0, 0.0),
    (20.0, 0.0),
    (20.0, 45.0),
    (20.0, 90.0),
    (40.0, 0.0),
    (40.0, 45.0),
    (40.0, 90.0),
    (60.0, 0.0),
    (60.0, 45.0),
    (60.0, 90.0),
    (75.0, 0.0),
    (75.0, 45.0),
    (75.0, 90.0),
];

/// The widths a fit explores, in facet slope: GGX's `alpha` range times `sqrt(sqrt 2 - 1)`.
const WIDTH_RANGE: (f64, f64) = (6.5e-4, 1.28);
/// Nodes of the grid per view: radial (Gauss-Legendre in `t = rho / (1 + rho)`) and azimuthal.
const RADIAL_NODES: usize = 24;
const AZIMUTH_NODES: usize = 32;
/// The step of the forward differences, in the logarithm of a width.
const STEP: f64 = 1e-3;
/// Converged when the next step would move each width by less than this, relatively.
const TOLERANCE: f64 = 1e-3;
/// The largest step, in the logarithm of a width (a factor of 2).
const MAX_STEP: f64 = std::f64::consts::LN_2;
/// The most Levenberg-Marquardt iterations.
const MAX_ITERATIONS: usize = 40;

/// The result of a fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    /// The fitted model (its third parameter fixed by convention, see the module's notes).
    pub model: Specular,
    /// `sqrt(E)` at the fitted model: the relative L2 error averaged over the views.
    pub residual: f64,
    /// Whether the optimizer converged; when not, `model` is the best point it found.
    pub converged: bool,
    /// How many times the error was evaluated (each builds the model's BSDF).
    pub evaluations: usize,
}

/// `sqrt(1 / (sqrt 2 - 1))`: GGX's `alpha` per unit of half-width at half maximum.
fn ggx_alpha_per_width() -> f64 {
    1.0 / (std::f64::consts::SQRT_2 - 1.0).sqrt()
}

/// A model's half-widths at half maximum in facet slope, along and across the scratches: `a/c`
/// and `b/c` for eq. 9; `p/(2r)` and `q/(2r)` for Ohira's lobe (a mirror direction turns by twice
/// its facet's tilt, see [`Ohira::matched_to`]); `alpha sqrt(sqrt 2 - 1)` for GGX (see
/// [`Ggx::matched_to`]).
pub fn widths(model: &Specular) -> (f64, f64) {
    match model {
        Specular::Takagi(m) => (f64::from(m.a() / m.c()), f64::from(m.b() / m.c())),
        Specular::Ohira(m) => (f64::from(m.p() / m.r()) / 2.0, f64::from(m.q() / m.r()) / 2.0),
        Specular::Ggx(m) => {
            (f64::from(m.alpha_u()) / ggx_alpha_per_width(), f64::from(m.alpha_v()) / ggx_alpha_per_width())
        }
    }
}

/// The model of `kind` with these half-widths (see [`widths`]), each clamped to the range a fit
/// explores; `c` and `r` by convention.
pub fn with_widths(kind: ModelKind, widths: (f64, f64)) -> Specular {
    let (along, across) = clamped(widths);
    let built = match kind {
        ModelKind::Takagi => {
            let c = f64::from(TAKAGI_C);
            Microfacet::new((along * c) as f32, (across * c) as f32, TAKAGI_C).map(Specular::Takagi)
        }
        ModelKind::Ohira => {
            let two_r = 2.0 * f64::from(OHIRA_R);
            Ohira::new((along * two_r) as f32, (across * two_r) as f32, OHIRA_R).map(Specular::Ohira)
        }
        ModelKind::Ggx => {
            let alpha = |width: f64| ((width * ggx_alpha_per_width()) as f32).clamp(Ggx::MIN_ALPHA, Ggx::MAX_ALPHA);
            Ggx::new(alpha(along), alpha(across)).map(Specular::Ggx)
        }
    };
    built.expect("every width within the range a fit explores gives a valid model")
}

impl Fit {
    /// Whether a fitted width lies at an end of the range a fit explores (slopes
    /// `6.5e-4..1.28`, GGX's `alpha` range): the fit is then the best within the range, not the
    /// unconstrained minimum.
    pub fn at_range_end(&self) -> bool {
        let (along, across) = widths(&self.model);
        [along, across].iter().any(|&w| w <= WIDTH_RANGE.0 * (1.0 + 1e-6) || w >= WIDTH_RANGE.1 * (1.0 - 1e-6))
    }
}

/// The fit of a model of kind `to` to `source`, started from the half-width match.
pub fn fit(source: &Specular, to: ModelKind) -> Fit {
    fit_from(source, &with_widths(to, widths(source)))
}

/// The fit of a model of `start`'s kind to `source`, started from `start`'s widths.
pub fn fit_from(source: &Specular, start: &Specular) -> Fit {
    let problem = Problem::new(source);
    let kind = start.kind();
    let (along, across) = clamped(widths(start));
    let mut evaluate = Evaluation::new(&problem, kind);
    let x = [along.ln(), across.ln()];
    let (x, error, converged) = levenberg_marquardt(&mut evaluate, x);
    Fit { model: model_at(kind, x), residual: error.sqrt(), converged, evaluations: evaluate.count }
}

/// The model of `kind` for OpenPBR's `specular_roughness` and `specular_roughness_anisotropy`
/// (each in `[0, 1]`): GGX by OpenPBR's own mapping ([`Ggx::from_openpbr`]), Takagi's and
/// Ohira's models by their fit to that GGX (the [`Fit`] says how close).
pub fn openpbr(kind: ModelKind, roughness: f32, anisotropy: f32) -> Result<Fit, crate::ParamError> {
    let ggx = Specular::Ggx(Ggx::from_openpbr(roughness, anisotropy)?);
    Ok(match kind {
        ModelKind::Ggx => Fit { model: ggx, residual: 0.0, converged: true, evaluations: 0 },
        _ => fit(&ggx, kind),
    })
}

/// The residual `sqrt(E(a, b))` of `b` against `a` (not symmetric: the grid and the normalization
/// are `a`'s).
pub fn residual(a: &Specular, b: &Specular) -> f64 {
    let problem = Problem::new(a);
    Evaluation::new(&problem, b.kind()).error_of(b).sqrt()
}

/// Both widths within the range a fit explores.
fn clamped((along, across): (f64, f64)) -> (f64, f64) {
    (along.clamp(WIDTH_RANGE.0, WIDTH_RANGE.1), across.clamp(WIDTH_RANGE.0, WIDTH_RANGE.1))
}

fn model_at(kind: ModelKind, x: [f64; 2]) -> Specular {
    with_widths(kind, (x[0].exp(), x[1].exp()))
}

/// The quadrature of the error for one source: the directions, each point's weight (with the
/// view's normalization and the mean over views folded in), and the source's `f cos`.
struct Problem {
    /// `(L, E)` in the local frame, unit, both above the surface.
    points: Vec<(DVec3, DVec3)>,
    weight: Vec<f64>,
    source: Vec<f64>,
}

impl Problem {
    fn new(source: &Specular) -> Self {
        let (along, across) = clamped(widths(source));
        let radial: Vec<(f64, f64)> = gauss_legendre(RADIAL_NODES)
            .into_iter()
            .map(|(s, w)| {
                // t in (0, 1), rho = t / (1 - t), d rho = dt / (1 - t)^2.
                let t = 0.5 * (1.0 + s);
                let rho = t / (1.0 - t);
                (rho, 0.5 * w / ((1.0 - t) * (1.0 - t)))
            })
            .collect();
        let azimuth_weight = std::f64::consts::TAU / AZIMUTH_NODES as f64;
        let mut views = Vec::with_capacity(VIEWS.len());
        let mut problem = Self { points: Vec::new(), weight: Vec::new(), source: Vec::new() };
        for &(theta, azimuth) in &VIEWS {
            let first = problem.weight.len();
            let (sin_t, cos_t) = f64::from(theta).to_radians().sin_cos();
            let (sin_a, cos_a) = f64::from(azimuth).to_radians().sin_cos();
            let e = DVec3::new(sin_t * cos_a, sin_t * sin_a, cos_t);
            for &(rho, radial_weight) in &radial {
                for j in 0..AZIMUTH_NODES {
                    let psi = (j as f64 + 0.5) * azimuth_weight;
                    let m = (along * rho * psi.cos(), across * rho * psi.sin());
                    let h = DVec3::new(-m.0, -m.1, 1.0).normalize();
                    let eh = e.dot(h);
                    let l = 2.0 * eh * h - e;
                    if !(eh > 0.0 && l.z > 0.0) {
                        continue;
                    }
                    // dw_L = 4 (E.h) cos^3(theta_h) d^2 m, d^2 m = along across rho d rho d psi.
                    let jacobian = 4.0 * eh * h.z.powi(3) * along * across * rho;
                    problem.points.push((l.normalize(), e));
                    problem.weight.push(radial_weight * azimuth_weight * jacobian);
                }
            }
            views.push(first..problem.weight.len());
        }
        problem.source = problem.f_cos(source);
        // Normalize each view by its own integral of (f_S cos)^2 and average over the views.
        for range in views {
            let norm: f64 = range.clone().map(|i| problem.weight[i] * problem.source[i] * problem.source[i]).sum();
            let scale = if norm > 0.0 { 1.0 / (norm * VIEWS.len() as f64) } else { 0.0 };
            problem.weight[range].iter_mut().for_each(|w| *w *= scale);
        }
        problem
    }

    /// `f cos(theta_L)` of `model` (`F = 1`) at every point, by the BSDF's `f64` reference.
    fn f_cos(&self, model: &Specular) -> Vec<f64> {
        let reflector = model.reflector(FacetSampling::Distribution);
        self.points.iter().map(|&(l, e)| reflector.value(l, e) * l.z).collect()
    }
}

/// The residuals of one kind of model against a [`Problem`], counting evaluations.
struct Evaluation<'a> {
    problem: &'a Problem,
    kind: ModelKind,
    count: usize,
    residuals: Vec<f64>,
}

impl<'a> Evaluation<'a> {
    fn new(problem: &'a Problem, kind: ModelKind) -> Self {
        Self { problem, kind, count: 0, residuals: Vec::new() }
    }

    /// `sqrt(w_i) (g_S - g_T)` at the model of widths `exp(x)`, into `self.residuals`; returns
    /// their sum of squares, `E`.
    fn at(&mut self, x: [f64; 2]) -> f64 {
        self.error_of(&model_at(self.kind, x))
    }

    fn error_of(&mut self, model: &Specular) -> f64 {
        self.count += 1;
        let target = self.problem.f_cos(model);
        self.residuals.clear();
        self.residuals.extend(
            self.problem.weight.iter().zip(&self.problem.source).zip(&target).map(|((w, s), t)| w.sqrt() * (s - t)),
        );
        self.residuals.iter().map(|r| r * r).sum()
    }
}

/// Levenberg-Marquardt over the two log-widths: the point, its error, and whether it
/// converged. The Jacobian comes from forward differences and is carried between steps by
/// Broyden's rank-one update (each error evaluation builds the model's tables, so evaluations
/// are what a fit costs); it is taken afresh after a rejected step and before convergence is
/// declared.
fn levenberg_marquardt(evaluation: &mut Evaluation<'_>, mut x: [f64; 2]) -> ([f64; 2], f64, bool) {
    let bounds = (WIDTH_RANGE.0.ln(), WIDTH_RANGE.1.ln());
    let mut error = evaluation.at(x);
    let mut residuals = evaluation.residuals.clone();
    let mut jacobian = differences(evaluation, x, &residuals, bounds.1);
    let mut fresh = true;
    let mut damping = 1e-2;
    for _ in 0..MAX_ITERATIONS {
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(p, q)| p * q).sum::<f64>();
        let (a, b, d) =
            (dot(&jacobian[0], &jacobian[0]), dot(&jacobian[0], &jacobian[1]), dot(&jacobian[1], &jacobian[1]));
        let gradient = [dot(&jacobian[0], &residuals), dot(&jacobian[1], &residuals)];
        // (J^T J + damping diag(J^T J)) step = -J^T r.
        let (a, d) = (a * (1.0 + damping), d * (1.0 + damping));
        let determinant = a * d - b * b;
        let mut step = if determinant > 0.0 && determinant.is_finite() {
            [-(d * gradient[0] - b * gradient[1]) / determinant, -(a * gradient[1] - b * gradient[0]) / determinant]
        } else {
            [0.0, 0.0]
        };
        // A trust region: no width changes by more than a factor MAX_STEP in one step.
        let longest = step[0].abs().max(step[1].abs());
        if longest > MAX_STEP {
            step = step.map(|s| s * MAX_STEP / longest);
        }
        let candidate = [(x[0] + step[0]).clamp(bounds.0, bounds.1), (x[1] + step[1]).clamp(bounds.0, bounds.1)];
        let moved = [candidate[0] - x[0], candidate[1] - x[1]];
        if moved[0].abs().max(moved[1].abs()) < TOLERANCE {
            if fresh {
                return (x, error, true);
            }
            (jacobian, fresh) = (differences(evaluation, x, &residuals, bounds.1), true);
            continue;
        }
        let candidate_error = evaluation.at(candidate);
        if candidate_error < error {
            // Broyden: J += (r_new - r - J s) s^T / (s^T s).
            let length_squared = moved[0] * moved[0] + moved[1] * moved[1];
            for (i, (&new, old)) in evaluation.residuals.iter().zip(residuals.iter_mut()).enumerate() {
                let miss = new - *old - jacobian[0][i] * moved[0] - jacobian[1][i] * moved[1];
                jacobian[0][i] += miss * moved[0] / length_squared;
                jacobian[1][i] += miss * moved[1] / length_squared;
                *old = new;
            }
            (x, error, fresh) = (candidate, candidate_error, false);
            damping = (damping / 3.0).max(1e-9);
        } else {
            damping *= 8.0;
            if !fresh {
                (jacobian, fresh) = (differences(evaluation, x, &residuals, bounds.1), true);
            }
        }
    }
    (x, error, false)
}

/// The Jacobian of the residuals at `x` by forward differences (backwards at the upper bound).
fn differences(evaluation: &mut Evaluation<'_>, x: [f64; 2], residuals: &[f64], upper: f64) -> [Vec<f64>; 2] {
    [0, 1].map(|k| {
        let mut moved = x;
        let step = if x[k] + STEP > upper { -STEP } else { STEP };
        moved[k] += step;
        evaluation.at(moved);
        evaluation.residuals.iter().zip(residuals).map(|(r, r0)| (r - r0) / step).collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widths_round_trip_through_every_kind() {
        for kind in ModelKind::ALL {
            for widths_in in [(0.025, 0.1), (0.2, 0.05), (0.01, 0.01)] {
                let (along, across) = widths(&with_widths(kind, widths_in));
                assert!(
                    (along / widths_in.0 - 1.0).abs() < 1e-5 && (across / widths_in.1 - 1.0).abs() < 1e-5,
                    "{kind:?}"
                );
            }
        }
        assert_eq!(with_widths(ModelKind::Takagi, (0.025, 0.1)).parameters()[2], TAKAGI_C);
    }

    #[test]
    fn the_same_lobe_has_no_residual_and_a_distant_one_nearly_one() {
        let model = Specular::Takagi(Microfacet::default());
        assert!(residual(&model, &model) == 0.0);
        let far = with_widths(ModelKind::Takagi, (0.5, 0.9));
        let r = residual(&model, &far);
        assert!(r > 0.9 && r < 1.1, "{r}");
    }
}
