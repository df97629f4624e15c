//! [`TelemetryDrain`]: the (non-real-time) thread that empties the tick ring.
//!
//! It writes one CSV row per tick to the telemetry file (if any), publishes every tick's
//! [`TickTelemetry`] and, every `status_every_ticks` ticks or when it changes, the
//! [`ControllerStatus`] over iceoryx2. Its publishers are created before it reports ready,
//! and the control loop starts only after that.

use crate::rt::ring::{RingConsumer, RING_TICKS};
use crate::rt::tick::TickRecord;
use crate::telemetry::rotating::RotatingCsv;
use lava_msg::ports::{self, PortOpenError};
use lava_msg::{ControllerStatus, TickTelemetry};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;
use thiserror::Error;

/// Why the drain could not start.
#[derive(Debug, Error)]
pub enum TelemetryDrainError {
    /// The telemetry file could not be created or written.
    #[error("telemetry file {path}: {source}")]
    File {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A publisher could not be created.
    #[error(transparent)]
    Port(#[from] PortOpenError),
    /// The thread could not be spawned or died before it was ready.
    #[error("telemetry thread: {0}")]
    Thread(String),
}

/// What the drain saw.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DrainSummary {
    /// Rows written.
    pub rows: u64,
    /// Status messages published.
    pub statuses: u64,
    /// The last status.
    pub last_status: ControllerStatus,
    /// Times the telemetry file rotated.
    pub rotations: u64,
    /// A write failed (the disk full): rows after it were not written.
    pub write_failed: bool,
}

/// Settings of the drain.
#[derive(Debug, Clone)]
pub struct TelemetryDrain {
    /// CSV file to write (none: publish only).
    pub file: Option<PathBuf>,
    /// Rotate the file at this size (see [`RotatingCsv`]).
    pub file_max_bytes: u64,
    /// Status service name.
    pub status_service: String,
    /// Telemetry service name.
    pub telemetry_service: String,
    /// Publish the status every this many ticks (and on every change).
    pub status_every_ticks: u32,
}

fn same(a: &ControllerStatus, b: &ControllerStatus) -> bool {
    let strip = |s: &ControllerStatus| ControllerStatus {
        header: Default::default(),
        overruns: 0,
        actual_q: [0.0; 6],
        ..*s
    };
    strip(a) == strip(b)
}

impl TelemetryDrain {
    /// Starts the thread; returns once its publishers exist. It runs until `stop` is set and
    /// the ring is empty.
    pub fn spawn(
        self,
        mut ring: RingConsumer<TickRecord, RING_TICKS>,
        stop: Arc<AtomicBool>,
    ) -> Result<JoinHandle<DrainSummary>, TelemetryDrainError> {
        let (ready_tx, ready_rx) = mpsc::channel::<Result<(), TelemetryDrainError>>();
        let handle = std::thread::Builder::new()
            .name("lava-telemetry".to_owned())
            .spawn(move || self.body(&mut ring, &stop, &ready_tx))
            .map_err(|e| TelemetryDrainError::Thread(e.to_string()))?;
        match ready_rx.recv() {
            Ok(Ok(())) => Ok(handle),
            Ok(Err(e)) => Err(e),
            Err(_) => Err(TelemetryDrainError::Thread(
                "exited before it was ready".to_owned(),
            )),
        }
    }

    fn body(
        self,
        ring: &mut RingConsumer<TickRecord, RING_TICKS>,
        stop: &AtomicBool,
        ready: &mpsc::Sender<Result<(), TelemetryDrainError>>,
    ) -> DrainSummary {
        let mut summary = DrainSummary::default();
        let opened = (|| {
            let node = ports::node()?;
            let status = ports::publisher::<ControllerStatus>(&node, &self.status_service)?;
            let telemetry = ports::publisher::<TickTelemetry>(&node, &self.telemetry_service)?;
            let file = match &self.file {
                Some(path) => Some(RotatingCsv::create(path, self.file_max_bytes).map_err(
                    |source| TelemetryDrainError::File {
                        path: path.clone(),
                        source,
                    },
                )?),
                None => None,
            };
            Ok::<_, TelemetryDrainError>((node, status, telemetry, file))
        })();
        let (_node, status_pub, telemetry_pub, mut file) = match opened {
            Ok(parts) => {
                let _ = ready.send(Ok(()));
                parts
            }
            Err(e) => {
                let _ = ready.send(Err(e));
                return summary;
            }
        };
        let every = u64::from(self.status_every_ticks.max(1));
        let mut published: Option<ControllerStatus> = None;
        loop {
            let mut any = false;
            while let Some(rec) = ring.pop() {
                any = true;
                if let Some(w) = file.as_mut() {
                    if let Err(e) = w.write_row(&rec.telemetry) {
                        tracing::warn!("telemetry file write failed ({e}); no more rows");
                        summary.write_failed = true;
                        file = None;
                    }
                }
                summary.rows += 1;
                let _ = telemetry_pub.send_copy(rec.telemetry);
                let changed = published.is_none_or(|p| !same(&p, &rec.status));
                if changed || rec.status.header.sequence.is_multiple_of(every) {
                    if status_pub.send_copy(rec.status).is_ok() {
                        summary.statuses += 1;
                    }
                    published = Some(rec.status);
                }
                summary.last_status = rec.status;
            }
            if !any {
                if stop.load(Ordering::Relaxed) {
                    break;
                }
                std::thread::sleep(Duration::from_millis(2));
            }
        }
        if let Some(mut w) = file {
            let _ = w.flush();
            summary.rotations = w.rotations();
        }
        summary
    }
}
