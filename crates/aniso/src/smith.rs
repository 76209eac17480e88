//! Smith masking for any normal distribution (beyond the paper), in `f64`.
//!
//! Under Smith's assumption, for any NDF `D` normalized as `int D(h) cos(theta_h) dw_h = 1`,
//! `1 + Lambda(w) = (1 / cos(theta_w)) int <w, h>+ D(h) dw_h`. Since `int h D dw_h` is the
//! normal (the tangent parts cancel for a centrally symmetric `D`), only the facets facing
//! away from `w` add anything: `cos(theta_w) Lambda(w) = int_{w.h < 0} |w.h| D(h) dw_h`.
//!
//! That integral is taken over the half-turn of facet azimuths facing away from `w` by
//! Gauss-Legendre in an azimuth variable that resolves both where a sharp lobe's facets are
//! and where the facets facing away from `w` are (`AzimuthMap`), and along each azimuth in
//! closed form where the NDF has one (eq. 9 has: `crate::microfacet`), numerically otherwise
//! ([`Ndf::facing_away`]). [`SmithTable`] tabulates it for the BSDF.

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::OnceLock;

use glam::DVec3;

use crate::lobe::{gauss_legendre, k_squared};

/// Nodes of the azimuth quadrature, over the half-turn of facets facing away from `w`.
pub(crate) const AZIMUTH_NODES: usize = 40;
/// Nodes of the numeric inner integral ([`Ndf::facing_away`]'s default).
const BETA_NODES: usize = 20;

/// A normal distribution the Smith integral can be taken of.
pub trait Ndf {
    /// `D(h)`, per steradian, with `int D cos(theta_h) dw_h = 1`, for a unit local `h`.
    fn d(&self, h: DVec3) -> f64;
    /// The stretch `(A, B)` under which the azimuth density is nearly uniform (`1/alpha` of
    /// each axis for GGX; `c/a`, `c/b` for eq. 9).
    fn stretch(&self) -> (f64, f64);
    /// Along the azimuth `(cos_az, sin_az)` of `h`, `int_0^x0 (g sqrt(1 - x^2) - cos_w x) D dx`
    /// over `x = cos(theta_h)`, where `g = -sin(theta_w) cos(az - az_w) > 0` and `x0 = g /
    /// hypot(g, cos_w)` is where the facets stop facing away from `w`. By default a
    /// Gauss-Legendre rule in `beta = atan(k tan(theta_h))`, which flattens an ellipsoid-like
    /// lobe; distributions with a closed form override it.
    fn facing_away(&self, cos_az: f64, sin_az: f64, g: f64, cos_w: f64) -> f64 {
        let (a, b) = self.stretch();
        let k = k_squared(a * a, b * b, cos_az, sin_az).sqrt();
        let beta_edge = (k * cos_w).atan2(g);
        let half = 0.5 * (FRAC_PI_2 - beta_edge);
        let mut sum = 0.0;
        for &(s, weight) in beta_rule() {
            let beta = beta_edge + half * (1.0 + s);
            let (sin_b, cos_b) = beta.sin_cos();
            let norm2 = sin_b * sin_b + k * k * cos_b * cos_b;
            let (sin_t, cos_t) = (sin_b / norm2.sqrt(), k * cos_b / norm2.sqrt());
            let facing = g * sin_t - cos_w * cos_t;
            if facing > 0.0 {
                // dx = sin(theta) dtheta, dtheta = k / (sin^2(beta) + k^2 cos^2(beta)) dbeta.
                let jacobian = sin_t * k / norm2;
                sum += half * weight * facing * self.d(DVec3::new(sin_t * cos_az, sin_t * sin_az, cos_t)) * jacobian;
            }
        }
        sum
    }
}

/// `cos(theta_w) Lambda(w)` for the unit direction `w` (`w.z >= 0`), with
/// `AZIMUTH_NODES` (40) nodes.
pub fn cos_lambda<N: Ndf + ?Sized>(ndf: &N, w: DVec3) -> f64 {
    cos_lambda_with(ndf, w, azimuth_rule())
}

