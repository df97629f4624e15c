//! The panel's side of iceoryx2, on its own thread: subscribes to the camera, the controller's
//! and vision's status and the simulator's truth (when there is one), keeps the newest of each
//! as a [`Snapshot`] and the newest frame as a small JPEG, and publishes the operator's
//! requests as [`OperatorCommand`]s.
//!
//! Invariants: the bus thread is the only owner of the iceoryx2 ports (they stay on the
//! thread that made them); the web side sees only the shared [`Latest`] (behind a mutex; the
//! panel is not real-time) and sends requests through a channel. Nothing published here can
//! be anything but an [`OperatorAction`] the web side named.

use crate::jpeg::encode_preview;
use crate::view::{ControllerView, DecisionView, MealView, Snapshot, VisionView};
use lava_msg::operator::{next_sequence, BiteMode, OperatorAction, OperatorCommand, VisionRequest};
use lava_msg::{clock, ports, service, ControllerStatus, Header, SimTruth, VisionStatus};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The newest preview frame.
#[derive(Debug, Clone, Default)]
pub struct Preview {
    /// JPEG bytes.
    pub jpeg: Arc<Vec<u8>>,
    /// The camera frame's sequence.
    pub sequence: u64,
    /// Its capture time, CLOCK_MONOTONIC ns.
    pub capture_ns: u64,
}

/// What the web side asks the bus to publish.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BusRequest {
    /// To the controller.
    Operator(OperatorAction),
    /// To vision: ask before each bite (true) or not.
    Ask(bool),
    /// To vision: approve this proposal.
    Approve(u64),
    /// To vision: the piece at this pixel of the 640 x 480 frame is the next target.
    Pick([f32; 2]),
    /// To vision: start a meal (a vision run with `--wait-for-start`).
    Start,
}

/// What the web side reads.
#[derive(Debug, Default)]
pub struct Latest {
    /// Status and tally.
    pub snapshot: Snapshot,
    /// The newest preview frame.
    pub preview: Option<Preview>,
    /// The newest decision picture (sequence = its proposal id).
    pub decision: Option<Preview>,
    /// Operator commands published.
    pub commands_sent: u64,
}

/// The services the bus opens.
#[derive(Debug, Clone)]
pub struct BusConfig {
    /// Prefix of the controller's and vision's services.
    pub service_prefix: String,
    /// The camera's service.
    pub camera_service: String,
    /// The simulator's truth service.
    pub truth_service: String,
    /// Preview frames per second at most.
    pub preview_fps: f64,
}

/// Handles to a running bus thread.
#[derive(Debug)]
pub struct Bus {
    /// Shared newest state.
    pub latest: Arc<Mutex<Latest>>,
    /// Requests to publish.
    pub requests: Sender<BusRequest>,
    /// The thread.
    pub thread: std::thread::JoinHandle<Result<(), ports::PortOpenError>>,
}

/// Starts the bus thread; it runs until `stop` is set.
pub fn spawn(cfg: BusConfig, stop: Arc<AtomicBool>) -> std::io::Result<Bus> {
    let latest = Arc::new(Mutex::new(Latest::default()));
    let (requests, rx) = std::sync::mpsc::channel();
    let shared = latest.clone();
    let thread = std::thread::Builder::new()
        .name("lava-panel-bus".to_owned())
        .spawn(move || run(&cfg, &shared, &rx, &stop))?;
    Ok(Bus {
        latest,
        requests,
        thread,
    })
}

