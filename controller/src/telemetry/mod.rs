//! Telemetry off the real-time thread.
//!
//! - [`drain`]: [`TelemetryDrain`], the thread that empties the tick ring, writes one CSV row
//!   per tick and publishes status and telemetry over iceoryx2;
//! - [`csv_row`]: the CSV format (one row per tick), written and read back;
//! - [`rotating`]: the telemetry file, rotated at a size (two files at most);
//! - [`latency`]: each primitive's latency chain, frame capture to the arm moving;
//! - [`report`]: `lava-controller report`: percentiles and histograms of a telemetry file.

pub mod csv_row;
pub mod drain;
pub mod latency;
pub mod report;
pub mod rotating;

pub use drain::TelemetryDrain;
