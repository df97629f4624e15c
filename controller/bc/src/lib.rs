//! Behaviour cloning for LAVA's low-level policy (paper, "Low-level policy").
//!
//! Kinesthetic demonstrations (joint positions at 500 Hz) of two trajectory
//! families are aligned on normalised time, and each family's nominal
//! trajectory is their Weiszfeld geometric median in `R^(N×6)`. The planner
//! turns a mid-level primitive (wall-guided scoop δ, γ; align γ, push
//! distance; direct scoop h) and the current joints into a time-scaled joint
//! trajectory that a 500 Hz loop samples without allocating.
//!
//! Modules, each owning one thing:
//! * [`family`], [`bowl`], [`spoon`] — vocabulary: families, bowl frame, spoon tip;
//! * [`manifest`], [`demonstration`], [`demo_reader`], [`demo_writer`],
//!   [`demo_error`] — the on-disk demonstration format (CSV + TOML manifest);
//! * [`generator`] — synthetic human-like demonstrations;
//! * [`resample`], [`weiszfeld`], [`fit`], [`library`] — fitting and the
//!   versioned library file;
//! * [`min_jerk`] — the one minimum-jerk profile and joint move (planner transit,
//!   waypoint strokes, the executor's point moves);
//! * [`waypoint_path`] — minimum-jerk waypoint paths (generator, align);
//! * [`via_move`] — a minimum-jerk joint move through via points (the executor's lift and
//!   carry);
//! * [`planner`] — primitives → joint trajectories;
//! * [`plot`] — PNG plots;
//! * [`error`] — [`BcError`], returned by the CLI entry points
//!   [`generate_demos`], [`fit_library`] and [`plot_demos`].
//!
//! Crate-wide invariants: no panics, `unwrap` or `expect` outside tests; files
//! are written atomically and only after their input has been validated.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod atomic_file;
pub mod bowl;
pub mod demo_error;
pub mod demo_reader;
pub mod demo_writer;
pub mod demonstration;
pub mod error;
pub mod family;
pub mod fit;
pub mod generator;
pub mod library;
pub mod manifest;
pub mod min_jerk;
pub mod planner;
pub mod plot;
pub mod resample;
pub mod spoon;
pub mod via_move;
pub mod waypoint_path;
pub mod weiszfeld;

pub use bowl::{BowlGeometry, BowlPose};
pub use demo_error::DemoError;
pub use demo_reader::{load_demo_set, read_demo_csv, DemoSet};
pub use demo_writer::DemoWriter;
pub use demonstration::Demonstration;
pub use error::BcError;
pub use family::TrajectoryFamily;
pub use fit::{fit_demo_set, fit_generated, fit_library, FitConfig, FitReport};
pub use generator::{generate_demos, generate_demos_with, GenerateReport, GeneratorConfig};
pub use library::{LibraryError, TrajectoryLibrary, LIBRARY_VERSION};
pub use manifest::{DemoMetadata, Manifest, ManifestEntry};
pub use planner::{
    align_angle, JointSample, PlanError, PlanSummary, PlannedTrajectory, Planner, PlannerConfig,
    Primitive, SampleFault,
};
pub use plot::{plot_demos, PlotReport};
pub use spoon::SpoonTool;
pub use weiszfeld::{geometric_median, MedianResult, WeiszfeldConfig};
