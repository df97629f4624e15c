//! Helpers for the vision system tests: a real `lava-vision run` process whose JSON decision
//! lines are collected as they come, and a subscriber to the simulator's ground truth.

use crate::binary;
use lava_msg::ports::{self, IpcNode, IpcSubscriber};
use lava_msg::SimTruth;
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// A running `lava-vision run`, killed on drop.
#[derive(Debug)]
pub struct VisionProcess {
    child: Child,
    lines: Arc<Mutex<Vec<String>>>,
    /// Its stderr log.
    pub log: PathBuf,
}

impl VisionProcess {
    /// Starts `lava-vision run` with `args` (after `run`), logging stderr into `dir`.
    pub fn start(dir: &Path, args: &[&str]) -> VisionProcess {
        let log = dir.join("vision.log");
        let file = std::fs::File::create(&log).expect("vision log");
        let mut child = Command::new(binary("lava-vision"))
            .arg("run")
            .args(args)
            .stdout(Stdio::piped())
            .stderr(file)
            .spawn()
            .expect("spawn lava-vision");
        let stdout = child.stdout.take().expect("stdout");
        let lines = Arc::new(Mutex::new(Vec::new()));
        let sink = lines.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if let Ok(mut l) = sink.lock() {
                    l.push(line);
                }
            }
        });
        VisionProcess { child, lines, log }
    }

    /// The decisions so far, parsed.
    pub fn decisions(&self) -> Vec<serde_json::Value> {
        self.lines
            .lock()
            .map(|l| {
                l.iter()
                    .filter_map(|s| serde_json::from_str(s).ok())
                    .collect()
            })
            .unwrap_or_default()
    }

    /// Its process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// True while the process runs.
    pub fn running(&mut self) -> bool {
        matches!(self.child.try_wait(), Ok(None))
    }

    /// Waits up to `timeout` for it to exit; its exit status if it did.
    pub fn wait(&mut self, timeout: Duration) -> Option<std::process::ExitStatus> {
        let deadline = Instant::now() + timeout;
        while Instant::now() < deadline {
            if let Ok(Some(status)) = self.child.try_wait() {
                return Some(status);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        None
    }

    /// Sends `signal` (SIGINT, SIGTERM, SIGKILL).
    pub fn signal(&mut self, signal: i32) {
        // SAFETY: kill(2) with the id of our own child process.
        unsafe { libc::kill(self.child.id() as i32, signal) };
    }

    /// The stderr log so far.
    pub fn log_text(&self) -> String {
        std::fs::read_to_string(&self.log).unwrap_or_default()
    }
}

impl Drop for VisionProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The simulator's ground truth, by frame capture time.
pub struct TruthWatch {
    _node: IpcNode,
    sub: IpcSubscriber<SimTruth>,
    /// Every truth message received, by capture time.
    pub by_capture: BTreeMap<u64, SimTruth>,
}

impl std::fmt::Debug for TruthWatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "TruthWatch({} messages)", self.by_capture.len())
    }
}

impl TruthWatch {
    /// Subscribes to `service`.
    pub fn new(service: &str) -> TruthWatch {
        let node = ports::node().expect("node");
        let sub = ports::subscriber::<SimTruth>(&node, service).expect("truth subscriber");
        TruthWatch {
            _node: node,
            sub,
            by_capture: BTreeMap::new(),
        }
    }

    /// Drains the subscriber.
    pub fn poll(&mut self) {
        while let Ok(Some(t)) = self.sub.receive() {
            let t = *t.payload();
            self.by_capture.insert(t.header.capture_ns, t);
        }
    }
}

/// Vision's status messages.
pub struct VisionWatch {
    _node: IpcNode,
    sub: IpcSubscriber<lava_msg::VisionStatus>,
    /// The newest.
    pub last: Option<lava_msg::VisionStatus>,
    /// Every distinct state seen, in order.
    pub states: Vec<u32>,
}

impl std::fmt::Debug for VisionWatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VisionWatch")
            .field("last", &self.last)
            .field("states", &self.states)
            .finish()
    }
}

impl VisionWatch {
    /// Subscribes to vision's status under `prefix`.
    pub fn new(prefix: &str) -> VisionWatch {
        let node = ports::node().expect("node");
        let name = lava_msg::service::scoped(prefix, lava_msg::service::VISION_STATUS);
        let sub = ports::subscriber(&node, &name).expect("vision status subscriber");
        VisionWatch {
            _node: node,
            sub,
            last: None,
            states: Vec::new(),
        }
    }

    /// Polls until `f` holds for the newest status or `timeout` passes.
    pub fn until(
        &mut self,
        timeout: Duration,
        mut f: impl FnMut(&lava_msg::VisionStatus) -> bool,
    ) -> bool {
        let deadline = Instant::now() + timeout;
        loop {
            while let Ok(Some(s)) = self.sub.receive() {
                let s = *s.payload();
                if self.states.last() != Some(&s.state) {
                    self.states.push(s.state);
                }
                self.last = Some(s);
            }
            if self.last.as_ref().is_some_and(&mut f) {
                return true;
            }
            if Instant::now() > deadline {
                return false;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }
}
