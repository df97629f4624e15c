//! `lava-vision`, LAVA's vision coprocessor: camera frame -> ScoopNet (wide or deep) ->
//! TargetNet (instances, for wide) or DepthNet (food depth h, for deep), through ONNX Runtime
//! (`ort`, loaded from a file) with OpenCV preprocessing that each model's card describes.
//!
//! - [`camera_pose`]: the camera's pose from the arm's joints (real cameras);
//! - [`card`]: model cards (`vision/models/<name>.card.toml`), validated at load;
//! - [`runtime`]: the process's one ONNX Runtime environment and checked, warmed-up models;
//! - [`preprocess`]: frames and PNGs -> NCHW input tensors, with OpenCV;
//! - [`nets`]: the three networks with typed results;
//! - [`mask`]: instance masks at the network's resolution;
//! - [`policy`]: LAVA's mid-level policy, pure code (masks and depth -> one primitive);
//! - [`overlay`]: decision pictures (PNG);
//! - [`pipeline`]: one frame -> networks -> policy -> one command;
//! - [`source`]: camera sources (iceoryx2, V4L2, video file, image folder);
//! - [`live`]: `lava-vision run`, the live loop;
//! - [`report`]: a decision as JSON;
//! - [`eval`]: `lava-vision eval`, accuracy on datasets the simulator wrote.

pub mod camera_pose;
pub mod card;
pub mod eval;
pub mod live;
pub mod mask;
pub mod nets;
pub mod overlay;
pub mod pipeline;
pub mod policy;
pub mod preprocess;
pub mod report;
pub mod runtime;
pub mod source;

pub use report::decision_json;

/// The shipped models: `vision/models` in the source tree.
pub fn default_models_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
}