fn run(
    cfg: &BusConfig,
    latest: &Mutex<Latest>,
    requests: &Receiver<BusRequest>,
    stop: &AtomicBool,
) -> Result<(), ports::PortOpenError> {
    let p = &cfg.service_prefix;
    let node = ports::node()?;
    let frames = ports::frame_subscriber(&node, &cfg.camera_service)?;
    let statuses = ports::subscriber::<ControllerStatus>(
        &node,
        &service::scoped(p, service::CONTROLLER_STATUS),
    )?;
    let visions =
        ports::subscriber::<VisionStatus>(&node, &service::scoped(p, service::VISION_STATUS))?;
    let truths = ports::subscriber::<SimTruth>(&node, &cfg.truth_service)?;
    let operator =
        ports::publisher::<OperatorCommand>(&node, &service::scoped(p, service::OPERATOR_COMMAND))?;
    let decisions =
        ports::decision_subscriber(&node, &service::scoped(p, service::DECISION_PICTURE))?;
    let to_vision =
        ports::publisher::<VisionRequest>(&node, &service::scoped(p, service::VISION_REQUEST))?;
    let mut intent = VisionRequest::default();
    let every = Duration::from_secs_f64(1.0 / cfg.preview_fps.clamp(0.5, 30.0));
    let mut last_preview: Option<Instant> = None;
    let mut sequence = 0u64;
    while !stop.load(Ordering::Relaxed) {
        let mut newest_frame = None;
        while let Ok(Some(f)) = frames.receive() {
            newest_frame = Some(f);
        }
        if let Some(f) = newest_frame {
            if last_preview.is_none_or(|t| t.elapsed() >= every) {
                last_preview = Some(Instant::now());
                match encode_preview(&f.payload().rgb) {
                    Ok(jpeg) => {
                        let h = f.payload().header;
                        lock(latest).preview = Some(Preview {
                            jpeg: Arc::new(jpeg),
                            sequence: h.sequence,
                            capture_ns: h.capture_ns,
                        });
                    }
                    Err(e) => tracing::warn!("preview frame not encoded: {e}"),
                }
            }
        }
        while let Ok(Some(s)) = statuses.receive() {
            let p = s.payload();
            lock(latest)
                .snapshot
                .controller_status(ControllerView::from(p), p.state_since_ns);
        }
        while let Ok(Some(s)) = visions.receive() {
            lock(latest).snapshot.vision = Some(VisionView::from(s.payload()));
        }
        while let Ok(Some(t)) = truths.receive() {
            lock(latest).snapshot.meal = Some(MealView::from(t.payload()));
        }
        while let Ok(Some(d)) = decisions.receive() {
            let meta = d.payload().meta();
            match encode_preview(&d.payload().rgb) {
                Ok(jpeg) => {
                    let mut l = lock(latest);
                    l.snapshot.decision = Some(DecisionView::from(&meta));
                    l.decision = Some(Preview {
                        jpeg: Arc::new(jpeg),
                        sequence: meta.header.sequence * 4 + u64::from(meta.status),
                        capture_ns: meta.header.capture_ns,
                    });
                }
                Err(e) => tracing::warn!("decision picture not encoded: {e}"),
            }
        }
        while let Ok(request) = requests.try_recv() {
            sequence = next_sequence(sequence);
            let now = clock::now_ns();
            let header = Header {
                sequence,
                capture_ns: now,
                publish_ns: now,
            };
            let sent = match request {
                BusRequest::Operator(action) => operator
                    .send_copy(OperatorCommand::new(action, sequence))
                    .map(|_| ())
                    .map_err(|e| format!("{e:?}")),
                other => {
                    apply(&mut intent, other, sequence);
                    lock(latest).snapshot.ask = intent.mode == BiteMode::AskBeforeEachBite as u32;
                    intent.header = header;
                    to_vision
                        .send_copy(intent)
                        .map(|_| ())
                        .map_err(|e| format!("{e:?}"))
                }
            };
            match sent {
                Ok(()) => lock(latest).commands_sent += 1,
                Err(e) => tracing::warn!("operator request not sent: {e}"),
            }
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    Ok(())
}

/// Folds a request to vision into the whole intent that travels in every message.
fn apply(intent: &mut VisionRequest, request: BusRequest, sequence: u64) {
    match request {
        BusRequest::Ask(on) => {
            intent.mode = if on {
                BiteMode::AskBeforeEachBite
            } else {
                BiteMode::Autonomous
            } as u32;
        }
        BusRequest::Approve(id) => intent.approve = intent.approve.max(id),
        BusRequest::Pick([u, v]) => {
            intent.has_pick = 1;
            intent.pick_sequence = sequence;
            intent.pick_u = u;
            intent.pick_v = v;
        }
        BusRequest::Start => intent.start_meal = sequence,
        BusRequest::Operator(_) => {}
    }
}

/// The shared state, even if a web task panicked while holding it.
pub fn lock(latest: &Mutex<Latest>) -> std::sync::MutexGuard<'_, Latest> {
    latest.lock().unwrap_or_else(|e| e.into_inner())
}