/// [`cos_lambda`] with `n` azimuth nodes (for convergence checks).
pub fn cos_lambda_with_nodes<N: Ndf + ?Sized>(ndf: &N, w: DVec3, n: usize) -> f64 {
    cos_lambda_with(ndf, w, &gauss_legendre(n))
}

fn cos_lambda_with<N: Ndf + ?Sized>(ndf: &N, w: DVec3, rule: &[(f64, f64)]) -> f64 {
    let sin_w = (w.x * w.x + w.y * w.y).sqrt();
    if sin_w <= 0.0 {
        return 0.0;
    }
    AwayNodes::new(ndf.stretch(), w.y.atan2(w.x), rule).cos_lambda(ndf, sin_w, w.z)
}

/// One quadrature node of [`AwayNodes`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct AwayNode {
    pub(crate) cos_az: f64,
    pub(crate) sin_az: f64,
    /// `-cos(az - az_w) > 0`: `g = sin(theta_w) away`.
    pub(crate) away: f64,
    /// The weight in `az`.
    pub(crate) weight: f64,
}

/// The quadrature nodes over the half-turn of facet azimuths facing away from a direction at
/// azimuth `az_w`: shared by every `theta_w` at that azimuth.
pub(crate) struct AwayNodes {
    pub(crate) nodes: Vec<AwayNode>,
}

impl AwayNodes {
    pub(crate) fn new(stretch: (f64, f64), az_w: f64, rule: &[(f64, f64)]) -> Self {
        let map = AzimuthMap { a: stretch.0, b: stretch.1 };
        let (start, end) = (map.chi(az_w + FRAC_PI_2), map.chi(az_w + 3.0 * FRAC_PI_2));
        let half = 0.5 * (end - start);
        let (mut az, mut chi) = (az_w + FRAC_PI_2, start);
        let mut slope = map.slope(az.cos(), az.sin());
        let (cos_w, sin_w) = (az_w.cos(), az_w.sin());
        let mut nodes = Vec::with_capacity(rule.len());
        // The rule's nodes run from +1 to -1; in increasing order each starts from the last.
        for &(t, weight) in rule.iter().rev() {
            let target = start + half * (1.0 + t);
            let (cos_az, sin_az);
            (az, cos_az, sin_az, slope) = map.invert(target, az + (target - chi) / slope);
            chi = target;
            let away = -(cos_az * cos_w + sin_az * sin_w);
            if away > 0.0 {
                nodes.push(AwayNode { cos_az, sin_az, away, weight: half * weight / slope });
            }
        }
        Self { nodes }
    }

    /// `cos(theta_w) Lambda(w)` for `w` at `(sin_w, cos_w)` and this azimuth.
    pub(crate) fn cos_lambda<N: Ndf + ?Sized>(&self, ndf: &N, sin_w: f64, cos_w: f64) -> f64 {
        self.nodes.iter().map(|n| n.weight * ndf.facing_away(n.cos_az, n.sin_az, sin_w * n.away, cos_w)).sum()
    }
}

/// The azimuth variable of the Smith quadrature, `chi = (az + psi) / 2` with
/// `tan(psi) = (B/A) tan(az)`: its nodes are spread half uniformly in `az` (where the facets
/// facing away from a `w` along the scratches are) and half as the lobe's `1/k^2`
/// (`d psi / d az = A B / k^2`: where a sharp lobe's facets are). Either alone misses the
/// other's region for (0.1, 4, 40) by up to 20% at grazing.
struct AzimuthMap {
    a: f64,
    b: f64,
}

impl AzimuthMap {
    /// `chi(az)`; `psi - az = atan((B - A) sin cos / (A cos^2 + B sin^2))`, continuous.
    fn chi(&self, az: f64) -> f64 {
        let (s, c) = az.sin_cos();
        self.chi_at(az, c, s)
    }

    fn chi_at(&self, az: f64, c: f64, s: f64) -> f64 {
        az + 0.5 * ((self.b - self.a) * s * c / (self.a * c * c + self.b * s * s)).atan()
    }

