//! The geometric median by Weiszfeld's algorithm with the Vardi–Zhang fix.
//!
//! Owns [`geometric_median`], [`WeiszfeldConfig`], [`MedianResult`] and
//! [`MedianError`]. The points are rows of a row-major matrix (`n × dim`):
//! for trajectories, one row is a whole resampled demonstration flattened to
//! `N · 6` values, so the median is taken in `R^(N×6)` as in the paper.
//!
//! Iteration (paper, Low-level policy): `x⁺ = Σ pᵢ/‖x−pᵢ‖ / Σ 1/‖x−pᵢ‖`,
//! started from the coordinate-wise mean, stopped when `‖x⁺ − x‖ < ε` or after
//! `max_iterations`. When the iterate coincides with data point `k` the plain
//! step is undefined; Vardi & Zhang (2000) replace it by
//! `x⁺ = (1 − η/r)·T̃ + (η/r)·x` with `T̃` the step without point `k`,
//! `R = Σᵢ≠ₖ (pᵢ − x)/‖pᵢ − x‖`, `r = ‖R‖`, `η` the multiplicity of `x` among
//! the points; if `r ≤ η`, `x` is the median and the iteration stops.
//!
//! Invariants: the objective `Σ ‖x − pᵢ‖` never increases from one iterate to
//! the next (a property of both steps); the result is finite whenever the
//! input is.

use thiserror::Error;

/// Stopping rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeiszfeldConfig {
    /// Stop when the Euclidean step is below this (same units as the points).
    pub epsilon: f64,
    /// Stop after this many iterations at the latest.
    pub max_iterations: usize,
}

impl Default for WeiszfeldConfig {
    fn default() -> Self {
        Self {
            epsilon: 1e-9,
            max_iterations: 10_000,
        }
    }
}

/// The median and how it was reached.
#[derive(Debug, Clone, PartialEq)]
pub struct MedianResult {
    /// The geometric median (`dim` values).
    pub median: Vec<f64>,
    /// Iterations performed.
    pub iterations: usize,
    /// Length of the last step.
    pub final_step: f64,
    /// Whether the step fell below ε (or the Vardi–Zhang optimality test held).
    pub converged: bool,
    /// `Σ ‖median − pᵢ‖`.
    pub objective: f64,
    /// How many iterations needed the Vardi–Zhang step.
    pub vardi_zhang_steps: usize,
}

/// Input the median cannot be computed from.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MedianError {
    /// No points, or zero dimension.
    #[error("geometric median of an empty set")]
    Empty,
    /// `data.len()` is not a multiple of `dim`.
    #[error("data length {len} is not a multiple of dimension {dim}")]
    Ragged {
        /// Data length.
        len: usize,
        /// Dimension.
        dim: usize,
    },
    /// A value is NaN or infinite.
    #[error("point {point} has a non-finite value")]
    NonFinite {
        /// Row index.
        point: usize,
    },
}

/// Euclidean distance with 8 independent accumulators (lets the compiler
/// vectorise; a single running sum cannot be reordered).
fn distance(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let (ca, cb) = (a.chunks_exact(8), b.chunks_exact(8));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..8 {
            let d = x[k] - y[k];
            acc[k] += d * d;
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| (x - y) * (x - y)).sum();
    (acc.iter().sum::<f64>() + tail).sqrt()
}

/// Geometric median of the rows of `data` (`n × dim`, row-major).
pub fn geometric_median(
    data: &[f64],
    dim: usize,
    cfg: &WeiszfeldConfig,
) -> Result<MedianResult, MedianError> {
    if dim == 0 || data.is_empty() {
        return Err(MedianError::Empty);
    }
    if data.len() % dim != 0 {
        return Err(MedianError::Ragged {
            len: data.len(),
            dim,
        });
    }
    let n = data.len() / dim;
    if let Some(point) = data
        .chunks_exact(dim)
        .position(|p| p.iter().any(|v| !v.is_finite()))
    {
        return Err(MedianError::NonFinite { point });
    }
    let mut x = vec![0.0; dim];
    for p in data.chunks_exact(dim) {
        for (xi, pi) in x.iter_mut().zip(p) {
            *xi += pi;
        }
    }
    for xi in &mut x {
        *xi /= n as f64;
    }
    let scale = data.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1.0);
    let coincide = 1e-12 * scale;
    let mut next = vec![0.0; dim];
    let mut result = MedianResult {
        median: Vec::new(),
        iterations: 0,
        final_step: f64::INFINITY,
        converged: false,
        objective: 0.0,
        vardi_zhang_steps: 0,
    };
    while result.iterations < cfg.max_iterations {
        result.iterations += 1;
        // One fused pass: distance, then weight and accumulate; points on
        // the iterate are counted (multiplicity) and left out of the sums.
        let mut multiplicity = 0usize;
        next.iter_mut().for_each(|v| *v = 0.0);
        let mut weight_sum = 0.0;
        for p in data.chunks_exact(dim) {
            let d = distance(&x, p);
            if d <= coincide {
                multiplicity += 1;
                continue;
            }
            let w = 1.0 / d;
            weight_sum += w;
            for (ni, pi) in next.iter_mut().zip(p) {
                *ni += w * pi;
            }
        }
        if weight_sum == 0.0 {
            // Every point coincides with x: x is the median.
            result.final_step = 0.0;
            result.converged = true;
            break;
        }
        if multiplicity == 0 {
            for ni in &mut next {
                *ni /= weight_sum;
            }
        } else {
            // Vardi–Zhang: R = Σ w pᵢ − (Σ w) x  (over the non-coincident points).
            result.vardi_zhang_steps += 1;
            let r = next
                .iter()
                .zip(&x)
                .map(|(s, xi)| {
                    let v = s - weight_sum * xi;
                    v * v
                })
                .sum::<f64>()
                .sqrt();
            let eta = multiplicity as f64;
            if r <= eta {
                result.final_step = 0.0;
                result.converged = true;
                break;
            }
            let keep = eta / r;
            for (ni, xi) in next.iter_mut().zip(&x) {
                *ni = (1.0 - keep) * (*ni / weight_sum) + keep * xi;
            }
        }
        result.final_step = distance(&next, &x);
        std::mem::swap(&mut x, &mut next);
        if result.final_step < cfg.epsilon {
            result.converged = true;
            break;
        }
    }
    result.objective = data.chunks_exact(dim).map(|p| distance(&x, p)).sum();
    result.median = x;
    Ok(result)
}
