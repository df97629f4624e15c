//! Errors of the robot link (RTDE client, dashboard, control program upload): [`LinkError`]
//! for set-up and shut-down; the hot path's small `Copy` errors ([`PollError`],
//! [`SendError`], [`StaleState`]) convert into it.

use crate::link::rtde_client::{PollError, SendError, StaleState};
use lava_rtde::client_session::SessionError;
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
    /// The robot cannot be driven: powered off, brakes engaged, or stopped for safety.
    #[error("the robot is not ready: robot_mode {robot_mode}, safety_mode {safety_mode} ({hint})")]
    RobotNotReady {
        /// `robot_mode` (7 = RUNNING).
        robot_mode: i32,
        /// `safety_mode` (1 = NORMAL).
        safety_mode: i32,
        /// What the operator does about it.
        hint: &'static str,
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
    /// The socket did not take a package when it was sent.
    #[error("the RTDE socket did not take a package ({pending} bytes waiting)")]
    SendStalled {
        /// Bytes still waiting.
        pending: usize,
    },
}

const RTDE: &str = "RTDE";

impl From<SessionError> for LinkError {
    fn from(e: SessionError) -> Self {
        match e {
            SessionError::Malformed(d) => LinkError::Malformed(d),
            SessionError::Timeout {
                waiting_for,
                timeout_ms,
            } => LinkError::Timeout {
                waiting_for,
                timeout: Duration::from_millis(timeout_ms),
            },
            SessionError::Refused(what) => LinkError::Refused(what),
            SessionError::Recipe(r) => LinkError::Recipe(r),
            SessionError::RobotMessage {
                source_name,
                message,
            } => LinkError::RobotMessage {
                source_name,
                message,
            },
            SessionError::UnexpectedReply { request, got } => LinkError::UnexpectedReply {
                request,
                got: format!("{got:?}"),
            },
            SessionError::Encode { source, .. } => LinkError::Encode(source),
        }
    }
}

impl From<PollError> for LinkError {
    fn from(e: PollError) -> Self {
        match e {
            PollError::Closed => LinkError::Closed { what: RTDE },
            PollError::Io(kind) => LinkError::Io {
                what: RTDE,
                source: kind.into(),
            },
            PollError::Malformed(d) => LinkError::Malformed(d),
        }
    }
}

impl From<SendError> for LinkError {
    fn from(e: SendError) -> Self {
        match e {
            SendError::Stalled { pending } => LinkError::SendStalled { pending },
            SendError::Closed => LinkError::Closed { what: RTDE },
            SendError::Io(kind) => LinkError::Io {
                what: RTDE,
                source: kind.into(),
            },
            SendError::Encode(x) => LinkError::Encode(x),
            SendError::NotRunning => LinkError::Refused("a package before synchronisation started"),
        }
    }
}

impl From<StaleState> for LinkError {
    fn from(e: StaleState) -> Self {
        LinkError::Stale {
            age: e.age,
            limit: e.limit,
        }
    }
}
