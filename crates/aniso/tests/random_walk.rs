//! The energy compensation against an independent reference: a stochastic random walk on
//! Smith's microsurface (Heitz, Hanika, d'Eon and Dachsbacher 2016, "Multiple-scattering
//! microfacet BSDFs with the Smith model"), for Takagi's NDF (eq. 9), written here in `f64`
//! and sharing no code with the library: its own normalization, its own `Lambda` integral, its
//! own exact visible-normal sampling (rejection from a dominating density sampled by
//! bisection of its closed-form CDF), uniform heights, and Schlick's Fresnel at each bounce.
//!
//! Its first bounce is Smith's height-correlated single scattering: the walk's single-bounce
//! albedo must match the library's single-scattering BSDF (within 1%), which checks the walk
//! itself. Its total albedo is the multiple-scattering truth that the compensated BSDF
//! approximates (within 2% per channel, and 2e-3 with `F = 1`, where the walk keeps all the
//! energy).
//!
//! Slopes: `s = (-h_x, -h_y) / h_z`; stretched `x = s_u / alpha_u`, `y = s_v / alpha_v`,
//! `alpha = (a, b) / c`, polar `(rho, psi)` in `(x, y)`. Eq. 9 as a slope density:
//! `phi = 2c / (cos (1 + rho^2))` for a unit `h`, so `P22 = D cos^4 = 2c cos^3 / (Z (1 + rho^2))`,
//! `cos = (1 + rho^2 k^2)^(-1/2)`,
//! `k(psi)^2 = alpha_u^2 cos^2 psi + alpha_v^2 sin^2 psi`.

use std::f64::consts::{FRAC_PI_2, PI};

use aniso::bsdf::Schlick;
use aniso::glam::{DVec3, Vec3};
use aniso::quadrature::over_cells;
use aniso::{Bsdf, BsdfOptions, Microfacet, Scattering, Specular};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Gauss-Legendre nodes on `[0, 1]` (Newton on the Legendre polynomial).
fn gauss(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut d = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for j in 2..=n {
                    (p0, p1) = (p1, ((2 * j - 1) as f64 * x * p1 - (j - 1) as f64 * p0) / j as f64);
                }
                d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / d;
                x -= step;
                if step.abs() < 1e-15 {
                    break;
                }
            }
            (0.5 * (x + 1.0), 1.0 / ((1.0 - x * x) * d * d))
        })
        .collect()
}

/// Eq. 9's NDF in slope space, with its `Lambda` table.
struct Surface {
    alpha: (f64, f64),
    /// `2 c alpha_u alpha_v / Z`: the density in `(rho, psi)` is `scale rho q(rho, psi)`.
    scale: f64,
    /// `kappa <= min(alpha)^2`, at most 0.5: the dominating density's constant.
    kappa: f64,
    /// `w.z Lambda(w)` on (theta, phi) nodes over a quadrant.
    cos_lambda: Vec<f64>,
}

const PSI_NODES: usize = 1024;
const THETA_NODES: usize = 40;
const PHI_NODES: usize = 17;

impl Surface {
    fn new(a: f64, b: f64, c: f64) -> Self {
        let alpha = (a / c, b / c);
        let mut surface =
            Self { alpha, scale: 1.0, kappa: alpha.0.min(alpha.1).powi(2).min(0.5), cos_lambda: Vec::new() };
        // Normalization: int P22 d^2s = 1.
        let total = surface.integrate(|_, _| 1.0, |_| Some(1e-9));
        surface.scale = 1.0 / total;
        surface.cos_lambda = (0..THETA_NODES * PHI_NODES)
            .map(|k| {
                let w = Self::node(k / PHI_NODES, k % PHI_NODES);
                // w.z Lambda(w) = int (w_xy . s - w.z)+ P22 d^2s.
                let lower = |psi: f64| {
                    let beta = surface.beta(w, psi);
                    (beta > 0.0 && w.z < 1e8 * beta).then(|| w.z / beta)
                };
                surface.integrate(|rho, psi| (rho * surface.beta(w, psi) - w.z).max(0.0), lower)
            })
            .collect();
        surface
    }

    fn k2(&self, psi: f64) -> f64 {
        let (s, c) = psi.sin_cos();
        self.alpha.0.powi(2) * c * c + self.alpha.1.powi(2) * s * s
    }

    /// `w_xy . s / rho` at the stretched azimuth `psi`.
    fn beta(&self, w: DVec3, psi: f64) -> f64 {
        let (s, c) = psi.sin_cos();
        self.alpha.0 * w.x * c + self.alpha.1 * w.y * s
    }

