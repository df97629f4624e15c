//! LAVA's RTDE client: socket glue over the sans-IO [`ClientSession`].
//!
//! Set-up ([`RtdeClient::connect`], or [`RtdeClient::over`] on any non-blocking
//! `Read + Write` stream, such as a test's in-memory pipe) drives the session's handshake:
//! protocol v2 (falling back to v1), controller version, the [`STATE_VARIABLES`] output recipe
//! at the controller's rate, the servo input recipe, start. After that the hot path:
//! [`RtdeClient::poll`] drains what arrived (a bounded number of reads) and decodes the
//! newest state; [`RtdeClient::send_servo`] writes one package. Neither spins, sleeps nor
//! allocates; both return small `Copy` errors ([`PollError`], [`SendError`]).
//!
//! Invariants: after set-up the output recipe matches [`STATE_VARIABLES`] exactly and the
//! servo recipe is the register protocol's; a package the socket cannot take within the call
//! is a counted [`SendError::Stalled`], never a wait (its unsent rest goes out first on the
//! next call); a malformed package from the robot is [`PollError::Malformed`], a closed or
//! reset connection [`PollError::Closed`] / [`PollError::Io`], never a hang.

use crate::link::error::LinkError;
use crate::link::servo::{ServoCommand, SERVO_VARIABLES};
use crate::link::state::{RobotState, STATE_VARIABLES};
use lava_msg::clock::now_ns;
use lava_rtde::client_session::SendError as SessionSendError;
use lava_rtde::{
    ClientSession, ControllerVersion, DecodeError, EncodeError, ProtocolVersion, Recipe,
    SessionConfig, SessionEvent, Value,
};
use std::io::{ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

const WHAT: &str = "RTDE";
/// Reads one poll makes at most (64 KiB at the buffer's size): a flood cannot hold the tick.
const READS_PER_POLL: usize = 16;
/// Writes one send makes at most (each takes what the socket has room for).
const WRITES_PER_SEND: usize = 4;
/// The receive buffer.
const RX_BYTES: usize = 4096;

/// What [`RtdeClient::poll`] found.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PollReport {
    /// Data packages decoded in this poll (only the newest is kept).
    pub packages: u32,
    /// Text messages received in this poll.
    pub messages: u32,
}

/// Why [`RtdeClient::poll`] failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum PollError {
    /// The robot closed the connection.
    #[error("the robot closed the RTDE connection")]
    Closed,
    /// A read failed (connection reset, ...).
    #[error("RTDE connection lost: {0:?}")]
    Io(ErrorKind),
    /// The robot sent bytes that are not RTDE (the stream cannot be trusted after this).
    #[error("malformed package from the robot: {0}")]
    Malformed(DecodeError),
}

/// Why [`RtdeClient::send_servo`] or [`RtdeClient::send_command`] did not send.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum SendError {
    /// The socket did not take the package within the call.
    #[error("the RTDE socket did not take the package ({pending} bytes still waiting)")]
    Stalled {
        /// Bytes of the package still waiting.
        pending: usize,
    },
    /// The robot closed the connection.
    #[error("the robot closed the RTDE connection")]
    Closed,
    /// A write failed.
    #[error("RTDE connection lost: {0:?}")]
    Io(ErrorKind),
    /// The package could not be packed (a bug).
    #[error("cannot pack the servo package: {0}")]
    Encode(EncodeError),
    /// Synchronisation is not running.
    #[error("RTDE synchronisation is not running")]
    NotRunning,
}

/// No state package arrived for too long.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("robot state is stale: no data package for {age:?} (limit {limit:?})")]
pub struct StaleState {
    /// Time since the last package.
    pub age: Duration,
    /// The limit.
    pub limit: Duration,
}

/// A connected, started RTDE client over a stream `S` (a TCP socket by default).
#[derive(Debug)]
pub struct RtdeClient<S = TcpStream> {
    stream: S,
    session: ClientSession,
    controller: ControllerVersion,
    state: RobotState,
    fresh: bool,
    last_data: Instant,
    packages: u64,
    send_stalls: u64,
    stop_deceleration: f64,
    rx: Box<[u8]>,
}