    /// `d chi / d az = (1 + A B / k^2) / 2`.
    fn slope(&self, c: f64, s: f64) -> f64 {
        let k2 = self.a * self.a * c * c + self.b * self.b * s * s;
        0.5 * (1.0 + self.a * self.b / k2)
    }

    /// The `az` with `chi(az) = chi` (`|az - chi| < pi/4`) by safeguarded Newton from
    /// `guess`, with its cosine, sine and slope.
    fn invert(&self, chi: f64, guess: f64) -> (f64, f64, f64, f64) {
        let (mut lo, mut hi) = (chi - FRAC_PI_2, chi + FRAC_PI_2);
        let mut az = guess.clamp(lo, hi);
        for _ in 0..60 {
            let (s, c) = az.sin_cos();
            let residual = self.chi_at(az, c, s) - chi;
            let slope = self.slope(c, s);
            if residual.abs() <= 1e-11 {
                return (az, c, s, slope);
            }
            if residual > 0.0 {
                hi = az
            } else {
                lo = az
            }
            let mut next = az - residual / slope;
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            az = next;
        }
        let (s, c) = az.sin_cos();
        (az, c, s, self.slope(c, s))
    }
}

/// The azimuth quadrature's Gauss-Legendre rule, computed once.
pub(crate) fn azimuth_rule() -> &'static [(f64, f64)] {
    static RULE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    RULE.get_or_init(|| gauss_legendre(AZIMUTH_NODES))
}

/// The numeric inner integral's Gauss-Legendre rule, computed once.
fn beta_rule() -> &'static [(f64, f64)] {
    static RULE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    RULE.get_or_init(|| gauss_legendre(BETA_NODES))
}

/// `Lambda(w)` for a unit local `w` above the surface, by quadrature (`+inf` at grazing).
pub fn lambda<N: Ndf + ?Sized>(ndf: &N, w: DVec3) -> f64 {
    cos_lambda(ndf, w) / w.z
}

/// The table's rows: `mu = cot(theta_w)` from `2^FIRST_OCTAVE` (89.9 degrees) over `OCTAVES`
/// octaves (to 1.8 degrees), `OCTAVE_STEPS` rows per octave, uniform in the float bits of `mu`
/// (a piecewise-linear `log2`: `e + f` for `mu = 2^e (1 + f)`).
pub(crate) const FIRST_OCTAVE: i32 = -9;
pub(crate) const OCTAVES: usize = 14;
pub(crate) const OCTAVE_STEPS: usize = 8;
pub(crate) const ROWS: usize = OCTAVES * OCTAVE_STEPS;
/// The table's columns over a quadrant of azimuth (see [`SmithTable`]).
pub(crate) const COLUMNS: usize = 64;

/// Smith's `Lambda` tabulated as `T = mu Lambda` (`mu = cot(theta_w)`; `T` tends to the mean
/// facing-away slope at grazing and to 0 at the normal, and has no singularity to resolve),
/// interpolated bilinearly in:
/// - rows, `log2(mu)` (piecewise linear, `ROWS` = 112): grazing angles get as many rows as
///   steep ones, and `T` is close to linear in `mu` within each octave;
/// - columns, `sqrt(v)` with `v = (h - 1) / (r - 1)`, `h = sqrt(cos^2 + r^2 sin^2)` of the
///   azimuth from the narrower axis and `r` the ratio of `T` across and along it at grazing
///   (`COLUMNS` = 64 intervals; `Columns`).
#[derive(Debug, Clone, PartialEq)]
pub struct SmithTable {
    values: Vec<f64>,
    columns: Columns,
}

