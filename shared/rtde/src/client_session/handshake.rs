//! The handshake's steps: which reply each awaits and what follows it.

use super::{ClientSession, SessionError, SessionEvent};
use crate::header::PackageType;
use crate::recipe::Recipe;
use crate::server_message::ServerMessage;
use crate::text::MessageLevel;
use crate::version::{ControllerVersion, ProtocolVersion};
use crate::ClientMessage;

/// Where the session is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Phase {
    /// Awaiting the reply to a protocol version request.
    Version(ProtocolVersion),
    /// Awaiting the controller version.
    ControllerVersion,
    /// Awaiting the output recipe.
    Outputs,
    /// Awaiting input recipe `n`.
    Inputs(usize),
    /// Awaiting the start reply.
    Start,
    /// Synchronised: data packages flow.
    Running,
    /// Set up, not started (as asked).
    SetUp,
    /// Failed: accepts nothing more.
    Failed,
}

impl Phase {
    /// True while a reply is awaited.
    pub(super) fn awaits(self) -> bool {
        !matches!(self, Phase::Running | Phase::SetUp | Phase::Failed)
    }

    /// What the awaited reply answers.
    pub(super) fn waiting_for(self) -> &'static str {
        match self {
            Phase::Version(_) => "protocol version",
            Phase::ControllerVersion => "controller version",
            Phase::Outputs => "setup outputs",
            Phase::Inputs(_) => "setup inputs",
            Phase::Start => "start",
            Phase::Running | Phase::SetUp | Phase::Failed => "nothing",
        }
    }
}

/// A reply during set-up, copied out of the receive buffer.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Reply {
    Version(bool),
    Controller(ControllerVersion),
    Outputs {
        id: Option<u8>,
        types: String,
    },
    Inputs {
        id: u8,
        types: String,
    },
    Start(bool),
    ErrorText {
        source: String,
        message: String,
    },
    /// A text message that is no error, a data package before start, a pause reply.
    Ignored,
}

impl Reply {
    pub(super) fn from_message(m: &ServerMessage<'_>) -> (Reply, PackageType) {
        let reply = match *m {
            ServerMessage::ProtocolVersionAccepted(a) => Reply::Version(a),
            ServerMessage::UrcontrolVersion(v) => Reply::Controller(v),
            ServerMessage::SetupOutputs { recipe_id, types } => Reply::Outputs {
                id: recipe_id,
                types: types.to_owned(),
            },
            ServerMessage::SetupInputs { recipe_id, types } => Reply::Inputs {
                id: recipe_id,
                types: types.to_owned(),
            },
            ServerMessage::Start(ok) => Reply::Start(ok),
            ServerMessage::Text(t)
                if matches!(t.level, MessageLevel::Error | MessageLevel::Exception) =>
            {
                Reply::ErrorText {
                    source: t.source.to_owned(),
                    message: t.message.to_owned(),
                }
            }
            ServerMessage::Text(_) | ServerMessage::Data { .. } | ServerMessage::Pause(_) => {
                Reply::Ignored
            }
        };
        (reply, m.kind())
    }
}

impl ClientSession {
    pub(super) fn request_version(&mut self, version: ProtocolVersion, now_ns: u64) {
        let msg = ClientMessage::RequestProtocolVersion {
            version: version.number(),
        };
        if self.request(msg, "protocol version", now_ns) {
            self.phase = Phase::Version(version);
        }
    }

    pub(super) fn on_reply(&mut self, (reply, kind): (Reply, PackageType), now_ns: u64) {
        if !self.phase.awaits() {
            return;
        }
        match (self.phase, reply) {
            (_, Reply::Ignored) => {}
            (_, Reply::ErrorText { source, message }) => self.fail(SessionError::RobotMessage {
                source_name: source,
                message,
            }),
            (Phase::Version(v), Reply::Version(true)) => {
                self.version = v;
                self.push(SessionEvent::Negotiated(v));
                if self.request(
                    ClientMessage::GetUrcontrolVersion,
                    "controller version",
                    now_ns,
                ) {
                    self.phase = Phase::ControllerVersion;
                }
            }
            (Phase::Version(ProtocolVersion::V2), Reply::Version(false)) => {
                self.request_version(ProtocolVersion::V1, now_ns)
            }
            (Phase::Version(_), Reply::Version(false)) => {
                self.fail(SessionError::Refused("protocol versions 2 and 1"))
            }
            (Phase::ControllerVersion, Reply::Controller(v)) => {
                self.controller = Some(v);
                self.push(SessionEvent::ControllerVersion(v));
                self.request_outputs(now_ns);
            }
            (Phase::Outputs, Reply::Outputs { id, types }) => self.on_outputs(id, &types, now_ns),
            (Phase::Inputs(i), Reply::Inputs { id, types }) => {
                self.on_inputs(i, id, &types, now_ns)
            }
            (Phase::Start, Reply::Start(true)) => {
                self.phase = Phase::Running;
                self.push(SessionEvent::Started);
            }
            (Phase::Start, Reply::Start(false)) => {
                self.fail(SessionError::Refused("start of synchronisation"))
            }
            (phase, _) => self.fail(SessionError::UnexpectedReply {
                request: phase.waiting_for(),
                got: kind,
            }),
        }
    }

    fn request_outputs(&mut self, now_ns: u64) {
        let v2 = self.version == ProtocolVersion::V2;
        let names = self.cfg.outputs.clone();
        let msg = ClientMessage::SetupOutputs {
            frequency: v2.then_some(self.cfg.frequency),
            names: &names,
        };
        if self.request(msg, "setup outputs", now_ns) {
            self.phase = Phase::Outputs;
        }
    }

    fn on_outputs(&mut self, id: Option<u8>, types: &str, now_ns: u64) {
        match Recipe::from_reply(id, &self.cfg.outputs, types) {
            Ok(recipe) => {
                self.latest = Vec::with_capacity(recipe.payload_len());
                self.output = Some(recipe);
                self.push(SessionEvent::OutputsSetUp);
                self.request_inputs(0, now_ns);
            }
            Err(e) => self.fail(SessionError::Recipe(e)),
        }
    }

    fn request_inputs(&mut self, index: usize, now_ns: u64) {
        let Some(names) = self.cfg.inputs.get(index).cloned() else {
            return self.finish_setup(now_ns);
        };
        if self.request(
            ClientMessage::SetupInputs { names: &names },
            "setup inputs",
            now_ns,
        ) {
            self.phase = Phase::Inputs(index);
        }
    }

    fn on_inputs(&mut self, index: usize, id: u8, types: &str, now_ns: u64) {
        let names = self.cfg.inputs.get(index).map_or("", String::as_str);
        match Recipe::from_reply(Some(id), names, types) {
            Ok(_) if id == 0 => self.fail(SessionError::Refused("setup inputs")),
            Ok(recipe) => {
                self.inputs.push(recipe);
                self.push(SessionEvent::InputsSetUp { index, id });
                self.request_inputs(index + 1, now_ns);
            }
            Err(e) => self.fail(SessionError::Recipe(e)),
        }
    }

    fn finish_setup(&mut self, now_ns: u64) {
        if !self.cfg.start {
            self.phase = Phase::SetUp;
            self.push(SessionEvent::SetUp);
        } else if self.request(ClientMessage::Start, "start", now_ns) {
            self.phase = Phase::Start;
        }
    }
}
