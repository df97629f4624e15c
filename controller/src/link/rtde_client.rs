//! LAVA's RTDE client: blocking set-up, then non-blocking state reads and servo writes.
//!
//! Set-up ([`RtdeClient::connect`]) negotiates protocol v2 (falling back to v1), reads the
//! controller version, sets up the [`STATE_VARIABLES`] output recipe at the controller's rate
//! and the servo input recipe, and starts synchronisation. After that the socket is
//! non-blocking: [`RtdeClient::poll`] drains what arrived and keeps the newest state, and
//! [`RtdeClient::send_servo`] writes one package. Both work in buffers allocated at set-up and
//! make no system call besides the socket's `recv` and `send`.
//!
//! Invariant: after `connect` returns, the output recipe matches [`STATE_VARIABLES`] exactly
//! and the servo recipe is ur_rtde's servoJ layout; a closed or reset connection is reported as
//! [`LinkError::Closed`] or [`LinkError::Io`], never as a hang.

use crate::link::error::LinkError;
use crate::link::servo::{self, ServoCommand, SERVO_VARIABLES};
use crate::link::state::{RobotState, STATE_VARIABLES};
use lava_rtde::{
    ClientMessage, ControllerVersion, MessageLevel, PackageType, ProtocolVersion, Recipe,
    ServerMessage, StreamBuffer, DEFAULT_MAX_PACKAGE,
};
use std::io::{ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

const WHAT: &str = "RTDE";

/// What [`RtdeClient::poll`] found.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PollReport {
    /// Data packages decoded in this poll (only the newest is kept).
    pub packages: u32,
    /// Text messages received in this poll.
    pub messages: u32,
}

/// A connected, started RTDE client.
#[derive(Debug)]
pub struct RtdeClient {
    stream: TcpStream,
    version: ProtocolVersion,
    controller: ControllerVersion,
    output: Recipe,
    servo: Recipe,
    rx: StreamBuffer,
    tx: [u8; 256],
    state: RobotState,
    fresh: bool,
    last_data: Instant,
    packages: u64,
    last_error_text: [u8; 255],
    last_error_len: usize,
    stop_deceleration: f64,
}

impl RtdeClient {
    /// Connects and sets everything up; `frequency` is the output rate (500 on e-Series).
    pub fn connect(
        addr: SocketAddr,
        timeout: Duration,
        frequency: f64,
    ) -> Result<RtdeClient, LinkError> {
        let mut setup = Setup::open(addr, timeout)?;
        let controller = setup.controller_version()?;
        let output = setup.outputs(frequency)?;
        let servo = setup.inputs(SERVO_VARIABLES)?;
        setup.start()?;
        let Setup {
            stream,
            rx,
            version,
            ..
        } = setup;
        stream.set_nonblocking(true).map_err(io_err)?;
        Ok(RtdeClient {
            stream,
            version,
            controller,
            output,
            servo,
            rx,
            tx: [0; 256],
            state: RobotState::default(),
            fresh: false,
            last_data: Instant::now(),
            packages: 0,
            last_error_text: [0; 255],
            last_error_len: 0,
            stop_deceleration: 4.0,
        })
    }

    /// The negotiated protocol version.
    pub fn version(&self) -> ProtocolVersion {
        self.version
    }
    /// The controller version.
    pub fn controller(&self) -> ControllerVersion {
        self.controller
    }
    /// The newest state received.
    pub fn state(&self) -> &RobotState {
        &self.state
    }
    /// True once at least one state package has arrived.
    pub fn has_state(&self) -> bool {
        self.fresh
    }
    /// Data packages received since connect.
    pub fn packages(&self) -> u64 {
        self.packages
    }
    /// When the newest state package arrived.
    pub fn last_data(&self) -> Instant {
        self.last_data
    }
    /// The newest error text message from the robot (empty if none).
    pub fn last_error_text(&self) -> &str {
        let bytes = self
            .last_error_text
            .get(..self.last_error_len)
            .unwrap_or_default();
        std::str::from_utf8(bytes).unwrap_or("")
    }

    /// Drains everything received, keeping the newest state. Does not block.
    pub fn poll(&mut self) -> Result<PollReport, LinkError> {
        let mut report = PollReport::default();
        loop {
            let spare = self.rx.spare();
            if spare.is_empty() {
                break;
            }
            match self.stream.read(spare) {
                Ok(0) => return Err(LinkError::Closed { what: WHAT }),
                Ok(n) => self.rx.commit(n),
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(source) => return Err(LinkError::Io { what: WHAT, source }),
            }
        }
        while let Some(frame) = self.rx.peek()? {
            let len = frame.len;
            match ServerMessage::decode(frame.kind, frame.payload, self.version)? {
                ServerMessage::Data { payload, .. } => {
                    self.state.decode(&self.output, payload)?;
                    report.packages += 1;
                }
                ServerMessage::Text(t) => {
                    report.messages += 1;
                    if matches!(t.level, MessageLevel::Error | MessageLevel::Exception) {
                        let n = t.message.len().min(self.last_error_text.len());
                        if let (Some(dst), Some(src)) = (
                            self.last_error_text.get_mut(..n),
                            t.message.as_bytes().get(..n),
                        ) {
                            dst.copy_from_slice(src);
                            self.last_error_len = n;
                        }
                    }
                }
                _ => {}
            }
            self.rx.consume(len);
        }
        if report.packages > 0 {
            self.fresh = true;
            self.last_data = Instant::now();
            self.packages += u64::from(report.packages);
        }
        Ok(report)
    }