/// The column coordinate of [`SmithTable`]: `v = (h - 1) / (r - 1)`, `h = sqrt(cos^2 + r^2
/// sin^2)` of the azimuth from the narrower axis (where `T` is smallest: `x` unless
/// `swapped`) and `r` the ratio of `T` across and along it at grazing. For an NDF whose
/// `Lambda` follows its projected roughness, `T` is linear in `v` (GGX: `alpha(az) = alpha_x
/// h`); eq. 9's sharp lobes are not quite, near the narrow axis, so the columns are uniform
/// in `sqrt(v)`, denser there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Columns {
    pub(crate) ratio: f64,
    pub(crate) swapped: bool,
}

impl Columns {
    /// At most [`MAX_RATIO`] (a lobe sharper than that in one direction only gets a coarser
    /// layout, never a non-finite one).
    pub(crate) fn of<N: Ndf + ?Sized>(ndf: &N) -> Self {
        let (along_x, along_y) = (cos_lambda(ndf, DVec3::X), cos_lambda(ndf, DVec3::Y));
        let (narrow, wide, swapped) =
            if along_y >= along_x { (along_x, along_y, false) } else { (along_y, along_x, true) };
        let ratio = wide / narrow;
        Self { ratio: if ratio > 1.0 { ratio.min(MAX_RATIO) } else { 1.0 }, swapped }
    }

    /// The azimuth (in the first quadrant) of `column`: `h = 1 + v (r - 1)`,
    /// `sin^2 = (h^2 - 1) / (r^2 - 1) = v (h + 1) / (r + 1)` from the narrow axis.
    pub(crate) fn azimuth(&self, column: usize) -> f64 {
        let v = (column as f64 / COLUMNS as f64).powi(2);
        let h = 1.0 + v * (self.ratio - 1.0);
        let from_narrow = (v * (h + 1.0) / (self.ratio + 1.0)).clamp(0.0, 1.0).sqrt().asin();
        if self.swapped { FRAC_PI_2 - from_narrow } else { from_narrow }
    }

    /// The fractional column of a direction with tangent components `x`, `y`.
    fn position(&self, x: f64, y: f64) -> f64 {
        let across = if self.swapped { x } else { y };
        let sin2 = across * across / (x * x + y * y);
        let r = self.ratio;
        let v = (r + 1.0) * sin2 / ((1.0 + (r * r - 1.0) * sin2).sqrt() + 1.0);
        (v.sqrt() * COLUMNS as f64).clamp(0.0, COLUMNS as f64)
    }
}

/// [`SmithTable`]'s entries and layout, for a shader: `T` at texel `(column, row)` is
/// `texels[row * width + column]`; row `i` is `mu = cot(theta_w)` with float bits
/// `first_octave + i / octave_steps` (`e + f` for `mu = 2^e (1 + f)`); column `j` is
/// `sqrt(v) = j / (width - 1)`, `v = (h - 1) / (r - 1)`, `h = sqrt(1 + (r^2 - 1) s^2)`, `s` the
/// sine of the azimuth from `x` (from `y` when `swapped`), `r = column_ratio`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmithTexture<'a> {
    /// Texels per row, `COLUMNS + 1`.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `T = mu Lambda`, row by row.
    pub texels: &'a [f64],
    /// The float-bit `log2(mu)` of row 0.
    pub first_octave: i32,
    /// Rows per octave of `mu`.
    pub octave_steps: usize,
    /// `r` of the column coordinate.
    pub column_ratio: f64,
    /// Whether the columns' azimuth runs from `y`.
    pub swapped: bool,
}

/// The largest column ratio (eq. 9 at (0.1, 4, 40) has 13).
const MAX_RATIO: f64 = 1e4;

/// `e + f` for `mu = 2^e (1 + f)`: the float bits of `mu` as a number, an exact inverse of
/// [`pseudo_exp2`]. For `mu > 0`.
pub(crate) fn pseudo_log2(mu: f64) -> f64 {
    let bits = mu.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as f64 - 1023.0;
    exponent + (bits & ((1u64 << 52) - 1)) as f64 / (1u64 << 52) as f64
}

/// `2^e (1 + f)` for `p = e + f`, `e = floor(p)`.
pub(crate) fn pseudo_exp2(p: f64) -> f64 {
    let e = p.floor();
    2f64.powi(e as i32) * (1.0 + p - e)
}

