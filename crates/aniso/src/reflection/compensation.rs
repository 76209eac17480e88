//! Energy compensation for the multiple scattering between facets that Smith's single
//! scattering drops (beyond the paper; Kulla and Conty 2017, "Revisiting physically based
//! shading at Imageworks"), for any microfacet [`Distribution`].
//!
//! - `E(w)`: the single-scattering albedo with `F = 1`, `int D G2 <w,h>+ / w.z dw_h`, tabulated
//!   per BSDF on a grid of eyes over a quadrant ([`super::view_grid`]) (a quadrant; anisotropic, not collapsed to one
//!   roughness) by the distribution's own quadrature over facet normals.
//! - The lobe `f_ms(L, E) = F_ms (1 - E(L)) (1 - E(E)) / C`, `C = int (1 - E(w)) cos dw`:
//!   reciprocal, and with `F = 1` the total albedo is `E(E) + (1 - E(E)) = 1` exactly where the
//!   table is exact.
//! - Colour for `F < 1`, per channel: `F_ms(L, E) = F_1(L) F_1(E) E_avg / (1 - F_bar (1 - E_avg))`.
//!   `F_1(w)` is the Fresnel factor of the first bounce of the light that does not leave after
//!   it, `int <w,h>+ D (G1(w) - G2) F(w.h) dw_h / int <w,h>+ D (G1(w) - G2) dw_h`, tabulated
//!   beside `E`; by reciprocity it is also the last bounce's towards `L`. The bounces between
//!   leave with probability `E_avg = 1 - C / pi` and keep
//!   `F_bar = int F_1 (1 - E) cos dw / C`: the geometric series over the orders `k >= 2`.
//!   1 where `F = 1`. This is Kulla and Conty's `F_avg^2 E_avg / (1 - F_avg (1 - E_avg))` with
//!   the view-dependent `F_1` in place of the hemispherical `F_avg`: at grazing views the
//!   light that stays on the surface meets its first facet at grazing incidence, where `F` is
//!   larger than its average (the random walk of `tests/random_walk.rs` shows it).
//! - Sampling: the compensation lobe with probability `1 - E(E)`, cosine-weighted; otherwise
//!   the single-scattering lobe. `pdf = E(E) pdf_single + (1 - E(E)) L.z / pi`.
//!
//! The table is `f32`, read by the `f64` reference and the lanes alike.

use std::f64::consts::{FRAC_1_PI, PI};

use glam::DVec3;

use super::fresnel::{Fresnel, FresnelLanes};
use super::view_grid::ViewGrid;
use super::{Distribution, Evaluated};
use crate::lane_math::{below_one, cos_sin_turns, finite_non_negative, not, quotient, splat};
use crate::lanes::{Lanes, V3};
use crate::lobe::gauss_legendre;
use crate::point::zero;
use crate::simd::{Level, Sweep, sweep};

/// The eyes of the albedo table: 49 polar angles by 9 azimuths over a quadrant.
const EYES: ViewGrid = ViewGrid { polar: 49, azimuth: 9 };
/// The cosine at which the grid's grazing eyes (90 degrees) are integrated.
const GRAZING_COS: f64 = 1e-3;
/// The smallest `C` the lobe is made for: below it, no energy is lost.
const SMALLEST_LOSS: f64 = 1e-7;

/// The compensation lobe of one BSDF.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Compensation {
    /// `E(w)` with `F = 1` at the eye grid's nodes.
    albedo: Vec<f32>,
    /// `F_1(w)` per channel at the nodes.
    first_fresnel: [Vec<f32>; 3],
    /// `E_avg / (1 - F_bar (1 - E_avg)) / C` per channel, in `f64` and `f32`.
    series: DVec3,
    series_lanes: [f32; 3],
}

