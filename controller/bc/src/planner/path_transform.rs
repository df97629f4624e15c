//! Turning a primitive's parameters into a spoon-tip path in the bowl frame.
//!
//! Owns [`primitive_tip_path`]. Invariants: wall-guided and direct scoops
//! start from the library's median tip path of their family (headed along
//! bowl +x); the transforms below keep it smooth (affine stretches, rigid
//! rotations, a C∞ soft floor), so continuity problems can only come from the
//! arm, not from the transform.
//!
//! * Wall-guided scoop (δ, γ): the stroke is stretched along x about its
//!   wall end so that the touchdown lands `touchdown_behind` short of the
//!   target at distance δ, then the path is rotated about the bowl z axis to
//!   the heading `γ + π` (bowl centre → target).
//! * Direct scoop (h): the path is shifted vertically by `h − h_demo` and
//!   kept the floor clearance above the curved floor ([`BowlGeometry::floor_z`]:
//!   lower towards the centre) by a soft floor (3 mm smoothing).
//! * Align: see [`super::align_path`].

use super::align_path::align_tip_path;
use super::error::PlanError;
use super::primitive::Primitive;
use super::PlannerConfig;
#[cfg(doc)]
use crate::bowl::BowlGeometry;
use crate::family::TrajectoryFamily;
use crate::library::TrajectoryLibrary;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::f64::consts::PI;

/// Smoothing length of the soft floor (m).
const FLOOR_SMOOTHING: f64 = 0.003;

/// Smooth `max(x, floor)`: `floor + s·ln(1 + e^((x − floor)/s))`.
fn soft_floor(x: f64, floor: f64) -> f64 {
    let z = (x - floor) / FLOOR_SMOOTHING;
    if z > 30.0 {
        x
    } else {
        floor + FLOOR_SMOOTHING * z.exp().ln_1p()
    }
}

/// Tip poses (bowl frame) and their nominal duration (s) for a primitive.
pub fn primitive_tip_path(
    library: &TrajectoryLibrary,
    cfg: &PlannerConfig,
    primitive: &Primitive,
) -> Result<(Vec<Isometry3<f64>>, f64), PlanError> {
    let bowl = &cfg.bowl;
    let family_path = |family| {
        library
            .family(family)
            .ok_or(PlanError::MissingFamily(family))
    };
    match *primitive {
        Primitive::WallGuidedScoop { delta, gamma } => {
            check_finite("delta", delta)?;
            check_finite("gamma", gamma)?;
            if !(0.0..=bowl.floor_radius).contains(&delta) {
                return Err(PlanError::InvalidParameter {
                    name: "delta",
                    value: delta,
                    why: "target must lie on the bowl floor (0 ≤ δ ≤ floor radius)",
                });
            }
            let family = family_path(TrajectoryFamily::WallGuidedScoop)?;
            let poses: Vec<Isometry3<f64>> =
                family.tip_in_bowl.iter().map(|p| p.to_isometry()).collect();
            let z_min = poses
                .iter()
                .map(|p| p.translation.z)
                .fold(f64::INFINITY, f64::min);
            let low = |p: &&Isometry3<f64>| p.translation.z <= z_min + 0.003;
            let x_touch = poses.iter().find(low).map_or(0.0, |p| p.translation.x);
            let x_wall = poses
                .iter()
                .filter(low)
                .map(|p| p.translation.x)
                .fold(f64::NEG_INFINITY, f64::max);
            let x_new = delta - cfg.touchdown_behind;
            if x_wall - x_touch < 1e-3 || x_wall - x_new < 0.005 {
                return Err(PlanError::InvalidParameter {
                    name: "delta",
                    value: delta,
                    why: "target too close to the wall for a push stroke",
                });
            }
            let s = ((x_wall - x_new) / (x_wall - x_touch)).clamp(0.25, 4.0);
            let heading = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), gamma + PI);
            let path = poses
                .iter()
                .map(|p| {
                    let mut t = p.translation.vector;
                    t.x = x_wall - (x_wall - t.x) * s;
                    Isometry3::from_parts(Translation3::from(heading * t), heading * p.rotation)
                })
                .collect();
            Ok((path, family.duration_s))
        }
        Primitive::DirectScoop { depth } => {
            check_finite("depth", depth)?;
            if !(0.0..=bowl.height).contains(&depth) {
                return Err(PlanError::InvalidParameter {
                    name: "depth",
                    value: depth,
                    why: "food depth must be between 0 and the bowl height",
                });
            }
            let family = family_path(TrajectoryFamily::DirectScoop)?;
            let shift = depth - family.food_depth_m;
            let path = family
                .tip_in_bowl
                .iter()
                .map(|p| {
                    let mut pose = p.to_isometry();
                    let z = pose.translation.z + shift;
                    let r = pose.translation.x.hypot(pose.translation.y);
                    let floor = bowl.floor_clearance + bowl.floor_z(r);
                    pose.translation.z = soft_floor(z, floor);
                    pose
                })
                .collect();
            Ok((path, family.duration_s))
        }
        Primitive::Align {
            delta,
            gamma,
            push_distance,
        } => {
            check_finite("delta", delta)?;
            check_finite("gamma", gamma)?;
            check_finite("push_distance", push_distance)?;
            align_tip_path(cfg, delta, gamma, push_distance)
        }
        // Needs the arm and the bowl pose: planned in `Planner::plan_into_bowl`.
        Primitive::FixedScoop => Err(PlanError::InvalidParameter {
            name: "primitive",
            value: 0.0,
            why: "the fixed scoop is planned with the arm (Planner::plan_into_bowl)",
        }),
    }
}

fn check_finite(name: &'static str, value: f64) -> Result<(), PlanError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value,
            why: "not finite",
        })
    }
}
