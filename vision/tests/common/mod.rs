//! What the pipeline tests share: the ONNX Runtime, a rendered bowl seen from the observation
//! pose, and the frame view the pipeline decides on.

#![allow(dead_code, clippy::unwrap_used)]

use lava_config::{FoodKind, WorkcellConfig, WorldConfig};
use lava_sim::camera::Frame;
use lava_vision::camera_pose::camera_pose;
use lava_vision::pipeline::FrameView;
use lava_vision::runtime::Runtime;
use std::sync::OnceLock;

/// The ONNX Runtime, initialised once per test binary.
pub fn runtime() -> &'static Runtime {
    static RT: OnceLock<Runtime> = OnceLock::new();
    RT.get_or_init(|| Runtime::init(None).unwrap())
}

/// A bowl of `kind` (4 cm deep, or 2 chunks) seen from the observation pose.
pub fn render(kind: FoodKind) -> Frame {
    let mut cfg = WorldConfig::default();
    cfg.food.kind = kind;
    cfg.food.chunks = if kind.has_chunks() { 2 } else { 0 };
    cfg.food.depth = if kind.has_depth() { 0.04 } else { 0.0 };
    let flange = lava_kinematics::forward(&WorkcellConfig::default().observation_q);
    Frame::of_settled_bowl(&cfg, 100, &flange).unwrap()
}

/// `f` as the pipeline sees it, with sequence (and capture time) `sequence`.
pub fn view(f: &Frame, sequence: u64) -> FrameView<'_> {
    let wc = WorkcellConfig::default();
    FrameView {
        sequence,
        capture_ns: sequence,
        width: f.width,
        height: f.height,
        rgb: &f.rgb,
        intrinsics: wc.camera.intrinsics,
        camera_pose: camera_pose(&wc.observation_q, &wc.camera),
    }
}