/// The albedo table's integrals, run in lanes at the best SIMD level: `E(e)` with `F = 1` for
/// each unit eye `e`, `int <e,h>+ D(h) G2(e, L) / e.z dw_h`, `L` the reflection of `e` about
/// `h` (0 where it is below the surface), `G2 = L.z / (L.z (1 + Lambda(e)) + L.z Lambda(L))`.
struct AlbedoBuild<'a, N> {
    ndf: &'a N,
    fresnel: FresnelLanes,
    /// The distribution's facet normals and weights as structure of arrays, padded with
    /// weight 0.
    nodes: [Vec<f32>; 4],
    eyes: Vec<DVec3>,
    albedo: Vec<f32>,
    first_fresnel: [Vec<f32>; 3],
}

impl<'a, N: Distribution> AlbedoBuild<'a, N> {
    fn new(ndf: &'a N, fresnel: &Fresnel, eyes: Vec<DVec3>) -> Self {
        let list = ndf.facet_quadrature();
        let padded = list.len().div_ceil(16) * 16;
        let nodes = [0, 1, 2, 3].map(|k| {
            let mut column: Vec<f32> = list.iter().map(|&(h, w)| [h.x, h.y, h.z, w][k] as f32).collect();
            column.resize(padded, if k == 2 { 1.0 } else { 0.0 });
            column
        });
        let n = eyes.len();
        Self {
            ndf,
            fresnel: fresnel.lanes(),
            nodes,
            albedo: vec![0.0; n],
            first_fresnel: [vec![1.0; n], vec![1.0; n], vec![1.0; n]],
            eyes,
        }
    }
}

impl<N: Distribution> Sweep for AlbedoBuild<'_, N> {
    #[inline(always)]
    fn sweep<S: Lanes>(&mut self) {
        let mut chunk = [0.0f32; 16];
        let mut total = |lanes: S| -> f64 {
            lanes.store(&mut chunk);
            chunk[..S::WIDTH].iter().map(|&v| f64::from(v)).sum()
        };
        let [x, y, z, w] = &self.nodes;
        for (index, eye) in self.eyes.iter().enumerate() {
            let e = V3 { x: splat::<S>(eye.x as f32), y: splat(eye.y as f32), z: splat(eye.z as f32) };
            let one_plus_lambda_e = splat::<S>(1.0) + quotient(self.ndf.cos_lambda_lanes(e), e.z);
            let g1_e = one_plus_lambda_e.fast_recip();
            // Sums of w <e,h>+ G2 [L up] (the albedo), of w <e,h>+ (G1(e) - G2 [L up]) (the
            // light that stays after the first bounce) and of the latter times F(e.h).
            let (mut kept, mut stays, mut stays_fresnel) = (0.0f64, 0.0f64, [0.0f64; 3]);
            for start in (0..w.len()).step_by(S::WIDTH) {
                let h = V3 { x: S::load(&x[start..]), y: S::load(&y[start..]), z: S::load(&z[start..]) };
                let eh = e.fused_dot(h);
                let l = h.scale(eh + eh) - e;
                let cos_lambda_l = self.ndf.cos_lambda_lanes(V3 { z: l.z.max(zero()), ..l });
                let g2 = quotient(l.z, l.z.mul_add(one_plus_lambda_e, cos_lambda_l));
                let visible = eh.gt(zero());
                let g2 = S::select(visible & l.z.gt(zero()) & finite_non_negative(g2), g2, zero());
                let weight = S::select(visible, S::load(&w[start..]) * eh, zero());
                kept += total(weight * g2);
                let staying = weight * (g1_e - g2).max(zero());
                stays += total(staying);
                let fresnel = self.fresnel.eval(eh.max(zero()));
                for (sum, f) in stays_fresnel.iter_mut().zip(fresnel) {
                    *sum += total(staying * f);
                }
            }
            self.albedo[index] = (kept / eye.z).clamp(0.0, 1.0) as f32;
            if stays > 0.0 {
                for (table, sum) in self.first_fresnel.iter_mut().zip(stays_fresnel) {
                    table[index] = (sum / stays).clamp(0.0, 1.0) as f32;
                }
            }
        }
    }
}

