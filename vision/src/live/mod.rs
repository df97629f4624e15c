//! `lava-vision run`: the live loop of the vision coprocessor.
//!
//! When the controller's status says it waits for a command at the observation pose, vision
//! takes the first frame captured at least `loop.settle_s` after the controller got there and
//! while the arm was still (never a frame taken while the arm moved, never one older than
//! `loop.max_frame_age_s`), decides, publishes one [`PrimitiveCommand`] carrying that frame's
//! capture time and the bowl pose it saw, logs the decision as one JSON line on stdout, and
//! waits until the controller reports that command finished (or refused). Meanwhile it
//! publishes heartbeats. A bowl judged clear gets `BowlDone`, and the loop ends once the
//! controller has taken it; with [`LiveOptions::wait_for_start`] it instead waits for the
//! operator's start (the panel's Start button) before the first meal and after each bowl.
//! A command cut short by a controller fault (a protective stop, then the operator's unlock,
//! or a restarted controller) is given up once the controller waits at the observation pose
//! again, and vision decides anew.
//!
//! Owns [`run`], [`LiveOptions`], [`LiveSummary`] and [`LiveError`]; [`arm_watch`] owns what is
//! known of the arm. Invariants: at most one command is out at a time; a command's sequence
//! is newer than every sequence the controller has reported; no frame, no status, a faulted
//! controller or a frame that gives no decision means no command, with the reason in the
//! [`VisionStatus`] and the log; SIGINT and SIGTERM end the loop cleanly.

pub mod arm_watch;
pub mod freeze;
pub mod operator;

use crate::camera_pose::camera_pose;
use crate::pipeline::{DecideError, Outcome, Pipeline};
use crate::source::{FrameSource, SourceError, SourceFrame};
use arm_watch::{ArmPhase, ArmWatch};
use freeze::FreezeWatch;
use lava_config::vision::LoopParams;
use lava_config::WorkcellConfig;
use lava_msg::decision::{
    publish_decision, DecisionMeta, DecisionPicture, STATUS_AWAITING_APPROVAL, STATUS_PUBLISHED,
};
use lava_msg::operator::VisionRequest;
use lava_msg::ports::{self, IpcPublisher};
use lava_msg::{
    service, ControllerStatus, Header, PrimitiveCommand, VisionError, VisionState, VisionStatus,
};
use operator::{same_bite, OperatorState, Proposal};
use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;
use thiserror::Error;

