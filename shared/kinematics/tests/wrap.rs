//! Angle wrapping into the joint limits.

use lava_kinematics::wrap_nearest;
use std::f64::consts::{PI, TAU};

#[test]
fn wrap_picks_the_representative_nearest_the_reference() {
    let a = wrap_nearest(-0.1, 6.0, -TAU, TAU).unwrap();
    assert!((a - (-0.1 + TAU)).abs() < 1e-12);
    let b = wrap_nearest(3.0, -3.0, -TAU, TAU).unwrap();
    assert!((b - (3.0 - TAU)).abs() < 1e-12);
    let c = wrap_nearest(-PI, PI, -TAU, TAU).unwrap();
    assert!((c - PI).abs() < 1e-12);
}

#[test]
fn wrap_respects_the_limits() {
    // Nearest to 6.2 would be 0.3 + 2π = 6.58 > 2π: must fall back to 0.3.
    let a = wrap_nearest(0.3, 6.2, -TAU, TAU).unwrap();
    assert!((a - 0.3).abs() < 1e-12);
    assert_eq!(wrap_nearest(2.0, 0.0, -1.0, 1.0), None);
}
