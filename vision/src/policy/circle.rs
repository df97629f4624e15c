//! A robust circle fit for the bowl's rim: the convex hull of the rim points, then a
//! deterministic RANSAC over triples of hull points with a radius prior, then an algebraic
//! (Kasa) least-squares refinement on the inliers.
//!
//! Owns [`Circle`], [`convex_hull`] and [`fit_circle`]. Invariants: no randomness (the
//! triples come from a fixed low-discrepancy sequence, so the same points give the same
//! circle); a fit is returned only with at least [`MIN_INLIERS`] inliers and a radius inside
//! the prior.

use glam::Vec2;

/// Fewest inliers for a circle to be believed.
pub const MIN_INLIERS: usize = 8;
/// Triples RANSAC tries.
const TRIALS: usize = 200;

/// A circle in the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre.
    pub centre: Vec2,
    /// Radius.
    pub radius: f32,
    /// Points within the tolerance.
    pub inliers: usize,
}

/// The convex hull of `points`, counter-clockwise, without collinear points (Andrew's
/// monotone chain).
pub fn convex_hull(points: &[Vec2]) -> Vec<Vec2> {
    let mut p: Vec<Vec2> = points.iter().copied().filter(|v| v.is_finite()).collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: Vec2, a: Vec2, b: Vec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<Vec2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vec2>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

/// The circle through three points (`None` if they are collinear).
fn circumcircle(a: Vec2, b: Vec2, c: Vec2) -> Option<(Vec2, f32)> {
    let d = 2.0 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
    if d.abs() < 1e-12 {
        return None;
    }
    let (a2, b2, c2) = (a.length_squared(), b.length_squared(), c.length_squared());
    let ux = (a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d;
    let uy = (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d;
    let centre = Vec2::new(ux, uy);
    Some((centre, centre.distance(a)))
}

/// Kasa's algebraic fit: minimises sum (|p - c|^2 - r^2)^2.
fn kasa(points: &[Vec2]) -> Option<(Vec2, f32)> {
    let n = points.len() as f64;
    if n < 3.0 {
        return None;
    }
    let mean = points.iter().fold(Vec2::ZERO, |s, p| s + *p) / points.len() as f32;
    let (mut suu, mut svv, mut suv, mut suuu, mut svvv, mut suvv, mut svuu) =
        (0.0f64, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for p in points {
        let (u, v) = ((p.x - mean.x) as f64, (p.y - mean.y) as f64);
        suu += u * u;
        svv += v * v;
        suv += u * v;
        suuu += u * u * u;
        svvv += v * v * v;
        suvv += u * v * v;
        svuu += v * u * u;
    }
    let det = suu * svv - suv * suv;
    if det.abs() < 1e-18 {
        return None;
    }
    let b1 = 0.5 * (suuu + suvv);
    let b2 = 0.5 * (svvv + svuu);
    let uc = (b1 * svv - b2 * suv) / det;
    let vc = (b2 * suu - b1 * suv) / det;
    let r = (uc * uc + vc * vc + (suu + svv) / n).sqrt();
    Some((mean + Vec2::new(uc as f32, vc as f32), r as f32))
}

/// Fits a circle of radius in `[r_min, r_max]` to the outer boundary of `points`: points
/// within `tolerance` of the circle are inliers. `None` without a believable circle.
pub fn fit_circle(points: &[Vec2], r_min: f32, r_max: f32, tolerance: f32) -> Option<Circle> {
    let hull = convex_hull(points);
    let n = hull.len();
    if n < MIN_INLIERS {
        return None;
    }
    let count = |c: Vec2, r: f32| {
        hull.iter()
            .filter(|p| (p.distance(c) - r).abs() <= tolerance)
            .count()
    };
    let mut best: Option<(Vec2, f32, usize)> = None;
    // Triples spread around the hull by the golden ratio: deterministic, well mixed.
    let phi = 0.618_034_f64;
    for t in 0..TRIALS {
        let f = |k: f64| ((t as f64 * phi + k).fract() * n as f64) as usize % n;
        let (i, j, k) = (f(0.0), f(1.0 / 3.0), f(2.0 / 3.0));
        if i == j || j == k || i == k {
            continue;
        }
        let Some((c, r)) = circumcircle(hull[i], hull[j], hull[k]) else {
            continue;
        };
        if !(r_min..=r_max).contains(&r) {
            continue;
        }
        let inliers = count(c, r);
        if best.is_none_or(|b| inliers > b.2) {
            best = Some((c, r, inliers));
        }
    }
    let (c, r, _) = best?;
    let inliers: Vec<Vec2> = hull
        .iter()
        .copied()
        .filter(|p| (p.distance(c) - r).abs() <= tolerance)
        .collect();
    let (centre, radius) = kasa(&inliers)
        .filter(|(_, r)| (r_min..=r_max).contains(r))
        .unwrap_or((c, r));
    let inliers = count(centre, radius);
    (inliers >= MIN_INLIERS).then_some(Circle {
        centre,
        radius,
        inliers,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(c: Vec2, r: f32, n: usize) -> Vec<Vec2> {
        (0..n)
            .map(|i| {
                let a = i as f32 / n as f32 * std::f32::consts::TAU;
                c + r * Vec2::new(a.cos(), a.sin())
            })
            .collect()
    }

    #[test]
    fn a_ring_is_found_exactly() {
        let c = Vec2::new(-0.49, -0.13);
        let fit = fit_circle(&ring(c, 0.08, 90), 0.06, 0.1, 0.002).unwrap();
        assert!(
            fit.centre.distance(c) < 1e-4 && (fit.radius - 0.08).abs() < 1e-4,
            "{fit:?}"
        );
    }

    #[test]
    fn inner_points_and_a_cut_edge_do_not_move_the_centre() {
        let c = Vec2::new(0.1, 0.2);
        // A ring cut by a straight edge (the image border) plus clutter inside.
        let mut pts: Vec<Vec2> = ring(c, 0.08, 120)
            .into_iter()
            .map(|p| Vec2::new(p.x, p.y.min(c.y + 0.06)))
            .collect();
        pts.extend(ring(c + Vec2::new(0.01, 0.0), 0.03, 50));
        let fit = fit_circle(&pts, 0.06, 0.1, 0.002).unwrap();
        assert!(fit.centre.distance(c) < 0.003, "{fit:?}");
    }

    #[test]
    fn too_few_points_or_a_wrong_size_give_nothing() {
        assert!(fit_circle(&ring(Vec2::ZERO, 0.08, 5), 0.06, 0.1, 0.002).is_none());
        assert!(fit_circle(&ring(Vec2::ZERO, 0.02, 60), 0.06, 0.1, 0.002).is_none());
        assert!(convex_hull(&[Vec2::ZERO, Vec2::ZERO]).len() == 1);
    }
}