/// Why the loop could not run.
#[derive(Debug, Error)]
pub enum LiveError {
    /// An iceoryx2 port could not be opened.
    #[error(transparent)]
    Port(#[from] ports::PortOpenError),
    /// The overlays folder could not be made.
    #[error("cannot create the overlays folder {path}: {source}")]
    Overlays {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// How to run.
#[derive(Debug, Clone)]
pub struct LiveOptions {
    /// Prefix of the iceoryx2 service names ("" = the standard ones).
    pub service_prefix: String,
    /// Write a decision picture per decision here.
    pub overlays: Option<PathBuf>,
    /// Stop after this long (None: until the bowl is done or a signal).
    pub max_seconds: Option<f64>,
    /// The loop's timing rules.
    pub timing: LoopParams,
    /// A simulator's dashboard that turns the bowl when a decision asks a person to.
    pub turn_bowl_dashboard: Option<std::net::Ipv4Addr>,
    /// Wait for the operator's start (the panel) before each meal, and keep running after a
    /// bowl is done (false: start at once, end when the bowl is done).
    pub wait_for_start: bool,
}

/// What a run did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LiveSummary {
    /// Frames received.
    pub frames: u64,
    /// Frames skipped as bad.
    pub bad_frames: u64,
    /// Commands published.
    pub decisions: u64,
    /// Frames that gave no decision.
    pub errors: u64,
    /// Whether a bowl was declared clear and the controller took it.
    pub bowl_done: bool,
    /// Meals the operator started (`wait_for_start`).
    pub meals_started: u64,
}

/// The command that is out.
#[derive(Debug, Clone, Copy)]
struct Pending {
    sequence: u64,
    bowl_done: bool,
    turn_bowl: Option<f32>,
    /// The controller faulted (or went silent) while it was out: once the controller waits
    /// at the observation pose again (re-armed or restarted) without having finished it,
    /// the command was cut short and is given up.
    interrupted: bool,
}

struct Ports {
    _node: ports::IpcNode,
    status: ports::IpcSubscriber<ControllerStatus>,
    commands: IpcPublisher<PrimitiveCommand>,
    vision: IpcPublisher<VisionStatus>,
    decisions: IpcPublisher<DecisionPicture>,
    requests: ports::IpcSubscriber<VisionRequest>,
}

fn open_ports(prefix: &str) -> Result<Ports, LiveError> {
    let node = ports::node()?;
    let status = ports::subscriber(&node, &service::scoped(prefix, service::CONTROLLER_STATUS))?;
    let commands = ports::publisher(&node, &service::scoped(prefix, service::PRIMITIVE_COMMAND))?;
    let vision = ports::publisher(&node, &service::scoped(prefix, service::VISION_STATUS))?;
    let decisions =
        ports::decision_publisher(&node, &service::scoped(prefix, service::DECISION_PICTURE))?;
    let requests = ports::subscriber(&node, &service::scoped(prefix, service::VISION_REQUEST))?;
    Ok(Ports {
        _node: node,
        status,
        commands,
        vision,
        decisions,
        requests,
    })
}

/// The loop's moving parts.
struct Live<'a> {
    pipeline: &'a mut Pipeline,
    workcell: &'a WorkcellConfig,
    source: Box<dyn FrameSource>,
    ports: Ports,
    watch: ArmWatch,
    opts: LiveOptions,
    status: VisionStatus,
    pending: Option<Pending>,
    last_sequence: u64,
    newest: Option<SourceFrame>,
    last_frame_ns: u64,
    freeze: FreezeWatch,
    last_status_ns: u64,
    last_heartbeat_ns: u64,
    last_vision_status_ns: u64,
    last_reopen_ns: u64,
    last_published_ns: u64,
    last_warned: Option<String>,
    source_ended: bool,
    started_ns: u64,
    operator: OperatorState,
    proposal: Option<Proposal>,
    proposals: u64,
    meal_started: bool,
    last_start: u64,
    meals_started: u64,
    bowls_done: u64,
}

fn nanos(d: Duration) -> u64 {
    d.as_nanos().min(u64::MAX as u128) as u64
}

/// Runs the loop until the bowl is done, a signal, the time limit, or the end of a file source.
pub fn run(
    pipeline: &mut Pipeline,
    workcell: &WorkcellConfig,
    source: Box<dyn FrameSource>,
    opts: LiveOptions,
    stop: Arc<AtomicBool>,
) -> Result<LiveSummary, LiveError> {
    if let Some(dir) = &opts.overlays {
        std::fs::create_dir_all(dir).map_err(|source| LiveError::Overlays {
            path: dir.clone(),
            source,
        })?;
    }
    let now = lava_msg::clock::now_ns();
    let mut live = Live {
        pipeline,
        workcell,
        source,
        ports: open_ports(&opts.service_prefix)?,
        watch: ArmWatch::new(),
        opts,
        status: VisionStatus::default(),
        pending: None,
        last_sequence: 0,
        newest: None,
        last_frame_ns: now,
        freeze: FreezeWatch::new(now),
        last_status_ns: now,
        last_heartbeat_ns: 0,
        last_vision_status_ns: 0,
        last_reopen_ns: now,
        last_published_ns: 0,
        last_warned: None,
        source_ended: false,
        started_ns: now,
        operator: OperatorState::default(),
        proposal: None,
        proposals: 0,
        meal_started: false,
        last_start: 0,
        meals_started: 0,
        bowls_done: 0,
    };
    let deadline = live
        .opts
        .max_seconds
        .map(|s| now.saturating_add((s.clamp(0.0, 1e6) * 1e9) as u64));
    while !stop.load(Ordering::Relaxed) {
        let now = lava_msg::clock::now_ns();
        if deadline.is_some_and(|d| now > d) {
            break;
        }
        if live.step(now) {
            break;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let s = &live.status;
    Ok(LiveSummary {
        frames: s.frames,
        bad_frames: s.bad_frames,
        decisions: s.decisions,
        errors: s.errors,
        bowl_done: live.bowls_done > 0,
        meals_started: live.meals_started,
    })
}

impl Live<'_> {
    /// One pass; true when the loop is over.
    fn step(&mut self, now: u64) -> bool {
        self.read_requests();
        self.read_statuses(now);
        self.read_frames(now);
        self.heartbeat(now);
        let state = self.next_state(now);
        if state == VisionState::Deciding {
            self.try_decide(now);
        }
        if state == VisionState::BowlDone {
            self.bowls_done += 1;
        }
        let mut over = state == VisionState::BowlDone
            || (self.source_ended && self.pending.is_none() && self.newest.is_none());
        if state == VisionState::BowlDone && self.opts.wait_for_start {
            tracing::info!("bowl done: waiting for the operator to start the next meal");
            self.meal_started = false;
            over = self.source_ended;
        }
        self.set_state(state, now);
        over
    }

    /// With `wait_for_start`: begins a meal when the operator's start is new.
    fn take_start(&mut self) {
        if !self.opts.wait_for_start || self.operator.start_meal <= self.last_start {
            return;
        }
        self.last_start = self.operator.start_meal;
        if !self.meal_started {
            self.meal_started = true;
            self.meals_started += 1;
            self.pipeline.new_bowl();
            tracing::info!(meal = self.meals_started, "the operator started a meal");
        }
    }

    fn read_requests(&mut self) {
        while let Ok(Some(r)) = self.ports.requests.receive() {
            if let Some(px) = self.operator.take(r.payload()) {
                tracing::info!(
                    "the operator chose the piece at pixel ({:.0}, {:.0})",
                    px[0],
                    px[1]
                );
                self.pipeline.set_pick(Some(px));
            }
        }
        if !self.operator.asks() {
            self.proposal = None;
        }
        self.take_start();
    }

    /// Whether a bite waits for approval and needs no fresh look yet (re-decided once a
    /// second, and at once after an approval).
    fn awaiting_approval(&self, now: u64) -> bool {
        self.proposal.is_some_and(|p| {
            self.operator.approved < p.id && now.saturating_sub(p.decided_ns) < 1_000_000_000
        })
    }

    fn read_statuses(&mut self, now: u64) {
        while let Ok(Some(s)) = self.ports.status.receive() {
            let s = *s.payload();
            self.last_sequence = self
                .last_sequence
                .max(s.last_finished)
                .max(s.last_refused)
                .max(s.executing);
            self.watch.push(s);
            self.last_status_ns = now;
        }
    }

    fn read_frames(&mut self, now: u64) {
        match self.source.poll() {
            Ok(Some(frame)) => {
                self.status.frames += 1;
                self.last_frame_ns = now;
                if self.source.live() {
                    self.freeze.observe(frame.rgb(), now);
                }
                self.newest = Some(frame);
            }
            Ok(None) => {}
            Err(SourceError::Ended(what)) => {
                if !self.source_ended {
                    tracing::info!("{what}: no more frames");
                }
                self.source_ended = true;
            }
            Err(e) => self.warn_once(&e.to_string()),
        }
        let lost =
            now.saturating_sub(self.last_frame_ns) > nanos(self.opts.timing.camera_lost_after);
        if lost && !self.source_ended && now.saturating_sub(self.last_reopen_ns) > 1_000_000_000 {
            self.last_reopen_ns = now;
            if let Err(e) = self.source.reopen() {
                self.warn_once(&format!("camera lost, reopening failed: {e}"));
            }
        }
        // A frame too old to be used is dropped.
        if self.newest.as_ref().is_some_and(|f| {
            now.saturating_sub(f.capture_ns()) > nanos(self.opts.timing.max_frame_age)
        }) {
            self.newest = None;
        }
    }

    fn heartbeat(&mut self, now: u64) {
        if now.saturating_sub(self.last_heartbeat_ns) < nanos(self.opts.timing.heartbeat) {
            return;
        }
        self.last_heartbeat_ns = now;
        let h = Header {
            sequence: 0,
            capture_ns: now,
            publish_ns: now,
        };
        let _ = self
            .ports
            .commands
            .send_copy(PrimitiveCommand::heartbeat(h));
    }

    fn next_state(&mut self, now: u64) -> VisionState {
        let t = self.opts.timing;
        let since_status = now.saturating_sub(self.last_status_ns);
        if self.watch.latest().is_none() || since_status > nanos(t.status_lost_after) {
            self.interrupt_pending();
            return if self.watch.latest().is_none()
                && now - self.started_ns < nanos(t.status_lost_after)
            {
                VisionState::Starting
            } else {
                VisionState::ControllerLost
            };
        }
        let phase = self.watch.phase();
        if let ArmPhase::Faulted(code) = phase {
            self.interrupt_pending();
            self.warn_once(&format!(
                "the controller is faulted (fault {code}): not deciding"
            ));
            return VisionState::ControllerFaulted;
        }
        if let Some(p) = self.pending {
            let latest = self.watch.latest().copied().unwrap_or_default();
            if latest.last_finished >= p.sequence {
                self.pending = None;
                self.pipeline.note_done();
                if p.bowl_done {
                    return VisionState::BowlDone;
                }
                if let Some(angle) = p.turn_bowl {
                    self.turn_bowl(angle);
                }
            } else if p.interrupted && matches!(phase, ArmPhase::Waiting { .. }) {
                tracing::warn!(
                    sequence = p.sequence,
                    "the command was cut short by a controller fault; the controller waits at the observation pose again: deciding anew"
                );
                self.pending = None;
            } else if latest.last_refused == p.sequence {
                tracing::warn!(
                    sequence = p.sequence,
                    refusal = latest.refusal,
                    "the controller refused the command"
                );
                self.status.error = VisionError::Refused as u32;
                self.pending = None;
                self.pipeline.note_refused();
            } else {
                return VisionState::WaitingDone;
            }
        }
        if now.saturating_sub(self.last_frame_ns) > nanos(t.camera_lost_after) {
            self.warn_once("camera lost: no frame");
            return VisionState::CameraLost;
        }
        if self.freeze.frozen(now, nanos(t.camera_lost_after)) {
            self.status.error = VisionError::CameraFrozen as u32;
            self.newest = None;
            self.warn_once(&format!(
                "camera frozen: the image has not changed for {:.1} s: not deciding",
                t.camera_lost_after.as_secs_f64()
            ));
            return VisionState::CameraLost;
        }
        if self.opts.wait_for_start && !self.meal_started {
            return VisionState::WaitingForStart;
        }
        match phase {
            ArmPhase::Waiting { .. } | ArmPhase::Done { .. } if self.awaiting_approval(now) => {
                VisionState::AwaitingApproval
            }
            ArmPhase::Waiting { since_ns } | ArmPhase::Done { since_ns }
                if self.ready(since_ns) =>
            {
                VisionState::Deciding
            }
            _ => VisionState::WaitingForArm,
        }
    }

    /// Marks the command that is out as met by a fault.
    fn interrupt_pending(&mut self) {
        if let Some(p) = self.pending.as_mut() {
            p.interrupted = true;
        }
    }

    /// Whether a frame usable for a decision is in hand.
    fn ready(&self, since_ns: u64) -> bool {
        let Some(f) = &self.newest else {
            return false;
        };
        let t = &self.opts.timing;
        let after_settle = f.capture_ns() >= since_ns.saturating_add(nanos(t.settle));
        let after_last = f.capture_ns() > self.last_published_ns;
        after_settle
            && after_last
            && self.watch.still_at(f.capture_ns(), t.still_tolerance) == Some(true)
    }

    fn try_decide(&mut self, now: u64) {
        let Some(frame) = self.newest.take() else {
            return;
        };
        let capture_ns = frame.capture_ns();
        let pose = match frame.camera_pose() {
            Some(p) => Some(p),
            None => self
                .watch
                .joints_at(capture_ns)
                .map(|q| camera_pose(&q, &self.workcell.camera)),
        };
        let Some(pose) = pose else {
            self.status.errors += 1;
            self.status.error = VisionError::NoPose as u32;
            self.warn_once("no joints at the frame's capture time: no camera pose");
            return;
        };
        let intrinsics = frame
            .intrinsics()
            .unwrap_or(self.workcell.camera.intrinsics);
        let view = frame.view(intrinsics, pose);
        self.set_state(VisionState::Deciding, now);
        match self.pipeline.decide(&view) {
            Ok(outcome) => {
                let sequence = self.last_sequence + 1;
                let mut cmd = outcome.command(sequence, capture_ns);
                if self.operator.asks() && !self.approved(&cmd, &view, &outcome, now) {
                    return;
                }
                let published_ns = lava_msg::clock::now_ns();
                cmd.header.publish_ns = published_ns;
                if let Err(e) = self.ports.commands.send_copy(cmd) {
                    self.warn_once(&format!("cannot publish the command: {e:?}"));
                    return;
                }
                self.last_sequence = sequence;
                self.last_published_ns = published_ns;
                if outcome.pick != lava_msg::decision::PICK_NONE {
                    self.pipeline.set_pick(None);
                }
                self.pending = Some(Pending {
                    sequence,
                    bowl_done: cmd.kind == lava_msg::CommandKind::BowlDone as u32,
                    turn_bowl: outcome.decision.turn_bowl,
                    interrupted: false,
                });
                self.status.decisions += 1;
                self.status.last_command = sequence;
                self.status.last_latency_ns = published_ns.saturating_sub(capture_ns);
                self.status.header.capture_ns = capture_ns;
                self.status.error = VisionError::None as u32;
                self.last_warned = None;
                self.picture(&view, &outcome, &cmd, STATUS_PUBLISHED, sequence);
                if let Some(dir) = &self.opts.overlays {
                    let path = dir.join(format!("decision_{sequence:04}.png"));
                    if let Err(e) = self.pipeline.write_overlay(&path, &view, &outcome) {
                        tracing::warn!("{e}");
                    }
                }
                // Last, so that a reader of the decision line finds its overlay on disk.
                log_decision(&cmd, &frame, &outcome, published_ns);
            }
            Err(e) => {
                self.status.errors += 1;
                self.status.error = match e {
                    DecideError::FrameSize { .. } => {
                        self.status.bad_frames += 1;
                        VisionError::BadFrame
                    }
                    DecideError::BadPose(_) => VisionError::NoPose,
                    DecideError::Scene(_) => VisionError::NoBowl,
                    _ => VisionError::Inference,
                } as u32;
                self.warn_once(&format!("no decision on frame {}: {e}", frame.sequence()));
            }
        }
    }

    /// "Ask before each bite": true when `cmd` is the bite the operator approved; otherwise
    /// it becomes (or stays) the proposal on show.
    fn approved(
        &mut self,
        cmd: &PrimitiveCommand,
        view: &crate::pipeline::FrameView,
        outcome: &Outcome,
        now: u64,
    ) -> bool {
        match self.proposal {
            Some(p) if same_bite(&p.command, cmd) && self.operator.approved >= p.id => {
                self.proposal = None;
                true
            }
            Some(p) if same_bite(&p.command, cmd) => {
                self.proposal = Some(Proposal {
                    command: *cmd,
                    decided_ns: now,
                    ..p
                });
                false
            }
            _ => {
                self.proposals += 1;
                let id = self.proposals;
                self.proposal = Some(Proposal {
                    id,
                    command: *cmd,
                    decided_ns: now,
                });
                tracing::info!(
                    proposal = id,
                    kind = cmd.kind,
                    "a bite waits for the operator's approval"
                );
                self.picture(view, outcome, cmd, STATUS_AWAITING_APPROVAL, id);
                false
            }
        }
    }

    /// Publishes the decision drawn over its frame for the panel.
    fn picture(
        &mut self,
        view: &crate::pipeline::FrameView,
        outcome: &Outcome,
        cmd: &PrimitiveCommand,
        status: u32,
        id: u64,
    ) {
        let rgb = match self.pipeline.overlay_rgb(view, outcome) {
            Ok(rgb) => rgb,
            Err(e) => return self.warn_once(&format!("no decision picture: {e}")),
        };
        let meta = DecisionMeta {
            header: lava_msg::Header {
                sequence: id,
                capture_ns: cmd.header.capture_ns,
                publish_ns: 0,
            },
            command_sequence: if status == STATUS_PUBLISHED {
                cmd.header.sequence
            } else {
                0
            },
            status,
            kind: cmd.kind,
            params: cmd.params,
            pick: outcome.pick,
            latency_ns: lava_msg::clock::now_ns().saturating_sub(cmd.header.capture_ns),
        };
        if let Err(e) = publish_decision(&self.ports.decisions, &meta, &rgb) {
            self.warn_once(&format!("decision picture not sent: {e}"));
        }
    }

    /// Has the bowl turned (LAVA-low's intervention): by the simulator's dashboard when one
    /// is configured, else by asking the operator in the log.
    fn turn_bowl(&mut self, angle: f32) {
        let deg = angle.to_degrees();
        match self.opts.turn_bowl_dashboard {
            Some(host) => match dashboard_command(host, &format!("sim rotate bowl {deg:.1}")) {
                Ok(reply) => tracing::info!(%reply, "bowl turned by {deg:.0} degrees"),
                Err(e) => self.warn_once(&format!("cannot turn the bowl via {host}: {e}")),
            },
            None => tracing::warn!("operator: please turn the bowl by {deg:.0} degrees"),
        }
    }

    fn set_state(&mut self, state: VisionState, now: u64) {
        let changed = self.status.state != state as u32;
        if changed {
            tracing::info!(state = state.name(), "vision");
        }
        self.status.state = state as u32;
        if changed || now.saturating_sub(self.last_vision_status_ns) > 200_000_000 {
            self.last_vision_status_ns = now;
            self.status.header.sequence += 1;
            self.status.header.publish_ns = now;
            let _ = self.ports.vision.send_copy(self.status);
        }
    }

    fn warn_once(&mut self, message: &str) {
        if self.last_warned.as_deref() != Some(message) {
            tracing::warn!("{message}");
            self.last_warned = Some(message.to_owned());
        }
    }
}

/// One JSON line per decision on stdout.
fn log_decision(cmd: &PrimitiveCommand, frame: &SourceFrame, o: &Outcome, published_ns: u64) {
    let line = crate::decision_json(cmd, frame.sequence(), o, published_ns);
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{line}");
    let _ = out.flush();
}

/// One command to a dashboard server (port 29999), its reply line.
fn dashboard_command(host: std::net::Ipv4Addr, command: &str) -> std::io::Result<String> {
    use std::io::{BufRead, BufReader};
    let stream = std::net::TcpStream::connect_timeout(
        &std::net::SocketAddr::from((host, 29999)),
        Duration::from_secs(1),
    )?;
    stream.set_read_timeout(Some(Duration::from_secs(2)))?;
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut line = String::new();
    reader.read_line(&mut line)?;
    writeln!(&stream, "{command}")?;
    line.clear();
    reader.read_line(&mut line)?;
    Ok(line.trim_end().to_owned())
}
