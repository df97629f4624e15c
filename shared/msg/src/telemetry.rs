//! Per-tick telemetry: timing and joints of one control tick.

use crate::header::Header;
use iceoryx2::prelude::ZeroCopySend;

/// One control tick.
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct TickTelemetry {
    /// Sequence = tick number; capture = scheduled wake; publish = when sent.
    pub header: Header,
    /// Scheduled wake-up, ns.
    pub scheduled_ns: u64,
    /// Actual wake-up, ns.
    pub woke_ns: u64,
    /// Compute time of the tick (wake to servo sent), ns.
    pub compute_ns: u64,
    /// A [`crate::ControllerState`] number.
    pub state: u32,
    /// 1 when a servo target was sent this tick, 0 on hold/stop.
    pub streaming: u32,
    /// Joint target sent (or held), rad.
    pub target_q: [f64; 6],
    /// Measured joints, rad.
    pub actual_q: [f64; 6],
    /// The primitive command this tick took (its sequence, capture and publish times), all
    /// zero when it took none (heartbeats are not commands): the start of the latency chain
    /// frame capture -> decision published -> taken by a tick.
    pub command: Header,
}
