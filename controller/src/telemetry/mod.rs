//! Telemetry off the real-time thread.
//!
//! - [`drain`]: [`TelemetryDrain`], the thread that empties the tick ring, writes one CSV row
//!   per tick and publishes status and telemetry over iceoryx2;
//! - [`csv_row`]: the CSV format (one row per tick), written and read back;
//! - [`report`]: `lava-controller report`: percentiles and histograms of a telemetry file.

pub mod csv_row;
pub mod drain;
pub mod report;

pub use drain::TelemetryDrain;
