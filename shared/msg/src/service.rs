//! The iceoryx2 service names, one per payload type.

/// [`crate::PrimitiveCommand`]s from vision (or a test publisher) to the controller.
pub const PRIMITIVE_COMMAND: &str = "lava/controller/command";
/// [`crate::ControllerStatus`] from the controller.
pub const CONTROLLER_STATUS: &str = "lava/controller/status";
/// Operator commands (panel -> controller).
pub const OPERATOR_COMMAND: &str = "lava/controller/operator";
/// Vision's decisions drawn over their frames (vision -> panel).
pub const DECISION_PICTURE: &str = "lava/vision/decision";
/// Operator requests to vision (panel -> vision).
pub const VISION_REQUEST: &str = "lava/vision/request";
/// [`crate::TickTelemetry`] from the controller, one per tick.
pub const TICK_TELEMETRY: &str = "lava/controller/telemetry";

/// [`crate::VisionStatus`] from vision.
pub const VISION_STATUS: &str = "lava/vision/status";

/// [`crate::CameraFrame`]s from the wrist camera (or the simulator) to vision.
pub const CAMERA_FRAME: &str = "lava/camera/colour";

/// [`crate::SimTruth`] from the simulator, one per camera frame: for evaluation and tests
/// only, never read by `lava-vision`.
pub const SIM_TRUTH: &str = "lava/sim/truth";

/// The service name with a prefix, so that several controllers (tests) can share a machine:
/// `prefix` empty gives `name` itself.
pub fn scoped(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_owned()
    } else {
        format!("{prefix}/{name}")
    }
}
