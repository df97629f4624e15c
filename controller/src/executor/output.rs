//! What one executor step asks for.

/// The executor's answer for one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExecutorOutput {
    /// Stream this joint target (the arm is moving).
    Servo([f64; 6]),
    /// Stream this joint target, which is where the arm already is (waiting, planning,
    /// holding at the bite-transfer pose): it keeps the control program's watchdog fed.
    Hold([f64; 6]),
    /// Stop streaming: the robot is not operational.
    Stop,
}

impl ExecutorOutput {
    /// The joint target, if any.
    pub fn target(&self) -> Option<[f64; 6]> {
        match self {
            ExecutorOutput::Servo(q) | ExecutorOutput::Hold(q) => Some(*q),
            ExecutorOutput::Stop => None,
        }
    }
}
