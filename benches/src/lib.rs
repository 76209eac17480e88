//! Realistic, fixed-seed inputs for aniso's benchmarks: unit normals, spun tangents, and lights
//! and eyes above the surface at most points.

use aniso::glam::Vec3;
use aniso::{ShadingBatch, Soa3, Spun, TangentField};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

pub mod textbook;

/// The batch lengths of the `microfacet` and `ohira` groups.
pub const LENGTHS: [usize; 4] = [64, 1024, 16384, 262144];

/// Share of points whose light is above the surface.
pub const LIT_SHARE: f64 = 0.9;

/// Owned structure-of-arrays columns: normal, tangent, light and view, `x`, `y`, `z` each.
pub struct Points {
    columns: [Vec<f32>; 12],
}

fn unit(rng: &mut Pcg64) -> Vec3 {
    loop {
        let v = Vec3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let length_squared = v.length_squared();
        if length_squared > 1e-2 && length_squared <= 1.0 {
            return v / length_squared.sqrt();
        }
    }
}

impl Points {
    /// `count` points on surfaces brushed about the `y` axis, from a fixed seed.
    pub fn realistic(count: usize, seed: u64) -> Self {
        let mut rng = Pcg64::seed_from_u64(seed);
        let field = Spun::new(Vec3::ZERO, Vec3::Y).expect("valid axis");
        let mut columns: [Vec<f32>; 12] = Default::default();
        for _ in 0..count {
            let normal = unit(&mut rng);
            let position = unit(&mut rng) * rng.random_range(0.2..1.0);
            let mut light = unit(&mut rng);
            if (light.dot(normal) < 0.0) == rng.random_bool(LIT_SHARE) {
                light = -light;
            }
            let mut view = unit(&mut rng);
            if view.dot(normal) < 0.0 {
                view = -view;
            }
            let tangent = field.tangent(position, normal);
            for (i, v) in [normal, tangent, light, view].into_iter().enumerate() {
                columns[3 * i].push(v.x);
                columns[3 * i + 1].push(v.y);
                columns[3 * i + 2].push(v.z);
            }
        }
        Self { columns }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.columns[0].len()
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Borrowed component slices in the order normal, tangent, light, view (`x`, `y`, `z`).
    pub fn columns(&self) -> &[Vec<f32>; 12] {
        &self.columns
    }

    /// The points as a batch.
    pub fn batch(&self) -> ShadingBatch<'_> {
        let soa = |i: usize| Soa3::new(&self.columns[i], &self.columns[i + 1], &self.columns[i + 2]);
        ShadingBatch { normal: soa(0), tangent: soa(3), light: soa(6), view: soa(9) }
    }
}
