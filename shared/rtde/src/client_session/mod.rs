//! [`ClientSession`]: the client side of one RTDE connection, sans-IO.
//!
//! Bytes and `now` in, bytes to send and events out; the caller owns the socket (LAVA's
//! controller, a test's in-memory pipe). The session walks the handshake: protocol version 2
//! (falling back to 1), controller version, the output recipe at the asked frequency, each
//! input recipe in order (ids 1, 2, ... as ur_rtde and the controller expect), then start.
//! Every step waits for its reply until a deadline computed from the `now` it was sent at;
//! [`ClientSession::handle_timeout`] turns a passed deadline into an error. After start the
//! session keeps the newest data package and packs input packages.
//!
//! Driving it: write [`ClientSession::transmit`] to the socket and report what was written with
//! [`ClientSession::transmitted`]; give received bytes to [`ClientSession::handle_bytes`];
//! take [`ClientSession::poll_event`] until `None`; call [`ClientSession::handle_timeout`] when
//! [`ClientSession::deadline`] passes.
//!
//! Invariants: buffers are allocated in [`ClientSession::new`] and at recipe set-up; in the
//! running phase `handle_bytes`, `send_input` and `transmitted` allocate nothing and return
//! small `Copy` errors; at most one input package is waiting to be sent (a second is refused
//! with [`SendError::Backlog`] rather than queued); after an error the session accepts
//! nothing more.

mod event;
mod handshake;

pub use event::{Received, SendError, SessionError, SessionEvent};

use crate::error::DecodeError;
use crate::header::DEFAULT_MAX_PACKAGE;
use crate::recipe::Recipe;
use crate::server_message::ServerMessage;
use crate::stream::StreamBuffer;
use crate::version::{ControllerVersion, ProtocolVersion};
use crate::{ClientMessage, Value};
use handshake::Phase;

/// Events that can wait for the caller at once (set-up produces at most one per reply).
const EVENTS: usize = 8;
/// Send buffer: the largest request (a 2048-byte name list) plus headroom.
const TX_CAPACITY: usize = 4096;

/// What to set up.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionConfig {
    /// Output variables, comma-joined (the state recipe).
    pub outputs: String,
    /// Output frequency, Hz (not sent under protocol v1).
    pub frequency: f64,
    /// Input recipes, each comma-joined, set up in this order.
    pub inputs: Vec<String>,
    /// How long each handshake step waits for its reply, ns.
    pub step_timeout_ns: u64,
    /// Start synchronisation after the recipes (false: end with [`SessionEvent::SetUp`]).
    pub start: bool,
}

/// The client side of one RTDE connection.
#[derive(Debug)]
pub struct ClientSession {
    cfg: SessionConfig,
    phase: Phase,
    version: ProtocolVersion,
    controller: Option<ControllerVersion>,
    deadline_ns: u64,
    output: Option<Recipe>,
    inputs: Vec<Recipe>,
    rx: StreamBuffer,
    tx: Box<[u8]>,
    tx_len: usize,
    tx_sent: usize,
    latest: Vec<u8>,
    has_state: bool,
    events: heapless::Deque<SessionEvent, EVENTS>,
}

impl ClientSession {
    /// A session that asks for protocol version 2 first; the request is ready to transmit.
    pub fn new(cfg: SessionConfig, now_ns: u64) -> ClientSession {
        let inputs = Vec::with_capacity(cfg.inputs.len());
        let mut s = ClientSession {
            cfg,
            phase: Phase::Version(ProtocolVersion::V2),
            version: ProtocolVersion::V2,
            controller: None,
            deadline_ns: 0,
            output: None,
            inputs,
            rx: StreamBuffer::new(64 * 1024, DEFAULT_MAX_PACKAGE),
            tx: vec![0; TX_CAPACITY].into_boxed_slice(),
            tx_len: 0,
            tx_sent: 0,
            latest: Vec::new(),
            has_state: false,
            events: heapless::Deque::new(),
        };
        s.request_version(ProtocolVersion::V2, now_ns);
        s
    }

    /// The protocol version in force (v2 until the controller refuses it).
    pub fn version(&self) -> ProtocolVersion {
        self.version
    }
    /// The controller's version, once known.
    pub fn controller(&self) -> Option<ControllerVersion> {
        self.controller
    }
    /// The output recipe, once set up.
    pub fn output_recipe(&self) -> Option<&Recipe> {
        self.output.as_ref()
    }
    /// Input recipe `index`, once set up.
    pub fn input_recipe(&self, index: usize) -> Option<&Recipe> {
        self.inputs.get(index)
    }
    /// True once synchronisation has started.
    pub fn is_running(&self) -> bool {
        self.phase == Phase::Running
    }
    /// True after an error.
    pub fn is_failed(&self) -> bool {
        self.phase == Phase::Failed
    }
    /// The newest data package's payload (the output recipe's fields), if one arrived.
    pub fn state_payload(&self) -> Option<&[u8]> {
        self.has_state.then_some(self.latest.as_slice())
    }

