//! Light smoothing of the IK'd joint knots before time scaling.
//!
//! Owns [`smooth_knots`]. The median of 25 demonstrations still carries
//! residual hand tremor (sub-millimetre, 6–11 Hz). Finite-difference
//! tangents amplify knot noise by `1/h²` in acceleration, so that noise —
//! not the motion — would set the time scaling. Repeated `[1, 2, 1] / 4`
//! passes (a binomial, near-Gaussian kernel) remove it. Invariants: the end
//! knots are unchanged (the path still starts at the first IK solution and
//! ends at rest at the last); every output knot is a convex combination of
//! input knots, so it stays inside any box joint limits the input satisfies;
//! the largest joint deviation is returned so the caller can report it.

/// Smooth `q` in place with `passes` binomial passes; returns the largest
/// absolute joint change (rad).
pub fn smooth_knots(q: &mut [[f64; 6]], passes: usize) -> f64 {
    let n = q.len();
    if n < 3 || passes == 0 {
        return 0.0;
    }
    let original: Vec<[f64; 6]> = q.to_vec();
    for _ in 0..passes {
        let mut prev = q.first().copied().unwrap_or([0.0; 6]);
        for i in 1..n - 1 {
            let (Some(&cur), Some(&next)) = (q.get(i), q.get(i + 1)) else {
                continue;
            };
            if let Some(out) = q.get_mut(i) {
                for j in 0..6 {
                    out[j] = 0.25 * prev[j] + 0.5 * cur[j] + 0.25 * next[j];
                }
            }
            prev = cur;
        }
    }
    q.iter()
        .zip(&original)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max)
}
