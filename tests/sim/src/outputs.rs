//! What each output variable reads from the simulated robot.
//!
//! A session's output recipe is resolved once, at set-up, into a list of [`Source`]s; packing a
//! data package then reads the robot without any name look-up or allocation. Variables the
//! simulation has no model for read as the zero of their real type, so every name of the real
//! controller is accepted with its real type.

use crate::registers::{self, RegisterBank, RegisterRef};
use crate::robot::Robot;
use lava_rtde::{FieldType, Value};

/// Where one output variable's value comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Source {
    /// `timestamp`.
    Timestamp,
    /// `actual_q`.
    ActualQ,
    /// `actual_qd`.
    ActualQd,
    /// `target_q`: the reference the joints track.
    TargetQ,
    /// `target_qd`.
    TargetQd,
    /// `target_qdd`.
    TargetQdd,
    /// `actual_TCP_pose`.
    ActualTcpPose,
    /// `target_TCP_pose`.
    TargetTcpPose,
    /// `robot_mode`.
    RobotMode,
    /// `safety_mode` and `safety_status`.
    SafetyMode,
    /// `runtime_state`.
    RuntimeState,
    /// `robot_status_bits`.
    RobotStatusBits,
    /// `safety_status_bits`.
    SafetyStatusBits,
    /// `speed_scaling`, `target_speed_fraction`: always 1.
    One,
    /// `joint_mode`: 253 (running) on every joint.
    JointModeRunning,
    /// A register.
    Register {
        /// Input or output bank.
        input: bool,
        /// Which register.
        reg: RegisterRef,
    },
    /// Not modelled: the zero of this type.
    Zero(FieldType),
}

/// Resolves a variable name (already known to be in the controller's table with type `ty`).
pub fn resolve(name: &str, ty: FieldType) -> Source {
    match name {
        "timestamp" => Source::Timestamp,
        "actual_q" => Source::ActualQ,
        "actual_qd" => Source::ActualQd,
        "target_q" => Source::TargetQ,
        "target_qd" => Source::TargetQd,
        "target_qdd" => Source::TargetQdd,
        "actual_TCP_pose" => Source::ActualTcpPose,
        "target_TCP_pose" => Source::TargetTcpPose,
        "robot_mode" => Source::RobotMode,
        "safety_mode" | "safety_status" => Source::SafetyMode,
        "runtime_state" => Source::RuntimeState,
        "robot_status_bits" => Source::RobotStatusBits,
        "safety_status_bits" => Source::SafetyStatusBits,
        "speed_scaling" | "target_speed_fraction" => Source::One,
        "joint_mode" => Source::JointModeRunning,
        _ => match registers::parse(name) {
            Some((input, reg)) => Source::Register { input, reg },
            None => Source::Zero(ty),
        },
    }
}

/// Reads a source.
pub fn read(robot: &Robot, source: Source) -> Value {
    let arm = robot.arm();
    match source {
        Source::Timestamp => Value::Double(robot.time()),
        Source::ActualQ => Value::Vector6d(arm.q()),
        Source::ActualQd => Value::Vector6d(arm.qd()),
        Source::TargetQ => Value::Vector6d(arm.reference()),
        Source::TargetQd => Value::Vector6d(arm.qd()),
        Source::TargetQdd => Value::Vector6d(arm.qdd()),
        Source::ActualTcpPose => Value::Vector6d(pose(&arm.q())),
        Source::TargetTcpPose => Value::Vector6d(pose(&arm.reference())),
        Source::RobotMode => Value::Int32(robot.robot_mode()),
        Source::SafetyMode => Value::Int32(robot.safety_mode()),
        Source::RuntimeState => Value::Uint32(robot.runtime_state()),
        Source::RobotStatusBits => Value::Uint32(robot.robot_status_bits()),
        Source::SafetyStatusBits => Value::Uint32(robot.safety_status_bits()),
        Source::One => Value::Double(1.0),
        Source::JointModeRunning => Value::Vector6Int32([253; 6]),
        Source::Register { input, reg } => {
            let bank = if input {
                &robot.registers.input
            } else {
                &robot.registers.output
            };
            register(bank, reg)
        }
        Source::Zero(ty) => ty.zero(),
    }
}

fn register(bank: &RegisterBank, reg: RegisterRef) -> Value {
    match reg {
        RegisterRef::Int(i) => Value::Int32(bank.int.get(i).copied().unwrap_or(0)),
        RegisterRef::Double(i) => Value::Double(bank.double.get(i).copied().unwrap_or(0.0)),
        RegisterRef::Bit(i) => Value::Bool(bank.bits >> i & 1 == 1),
        RegisterRef::BitWord(lo) => Value::Uint32((bank.bits >> lo) as u32),
    }
}

/// The flange pose as UR reports it: x, y, z (m) and a rotation vector (rad).
fn pose(q: &[f64; 6]) -> [f64; 6] {
    let iso = lava_kinematics::forward(q);
    let t = iso.translation.vector;
    let r = iso.rotation.scaled_axis();
    [t.x, t.y, t.z, r.x, r.y, r.z]
}
