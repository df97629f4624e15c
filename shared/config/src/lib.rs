//! LAVA's configuration schema, shared by the controller, vision and the simulator.
//!
//! Each file in `config/` is TOML. A raw struct (`*File`) mirrors the file with serde,
//! rejecting unknown keys; [`Validate::validate`] turns it into a checked struct whose every
//! number is inside its documented bounds. Errors name the file, the field, the value and the
//! limit ([`ConfigError`]). Which schema a file has follows from its name: `sim*.toml` is a
//! [`SimConfig`], `controller*.toml` a [`ControllerConfig`], `world*.toml` a [`WorldConfig`]
//! (the simulated food, physics and camera appearance), `workcell*.toml` a [`WorkcellConfig`]
//! (bowl, spoon, camera geometry, observation pose: read by all three processes) and
//! `vision*.toml` a [`VisionConfig`], `eval*.toml` an [`EvalConfig`] (the harness). Controller and world files are validated *in* a
//! workcell ([`load_controller`], [`load_world`]); alone, they take the default workcell.

pub mod camera;
pub mod check;
pub mod controller;
pub mod error;
pub mod eval;
pub mod executor;
pub mod fuzz;
pub mod limits;
pub mod load;
pub mod rt;
pub mod sim;
pub mod vision;
pub mod workcell;
pub mod world;

pub use camera::CameraConfig;
pub use controller::{load_controller, ControllerConfig, ControllerFile, RobotLink, ServoParams};
pub use error::{ConfigError, FieldError};
pub use eval::{EvalConfig, EvalFile};
pub use executor::ExecutorParams;
pub use limits::SafetyLimits;
pub use load::{from_file, from_file_or_default, from_str, Validate};
pub use rt::RtParams;
pub use sim::{SimConfig, SimFile};
pub use vision::{VisionConfig, VisionFile};
pub use workcell::{TransferHeading, TransferPose, WorkcellConfig, WorkcellFile};
pub use world::{load_world, FoodKind, PrimitiveClass, SuccessThresholds, WorldConfig, WorldFile};

use std::path::Path;

/// A configuration of any kind in `config/`, chosen by file name.
#[derive(Debug, Clone, PartialEq)]
pub enum AnyConfig {
    /// `sim*.toml`.
    Sim(SimConfig),
    /// `controller*.toml`.
    Controller(Box<ControllerConfig>),
    /// `world*.toml`.
    World(Box<WorldConfig>),
    /// `workcell*.toml`.
    Workcell(Box<WorkcellConfig>),
    /// `vision*.toml`.
    Vision(Box<VisionConfig>),
    /// `eval*.toml`.
    Eval(EvalConfig),
}

/// Loads any file of `config/`, choosing the schema by its name.
pub fn load_any(file: &Path) -> Result<AnyConfig, ConfigError> {
    let name = file.file_name().and_then(|n| n.to_str()).unwrap_or("");
    if name.starts_with("sim") {
        from_file::<SimFile>(file).map(AnyConfig::Sim)
    } else if name.starts_with("controller") {
        from_file::<ControllerFile>(file).map(|c| AnyConfig::Controller(Box::new(c)))
    } else if name.starts_with("world") {
        from_file::<WorldFile>(file).map(|c| AnyConfig::World(Box::new(c)))
    } else if name.starts_with("workcell") {
        from_file::<WorkcellFile>(file).map(|c| AnyConfig::Workcell(Box::new(c)))
    } else if name.starts_with("eval") {
        from_file::<EvalFile>(file).map(AnyConfig::Eval)
    } else if name.starts_with("vision") {
        from_file::<VisionFile>(file).map(|c| AnyConfig::Vision(Box::new(c)))
    } else {
        Err(ConfigError::Parse {
            file: file.to_path_buf(),
            message: "unknown configuration kind: the name must start with `sim`, `controller`, `world`, `workcell`, `vision` or `eval`"
                .to_owned(),
        })
    }
}
