//! The real-time wrist camera: a thread that renders the bowl world from the simulated arm's
//! flange at a fixed rate and publishes every image over iceoryx2 as a [`CameraFrame`].
//!
//! Owns [`CameraFeed`], [`FeedStats`] and [`FeedStartError`]. Invariants: the world is locked
//! only to copy a [`Snapshot`] (rasterising runs unlocked, so the physics thread keeps its
//! period); each image is written straight into the loaned shared-memory sample and sent;
//! the capture timestamp is `CLOCK_MONOTONIC` when the snapshot was taken; the frame's ground
//! truth ([`SimTruth`], same sequence and capture time) goes on its own simulator-only
//! service when one is configured; one appearance
//! ([`Randomisation`]) is drawn per feed from its seed and kept, as one real camera and bowl
//! keep theirs; a frame that cannot be rendered in its period delays the next one (frames are
//! never queued).

use crate::camera::frame::Snapshot;
use crate::camera::truth::{count_visible, take_truth};
use crate::camera::{CameraModel, Frame, Randomisation};
use crate::scene::BowlWorld;
use crate::shared_robot::SharedRobot;
use lava_config::CameraConfig;
use lava_msg::frame::{FRAME_BYTES, FRAME_HEIGHT, FRAME_WIDTH};
use lava_msg::ports::{IpcPublisher, PortOpenError};
use lava_msg::{CameraFrame, Header, SimTruth};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use thiserror::Error;

/// Why the feed did not start.
#[derive(Debug, Error)]
pub enum FeedStartError {
    /// The configured image is not the 640 x 480 a frame holds.
    #[error("camera.width x camera.height is {width} x {height}; published frames are {FRAME_WIDTH} x {FRAME_HEIGHT}")]
    Size {
        /// Configured width.
        width: usize,
        /// Configured height.
        height: usize,
    },
    /// The rate is not in (0, 60] Hz.
    #[error("camera rate {0} Hz is outside (0, 60]")]
    Rate(f64),
    /// iceoryx2 refused a port.
    #[error(transparent)]
    Port(#[from] PortOpenError),
    /// The thread could not be started.
    #[error("cannot start the camera thread: {0}")]
    Thread(String),
}

/// Counters of the feed.
#[derive(Debug, Default)]
pub struct FeedStats {
    /// Frames published.
    pub frames: AtomicU64,
    /// Slowest snapshot + render + send, ns.
    pub max_frame_ns: AtomicU64,
    /// Periods that ended before their frame was out.
    pub late: AtomicU64,
    /// Frames that could not be loaned or sent.
    pub send_errors: AtomicU64,
}

/// The running camera thread.
#[derive(Debug)]
pub struct CameraFeed {
    /// Counters.
    pub stats: Arc<FeedStats>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

/// What the camera thread needs.
#[derive(Debug, Clone)]
pub struct FeedSettings {
    /// Camera intrinsics, hand-eye and randomisation ranges.
    pub camera: CameraConfig,
    /// The iceoryx2 service name.
    pub service: String,
    /// The simulator-only service of each frame's ground truth (`None`: not published).
    pub truth_service: Option<String>,
    /// Frames per second.
    pub rate_hz: f64,
    /// Appearance seed.
    pub seed: u64,
}

impl CameraFeed {
    /// Starts publishing frames of `world` seen from `server`'s arm; returns once the
    /// publisher exists (or failed).
    pub fn spawn(
        server: Arc<Mutex<SharedRobot>>,
        world: Arc<Mutex<BowlWorld>>,
        settings: FeedSettings,
    ) -> Result<CameraFeed, FeedStartError> {
        let (w, h) = (settings.camera.width, settings.camera.height);
        if w != FRAME_WIDTH || h != FRAME_HEIGHT {
            return Err(FeedStartError::Size {
                width: w,
                height: h,
            });
        }
        if !(settings.rate_hz > 0.0 && settings.rate_hz <= 60.0) {
            return Err(FeedStartError::Rate(settings.rate_hz));
        }
        let stats = Arc::new(FeedStats::default());
        let stop = Arc::new(AtomicBool::new(false));
        let (ready_tx, ready_rx) = mpsc::channel();
        let (s, st) = (stats.clone(), stop.clone());
        // iceoryx2's ipc ports stay on the thread that made them: make them there.
        let thread = std::thread::Builder::new()
            .name("lava-sim-camera".to_owned())
            .spawn(move || {
                let ports = lava_msg::ports::node().and_then(|node| {
                    let publisher = lava_msg::ports::frame_publisher(&node, &settings.service)?;
                    let truth = match &settings.truth_service {
                        Some(name) => Some(lava_msg::ports::publisher::<SimTruth>(&node, name)?),
                        None => None,
                    };
                    Ok((
                        node,
                        Publishers {
                            frames: publisher,
                            truth,
                        },
                    ))
                });
                match ports {
                    Ok((_node, publishers)) => {
                        let _ = ready_tx.send(Ok(()));
                        run(&server, &world, &publishers, &settings, &s, &st);
                    }
                    Err(e) => {
                        let _ = ready_tx.send(Err(e));
                    }
                }
            })
            .map_err(|e| FeedStartError::Thread(e.to_string()))?;
        match ready_rx.recv() {
            Ok(Ok(())) => Ok(CameraFeed {
                stats,
                stop,
                thread: Some(thread),
            }),
            Ok(Err(e)) => Err(e.into()),
            Err(_) => Err(FeedStartError::Thread("the camera thread ended".to_owned())),
        }
    }

