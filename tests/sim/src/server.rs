//! The simulator's sockets: RTDE (30004), dashboard (29999) and the two script ports
//! (30002, 30003), each connection on its own thread, all sharing one [`SharedRobot`].
//!
//! RTDE connections wake on every tick of the [`ticker`](crate::ticker), drain what the client
//! sent, answer it, and stream a data package when one is due. A client that breaks the
//! protocol (a malformed package, or a package left truncated for longer than
//! [`TRUNCATION_TIMEOUT`]) gets a text message saying why, and its connection is closed; the
//! others are not affected.

use crate::dashboard;
use crate::program;
use crate::scene::{commands, BowlWorld};
use crate::session::{ConnId, Session, SessionError};
use crate::shared_robot::{SharedRobot, StateFault, GARBLED_PACKAGE};
use crate::ticker::{self, TickSignal};
use lava_config::{SimConfig, WorldConfig};
use lava_rtde::{
    clip_to_field, MessageLevel, ProtocolVersion, ServerMessage, StreamBuffer, TextMessage,
    DEFAULT_MAX_PACKAGE,
};
use std::io::{self, BufRead, BufReader, ErrorKind, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How long a partly received package may wait for the rest.
pub const TRUNCATION_TIMEOUT: Duration = Duration::from_millis(500);
/// Bytes queued for a client that does not read before it counts as gone.
const MAX_BACKLOG: usize = 1 << 20;

/// The bowl world the dashboard's `sim tally|load|rotate bowl` commands act on.
#[derive(Debug)]
pub struct SceneLink {
    /// The world (the physics thread's).
    pub world: Arc<Mutex<BowlWorld>>,
    /// The world configuration set-ups are built on.
    pub base: WorldConfig,
    /// The set-up loaded now.
    pub setup: String,
}

type SceneSlot = Arc<Mutex<Option<SceneLink>>>;

/// A running simulator.
#[derive(Debug)]
pub struct Server {
    /// The shared state.
    pub robot: Arc<Mutex<SharedRobot>>,
    scene: SceneSlot,
    stop: Arc<AtomicBool>,
    /// Addresses actually bound: RTDE, dashboard, secondary, real-time.
    pub addrs: [SocketAddr; 4],
}

struct Shared {
    robot: Arc<Mutex<SharedRobot>>,
    scene: SceneSlot,
    signal: Arc<TickSignal>,
    stop: Arc<AtomicBool>,
    next_id: AtomicU64,
    rtde_clients: AtomicUsize,
    max_rtde_clients: usize,
}

impl Server {
    /// Binds every port and starts serving.
    pub fn start(cfg: SimConfig) -> io::Result<Server> {
        let bind = |port| TcpListener::bind((cfg.bind, port));
        let listeners = [
            bind(cfg.rtde_port)?,
            bind(cfg.dashboard_port)?,
            bind(cfg.secondary_port)?,
            bind(cfg.realtime_port)?,
        ];
        let addrs = [
            listeners[0].local_addr()?,
            listeners[1].local_addr()?,
            listeners[2].local_addr()?,
            listeners[3].local_addr()?,
        ];
        let period = Duration::from_secs_f64(cfg.period_s);
        let max_rtde_clients = cfg.max_rtde_clients;
        let robot = Arc::new(Mutex::new(SharedRobot::new(crate::robot::Robot::new(cfg))));
        let stop = Arc::new(AtomicBool::new(false));
        let scene: SceneSlot = Arc::new(Mutex::new(None));
        let shared = Arc::new(Shared {
            robot: robot.clone(),
            scene: scene.clone(),
            signal: Arc::new(TickSignal::default()),
            stop: stop.clone(),
            next_id: AtomicU64::new(1),
            rtde_clients: AtomicUsize::new(0),
            max_rtde_clients,
        });
        {
            let (w, s, st) = (robot.clone(), shared.signal.clone(), stop.clone());
            std::thread::Builder::new()
                .name("sim-ticker".into())
                .spawn(move || ticker::run(w, s, period, st))?;
        }
        let [rtde, dash, secondary, realtime] = listeners;
        accept_loop(rtde, shared.clone(), "rtde", serve_rtde)?;
        accept_loop(dash, shared.clone(), "dashboard", serve_dashboard)?;
        accept_loop(secondary, shared.clone(), "secondary", serve_script)?;
        accept_loop(realtime, shared, "realtime", serve_script)?;
        Ok(Server {
            robot,
            scene,
            stop,
            addrs,
        })
    }

    /// Lets the dashboard's bowl-world commands act on `link`.
    pub fn attach_scene(&self, link: SceneLink) {
        if let Ok(mut slot) = self.scene.lock() {
            *slot = Some(link);
        }
    }

    /// Stops the clock (connections end with the process).
    pub fn shutdown(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

fn accept_loop(
    listener: TcpListener,
    shared: Arc<Shared>,
    name: &'static str,
    serve: fn(TcpStream, ConnId, &Shared) -> io::Result<()>,
) -> io::Result<()> {
    std::thread::Builder::new()
        .name(format!("sim-{name}-accept"))
        .spawn(move || {
            for stream in listener.incoming() {
                let Ok(stream) = stream else { continue };
                let shared = shared.clone();
                let id = shared.next_id.fetch_add(1, Ordering::Relaxed);
                let peer = stream.peer_addr().ok();
                let _ = std::thread::Builder::new()
                    .name(format!("sim-{name}-{id}"))
                    .spawn(move || {
                        tracing::debug!(conn = id, ?peer, "{name} connection opened");
                        match serve(stream, id, &shared) {
                            Ok(()) => tracing::debug!(conn = id, "{name} connection closed"),
                            Err(e) => tracing::info!(conn = id, "{name} connection ended: {e}"),
                        }
                    });
            }
        })?;
    Ok(())
}

/// Sends everything in `out`, retrying on would-block until `deadline`.
fn flush(stream: &mut TcpStream, out: &mut Vec<u8>, deadline: Option<Instant>) -> io::Result<()> {
    let mut sent = 0;
    while sent < out.len() {
        match stream.write(&out[sent..]) {
            Ok(0) => return Err(ErrorKind::WriteZero.into()),
            Ok(n) => sent += n,
            Err(e) if e.kind() == ErrorKind::WouldBlock => {
                if deadline.is_none_or(|d| Instant::now() > d) {
                    break;
                }
                std::thread::sleep(Duration::from_micros(200));
            }
            Err(e) if e.kind() == ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    out.drain(..sent);
    if out.len() > MAX_BACKLOG {
        return Err(io::Error::new(
            ErrorKind::TimedOut,
            "client is not reading its data",
        ));
    }
    Ok(())
}

/// Tells the client why it is being dropped (a text message), then returns the error.
fn note_protocol_error(shared: &Shared) {
    if let Ok(mut w) = shared.robot.lock() {
        w.robot.note_protocol_error();
    }
}

fn refuse(stream: &mut TcpStream, v: ProtocolVersion, why: &str, out: &mut Vec<u8>) -> io::Error {
    let msg = ServerMessage::Text(TextMessage {
        message: clip_to_field(why),
        source: "lava-sim",
        level: MessageLevel::Error,
    });
    let mut buf = [0u8; 600];
    if let Ok(n) = msg.encode(&mut buf, v) {
        out.extend_from_slice(&buf[..n]);
    }
    let _ = flush(
        stream,
        out,
        Some(Instant::now() + Duration::from_millis(200)),
    );
    let _ = stream.shutdown(std::net::Shutdown::Both);
    io::Error::new(ErrorKind::InvalidData, why.to_owned())
}

fn serve_rtde(mut stream: TcpStream, id: ConnId, shared: &Shared) -> io::Result<()> {
    stream.set_nodelay(true)?;
    let mut out = Vec::with_capacity(64 * 1024);
    if shared.rtde_clients.fetch_add(1, Ordering::SeqCst) >= shared.max_rtde_clients {
        shared.rtde_clients.fetch_sub(1, Ordering::SeqCst);
        let why = format!("too many RTDE clients (limit {})", shared.max_rtde_clients);
        return Err(refuse(&mut stream, ProtocolVersion::V2, &why, &mut out));
    }
    let mut session = Session::new(id);
    let result = rtde_loop(&mut stream, &mut session, shared, &mut out);
    if let Ok(mut w) = shared.robot.lock() {
        session.release(&mut w);
    }
    shared.rtde_clients.fetch_sub(1, Ordering::SeqCst);
    result
}

fn rtde_loop(
    stream: &mut TcpStream,
    session: &mut Session,
    shared: &Shared,
    out: &mut Vec<u8>,
) -> io::Result<()> {
    stream.set_nonblocking(true)?;
    let mut rx = StreamBuffer::new(64 * 1024, DEFAULT_MAX_PACKAGE);
    let mut seen_tick = 0;
    let mut partial_since: Option<Instant> = None;
    loop {
        if shared.stop.load(Ordering::Relaxed) {
            return Ok(());
        }
        let tick = shared.signal.wait_past(seen_tick, Duration::from_millis(2));
        let eof = receive(stream, &mut rx)?;
        if let Err(e) = handle_frames(&mut rx, session, shared, out) {
            note_protocol_error(shared);
            return Err(refuse(stream, session.version(), &e.to_string(), out));
        }
        let pending = rx.pending().len();
        if eof {
            if pending > 0 {
                tracing::info!(
                    conn = session.id(),
                    "connection closed inside a package ({pending} bytes)"
                );
            }
            return Ok(());
        }
        partial_since = if pending == 0 {
            None
        } else {
            partial_since.or(Some(Instant::now()))
        };
        if partial_since.is_some_and(|t| t.elapsed() > TRUNCATION_TIMEOUT) {
            let why = format!(
                "truncated package: {pending} bytes received, the rest did not arrive within {} ms",
                TRUNCATION_TIMEOUT.as_millis()
            );
            note_protocol_error(shared);
            return Err(refuse(stream, session.version(), &why, out));
        }
        if tick > seen_tick {
            seen_tick = tick;
            let mut w = shared
                .robot
                .lock()
                .map_err(|_| io::Error::other("robot lock poisoned"))?;
            match w.state_fault {
                StateFault::None => {
                    if let Err(e) = session.pack_state(&w.robot, out) {
                        drop(w);
                        return Err(refuse(stream, session.version(), &e.to_string(), out));
                    }
                }
                StateFault::Paused => {}
                StateFault::GarbleOnce => {
                    if session.started() {
                        out.extend_from_slice(&GARBLED_PACKAGE);
                        w.state_fault = StateFault::None;
                    }
                }
            }
        }
        flush(stream, out, None)?;
    }
}

/// Reads what has arrived; returns true on end of stream.
fn receive(stream: &mut TcpStream, rx: &mut StreamBuffer) -> io::Result<bool> {
    loop {
        let spare = rx.spare();
        if spare.is_empty() {
            return Ok(false);
        }
        match stream.read(spare) {
            Ok(0) => return Ok(true),
            Ok(n) => rx.commit(n),
            Err(e) if e.kind() == ErrorKind::WouldBlock => return Ok(false),
            Err(e) if e.kind() == ErrorKind::Interrupted => {}
            Err(e) if e.kind() == ErrorKind::ConnectionReset => return Ok(true),
            Err(e) => return Err(e),
        }
    }
}

fn handle_frames(
    rx: &mut StreamBuffer,
    session: &mut Session,
    shared: &Shared,
    out: &mut Vec<u8>,
) -> Result<(), SessionError> {
    loop {
        let Some(frame) = rx.peek()? else {
            return Ok(());
        };
        let len = frame.len;
        {
            let mut w = shared.robot.lock().map_err(|_| {
                SessionError::Malformed(lava_rtde::DecodeError::Truncated { wanted: 0, left: 0 })
            })?;
            session.handle(frame, &mut w, out)?;
        }
        rx.consume(len);
    }
}

fn serve_dashboard(stream: TcpStream, _id: ConnId, shared: &Shared) -> io::Result<()> {
    let mut writer = stream.try_clone()?;
    writeln!(writer, "{}", dashboard::GREETING)?;
    let reader = BufReader::new(stream);
    for line in reader.lines() {
        let line = line?;
        let reply = match scene_answer(&line, shared)? {
            Some(text) => dashboard::Reply {
                line: text,
                close: false,
            },
            None => {
                let mut w = shared
                    .robot
                    .lock()
                    .map_err(|_| io::Error::other("robot lock poisoned"))?;
                dashboard::answer(&line, &mut w)
            }
        };
        writeln!(writer, "{}", reply.line)?;
        if reply.close {
            break;
        }
    }
    Ok(())
}

fn poisoned() -> io::Error {
    io::Error::other("simulator lock poisoned")
}

/// A bowl-world command, answered with one lock at a time (robot, then world) so that the
/// physics and camera threads never wait on a lock held across another.
fn scene_answer(line: &str, shared: &Shared) -> io::Result<Option<String>> {
    if !commands::is_scene_command(line) {
        return Ok(None);
    }
    let q = shared.robot.lock().map_err(|_| poisoned())?.robot.arm().q();
    let mut slot = shared.scene.lock().map_err(|_| poisoned())?;
    let Some(link) = slot.as_mut() else {
        return Ok(Some(
            "error: no bowl world (lava-sim serve was started with --no-world)".to_owned(),
        ));
    };
    let mut world = link.world.lock().map_err(|_| poisoned())?;
    Ok(commands::answer(
        line,
        &mut world,
        &link.base,
        &mut link.setup,
        &q,
    ))
}

/// A script socket: collects text until it holds a whole program (a last line `end`), then
/// loads it. A refusal is written back on the same socket as one line.
fn serve_script(mut stream: TcpStream, id: ConnId, shared: &Shared) -> io::Result<()> {
    let mut text = Vec::new();
    let mut buf = [0u8; 16 * 1024];
    loop {
        let n = stream.read(&mut buf)?;
        if n > 0 {
            text.extend_from_slice(&buf[..n]);
        }
        let script = String::from_utf8_lossy(&text);
        if !(program::is_complete(&script) || (n == 0 && !text.is_empty())) {
            if n == 0 {
                return Ok(());
            }
            continue;
        }
        let result = {
            let mut w = shared
                .robot
                .lock()
                .map_err(|_| io::Error::other("robot lock poisoned"))?;
            w.robot.load_script(&script)
        };
        match result {
            Ok(kind) => tracing::info!(conn = id, "program {} started", kind.name()),
            Err(e) => {
                tracing::warn!(conn = id, "script refused: {e}");
                let line = format!("lava-sim: script refused: {e}\n");
                let _ = stream.write_all(line.as_bytes());
            }
        }
        text.clear();
        if n == 0 {
            return Ok(());
        }
    }
}
