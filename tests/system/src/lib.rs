//! Helpers for the system tests: start real `lava-sim` processes on their own loopback
//! addresses, and talk to their dashboards.
//!
//! Each test picks its own address (127.0.0.N), since the simulator's ports are the real
//! controller's fixed ones; several simulators then run side by side.

pub mod browser;
pub mod controller;
pub mod faults;
pub mod panel;
pub mod rig;
pub mod vision;

use std::io::{BufRead, BufReader, Write};
use std::net::{Ipv4Addr, TcpStream};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Path of a workspace binary: `$LAVA_<NAME>_BIN`, else next to the running test executable's
/// profile directory (`target/<profile>/<name>`).
pub fn binary(name: &str) -> PathBuf {
    let var = format!(
        "LAVA_{}_BIN",
        name.trim_start_matches("lava-").to_uppercase()
    );
    if let Ok(p) = std::env::var(&var) {
        return PathBuf::from(p);
    }
    let exe = std::env::current_exe().unwrap_or_default();
    // target/<profile>/deps/<test> -> target/<profile>/<name>
    let profile_dir = exe
        .parent()
        .and_then(|d| d.parent())
        .map(PathBuf::from)
        .unwrap_or_default();
    let path = profile_dir.join(name);
    assert!(
        path.exists(),
        "{} not found: build it first (cargo build --workspace --bins) or set {var}",
        path.display()
    );
    path
}

/// A running simulator process, killed on drop.
#[derive(Debug)]
pub struct SimProcess {
    child: Child,
    /// Its address.
    pub host: Ipv4Addr,
}

impl SimProcess {
    /// Starts `lava-sim serve --bind host --no-world` (the arm only, with extra arguments) and
    /// waits until it is ready.
    pub fn start(host: Ipv4Addr, extra: &[&str]) -> SimProcess {
        let mut args = vec!["--no-world"];
        args.extend_from_slice(extra);
        SimProcess::spawn(host, &args)
    }

    /// Starts `lava-sim serve --bind host` with its bowl world and camera (extra arguments:
    /// `--world FILE`, `--camera-service NAME`, ...) and waits until it is ready.
    pub fn start_with_world(host: Ipv4Addr, extra: &[&str]) -> SimProcess {
        SimProcess::spawn(host, extra)
    }

    fn spawn(host: Ipv4Addr, extra: &[&str]) -> SimProcess {
        let mut child = Command::new(binary("lava-sim"))
            .args(["serve", "--bind", &host.to_string()])
            .args(extra)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn lava-sim");
        let stdout = child.stdout.take().expect("stdout");
        let mut line = String::new();
        BufReader::new(stdout)
            .read_line(&mut line)
            .expect("read lava-sim stdout");
        assert!(
            line.contains("lava-sim ready"),
            "lava-sim did not start: {line:?}"
        );
        SimProcess { child, host }
    }

    /// Its process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Kills the process now (a crashed controller, a pulled cable).
    pub fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Sends one dashboard command and returns the reply.
    pub fn dashboard(&self, command: &str) -> String {
        let stream = TcpStream::connect((self.host, 29999)).expect("dashboard connect");
        stream.set_read_timeout(Some(Duration::from_secs(2))).ok();
        let mut reader = BufReader::new(stream.try_clone().expect("clone"));
        let mut line = String::new();
        reader.read_line(&mut line).expect("greeting");
        writeln!(&stream, "{command}").expect("send");
        line.clear();
        reader.read_line(&mut line).expect("reply");
        line.trim_end().to_owned()
    }

    /// One counter of `sim stats`.
    pub fn stat(&self, key: &str) -> u64 {
        let stats = self.dashboard("sim stats");
        stats
            .split_whitespace()
            .find_map(|kv| kv.strip_prefix(key).and_then(|r| r.strip_prefix('=')))
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("no {key} in {stats:?}"))
    }

    /// The servo-target count once it has not changed for 200 ms (waiting at most 3 s).
    /// A stop seen in the controller's status can come from the very tick that sent the last
    /// target, still on its way to the simulator: it is counted here, before a test checks
    /// that nothing follows. A stream that goes on never settles and fails that check.
    pub fn settled_targets(&self) -> u64 {
        let deadline = Instant::now() + Duration::from_secs(3);
        let mut last = self.stat("targets");
        let mut since = Instant::now();
        while Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(20));
            let now = self.stat("targets");
            if now != last {
                last = now;
                since = Instant::now();
            } else if since.elapsed() >= Duration::from_millis(200) {
                break;
            }
        }
        last
    }
}

impl Drop for SimProcess {
    fn drop(&mut self) {
        self.kill();
    }
}

/// Polls `f` until it returns true or `timeout` passes.
pub fn eventually(timeout: Duration, mut f: impl FnMut() -> bool) -> bool {
    let deadline = Instant::now() + timeout;
    while Instant::now() < deadline {
        if f() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    false
}
