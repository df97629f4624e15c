//! One corrupted demonstration moves the median far less than the mean.

mod common;

use lava_bc::fit::demo_matrix;
use lava_bc::generator::{generate_family, GeneratorConfig};
use lava_bc::{geometric_median, TrajectoryFamily, WeiszfeldConfig};

fn mean(data: &[f64], dim: usize) -> Vec<f64> {
    let n = data.len() / dim;
    (0..dim)
        .map(|j| data.chunks_exact(dim).map(|p| p[j]).sum::<f64>() / n as f64)
        .collect()
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn a_corrupted_demo_moves_the_median_far_less_than_the_mean() {
    let cfg = GeneratorConfig {
        outlier_probability: 0.0,
        ..GeneratorConfig::default()
    };
    let demos: Vec<_> = generate_family(TrajectoryFamily::DirectScoop, 5, 9, &cfg)
        .unwrap()
        .into_iter()
        .map(lava_bc::Demonstration::from)
        .collect();
    let n = 100;
    let dim = n * 6;
    let clean = demo_matrix(&demos, n, None);
    let mut corrupted = clean.clone();
    // Demo 0 becomes garbage: a 1.5 rad offset on every joint plus a ramp.
    for (k, v) in corrupted[..dim].iter_mut().enumerate() {
        *v += 1.5 + 0.002 * k as f64;
    }
    let cfg = WeiszfeldConfig::default();
    let med_clean = geometric_median(&clean, dim, &cfg).unwrap().median;
    let med_bad = geometric_median(&corrupted, dim, &cfg).unwrap().median;
    let shift_median = dist(&med_clean, &med_bad);
    let shift_mean = dist(&mean(&clean, dim), &mean(&corrupted, dim));
    eprintln!("median moved {shift_median:.4}, mean moved {shift_mean:.4}");
    assert!(shift_mean > 1.0);
    assert!(
        shift_median < 0.1 * shift_mean,
        "median {shift_median} vs mean {shift_mean}"
    );
}
