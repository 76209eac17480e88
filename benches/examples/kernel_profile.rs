//! Runs one batch kernel many times, for instruction counts under
//! `valgrind --tool=callgrind` (which has no AVX-512, so it profiles scalar, sse2 and avx2).
//!
//! `cargo run --release -p aniso-benches --example kernel_profile -- microfacet avx2 1024 1000`

use aniso::{Level, Microfacet, Ohira, Specular};
use aniso_benches::Points;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let model = match args.get(1).map(String::as_str) {
        Some("ohira") => Specular::Ohira(Ohira::default()),
        _ => Specular::Takagi(Microfacet::default()),
    };
    let level = args.get(2).and_then(|l| Level::parse_choice(l).ok().flatten()).unwrap_or_else(Level::best);
    let length: usize = args.get(3).and_then(|n| n.parse().ok()).unwrap_or(1024);
    let repeats: usize = args.get(4).and_then(|n| n.parse().ok()).unwrap_or(1000);
    let points = Points::realistic(length, 0x5eed);
    let batch = points.batch();
    let mut out = vec![0.0f32; length];
    let mut sum = 0.0f64;
    for _ in 0..repeats {
        model.eval_batch_at(level, &batch, &mut out).expect("well formed");
        sum += f64::from(out[length / 2]);
    }
    println!("{level}: {} evaluations, checksum {sum}", length * repeats);
}