/// The grid's eye `(i, j)`, with a grazing eye raised to [`GRAZING_COS`].
fn grid_eye(i: usize, j: usize) -> DVec3 {
    let e = EYES.node(i, j);
    if e.z >= GRAZING_COS {
        return e;
    }
    let scale = (1.0 - GRAZING_COS * GRAZING_COS).sqrt() / e.x.hypot(e.y);
    DVec3::new(e.x * scale, e.y * scale, GRAZING_COS)
}

impl Compensation {
    /// The lobe for the distribution `ndf` and the Fresnel term `fresnel`, or `None` where the
    /// single scattering loses no energy.
    pub(crate) fn new<N: Distribution>(ndf: &N, fresnel: &Fresnel) -> Option<Self> {
        let eyes = (0..EYES.polar).flat_map(|i| (0..EYES.azimuth).map(move |j| grid_eye(i, j))).collect();
        let mut build = AlbedoBuild::new(ndf, fresnel, eyes);
        sweep(Level::best(), &mut build).expect("a supported level");
        let mut lobe = Self {
            albedo: build.albedo,
            first_fresnel: build.first_fresnel,
            series: DVec3::ZERO,
            series_lanes: [0.0; 3],
        };
        let average = lobe.hemispherical_average(|w| lobe.albedo(w));
        let loss = PI * (1.0 - average);
        if !(loss > SMALLEST_LOSS) {
            return None;
        }
        // F_bar per channel: the Fresnel factor of a bounce that the light does not leave.
        let staying = DVec3::from_array([0, 1, 2].map(|c| {
            let table = &lobe.first_fresnel[c];
            lobe.hemispherical_average(|w| (1.0 - lobe.albedo(w)) * Self::interpolate(table, w)) * PI / loss
        }));
        lobe.series = DVec3::splat(average / loss) / (DVec3::ONE - staying * (1.0 - average));
        lobe.series_lanes = lobe.series.as_vec3().to_array();
        Some(lobe)
    }

    /// The bilinear interpolation of the node values `table` at the unit local `w`.
    fn interpolate(table: &[f32], w: DVec3) -> f64 {
        let canonical = DVec3::new(w.x.abs(), w.y.abs(), w.z);
        EYES.bilinear(canonical).iter().map(|&(k, weight)| weight * f64::from(table[k])).sum()
    }

    /// `F_1(w)` per channel.
    fn first_fresnel(&self, w: DVec3) -> DVec3 {
        DVec3::from_array([0, 1, 2].map(|c| Self::interpolate(&self.first_fresnel[c], w)))
    }

    /// `E(w)` for the unit local `w`, bilinear between the grid's nodes.
    pub(crate) fn albedo(&self, w: DVec3) -> f64 {
        Self::interpolate(&self.albedo, w)
    }

    /// `int g(w) cos dw / pi` for `g` interpolated from the tables: Gauss-Legendre over each
    /// cell of the grid in `(p, phi)`, a quadrant times 4.
    fn hemispherical_average(&self, g: impl Fn(DVec3) -> f64) -> f64 {
        let rule = gauss_legendre(6);
        let polar_cells = (EYES.polar - 1) as f64;
        let azimuth_of = |r: f64| r.atan2(1.0 - r);
        let mut sum = 0.0;
        for i in 0..EYES.polar - 1 {
            for j in 0..EYES.azimuth - 1 {
                let (p0, p1) = (i as f64 / polar_cells, (i + 1) as f64 / polar_cells);
                let r = |j: usize| j as f64 / (EYES.azimuth - 1) as f64;
                let (phi0, phi1) = (azimuth_of(r(j)), azimuth_of(r(j + 1)));
                for &(x, wx) in &rule {
                    let p = 0.5 * (p0 + p1) + 0.5 * (p1 - p0) * x;
                    let theta = std::f64::consts::FRAC_PI_2 * (1.0 - (1.0 - p) * (1.0 - p));
                    let (sin, cos) = theta.sin_cos();
                    // d theta / d p = pi (1 - p); cos dw = cos sin d theta d phi.
                    let jacobian = PI * (1.0 - p) * sin * cos * 0.25 * (p1 - p0) * (phi1 - phi0);
                    for &(y, wy) in &rule {
                        let phi = 0.5 * (phi0 + phi1) + 0.5 * (phi1 - phi0) * y;
                        let w = DVec3::new(sin * phi.cos(), sin * phi.sin(), cos);
                        sum += wx * wy * jacobian * g(w);
                    }
                }
            }
        }
        4.0 * sum * FRAC_1_PI
    }