impl SmithTable {
    /// A table with no entries, to be replaced by [`Self::new`] (for an NDF that holds its
    /// own table).
    pub(crate) fn empty() -> Self {
        Self { values: Vec::new(), columns: Columns { ratio: 1.0, swapped: false } }
    }

    /// Tabulates `ndf` by [`cos_lambda`], in `f64`.
    pub fn new<N: Ndf + ?Sized>(ndf: &N) -> Self {
        let columns = Columns::of(ndf);
        let mut values = vec![0.0; ROWS * (COLUMNS + 1)];
        for column in 0..=COLUMNS {
            let nodes = AwayNodes::new(ndf.stretch(), columns.azimuth(column), azimuth_rule());
            for row in 0..ROWS {
                let (sin_w, cos_w) = Self::row_angle(row);
                values[row * (COLUMNS + 1) + column] = nodes.cos_lambda(ndf, sin_w, cos_w) / sin_w;
            }
        }
        Self { values, columns }
    }

    /// A table from its entries (row by row, `COLUMNS + 1` per row) and column layout.
    pub(crate) fn from_values(values: Vec<f64>, columns: Columns) -> Self {
        assert_eq!(values.len(), ROWS * (COLUMNS + 1));
        Self { values, columns }
    }

    /// `(sin, cos)` of `theta_w` at `row`.
    pub(crate) fn row_angle(row: usize) -> (f64, f64) {
        let mu = pseudo_exp2(f64::from(FIRST_OCTAVE) + row as f64 / OCTAVE_STEPS as f64);
        let sin = 1.0 / mu.hypot(1.0);
        (sin, mu * sin)
    }

    /// The tabulated `T`, row by row, `COLUMNS + 1` per row.
    pub(crate) fn values(&self) -> &[f64] {
        &self.values
    }

    /// The column layout.
    pub(crate) fn columns(&self) -> Columns {
        self.columns
    }

    /// The table as a shader reads it (`include/aniso.glsl`'s `aniso_takagi_cos_lambda_table`; `aniso::shader`).
    pub fn texture(&self) -> SmithTexture<'_> {
        SmithTexture {
            width: COLUMNS + 1,
            height: ROWS,
            texels: &self.values,
            first_octave: FIRST_OCTAVE,
            octave_steps: OCTAVE_STEPS,
            column_ratio: self.columns.ratio,
            swapped: self.columns.swapped,
        }
    }

    /// The roughness `(alpha_x, alpha_y)` of the GGX whose `Lambda` has the same grazing limit
    /// along each axis: `alpha = 2 T` at the table's first row (89.9 degrees), GGX's `T` tending
    /// to `alpha / 2`. The `lambda_alpha` of `include/aniso.glsl`'s `aniso_bsdf_eval` (`docs/realtime.md`).
    pub fn grazing_alpha(&self) -> (f64, f64) {
        let (sin, cos) = Self::row_angle(0);
        let mu = cos / sin;
        let t = |x: f64, y: f64| mu * self.lambda(DVec3::new(sin * x, sin * y, cos));
        (2.0 * t(1.0, 0.0), 2.0 * t(0.0, 1.0))
    }

    /// `Lambda(w)` for a unit local `w` with `w.z > 0`.
    pub fn lambda(&self, w: DVec3) -> f64 {
        let tangent2 = w.x * w.x + w.y * w.y;
        if tangent2 <= 0.0 {
            return 0.0;
        }
        if w.z <= 0.0 {
            return f64::INFINITY;
        }
        let mu = w.z / tangent2.sqrt();
        let row = ((pseudo_log2(mu) - f64::from(FIRST_OCTAVE)) * OCTAVE_STEPS as f64).clamp(0.0, (ROWS - 1) as f64);
        let column = self.columns.position(w.x, w.y);
        let (i, j) = ((row as usize).min(ROWS - 2), (column as usize).min(COLUMNS - 1));
        let (fx, fy) = (row - i as f64, column - j as f64);
        let at = |i: usize, j: usize| self.values[i * (COLUMNS + 1) + j];
        let t = (1.0 - fx) * ((1.0 - fy) * at(i, j) + fy * at(i, j + 1))
            + fx * ((1.0 - fy) * at(i + 1, j) + fy * at(i + 1, j + 1));
        t / mu
    }
}

