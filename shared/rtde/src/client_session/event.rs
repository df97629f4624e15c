//! What a [`super::ClientSession`] tells its caller: set-up events and errors, and the small
//! `Copy` errors of the running phase's receive and send.

use crate::error::{DecodeError, EncodeError, RecipeError};
use crate::header::PackageType;
use crate::version::{ControllerVersion, ProtocolVersion};

/// Something that happened in the session.
#[derive(Debug, Clone, PartialEq)]
pub enum SessionEvent {
    /// The protocol version is agreed (v2, or v1 after v2 was refused).
    Negotiated(ProtocolVersion),
    /// The controller's version is known.
    ControllerVersion(ControllerVersion),
    /// The output recipe is set up ([`super::ClientSession::output_recipe`]).
    OutputsSetUp,
    /// Input recipe `index` (in set-up order) is set up with this id.
    InputsSetUp {
        /// Position in [`super::SessionConfig::inputs`].
        index: usize,
        /// The id the controller gave it.
        id: u8,
    },
    /// Every recipe is set up and synchronisation was not asked for.
    SetUp,
    /// Synchronisation started: data packages follow.
    Started,
    /// Data packages arrived; the newest is [`super::ClientSession::state_payload`].
    State {
        /// How many since the last event.
        packages: u32,
    },
    /// The session failed; it accepts nothing more.
    Error(SessionError),
}

/// Why the session failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SessionError {
    /// The controller sent bytes that are not a valid package.
    #[error("malformed package from the controller: {0}")]
    Malformed(#[from] DecodeError),
    /// A handshake reply did not come in time.
    #[error("no reply to {waiting_for} within {timeout_ms} ms")]
    Timeout {
        /// What was awaited.
        waiting_for: &'static str,
        /// The step's timeout.
        timeout_ms: u64,
    },
    /// The controller refused a request.
    #[error("the controller refused {0}")]
    Refused(&'static str),
    /// A recipe reply that cannot be used (NOT_FOUND, IN_USE, ...).
    #[error("recipe refused: {0}")]
    Recipe(#[from] RecipeError),
    /// An error text message during set-up.
    #[error("controller error message from {source_name:?}: {message}")]
    RobotMessage {
        /// Its source field.
        source_name: String,
        /// The message.
        message: String,
    },
    /// A reply of the wrong kind.
    #[error("unexpected {got:?} package while waiting for {request}")]
    UnexpectedReply {
        /// What was awaited.
        request: &'static str,
        /// What came.
        got: PackageType,
    },
    /// A request could not be encoded (a name list too long, ...).
    #[error("cannot encode {request}: {source}")]
    Encode {
        /// The request.
        request: &'static str,
        /// Why.
        source: EncodeError,
    },
}

/// What one [`super::ClientSession::handle_bytes`] call received in the running phase.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Received {
    /// Data packages decoded (only the newest is kept).
    pub packages: u32,
    /// Text messages.
    pub messages: u32,
}

/// Why an input package was not queued for sending.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum SendError {
    /// The previous package is not all sent yet: the socket did not take it.
    #[error(
        "the previous package is still waiting ({pending} bytes): the socket is not taking data"
    )]
    Backlog {
        /// Bytes still waiting.
        pending: usize,
    },
    /// Synchronisation has not started (or the session failed).
    #[error("the session is not running")]
    NotRunning,
    /// No input recipe at this index.
    #[error("no input recipe {0}")]
    NoSuchInput(usize),
    /// The values do not fit the recipe.
    #[error("cannot encode the input package: {0}")]
    Encode(#[from] EncodeError),
}