    /// The probability of drawing from the compensation lobe for the eye `e`: `1 - E(E)`.
    fn probability(&self, e: DVec3) -> f64 {
        (1.0 - self.albedo(e)).clamp(0.0, 1.0)
    }

    /// `f_ms(L, E)` per channel and, when `with_pdf`, its share of the mixture's density
    /// given the single-scattering lobe's `pdf_single`, for unit local `l`, `e` above the
    /// surface.
    pub(crate) fn add(&self, (f, pdf_single): (DVec3, f64), l: DVec3, e: DVec3) -> (DVec3, f64) {
        let lost_e = self.probability(e);
        let value = (1.0 - self.albedo(l)).max(0.0) * lost_e;
        let colour = self.first_fresnel(l) * self.first_fresnel(e) * self.series;
        (f + colour * value, (1.0 - lost_e) * pdf_single + lost_e * l.z * FRAC_1_PI)
    }

    /// A light direction for the unit local eye `e` above the surface and `u1`, `u2` in
    /// `[0, 1)`: from the compensation lobe with probability `1 - E(E)`, else from `single`
    /// with `u1` rescaled.
    pub(crate) fn sample(
        &self,
        e: DVec3,
        u1: f64,
        u2: f64,
        single: impl FnOnce(f64) -> Option<DVec3>,
    ) -> Option<DVec3> {
        let p = self.probability(e);
        if u1 < p {
            Some(cosine_direction((u1 / p).min(1.0), u2))
        } else {
            single(((u1 - p) / (1.0 - p)).clamp(0.0, 1.0))
        }
    }

    /// `E` and `F_1` per channel at the unit local `w`, in lanes.
    #[inline(always)]
    fn tables_lanes<S: Lanes>(&self, w: V3<S>) -> (S, [S; 3]) {
        let (first, a, b) = EYES.bilinear_lanes(w.x.abs(), w.y.abs(), w.z);
        let next_row = first + splat(EYES.azimuth as f32);
        let [red, green, blue] = &self.first_fresnel;
        (
            bilinear_lanes(&self.albedo, first, next_row, a, b),
            [
                bilinear_lanes(red, first, next_row, a, b),
                bilinear_lanes(green, first, next_row, a, b),
                bilinear_lanes(blue, first, next_row, a, b),
            ],
        )
    }