    /// Bytes waiting to be written to the socket.
    pub fn transmit(&self) -> &[u8] {
        self.tx.get(self.tx_sent..self.tx_len).unwrap_or_default()
    }

    /// Reports that the first `n` bytes of [`ClientSession::transmit`] were written.
    pub fn transmitted(&mut self, n: usize) {
        self.tx_sent = (self.tx_sent + n).min(self.tx_len);
        if self.tx_sent == self.tx_len {
            self.tx_sent = 0;
            self.tx_len = 0;
        }
    }

    /// The next event, if any.
    pub fn poll_event(&mut self) -> Option<SessionEvent> {
        self.events.pop_front()
    }

    /// When the step in flight gives up (None when nothing is awaited).
    pub fn deadline(&self) -> Option<u64> {
        self.phase.awaits().then_some(self.deadline_ns)
    }

    /// Fails the step in flight if its deadline has passed.
    pub fn handle_timeout(&mut self, now_ns: u64) {
        if self.phase.awaits() && now_ns > self.deadline_ns {
            let error = SessionError::Timeout {
                waiting_for: self.phase.waiting_for(),
                timeout_ms: self.cfg.step_timeout_ns / 1_000_000,
            };
            self.fail(error);
        }
    }

    /// Takes received bytes: whole packages are handled at once, a partial one waits for the
    /// rest. A package that is not valid RTDE fails the session and is returned.
    pub fn handle_bytes(&mut self, now_ns: u64, mut bytes: &[u8]) -> Result<Received, DecodeError> {
        let mut received = Received::default();
        while !bytes.is_empty() {
            let spare = self.rx.spare();
            let n = spare.len().min(bytes.len());
            let (now_in, rest) = bytes.split_at(n);
            if let Some(dst) = spare.get_mut(..n) {
                dst.copy_from_slice(now_in);
            }
            self.rx.commit(n);
            bytes = rest;
            if let Err(e) = self.drain_frames(now_ns, &mut received) {
                self.fail(SessionError::Malformed(e));
                return Err(e);
            }
        }
        if received.packages > 0 {
            self.note_state(received.packages);
        }
        Ok(received)
    }

    /// Queues one input package of recipe `index` for sending (running phase only).
    pub fn send_input(&mut self, index: usize, values: &[Value]) -> Result<(), SendError> {
        if self.phase != Phase::Running {
            return Err(SendError::NotRunning);
        }
        if self.tx_len > 0 {
            return Err(SendError::Backlog {
                pending: self.tx_len - self.tx_sent,
            });
        }
        let recipe = self
            .inputs
            .get(index)
            .ok_or(SendError::NoSuchInput(index))?;
        self.tx_len = recipe.encode(values, &mut self.tx)?;
        Ok(())
    }

    fn drain_frames(&mut self, now_ns: u64, received: &mut Received) -> Result<(), DecodeError> {
        while let Some(frame) = self.rx.peek()? {
            let len = frame.len;
            let msg = ServerMessage::decode(frame.kind, frame.payload, self.version)?;
            match msg {
                ServerMessage::Data { payload, .. } if self.phase == Phase::Running => {
                    let recipe = self.output.as_ref();
                    if let Some(r) = recipe {
                        r.check(payload)?;
                    }
                    self.latest.clear();
                    self.latest.extend_from_slice(payload);
                    self.has_state = true;
                    received.packages += 1;
                }
                ServerMessage::Text(_) if self.phase == Phase::Running => received.messages += 1,
                other => {
                    // Owned copies of what the reply says, so the frame can be consumed.
                    let reply = handshake::Reply::from_message(&other);
                    self.rx.consume(len);
                    self.on_reply(reply, now_ns);
                    continue;
                }
            }
            self.rx.consume(len);
        }
        Ok(())
    }

    fn note_state(&mut self, packages: u32) {
        if let Some(SessionEvent::State { packages: p }) = self.events.back_mut() {
            *p = p.saturating_add(packages);
        } else {
            let _ = self.events.push_back(SessionEvent::State { packages });
        }
    }

    fn push(&mut self, event: SessionEvent) {
        // Set-up never queues more than EVENTS (one per reply, read between replies); if a
        // caller never reads them, the oldest is dropped rather than the newest.
        if self.events.is_full() {
            let _ = self.events.pop_front();
        }
        let _ = self.events.push_back(event);
    }

    fn fail(&mut self, error: SessionError) {
        if self.phase != Phase::Failed {
            self.phase = Phase::Failed;
            self.push(SessionEvent::Error(error));
        }
    }

    fn request(&mut self, msg: ClientMessage<'_>, request: &'static str, now_ns: u64) -> bool {
        let at = self.tx_len;
        let out = self.tx.get_mut(at..).unwrap_or_default();
        match msg.encode(out, self.version) {
            Ok(n) => {
                self.tx_len = at + n;
                self.deadline_ns = now_ns.saturating_add(self.cfg.step_timeout_ns);
                true
            }
            Err(source) => {
                self.fail(SessionError::Encode { request, source });
                false
            }
        }
    }
}
