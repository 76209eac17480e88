//! Realistic, fixed-seed inputs for aniso's benchmarks: unit normals, spun tangents, and lights
//! and eyes above the surface at most points.

use aniso::glam::Vec3;
use aniso::{ShadingBatch, ShadingBuf, Spun, TangentField};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

pub mod textbook;

/// The batch lengths of the `microfacet` and `ohira` groups.
pub const LENGTHS: [usize; 4] = [64, 1024, 16384, 262144];

/// Share of points whose light is above the surface.
pub const LIT_SHARE: f64 = 0.9;

/// Fixed-seed benchmark inputs, owned.
pub struct Points {
    buf: ShadingBuf,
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
        let mut buf = ShadingBuf::with_capacity(count);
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
            buf.push(normal, field.tangent(position, normal), light, view);
        }
        Self { buf }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.buf.len()
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.buf.is_empty()
    }

    /// The component columns in the order normal, tangent, light, view (`x`, `y`, `z`).
    pub fn columns(&self) -> [&Vec<f32>; 12] {
        self.buf.columns()
    }

    /// The points as a batch.
    pub fn batch(&self) -> ShadingBatch<'_> {
        self.buf.batch()
    }
}