impl RtdeClient<TcpStream> {
    /// Connects and sets everything up; `frequency` is the output rate (500 on e-Series).
    pub fn connect(
        addr: SocketAddr,
        timeout: Duration,
        frequency: f64,
    ) -> Result<RtdeClient, LinkError> {
        let stream = super::tcp::connect(addr, timeout, WHAT)?;
        stream.set_nonblocking(true).map_err(io_err)?;
        RtdeClient::over(stream, timeout, frequency)
    }
}

impl<S: Read + Write> RtdeClient<S> {
    /// Sets up over an open, non-blocking stream (each handshake step within `timeout`).
    pub fn over(mut stream: S, timeout: Duration, frequency: f64) -> Result<Self, LinkError> {
        let cfg = SessionConfig {
            outputs: STATE_VARIABLES.join(","),
            frequency,
            inputs: vec![SERVO_VARIABLES.to_owned()],
            step_timeout_ns: duration_ns(timeout),
            start: true,
        };
        let session = handshake(&mut stream, cfg)?;
        let controller = session.controller().unwrap_or(ControllerVersion {
            major: 0,
            minor: 0,
            bugfix: 0,
            build: 0,
        });
        Ok(RtdeClient {
            stream,
            session,
            controller,
            state: RobotState::default(),
            fresh: false,
            last_data: Instant::now(),
            packages: 0,
            send_stalls: 0,
            stop_deceleration: 4.0,
            rx: vec![0; RX_BYTES].into_boxed_slice(),
        })
    }