    /// Stops the thread.
    pub fn stop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl Drop for CameraFeed {
    fn drop(&mut self) {
        self.stop();
    }
}

/// The feed's ports.
struct Publishers {
    frames: IpcPublisher<CameraFrame>,
    truth: Option<IpcPublisher<SimTruth>>,
}

fn run(
    server: &Mutex<SharedRobot>,
    world: &Mutex<BowlWorld>,
    publishers: &Publishers,
    settings: &FeedSettings,
    stats: &FeedStats,
    stop: &AtomicBool,
) {
    let model = CameraModel::new(&settings.camera);
    let look = Randomisation::draw(&settings.camera, settings.seed);
    let period = Duration::from_secs_f64(1.0 / settings.rate_hz);
    let mut next = Instant::now();
    let mut sequence = 0u64;
    while !stop.load(Ordering::Relaxed) {
        let now = Instant::now();
        if next > now {
            std::thread::sleep(next - now);
        }
        let started = Instant::now();
        let Ok(q) = server.lock().map(|s| s.robot.arm().q()) else {
            return;
        };
        let flange = lava_kinematics::forward(&q);
        let capture_ns = lava_msg::clock::now_ns();
        sequence += 1;
        let (snapshot, mut truth) = match world.lock() {
            Ok(w) => (
                Snapshot::take(&w, &model, &flange, &look),
                take_truth(&w, sequence, capture_ns),
            ),
            Err(_) => return,
        };
        // A real sensor's noise differs frame to frame (vision takes an image that stopped
        // changing for a frozen camera): a new noise draw per frame, never none at all.
        let mut noise = look.clone();
        noise.noise_seed = look.noise_seed.wrapping_add(sequence);
        noise.noise_sigma = look.noise_sigma.max(1.0);
        let frame = snapshot.render(&model, &noise);
        if publish_frame(&publishers.frames, &frame, &model, sequence, capture_ns).is_err() {
            stats.send_errors.fetch_add(1, Ordering::Relaxed);
        } else {
            stats.frames.fetch_add(1, Ordering::Relaxed);
        }
        if let Some(p) = &publishers.truth {
            count_visible(&mut truth, &frame);
            truth.header.publish_ns = lava_msg::clock::now_ns();
            if p.send_copy(truth).is_err() {
                stats.send_errors.fetch_add(1, Ordering::Relaxed);
            }
        }
        let took = started.elapsed();
        stats
            .max_frame_ns
            .fetch_max(took.as_nanos() as u64, Ordering::Relaxed);
        next += period;
        let now = Instant::now();
        if next < now {
            stats.late.fetch_add(1, Ordering::Relaxed);
            next = now;
        }
    }
}

/// Why a frame could not be published.
#[derive(Debug, thiserror::Error)]
pub enum FramePublishError {
    /// The image is not 640x480 RGB.
    #[error("frame has {len} bytes, expected {FRAME_BYTES}")]
    WrongSize {
        /// Its length.
        len: usize,
    },
    /// No shared-memory sample could be loaned.
    #[error("loan: {0}")]
    Loan(String),
    /// The sample could not be sent.
    #[error("send: {0}")]
    Send(String),
}

/// Writes `frame` into a loaned sample and sends it (also used by `lava-vision`'s decision
/// benchmark to feed real shared-memory frames).
pub fn publish_frame(
    publisher: &IpcPublisher<CameraFrame>,
    frame: &Frame,
    model: &CameraModel,
    sequence: u64,
    capture_ns: u64,
) -> Result<(), FramePublishError> {
    if frame.rgb.len() != FRAME_BYTES {
        return Err(FramePublishError::WrongSize {
            len: frame.rgb.len(),
        });
    }
    let mut sample = publisher
        .loan_uninit()
        .map_err(|e| FramePublishError::Loan(format!("{e:?}")))?;
    let payload = sample.payload_mut().as_mut_ptr();
    let pose = frame.truth.camera_pose.to_homogeneous();
    let mut camera_pose = [0.0; 16];
    for (i, v) in camera_pose.iter_mut().enumerate() {
        *v = pose[(i / 4, i % 4)];
    }
    // SAFETY: `payload` points to the loaned, properly aligned, uninitialised CameraFrame in
    // shared memory, which this thread owns exclusively until `assume_init`. Every field is
    // written through `addr_of_mut!` (no reference to uninitialised memory is made), the image
    // with one copy of exactly FRAME_BYTES bytes (checked above), so the sample is fully
    // initialised when `assume_init` runs.
    let sample = unsafe {
        std::ptr::addr_of_mut!((*payload).header).write(Header {
            sequence,
            capture_ns,
            publish_ns: 0,
        });
        std::ptr::addr_of_mut!((*payload).width).write(FRAME_WIDTH as u32);
        std::ptr::addr_of_mut!((*payload).height).write(FRAME_HEIGHT as u32);
        std::ptr::addr_of_mut!((*payload).intrinsics).write(model.k);
        std::ptr::addr_of_mut!((*payload).camera_pose).write(camera_pose);
        std::ptr::copy_nonoverlapping(
            frame.rgb.as_ptr(),
            std::ptr::addr_of_mut!((*payload).rgb).cast::<u8>(),
            FRAME_BYTES,
        );
        std::ptr::addr_of_mut!((*payload).header.publish_ns).write(lava_msg::clock::now_ns());
        sample.assume_init()
    };
    sample
        .send()
        .map(|_| ())
        .map_err(|e| FramePublishError::Send(format!("{e:?}")))
}
