//! Errors of the robot link (RTDE client, dashboard, control program upload).

use lava_rtde::{DecodeError, EncodeError, RecipeError};
use std::io;
use std::time::Duration;
use thiserror::Error;

/// Why talking to the robot failed.
#[derive(Debug, Error)]
pub enum LinkError {
    /// The TCP connection could not be made.
    #[error("cannot connect to {what} at {addr}: {source}")]
    Connect {
        /// Which server (RTDE, dashboard, script).
        what: &'static str,
        /// Its address.
        addr: String,
        /// Why.
        source: io::Error,
    },
    /// The peer closed the connection.
    #[error("{what} connection closed by the robot")]
    Closed {
        /// Which connection.
        what: &'static str,
    },
    /// A read or write failed (connection reset, broken pipe, ...).
    #[error("{what} connection lost: {source}")]
    Io {
        /// Which connection.
        what: &'static str,
        /// Why.
        source: io::Error,
    },
    /// No reply within the timeout.
    #[error("no reply to {waiting_for} within {timeout:?}")]
    Timeout {
        /// What was awaited.
        waiting_for: &'static str,
        /// The timeout.
        timeout: Duration,
    },
    /// The robot sent bytes that are not RTDE.
    #[error("malformed package from the robot: {0}")]
    Malformed(#[from] DecodeError),
    /// A package could not be encoded (a buffer too small: a bug).
    #[error("cannot encode a package: {0}")]
    Encode(#[from] EncodeError),
    /// A recipe was refused (an unknown variable, an input in use).
    #[error("recipe refused: {0}")]
    Recipe(#[from] RecipeError),
    /// The robot answered something other than what the request needs.
    #[error("unexpected reply to {request}: {got}")]
    UnexpectedReply {
        /// The request.
        request: &'static str,
        /// What came instead.
        got: String,
    },
    /// The robot refused a request.
    #[error("the robot refused {0}")]
    Refused(&'static str),
    /// The robot sent an error text message.
    #[error("robot error message from {source_name:?}: {message}")]
    RobotMessage {
        /// Its source field.
        source_name: String,
        /// The message.
        message: String,
    },
    /// The control program did not start.
    #[error("control program did not start within {timeout:?}: {reason}")]
    ProgramNotStarted {
        /// The wait.
        timeout: Duration,
        /// What the robot said, if anything.
        reason: String,
    },
    /// No state package arrived for too long.
    #[error("robot state is stale: no data package for {age:?} (limit {limit:?})")]
    Stale {
        /// Time since the last package.
        age: Duration,
        /// The limit.
        limit: Duration,
    },
}
