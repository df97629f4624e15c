//! Helpers for the controller system tests: a real `lava-controller run` process, a real
//! `lava-cmd-pub` command publisher process, and iceoryx2 subscribers to the controller's
//! status and telemetry in the test process.

use crate::binary;
use lava_msg::ports::{self, IpcNode, IpcSubscriber};
use lava_msg::{service, ControllerStatus, TickTelemetry};
use std::io::{BufRead, BufReader, Write};
use std::net::Ipv4Addr;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// A scratch folder under the target directory.
pub fn scratch(name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap_or_default();
    let dir = exe
        .parent()
        .and_then(|d| d.parent())
        .map(|d| d.join("lava-system-scratch").join(name))
        .unwrap_or_else(|| std::env::temp_dir().join(name));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

/// A trajectory library made by the real CLI (`gen-demos`, `fit-bc`), once per test binary.
pub fn library() -> PathBuf {
    static LIB: OnceLock<PathBuf> = OnceLock::new();
    LIB.get_or_init(|| {
        let dir = scratch(&format!("library-{}", std::process::id()));
        let demos = dir.join("demos");
        let lib = dir.join("library.json");
        let run = |args: &[&str]| {
            let out = Command::new(binary("lava-controller"))
                .args(args)
                .output()
                .expect("run lava-controller");
            assert!(
                out.status.success(),
                "{args:?}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        };
        let d = demos.to_string_lossy().into_owned();
        run(&["gen-demos", "--out", &d, "--seed", "7", "--per-family", "6"]);
        let manifest = demos.join("manifest.toml").to_string_lossy().into_owned();
        run(&[
            "fit-bc",
            "--manifest",
            &manifest,
            "--out",
            &lib.to_string_lossy(),
        ]);
        lib
    })
    .clone()
}

/// The controller configuration the tests use: the simulator at `host`, a noisy-machine
/// staleness bound and watchdog, a modest real-time priority unless `extra` has its own
/// `[rt]` section.
pub fn write_config(dir: &Path, host: Ipv4Addr, extra: &str) -> PathBuf {
    let path = dir.join("controller.toml");
    let rt = if extra.contains("[rt]") {
        ""
    } else {
        "[rt]\npriority = 20\nlock_memory = false\n"
    };
    let text = format!(
        "[robot]\nhost = \"{host}\"\nstale_after_s = 0.25\n\n[servo]\nwatchdog_periods = 100\n\n{rt}\n{extra}"
    );
    std::fs::write(&path, text).expect("write config");
    path
}

/// A running `lava-controller run`, killed on drop.
#[derive(Debug)]
pub struct ControllerProcess {
    child: Child,
    /// Its log (stderr and stdout).
    pub log: PathBuf,
    /// Its telemetry CSV.
    pub telemetry: PathBuf,
}

impl ControllerProcess {
    /// Starts the controller against the simulator at `host`, services under `prefix`.
    pub fn start(host: Ipv4Addr, prefix: &str, extra_config: &str) -> ControllerProcess {
        let telemetry = scratch(prefix).join("telemetry.csv");
        ControllerProcess::start_with_telemetry(host, prefix, extra_config, &telemetry)
    }

    /// [`ControllerProcess::start`] with the telemetry CSV at `telemetry` (`/dev/full`: a
    /// full disk).
    pub fn start_with_telemetry(
        host: Ipv4Addr,
        prefix: &str,
        extra_config: &str,
        telemetry: &Path,
    ) -> ControllerProcess {
        let dir = scratch(prefix);
        let config = write_config(&dir, host, extra_config);
        let log = dir.join("controller.log");
        let telemetry = telemetry.to_owned();
        let file = std::fs::File::create(&log).expect("log");
        let child = Command::new(binary("lava-controller"))
            .arg("run")
            .arg("--config")
            .arg(&config)
            .arg("--library")
            .arg(library())
            .arg("--telemetry")
            .arg(&telemetry)
            .args(["--service-prefix", prefix])
            .stdout(file.try_clone().expect("log"))
            .stderr(file)
            .spawn()
            .expect("spawn lava-controller");
        ControllerProcess {
            child,
            log,
            telemetry,
        }
    }

    /// The log so far.
    pub fn log_text(&self) -> String {
        std::fs::read_to_string(&self.log).unwrap_or_default()
    }

    /// Its process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// True while the process runs.
    pub fn running(&mut self) -> bool {
        matches!(self.child.try_wait(), Ok(None))
    }

    /// Asks it to stop (SIGINT) and waits up to `timeout`; true if it exited successfully.
    pub fn interrupt(&mut self, timeout: Duration) -> bool {
        self.signal_and_wait(libc::SIGINT, timeout)
    }

    /// Sends `signal` and waits up to `timeout`; true if it exited successfully.
    pub fn signal_and_wait(&mut self, signal: i32, timeout: Duration) -> bool {
        // SAFETY: kill(2) with the id of our own child process.
        unsafe { libc::kill(self.child.id() as i32, signal) };
        let deadline = Instant::now() + timeout;
        while Instant::now() < deadline {
            if let Ok(Some(status)) = self.child.try_wait() {
                return status.success();
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    }

    /// Kills it at once (SIGKILL: a crash, the power cable) and reaps it.
    pub fn crash(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for ControllerProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A running `lava-cmd-pub`, killed on drop.
#[derive(Debug)]
pub struct PublisherProcess {
    child: Child,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
}

impl PublisherProcess {
    /// Starts the publisher for services under `prefix`; waits until it is ready.
    pub fn start(prefix: &str) -> PublisherProcess {
        let mut child = Command::new(binary("lava-cmd-pub"))
            .args(["--prefix", prefix])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("spawn lava-cmd-pub");
        let stdin = child.stdin.take();
        let mut stdout = BufReader::new(child.stdout.take().expect("stdout"));
        let mut line = String::new();
        stdout.read_line(&mut line).expect("publisher stdout");
        assert_eq!(line.trim(), "ready", "publisher did not start");
        PublisherProcess {
            child,
            stdin,
            stdout,
        }
    }

    /// Publishes `KIND P0 P1 P2`; returns the command's sequence number.
    pub fn send(&mut self, kind: u32, params: [f64; 3]) -> u64 {
        let stdin = self.stdin.as_mut().expect("publisher stdin");
        writeln!(stdin, "{kind} {} {} {}", params[0], params[1], params[2]).expect("write");
        stdin.flush().expect("flush");
        let mut line = String::new();
        self.stdout.read_line(&mut line).expect("publisher reply");
        line.trim()
            .strip_prefix("sent ")
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("publisher said {line:?}"))
    }

    /// SIGKILL, as a crashed vision process.
    pub fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for PublisherProcess {
    fn drop(&mut self) {
        self.kill();
    }
}

/// Subscribers to the controller's status and telemetry under `prefix`.
pub struct Watch {
    _node: IpcNode,
    status: IpcSubscriber<ControllerStatus>,
    telemetry: IpcSubscriber<TickTelemetry>,
    /// The newest status.
    pub last: Option<ControllerStatus>,
    /// Every distinct state seen, in order.
    pub states: Vec<u32>,
    /// Every status received.
    pub history: Vec<ControllerStatus>,
    /// Every telemetry record received.
    pub ticks: Vec<TickTelemetry>,
}

impl std::fmt::Debug for Watch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Watch")
            .field("last", &self.last)
            .field("states", &self.states)
            .finish()
    }
}

impl Watch {
    /// Subscribes (creating the services if the controller has not yet).
    pub fn new(prefix: &str) -> Watch {
        let node = ports::node().expect("node");
        let status = ports::subscriber(&node, &service::scoped(prefix, service::CONTROLLER_STATUS))
            .expect("status subscriber");
        let telemetry = ports::subscriber(&node, &service::scoped(prefix, service::TICK_TELEMETRY))
            .expect("telemetry subscriber");
        Watch {
            _node: node,
            status,
            telemetry,
            last: None,
            states: Vec::new(),
            history: Vec::new(),
            ticks: Vec::new(),
        }
    }

    /// Drains both subscribers.
    pub fn poll(&mut self) {
        while let Ok(Some(s)) = self.status.receive() {
            let s = *s.payload();
            if self.states.last() != Some(&s.state) {
                self.states.push(s.state);
            }
            self.history.push(s);
            self.last = Some(s);
        }
        while let Ok(Some(t)) = self.telemetry.receive() {
            self.ticks.push(*t.payload());
        }
    }

    /// Polls until `f` holds for the newest status or `timeout` passes.
    pub fn until(
        &mut self,
        timeout: Duration,
        mut f: impl FnMut(&ControllerStatus) -> bool,
    ) -> bool {
        let deadline = Instant::now() + timeout;
        loop {
            self.poll();
            if self.last.as_ref().is_some_and(&mut f) {
                return true;
            }
            if Instant::now() > deadline {
                return false;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }
}
