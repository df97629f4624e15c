//! The Denavit–Hartenberg table of the arm and the transform of one link.
//!
//! Owns: [`DhParameters`] (plain data, `Copy`) and the UR5e constants [`UR5E`]
//! exactly as published by Universal Robots. Invariant: standard (distal) DH,
//! `T = Rz(θ) · Tz(d) · Tx(a) · Rx(α)`; lengths in metres, angles in radians.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::f64::consts::FRAC_PI_2;

/// A six-link standard DH table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhParameters {
    /// Link offsets along the previous z axis (m).
    pub d: [f64; 6],
    /// Link lengths along the new x axis (m).
    pub a: [f64; 6],
    /// Link twists about the new x axis (rad).
    pub alpha: [f64; 6],
}

/// The UR5e (e-Series) nominal DH parameters.
pub const UR5E: DhParameters = DhParameters {
    d: [0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996],
    a: [0.0, -0.425, -0.3922, 0.0, 0.0, 0.0],
    alpha: [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0],
};

impl Default for DhParameters {
    fn default() -> Self {
        UR5E
    }
}

impl DhParameters {
    /// Transform of link `i` (0-based) for joint angle `theta`: frame `i` in frame `i-1`.
    ///
    /// `i` must be below 6; larger values are clamped to the last link.
    pub fn link(&self, i: usize, theta: f64) -> Isometry3<f64> {
        let i = i.min(5);
        let (d, a, alpha) = (self.d[i], self.a[i], self.alpha[i]);
        dh_transform(a, alpha, d, theta)
    }
}

/// `Rz(θ) · Tz(d) · Tx(a) · Rx(α)` as an isometry.
pub fn dh_transform(a: f64, alpha: f64, d: f64, theta: f64) -> Isometry3<f64> {
    let (s, c) = theta.sin_cos();
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha);
    Isometry3::from_parts(Translation3::new(a * c, a * s, d), rotation)
}