    /// [`Self::add`] in lanes, onto the single-scattering evaluation, for the lanes `ok`
    /// with `l`, `e` above the surface.
    #[inline(always)]
    pub(crate) fn add_lanes<S: Lanes, const PDF: bool>(
        &self,
        single: Evaluated<S>,
        l: V3<S>,
        e: V3<S>,
        ok: S::Mask,
    ) -> Evaluated<S> {
        let ok = ok & l.z.gt(zero()) & e.z.gt(zero());
        let one = splat::<S>(1.0);
        let ((albedo_e, fresnel_e), (albedo_l, fresnel_l)) = (self.tables_lanes(e), self.tables_lanes(l));
        let lost_e = (one - albedo_e).max(zero()).min(one);
        let value = (one - albedo_l).max(zero()) * lost_e;
        let [series_r, series_g, series_b] = self.series_lanes;
        let f = [
            S::select(ok, (fresnel_l[0] * fresnel_e[0] * splat(series_r)).mul_add(value, single.f[0]), single.f[0]),
            S::select(ok, (fresnel_l[1] * fresnel_e[1] * splat(series_g)).mul_add(value, single.f[1]), single.f[1]),
            S::select(ok, (fresnel_l[2] * fresnel_e[2] * splat(series_b)).mul_add(value, single.f[2]), single.f[2]),
        ];
        let pdf = if PDF {
            let cosine = l.z * splat(std::f32::consts::FRAC_1_PI);
            S::select(ok, (splat::<S>(1.0) - lost_e).mul_add(single.pdf, lost_e * cosine), single.pdf)
        } else {
            single.pdf
        };
        Evaluated { f, pdf, cos_light: S::select(ok, l.z, single.cos_light) }
    }

    /// The first step of [`Self::sample`] in lanes: which lanes draw from the compensation
    /// lobe (`u1 < 1 - E(E)`), and `u1` rescaled to `[0, 1)` within the lobe it picks.
    #[inline(always)]
    pub(crate) fn pick_lanes<S: Lanes>(&self, e: V3<S>, u1: S) -> (S::Mask, S) {
        let one = splat::<S>(1.0);
        let p = (one - self.tables_lanes(e).0).max(zero()).min(one);
        let compensating = u1.lt(p);
        let rest = (one - p).max(splat(f32::EPSILON));
        (compensating, below_one(S::select(compensating, quotient(u1, p), quotient(u1 - p, rest))))
    }

    /// The second step of [`Self::sample`] in lanes, for the lanes `ok`: the cosine-weighted
    /// direction for `u` and `u2` where `compensating`, else the single-scattering lobe's
    /// draw `single` (drawn with `u`); and whether the direction is above the surface.
    #[inline(always)]
    pub(crate) fn sample_lanes<S: Lanes>(
        compensating: S::Mask,
        u: S,
        u2: S,
        ok: S::Mask,
        (single_l, single_ok): (V3<S>, S::Mask),
    ) -> (V3<S>, S::Mask) {
        let one = splat::<S>(1.0);
        let radius = u.sqrt();
        let (cos, sin) = cos_sin_turns(u2.max(zero()).min(one));
        let cosine = V3 { x: radius * cos, y: radius * sin, z: (one - u).max(zero()).sqrt() };
        let l = V3 {
            x: S::select(compensating, cosine.x, single_l.x),
            y: S::select(compensating, cosine.y, single_l.y),
            z: S::select(compensating, cosine.z, single_l.z),
        };
        let drawn = (compensating & ok & cosine.z.gt(zero())) | (not::<S>(compensating) & single_ok);
        (l, drawn)
    }
}

/// The bilinear interpolation in lanes of `table` between the nodes `first`, `first + 1`
/// and `next_row`, `next_row + 1`, with the fractions `a` (between the rows) and `b`.
#[inline(always)]
fn bilinear_lanes<S: Lanes>(table: &[f32], first: S, next_row: S, a: S, b: S) -> S {
    let (e00, e01) = S::gather_pair(table, first);
    let (e10, e11) = S::gather_pair(table, next_row);
    let low = b.mul_add(e01 - e00, e00);
    let high = b.mul_add(e11 - e10, e10);
    a.mul_add(high - low, low)
}

/// A cosine-weighted direction for `u1`, `u2` in `[0, 1]`: density `L.z / pi`.
fn cosine_direction(u1: f64, u2: f64) -> DVec3 {
    let radius = u1.sqrt();
    let (sin, cos) = (2.0 * PI * u2).sin_cos();
    DVec3::new(radius * cos, radius * sin, (1.0 - u1).max(0.0).sqrt())
}
