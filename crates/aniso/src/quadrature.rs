//! Adaptive cubature over the hemisphere of directions in `(cos theta, azimuth)` coordinates
//! (`dw = dcos daz`): the independent integrator of the BSDF tests and of
//! [`crate::Bsdf::albedo`]. Each cell's 3x3 Gauss-Legendre rule is compared with the sum of its
//! quarters' and split until they agree, so narrow lobes get small cells where they are and
//! nowhere else (a fixed rule per cell, as Mitsuba's `chi2.py` uses, is far too coarse for
//! lobes as narrow as (0.1, 4, 40)).

use std::f64::consts::PI;

/// 3x3 Gauss-Legendre of `g` on a cell of `(cos theta, azimuth)` (`dw = dcos daz`).
pub fn gauss(g: &dyn Fn(f64, f64) -> f64, (c0, c1): (f64, f64), (p0, p1): (f64, f64)) -> f64 {
    const X: f64 = 0.774_596_669_241_483_4;
    const NODES: [(f64, f64); 3] = [(-X, 5.0 / 9.0), (0.0, 8.0 / 9.0), (X, 5.0 / 9.0)];
    let (hc, hp) = (0.5 * (c1 - c0), 0.5 * (p1 - p0));
    let mut sum = 0.0;
    for (x, wx) in NODES {
        for (y, wy) in NODES {
            sum += wx * wy * g(c0 + hc * (1.0 + x), p0 + hp * (1.0 + y));
        }
    }
    sum * hc * hp
}

/// `int g` over a cell, adaptively: the cell's Gauss rule against the sum of its quarters',
/// split until they agree within `accept(value)`, at most `depth` times.
pub fn cubature(
    g: &dyn Fn(f64, f64) -> f64,
    (c, p): ((f64, f64), (f64, f64)),
    whole: f64,
    accept: &dyn Fn(f64) -> f64,
    depth: u32,
) -> f64 {
    let (cm, pm) = (0.5 * (c.0 + c.1), 0.5 * (p.0 + p.1));
    let quarters = [((c.0, cm), (p.0, pm)), ((cm, c.1), (p.0, pm)), ((c.0, cm), (pm, p.1)), ((cm, c.1), (pm, p.1))];
    let values = quarters.map(|(qc, qp)| gauss(g, qc, qp));
    let parts: f64 = values.iter().sum();
    if depth == 0 || (parts - whole).abs() <= accept(parts) {
        parts
    } else {
        quarters.iter().zip(values).map(|(&cell, value)| cubature(g, cell, value, accept, depth - 1)).sum()
    }
}

/// The hemisphere `[0, 1] x [0, 2 pi)` split into `nc x np` cells, each integrated until the
/// error is below `accept(value)`.
pub fn over_cells(g: &dyn Fn(f64, f64) -> f64, nc: usize, np: usize, accept: &dyn Fn(f64) -> f64) -> Vec<f64> {
    let mut cells = Vec::with_capacity(nc * np);
    for i in 0..nc {
        for j in 0..np {
            let c = (i as f64 / nc as f64, (i + 1) as f64 / nc as f64);
            let p = (2.0 * PI * j as f64 / np as f64, 2.0 * PI * (j + 1) as f64 / np as f64);
            cells.push(cubature(g, (c, p), gauss(g, c, p), accept, 14));
        }
    }
    cells
}