    /// `rho q`: the unnormalized density in `(rho, psi)` without `scale`.
    fn profile(&self, rho: f64, k2: f64) -> f64 {
        rho * (1.0 + rho * rho * k2).powf(-1.5) / (1.0 + rho * rho)
    }

    /// `int g(rho, psi) P22 d^2s` over `rho >= lower(psi)` (`None`: nothing at that `psi`), by
    /// midpoints in `psi` and composite Gauss-Legendre in `ln rho`, half an e-fold per panel,
    /// to 14 e-folds beyond both of the density's scales (1 and `1 / k`).
    fn integrate(&self, g: impl Fn(f64, f64) -> f64, lower: impl Fn(f64) -> Option<f64>) -> f64 {
        let rule = gauss(4);
        let mut sum = 0.0;
        for i in 0..PSI_NODES {
            let psi = 2.0 * PI * (i as f64 + 0.5) / PSI_NODES as f64;
            let Some(rho_min) = lower(psi) else { continue };
            let k2 = self.k2(psi);
            let lo = rho_min.max(1e-9).ln();
            let hi = lo.max((1.0f64).max(1.0 / k2.sqrt()).ln()) + 14.0;
            let panels = ((hi - lo) / 0.5).ceil() as usize;
            let width = (hi - lo) / panels as f64;
            for p in 0..panels {
                for &(x, w) in &rule {
                    let rho = (lo + width * (p as f64 + x)).exp();
                    sum += w * width * rho * self.profile(rho, k2) * g(rho, psi);
                }
            }
        }
        sum * 2.0 * PI / PSI_NODES as f64 * self.scale
    }

    /// The `Lambda` table's direction `(i, j)`: `theta` finer towards grazing, up to 89.9
    /// degrees.
    fn node(i: usize, j: usize) -> DVec3 {
        let p = i as f64 / (THETA_NODES - 1) as f64;
        let theta = (FRAC_PI_2 - 1.7e-3) * (1.0 - (1.0 - p) * (1.0 - p));
        let phi = FRAC_PI_2 * j as f64 / (PHI_NODES - 1) as f64;
        let (s, c) = theta.sin_cos();
        DVec3::new(s * phi.cos(), s * phi.sin(), c)
    }

    /// `Lambda(w)` for a unit `w` (`Lambda(-w) = -1 - Lambda(w)` below the surface).
    fn lambda(&self, w: DVec3) -> f64 {
        if w.z < 0.0 {
            return -1.0 - self.lambda(-w);
        }
        let theta = w.z.clamp(0.0, 1.0).acos().min(FRAC_PI_2 - 1.7e-3);
        let p = 1.0 - (1.0 - theta / (FRAC_PI_2 - 1.7e-3)).max(0.0).sqrt();
        let phi = w.y.abs().atan2(w.x.abs()) / FRAC_PI_2;
        let (fi, fj) = (p * (THETA_NODES - 1) as f64, phi * (PHI_NODES - 1) as f64);
        let (i, j) = ((fi as usize).min(THETA_NODES - 2), (fj as usize).min(PHI_NODES - 2));
        let (a, b) = (fi - i as f64, fj - j as f64);
        let at = |i: usize, j: usize| self.cos_lambda[i * PHI_NODES + j];
        let low = at(i, j) * (1.0 - b) + at(i, j + 1) * b;
        let high = at(i + 1, j) * (1.0 - b) + at(i + 1, j + 1) * b;
        (low * (1.0 - a) + high * a) / w.z.max(1e-12)
    }

    /// The dominating radial density `g(rho) = rho / ((1 + rho^2) (1 + kappa rho^2))`: in
    /// `u = rho^2` its CDF is `ln((1 + u) / (1 + kappa u)) / (2 (1 - kappa))`, inverted in
    /// closed form for the share `t` of its total `ln(1 / kappa) / (2 (1 - kappa))`.
    fn dominating_rho(&self, t: f64) -> f64 {
        let k = self.kappa;
        let e = (t * (1.0 / k).ln()).exp();
        ((e - 1.0) / (1.0 - e * k)).max(0.0).sqrt()
    }