    /// Fails when no state package arrived within `limit`.
    pub fn check_fresh(&self, now: Instant, limit: Duration) -> Result<(), LinkError> {
        let age = now.saturating_duration_since(self.last_data);
        if age > limit {
            Err(LinkError::Stale { age, limit })
        } else {
            Ok(())
        }
    }

    /// Sends one servoj command.
    pub fn send_servo(&mut self, cmd: &ServoCommand) -> Result<(), LinkError> {
        let n = servo::encode_servo(&self.servo, cmd, &mut self.tx)?;
        self.send(n)
    }

    /// Sets the deceleration sent with stop commands, rad/s^2.
    pub fn set_stop_deceleration(&mut self, deceleration: f64) {
        self.stop_deceleration = deceleration;
    }

    /// Sends a bare command (clear, servo stop, stop script).
    pub fn send_command(&mut self, code: i32, deceleration: f64) -> Result<(), LinkError> {
        let n = servo::encode_command(&self.servo, code, deceleration, &mut self.tx)?;
        self.send(n)
    }

    fn send(&mut self, n: usize) -> Result<(), LinkError> {
        let bytes = self.tx.get(..n).unwrap_or_default();
        let mut sent = 0;
        let deadline = Instant::now() + Duration::from_millis(20);
        while sent < bytes.len() {
            match self.stream.write(bytes.get(sent..).unwrap_or_default()) {
                Ok(0) => return Err(LinkError::Closed { what: WHAT }),
                Ok(k) => sent += k,
                Err(e) if e.kind() == ErrorKind::WouldBlock && Instant::now() < deadline => {}
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(source) => return Err(LinkError::Io { what: WHAT, source }),
            }
        }
        Ok(())
    }

    /// Waits (polling) until `ready` holds for the newest state, or `timeout` passes. With
    /// `keep_sending`, that command is re-sent every millisecond meanwhile, so the control
    /// program's watchdog stays fed.
    pub fn wait_for(
        &mut self,
        timeout: Duration,
        waiting_for: &'static str,
        keep_sending: Option<i32>,
        mut ready: impl FnMut(&RobotState) -> bool,
    ) -> Result<(), LinkError> {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(code) = keep_sending {
                self.send_command(code, self.stop_deceleration)?;
            }
            self.poll()?;
            if self.fresh && ready(&self.state) {
                return Ok(());
            }
            if Instant::now() > deadline {
                return Err(LinkError::Timeout {
                    waiting_for,
                    timeout,
                });
            }
            std::thread::sleep(Duration::from_millis(1));
        }
    }
}

fn io_err(source: std::io::Error) -> LinkError {
    LinkError::Io { what: WHAT, source }
}

/// The blocking request/reply phase before synchronisation starts.
struct Setup {
    stream: TcpStream,
    rx: StreamBuffer,
    version: ProtocolVersion,
    timeout: Duration,
}

impl Setup {
    /// Connects and negotiates the protocol version.
    fn open(addr: SocketAddr, timeout: Duration) -> Result<Setup, LinkError> {
        let stream = super::tcp::connect(addr, timeout, WHAT)?;
        stream.set_read_timeout(Some(timeout)).map_err(io_err)?;
        let mut setup = Setup {
            stream,
            rx: StreamBuffer::new(64 * 1024, DEFAULT_MAX_PACKAGE),
            version: ProtocolVersion::V2,
            timeout,
        };
        setup.negotiate()?;
        Ok(setup)
    }

    fn request(&mut self, msg: ClientMessage<'_>) -> Result<(), LinkError> {
        let mut buf = [0u8; 4096];
        let n = msg.encode(&mut buf, self.version)?;
        self.stream
            .write_all(buf.get(..n).unwrap_or_default())
            .map_err(io_err)
    }

