//! UR5e kinematics from the official Denavit–Hartenberg parameters.
//!
//! This crate owns the geometry of the arm and nothing else: no I/O, no
//! allocation on the solving paths, no global state.
//!
//! * [`dh`] — the DH table ([`DhParameters`], [`UR5E`]) and one-link transforms.
//! * [`mod@forward`] — flange pose from joint angles ([`forward()`], [`forward_with`]).
//! * [`inverse`] — the closed-form UR inverse kinematics (up to 8 solutions).
//! * [`limits`] — [`JointLimits`] (position range, speed, acceleration), the target
//!   check every streamed target passes, and the `2π` wrap that picks the
//!   representative of an angle nearest to the current joint value.
//! * [`arm`] — [`Ur5e`]: DH table + tool offset (e.g. a spoon tip) + limits, with
//!   "nearest solution to the current joints" selection.
//! * [`error`] — [`IkError`], naming why a pose has no usable solution.
//!
//! Conventions (invariants every module keeps):
//! * Standard DH: `T_i = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)`; the base frame is
//!   the UR base frame, the last frame is the tool flange. With all joints at
//!   zero the flange sits at `(-0.8172, -0.2329, 0.0628)` m with its z axis along
//!   the base `-y`.
//! * Poses are `Isometry3<f64>` mapping points of the child frame into the parent
//!   frame (`base_T_flange`, `flange_T_tool`).
//! * Joint vectors are `[f64; 6]` in radians, base to wrist 3.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod arm;
pub mod dh;
pub mod error;
pub mod forward;
pub mod inverse;
pub mod limits;

pub use arm::Ur5e;
pub use dh::{DhParameters, UR5E};
pub use error::IkError;
pub use forward::{forward, forward_with, joint_frames};
pub use inverse::{inverse_all, IkSolutions};
pub use limits::{wrap_nearest, JointLimits, JointViolation};

/// Re-exported so users need not name nalgebra's generic types themselves.
pub use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
