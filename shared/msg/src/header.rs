//! The header every payload starts with: who-came-first (sequence) and when (timestamps).

use iceoryx2::prelude::ZeroCopySend;

/// Sequence number and timestamps (`CLOCK_MONOTONIC`, ns) of one message.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, ZeroCopySend)]
#[repr(C)]
pub struct Header {
    /// Per-publisher sequence number, starting at 1 (0 = never set).
    pub sequence: u64,
    /// When the data the message is about was captured (a camera frame, a robot state), ns.
    pub capture_ns: u64,
    /// When the message was published, ns.
    pub publish_ns: u64,
}
