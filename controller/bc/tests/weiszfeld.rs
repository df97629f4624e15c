//! The Weiszfeld median against independent references.

use lava_bc::{geometric_median, WeiszfeldConfig};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn objective(data: &[f64], dim: usize, x: &[f64]) -> f64 {
    data.chunks_exact(dim)
        .map(|p| {
            p.iter()
                .zip(x)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

/// Derivative-free pattern search on the summed distances, over the
/// coordinate axes plus fixed random directions (so it cannot stall at a
/// kink): shares nothing with Weiszfeld's fixed-point step.
fn brute_force_minimiser(data: &[f64], dim: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut dirs: Vec<Vec<f64>> = (0..dim)
        .map(|j| (0..dim).map(|k| if j == k { 1.0 } else { 0.0 }).collect())
        .collect();
    for _ in 0..24 {
        let v: Vec<f64> = (0..dim).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let n = v.iter().map(|a| a * a).sum::<f64>().sqrt().max(1e-12);
        dirs.push(v.into_iter().map(|a| a / n).collect());
    }
    let mut x = data.get(..dim).unwrap().to_vec();
    let mut best = objective(data, dim, &x);
    let mut step = data.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1.0);
    while step > 1e-12 {
        let mut improved = false;
        for d in &dirs {
            for sign in [1.0, -1.0] {
                let y: Vec<f64> = x.iter().zip(d).map(|(a, b)| a + sign * step * b).collect();
                let f = objective(data, dim, &y);
                if f < best {
                    best = f;
                    x = y;
                    improved = true;
                }
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    x
}

const TIGHT: WeiszfeldConfig = WeiszfeldConfig {
    epsilon: 1e-13,
    max_iterations: 100_000,
};

#[test]
fn matches_a_brute_force_minimiser_on_random_inputs() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for case in 0..200 {
        let dim = rng.gen_range(1..=4);
        let n = rng.gen_range(3..=12);
        let data: Vec<f64> = (0..n * dim).map(|_| rng.gen_range(-5.0..5.0)).collect();
        let w = geometric_median(&data, dim, &TIGHT).unwrap();
        let b = brute_force_minimiser(&data, dim);
        let (fw, fb) = (objective(&data, dim, &w.median), objective(&data, dim, &b));
        assert!(
            fw <= fb + 1e-9,
            "case {case}: weiszfeld {fw} worse than brute force {fb}"
        );
        assert!((w.objective - fw).abs() < 1e-9);
        if dim > 1 {
            // Non-collinear random points: the median is unique.
            let d: f64 = w
                .median
                .iter()
                .zip(&b)
                .map(|(a, c)| (a - c) * (a - c))
                .sum::<f64>()
                .sqrt();
            assert!(d < 1e-5, "case {case}: medians {:?} vs {:?}", w.median, b);
        }
    }
}

#[test]
fn one_dimensional_median_of_an_odd_set_is_the_middle_value() {
    let data = [7.0, -2.0, 3.5, 100.0, 0.25, 3.0, -50.0];
    let w = geometric_median(&data, 1, &TIGHT).unwrap();
    assert!((w.median[0] - 3.0).abs() < 1e-9, "got {}", w.median[0]);
    assert!(w.converged);
}

#[test]
fn collinear_points_give_the_median_along_the_line() {
    // Points p = a + s·u for s in an odd set: the median is at the middle s.
    let a = [1.0, -2.0, 0.5];
    let u = [0.6, 0.0, 0.8];
    let s = [-3.0, 10.0, 0.7, 2.0, -1.0];
    let data: Vec<f64> = s
        .iter()
        .flat_map(|si| (0..3).map(move |j| a[j] + si * u[j]))
        .collect();
    let w = geometric_median(&data, 3, &TIGHT).unwrap();
    for j in 0..3 {
        assert!(
            (w.median[j] - (a[j] + 0.7 * u[j])).abs() < 1e-9,
            "{:?}",
            w.median
        );
    }
}

#[test]
fn iterate_on_a_data_point_that_is_the_median_stops_there() {
    // The mean (start) is the data point (0, 0), which is also the median.
    let data = [0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, -1.0];
    let w = geometric_median(&data, 2, &TIGHT).unwrap();
    assert_eq!(w.median, vec![0.0, 0.0]);
    assert!(w.vardi_zhang_steps >= 1);
    assert!(w.converged);
}

#[test]
fn iterate_on_a_data_point_that_is_not_the_median_moves_on() {
    // The mean is the data point (0, 0), but three points pull to +x harder
    // than one pulls to −x: the Vardi–Zhang step must leave (0, 0).
    let data = [0.0, 0.0, -9.0, 0.0, 3.0, 1.0, 3.0, -1.0, 3.0, 0.0];
    let w = geometric_median(&data, 2, &TIGHT).unwrap();
    assert!(w.vardi_zhang_steps >= 1);
    let b = brute_force_minimiser(&data, 2);
    assert!(w.median[0] > 0.1, "stuck at {:?}", w.median);
    assert!((objective(&data, 2, &w.median) - objective(&data, 2, &b)).abs() < 1e-9);
}

#[test]
fn bad_input_is_refused() {
    assert!(geometric_median(&[], 3, &TIGHT).is_err());
    assert!(geometric_median(&[1.0, 2.0], 3, &TIGHT).is_err());
    assert!(geometric_median(&[1.0, f64::NAN, 3.0], 3, &TIGHT).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn objective_is_never_worse_than_any_data_point_or_the_mean(
        data in proptest::collection::vec(-10.0f64..10.0, 6..60)
    ) {
        let dim = 3;
        let n = data.len() / dim;
        let data = &data[..n * dim];
        let w = geometric_median(data, dim, &TIGHT).unwrap();
        for p in data.chunks_exact(dim) {
            prop_assert!(w.objective <= objective(data, dim, p) + 1e-9);
        }
        let mean: Vec<f64> = (0..dim).map(|j| data.chunks_exact(dim).map(|p| p[j]).sum::<f64>() / n as f64).collect();
        prop_assert!(w.objective <= objective(data, dim, &mean) + 1e-9);
    }
}