    /// Reads until a reply of `kind` arrives; an error text message before it is an error.
    fn reply<T>(
        &mut self,
        kind: PackageType,
        waiting_for: &'static str,
        take: impl Fn(ServerMessage<'_>) -> Result<T, LinkError>,
    ) -> Result<T, LinkError> {
        let deadline = Instant::now() + self.timeout;
        loop {
            if let Some(frame) = self.rx.peek()? {
                let len = frame.len;
                let msg = ServerMessage::decode(frame.kind, frame.payload, self.version)?;
                let result = match msg {
                    ServerMessage::Text(t)
                        if matches!(t.level, MessageLevel::Error | MessageLevel::Exception) =>
                    {
                        Some(Err(LinkError::RobotMessage {
                            source_name: t.source.to_owned(),
                            message: t.message.to_owned(),
                        }))
                    }
                    m if m.kind() == kind => Some(take(m)),
                    _ => None,
                };
                self.rx.consume(len);
                match result {
                    Some(r) => return r,
                    None => continue,
                }
            }
            if Instant::now() > deadline {
                return Err(LinkError::Timeout {
                    waiting_for,
                    timeout: self.timeout,
                });
            }
            let spare = self.rx.spare();
            match self.stream.read(spare) {
                Ok(0) => return Err(LinkError::Closed { what: WHAT }),
                Ok(n) => self.rx.commit(n),
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                    return Err(LinkError::Timeout {
                        waiting_for,
                        timeout: self.timeout,
                    })
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(source) => return Err(LinkError::Io { what: WHAT, source }),
            }
        }
    }

    fn negotiate(&mut self) -> Result<(), LinkError> {
        for version in [ProtocolVersion::V2, ProtocolVersion::V1] {
            self.request(ClientMessage::RequestProtocolVersion {
                version: version.number(),
            })?;
            let accepted = self.reply(
                PackageType::RequestProtocolVersion,
                "protocol version",
                |m| match m {
                    ServerMessage::ProtocolVersionAccepted(a) => Ok(a),
                    other => Err(unexpected("protocol version", &other)),
                },
            )?;
            if accepted {
                self.version = version;
                return Ok(());
            }
        }
        Err(LinkError::Refused("protocol versions 2 and 1"))
    }

    fn controller_version(&mut self) -> Result<ControllerVersion, LinkError> {
        self.request(ClientMessage::GetUrcontrolVersion)?;
        self.reply(
            PackageType::GetUrcontrolVersion,
            "controller version",
            |m| match m {
                ServerMessage::UrcontrolVersion(v) => Ok(v),
                other => Err(unexpected("controller version", &other)),
            },
        )
    }

    fn outputs(&mut self, frequency: f64) -> Result<Recipe, LinkError> {
        self.output_recipe(frequency, &STATE_VARIABLES.join(","))
    }

    /// Sets up an output recipe of `names` (the frequency is dropped under protocol v1).
    fn output_recipe(&mut self, frequency: f64, names: &str) -> Result<Recipe, LinkError> {
        let v2 = self.version == ProtocolVersion::V2;
        self.request(ClientMessage::SetupOutputs {
            frequency: v2.then_some(frequency),
            names,
        })?;
        let (id, types) = self.reply(PackageType::SetupOutputs, "setup outputs", |m| match m {
            ServerMessage::SetupOutputs { recipe_id, types } => Ok((recipe_id, types.to_owned())),
            other => Err(unexpected("setup outputs", &other)),
        })?;
        Ok(Recipe::from_reply(id, names, &types)?)
    }

    fn inputs(&mut self, names: &str) -> Result<Recipe, LinkError> {
        self.request(ClientMessage::SetupInputs { names })?;
        let (id, types) = self.reply(PackageType::SetupInputs, "setup inputs", |m| match m {
            ServerMessage::SetupInputs { recipe_id, types } => Ok((recipe_id, types.to_owned())),
            other => Err(unexpected("setup inputs", &other)),
        })?;
        Ok(Recipe::from_reply(Some(id), names, &types)?)
    }

    fn start(&mut self) -> Result<(), LinkError> {
        self.request(ClientMessage::Start)?;
        let ok = self.reply(PackageType::Start, "start", |m| match m {
            ServerMessage::Start(ok) => Ok(ok),
            other => Err(unexpected("start", &other)),
        })?;
        if ok {
            Ok(())
        } else {
            Err(LinkError::Refused("start of synchronisation"))
        }
    }
}

fn unexpected(request: &'static str, got: &ServerMessage<'_>) -> LinkError {
    LinkError::UnexpectedReply {
        request,
        got: format!("{:?}", got.kind()),
    }
}

/// Negotiates and sets up an output recipe of `names` (comma-joined) without starting:
/// checks that the controller knows every variable, with a [`LinkError::Recipe`] naming the
/// first one it does not.
pub fn probe_outputs(
    addr: SocketAddr,
    timeout: Duration,
    names: &str,
) -> Result<Recipe, LinkError> {
    let mut setup = Setup::open(addr, timeout)?;
    setup.output_recipe(125.0, names)
}
