//! `lava-vision`, LAVA's vision coprocessor: camera frame -> ScoopNet (wide or deep) ->
//! TargetNet (instances, for wide) or DepthNet (food depth h, for deep), through ONNX Runtime
//! (`ort`, loaded from a file) with OpenCV preprocessing that each model's card describes.
//!
//! - [`card`]: model cards (`vision/models/<name>.card.toml`), validated at load;
//! - [`runtime`]: the process's one ONNX Runtime environment and checked, warmed-up models;
//! - [`preprocess`]: frames and PNGs -> NCHW input tensors, with OpenCV;
//! - [`nets`]: the three networks with typed results;
//! - [`eval`]: `lava-vision eval`, accuracy on datasets the simulator wrote.

pub mod card;
pub mod eval;
pub mod nets;
pub mod preprocess;
pub mod runtime;

/// The shipped models: `vision/models` in the source tree.
pub fn default_models_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
}