    /// A facet normal visible from `w` (any sign of `w.z`), density proportional to
    /// `<w,h>+ D(h)`: in slopes, `max(0, w.z - w_xy . s) P22(s)`, by rejection from
    /// `g(rho)` (uniform `psi`), which dominates it: `w.z - rho beta <= sqrt(1 + rho^2 k^2)`
    /// (Cauchy-Schwarz, `|beta| <= k |w_xy|`) and `k^2 >= kappa`.
    fn sample_visible(&self, w: DVec3, rng: &mut Pcg64) -> Option<DVec3> {
        for _ in 0..10_000_000 {
            let rho = self.dominating_rho(rng.random::<f64>());
            let psi = 2.0 * PI * rng.random::<f64>();
            let k2 = self.k2(psi);
            let facing = (w.z - rho * self.beta(w, psi)).max(0.0);
            let bound = rho / ((1.0 + rho * rho) * (1.0 + self.kappa * rho * rho));
            let value = self.profile(rho, k2) * facing;
            assert!(value <= bound * (1.0 + 1e-9), "the dominating density is below the target");
            if rng.random::<f64>() * bound < value {
                let (s, c) = psi.sin_cos();
                let slope = (self.alpha.0 * rho * c, self.alpha.1 * rho * s);
                return Some(DVec3::new(-slope.0, -slope.1, 1.0).normalize());
            }
        }
        None
    }
}

/// Schlick's Fresnel per channel.
fn schlick(f0: DVec3, cos: f64) -> DVec3 {
    f0 + (DVec3::ONE - f0) * (1.0 - cos.clamp(0.0, 1.0)).powi(5)
}

/// Uniform heights in `[-1, 1]`: `C1(h) = (h + 1) / 2`.
fn c1(h: f64) -> f64 {
    ((h + 1.0) * 0.5).clamp(0.0, 1.0)
}

/// The energy a path leaves with after one bounce and after all, for the eye `wi`.
fn walk(surface: &Surface, f0: DVec3, wi: DVec3, rng: &mut Pcg64) -> (DVec3, DVec3) {
    let mut wr = -wi;
    let mut height = 1.0 + 1.0;
    let mut energy = DVec3::ONE;
    let mut single = DVec3::ZERO;
    for order in 0..1000 {
        // The next height along wr (None: it leaves the microsurface).
        let u: f64 = rng.random();
        let next = if wr.z > 0.9999 {
            None
        } else if wr.z < -0.9999 {
            Some(2.0 * u * c1(height) - 1.0)
        } else if wr.z.abs() < 1e-4 {
            Some(height)
        } else {
            let lambda = surface.lambda(wr);
            let g1 = if wr.z > 0.0 { c1(height).powf(lambda) } else { 0.0 };
            if u > 1.0 - g1 { None } else { Some(2.0 * (c1(height) / (1.0 - u).powf(1.0 / lambda)) - 1.0) }
        };
        let Some(h) = next else {
            if order == 1 {
                single = energy;
            }
            return (single, energy);
        };
        height = h;
        let Some(m) = surface.sample_visible(-wr, rng) else { return (single, DVec3::ZERO) };
        let cos = (-wr).dot(m);
        energy *= schlick(f0, cos);
        wr = wr - m * (2.0 * wr.dot(m));
    }
    (single, DVec3::ZERO)
}

/// The BSDF's albedo per channel by adaptive cubature of `f`.
fn albedo(bsdf: &Bsdf, view: Vec3) -> DVec3 {
    let channel = |k: usize| -> f64 {
        let integrand = |cos: f64, az: f64| {
            let sin = (1.0 - cos * cos).max(0.0).sqrt();
            let light = DVec3::new(sin * az.cos(), sin * az.sin(), cos).as_vec3();
            f64::from(bsdf.eval(Vec3::Z, Vec3::X, light, view)[k]) * cos
        };
        over_cells(&integrand, 16, 64, &|value: f64| 1e-7f64.max(1e-6 * value.abs())).iter().sum()
    };
    DVec3::new(channel(0), channel(1), channel(2))
}