    /// The negotiated protocol version.
    pub fn version(&self) -> ProtocolVersion {
        self.session.version()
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
    /// Sends the socket did not take in time, since connect.
    pub fn send_stalls(&self) -> u64 {
        self.send_stalls
    }
    /// When the newest state package arrived.
    pub fn last_data(&self) -> Instant {
        self.last_data
    }

    /// Drains what arrived, keeping the newest state. Does not block.
    pub fn poll(&mut self) -> Result<PollReport, PollError> {
        let now = now_ns();
        let mut report = PollReport::default();
        for _ in 0..READS_PER_POLL {
            match self.stream.read(&mut self.rx) {
                Ok(0) => return Err(PollError::Closed),
                Ok(n) => {
                    let bytes = self.rx.get(..n).unwrap_or_default();
                    let got = self
                        .session
                        .handle_bytes(now, bytes)
                        .map_err(PollError::Malformed)?;
                    report.packages = report.packages.saturating_add(got.packages);
                    report.messages = report.messages.saturating_add(got.messages);
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(PollError::Io(e.kind())),
            }
        }
        // Running, the session only reports state (read below); nothing else waits.
        while self.session.poll_event().is_some() {}
        if report.packages > 0 {
            if let (Some(recipe), Some(payload)) =
                (self.session.output_recipe(), self.session.state_payload())
            {
                self.state
                    .decode(recipe, payload)
                    .map_err(PollError::Malformed)?;
            }
            self.fresh = true;
            self.last_data = Instant::now();
            self.packages = self.packages.saturating_add(u64::from(report.packages));
        }
        Ok(report)
    }

    /// Fails when no state package arrived within `limit`.
    pub fn check_fresh(&self, now: Instant, limit: Duration) -> Result<(), StaleState> {
        let age = now.saturating_duration_since(self.last_data);
        if age > limit {
            Err(StaleState { age, limit })
        } else {
            Ok(())
        }
    }

    /// Sends one servoj command.
    pub fn send_servo(&mut self, cmd: &ServoCommand) -> Result<(), SendError> {
        self.send_values(&cmd.to_values())
    }

    /// Sets the deceleration sent with stop commands, rad/s^2.
    pub fn set_stop_deceleration(&mut self, deceleration: f64) {
        self.stop_deceleration = deceleration;
    }

    /// Sends a bare command (clear, servo stop, stop script) with its argument.
    pub fn send_command(&mut self, code: i32, argument: f64) -> Result<(), SendError> {
        self.send_values(&lava_rtde::register_protocol::command_values(
            code, argument,
        ))
    }

    fn send_values(&mut self, values: &[Value]) -> Result<(), SendError> {
        self.flush()?;
        match self.session.send_input(0, values) {
            Ok(()) => {}
            Err(SessionSendError::Backlog { pending }) => return Err(self.stalled(pending)),
            Err(SessionSendError::Encode(e)) => return Err(SendError::Encode(e)),
            Err(SessionSendError::NotRunning | SessionSendError::NoSuchInput(_)) => {
                return Err(SendError::NotRunning)
            }
        }
        self.flush()?;
        match self.session.transmit().len() {
            0 => Ok(()),
            pending => Err(self.stalled(pending)),
        }
    }

    fn stalled(&mut self, pending: usize) -> SendError {
        self.send_stalls = self.send_stalls.saturating_add(1);
        SendError::Stalled { pending }
    }

    /// Writes what the session has waiting, as far as the socket takes it now.
    fn flush(&mut self) -> Result<(), SendError> {
        for _ in 0..WRITES_PER_SEND {
            let pending = self.session.transmit();
            if pending.is_empty() {
                return Ok(());
            }
            match self.stream.write(pending) {
                Ok(0) => return Err(SendError::Closed),
                Ok(n) => self.session.transmitted(n),
                Err(e) if e.kind() == ErrorKind::WouldBlock => return Ok(()),
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(SendError::Io(e.kind())),
            }
        }
        Ok(())
    }

    /// Waits (polling every millisecond; set-up and shut-down only, never on the tick) until
    /// `ready` holds for the newest state, or `timeout` passes. With `keep_sending`, that
    /// command is re-sent each time, so the control program's watchdog stays fed.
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
                match self.send_command(code, self.stop_deceleration) {
                    Ok(()) | Err(SendError::Stalled { .. }) => {}
                    Err(e) => return Err(e.into()),
                }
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

fn duration_ns(d: Duration) -> u64 {
    d.as_nanos().min(u128::from(u64::MAX)) as u64
}

/// Drives a session's handshake over a non-blocking stream until it started (or, when not
/// asked to start, is set up).
fn handshake<S: Read + Write>(
    stream: &mut S,
    cfg: SessionConfig,
) -> Result<ClientSession, LinkError> {
    let mut session = ClientSession::new(cfg, now_ns());
    let mut buf = [0u8; RX_BYTES];
    loop {
        while !session.transmit().is_empty() {
            match stream.write(session.transmit()) {
                Ok(0) => return Err(LinkError::Closed { what: WHAT }),
                Ok(n) => session.transmitted(n),
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(source) => return Err(io_err(source)),
            }
        }
        let got = match stream.read(&mut buf) {
            Ok(0) => return Err(LinkError::Closed { what: WHAT }),
            Ok(n) => n,
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::Interrupted) => 0,
            Err(source) => return Err(io_err(source)),
        };
        if got > 0 {
            // A malformed package also queues an error event, which is returned below.
            let _ = session.handle_bytes(now_ns(), buf.get(..got).unwrap_or_default());
        }
        session.handle_timeout(now_ns());
        while let Some(event) = session.poll_event() {
            match event {
                SessionEvent::Started | SessionEvent::SetUp => return Ok(session),
                SessionEvent::Error(e) => return Err(e.into()),
                _ => {}
            }
        }
        if got == 0 {
            std::thread::sleep(Duration::from_millis(1));
        }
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
    let mut stream = super::tcp::connect(addr, timeout, WHAT)?;
    stream.set_nonblocking(true).map_err(io_err)?;
    let cfg = SessionConfig {
        outputs: names.to_owned(),
        frequency: 125.0,
        inputs: Vec::new(),
        step_timeout_ns: duration_ns(timeout),
        start: false,
    };
    let session = handshake(&mut stream, cfg)?;
    session
        .output_recipe()
        .cloned()
        .ok_or(LinkError::Refused("setup outputs"))
}