/// GGX (Trowbridge-Reitz), for checking the Smith machinery against its closed form.
#[derive(Debug, Clone, Copy)]
pub struct Ggx {
    /// Roughness along `x` and `y`.
    pub alpha: (f64, f64),
}

impl Ndf for Ggx {
    fn d(&self, h: DVec3) -> f64 {
        let (ax, ay) = self.alpha;
        let t = (h.x / ax).powi(2) + (h.y / ay).powi(2) + h.z * h.z;
        1.0 / (PI * ax * ay * t * t)
    }
    fn stretch(&self) -> (f64, f64) {
        (1.0 / self.alpha.0, 1.0 / self.alpha.1)
    }
}

impl Ggx {
    /// GGX's closed-form `Lambda(w) = (-1 + sqrt(1 + alpha^2 tan^2)) / 2` with the projected
    /// roughness `alpha^2 = alpha_x^2 cos^2 + alpha_y^2 sin^2` of the azimuth.
    pub fn lambda_closed_form(&self, w: DVec3) -> f64 {
        let tangent2 = w.x * w.x + w.y * w.y;
        let alpha2 = (self.alpha.0.powi(2) * w.x * w.x + self.alpha.1.powi(2) * w.y * w.y) / tangent2.max(1e-300);
        0.5 * (-1.0 + (1.0 + alpha2 * tangent2 / (w.z * w.z)).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn direction(theta_deg: f64, az_deg: f64) -> DVec3 {
        let (t, a) = (theta_deg.to_radians(), az_deg.to_radians());
        DVec3::new(t.sin() * a.cos(), t.sin() * a.sin(), t.cos())
    }

    #[test]
    fn the_smith_integral_reproduces_ggx_closed_form() {
        for alpha in [(0.1, 0.1), (0.5, 0.5), (0.05, 0.4), (0.9, 0.3)] {
            let ggx = Ggx { alpha };
            for theta in [10.0, 45.0, 70.0, 85.0, 89.0] {
                for az in [0.0, 30.0, 90.0, 200.0] {
                    let w = direction(theta, az);
                    let (got, want) = (lambda(&ggx, w), ggx.lambda_closed_form(w));
                    assert!((got - want).abs() <= 1e-4 * want.max(1.0), "{alpha:?} {theta} {az}: {got} vs {want}");
                }
            }
        }
    }

    /// Within 1e-3 up to 89 degrees, or 1.5e-4 relative where `Lambda` exceeds 6.7: the
    /// roughest, most anisotropic case, (0.9, 0.2) at 89 degrees, is off by 1.2e-3 of 9.5 and
    /// of 18.2 (there `Lambda` spans 5.7 to 26 across the azimuths, and the columns, uniform
    /// in `sqrt(v)`, interpolate GGX's linear `T(v)` to about a 16 000th of the span).
    #[test]
    fn the_table_interpolates_ggx_within_1e_3_up_to_89_degrees() {
        for alpha in [(0.05, 0.4), (0.3, 0.3), (0.9, 0.2)] {
            let ggx = Ggx { alpha };
            let table = SmithTable::new(&ggx);
            for theta in [0.0, 20.0, 50.0, 75.0, 80.0, 85.0, 88.0, 89.0] {
                for az in [0.0, 1.0, 4.0, 17.0, 45.0, 71.0, 90.0, 133.0] {
                    let w = direction(theta, az);
                    let (got, want) = (table.lambda(w), ggx.lambda_closed_form(w));
                    assert!(
                        (got - want).abs() <= 1e-3f64.max(1.5e-4 * want),
                        "{alpha:?} {theta} {az}: {got} vs {want}"
                    );
                }
            }
        }
    }
}