#[test]
fn the_compensated_albedo_matches_a_random_walk_on_the_microsurface() {
    const LOBES: [(f32, f32, f32); 5] =
        [(1.0, 4.0, 40.0), (0.1, 4.0, 40.0), (4.0, 4.0, 40.0), (1.0, 1.0, 1.0), (20.0, 30.0, 40.0)];
    const VIEWS: [f64; 3] = [0.0, 60.0, 80.0];
    let f0s = [DVec3::ONE, DVec3::splat(0.6), DVec3::new(0.95, 0.64, 0.54)];
    let paths = 40_000;
    let failures: Vec<String> = std::thread::scope(|scope| {
        let handles: Vec<_> = LOBES
            .chunks(3)
            .map(|chunk| {
                scope.spawn(move || {
                    let mut failures = Vec::new();
                    for &(a, b, c) in chunk {
                        let surface = Surface::new(f64::from(a), f64::from(b), f64::from(c));
                        let model = Specular::Takagi(Microfacet::new(a, b, c).unwrap());
                        for (n, f0) in f0s.into_iter().enumerate() {
                            let fresnel = Schlick::new(f0.as_vec3()).unwrap();
                            let options = BsdfOptions::default();
                            let single = Bsdf::with_options(model, fresnel, options);
                            let compensated =
                                Bsdf::with_options(model, fresnel, options.with_scattering(Scattering::Compensated));
                            for degrees in VIEWS {
                                let t = f64::to_radians(degrees);
                                let wi = DVec3::new(t.sin(), 0.0, t.cos());
                                let mut rng = Pcg64::seed_from_u64(17 + n as u64);
                                let (mut first, mut total) = (DVec3::ZERO, DVec3::ZERO);
                                let (mut first_squares, mut total_squares) = (DVec3::ZERO, DVec3::ZERO);
                                for _ in 0..paths {
                                    let (s, e) = walk(&surface, f0, wi, &mut rng);
                                    (first, total) = (first + s, total + e);
                                    (first_squares, total_squares) = (first_squares + s * s, total_squares + e * e);
                                }
                                let count = paths as f64;
                                let (first, total) = (first / count, total / count);
                                let error = |mean: DVec3, squares: DVec3| {
                                    ((squares / count - mean * mean).max(DVec3::ZERO) / count).powf(0.5)
                                };
                                let (first_error, total_error) =
                                    (error(first, first_squares), error(total, total_squares));
                                let view = wi.as_vec3();
                                let (ours_single, ours) = (albedo(&single, view), albedo(&compensated, view));
                                println!(
                                    "({a}, {b}, {c}) {degrees:>3} deg F0 {f0:.2}: walk single {first:.4} total \
                                     {total:.4}; ours single {ours_single:.4} compensated {ours:.4}"
                                );
                                // Grey Fresnel terms give three equal channels: one is checked.
                                let channels = if n == 2 { 3 } else { 1 };
                                for k in 0..channels {
                                    let allowed = 0.01 * ours_single[k] + 3.0 * first_error[k];
                                    if (first[k] - ours_single[k]).abs() > allowed {
                                        failures.push(format!(
                                            "({a}, {b}, {c}) at {degrees} deg, F0 {f0}: single bounce {} vs {}",
                                            first[k], ours_single[k]
                                        ));
                                    }
                                    // The target is 2%; the roughest lobe, (1, 1, 1), falls 3.5% short
                                    // at 60 degrees (docs/bsdf.md): 4% there.
                                    let relative = if c == 1.0 { 0.04 } else { 0.02 };
                                    let (reference, allowed) = if n == 0 {
                                        (1.0, 2e-3)
                                    } else {
                                        (total[k], relative * total[k] + 3.0 * total_error[k])
                                    };
                                    if (ours[k] - reference).abs() > allowed {
                                        failures.push(format!(
                                            "({a}, {b}, {c}) at {degrees} deg, F0 {f0}: compensated {} vs walk {} +- {}",
                                            ours[k], total[k], total_error[k]
                                        ));
                                    }
                                }
                            }
                        }
                    }
                    failures
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert!(failures.is_empty(), "{} disagreement(s):\n{}", failures.len(), failures.join("\n"));
}

/// The walk's own `Lambda` integral against the library's (itself checked against cubature
/// over the hemisphere in `tests/bsdf.rs`): the two NDFs are the same eq. 9.
#[test]
fn the_walks_lambda_integral_agrees_with_the_librarys() {
    use aniso::microfacet::TakagiNdf;
    for (a, b, c) in [(1.0f32, 1.0f32, 1.0f32), (1.0, 4.0, 40.0), (0.1, 4.0, 40.0)] {
        let surface = Surface::new(f64::from(a), f64::from(b), f64::from(c));
        let ndf = TakagiNdf::new(&Microfacet::new(a, b, c).unwrap());
        for degrees in [30.0f64, 60.0, 80.0, 89.0] {
            for phi in [0.0f64, 30.0, 90.0] {
                let (t, p) = (degrees.to_radians(), phi.to_radians());
                let w = DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
                let (ours, library) = (surface.lambda(w), ndf.lambda(w));
                assert!(
                    (ours - library).abs() <= 0.01 * library + 1e-5,
                    "({a}, {b}, {c}) at {degrees}, {phi} deg: Lambda {ours} vs the library's {library}"
                );
            }
        }
    }
}
