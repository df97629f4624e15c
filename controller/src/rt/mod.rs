//! Real-time support: the monotonic clock and absolute-time sleeping.

pub mod clock;
