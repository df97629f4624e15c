//! Security of the box: `lava-controller run` and `lava-vision run`, running against the
//! simulator mid-meal, open no listening socket (TCP or UDP, v4 or v6). The test reads each
//! process's sockets the way `ss -lp` does: the socket inodes under `/proc/PID/fd` against the
//! listening entries of `/proc/net/{tcp,tcp6,udp,udp6}`.

#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use lava_system_tests::controller::{scratch, ControllerProcess};
use lava_system_tests::vision::VisionProcess;
use lava_system_tests::SimProcess;
use std::collections::HashSet;
use std::net::Ipv4Addr;
use std::time::Duration;

/// The socket inodes a process holds.
fn socket_inodes(pid: u32) -> HashSet<u64> {
    let mut out = HashSet::new();
    for e in std::fs::read_dir(format!("/proc/{pid}/fd"))
        .unwrap()
        .flatten()
    {
        if let Ok(target) = std::fs::read_link(e.path()) {
            let t = target.to_string_lossy();
            if let Some(n) = t.strip_prefix("socket:[").and_then(|r| r.strip_suffix(']')) {
                out.insert(n.parse().unwrap());
            }
        }
    }
    out
}

/// Inodes of listening TCP sockets and bound, unconnected UDP sockets on the box.
fn listening_inodes() -> HashSet<u64> {
    let mut out = HashSet::new();
    for (file, listen_state) in [
        ("/proc/net/tcp", "0A"),
        ("/proc/net/tcp6", "0A"),
        ("/proc/net/udp", "07"),
        ("/proc/net/udp6", "07"),
    ] {
        let Ok(text) = std::fs::read_to_string(file) else {
            continue;
        };
        for line in text.lines().skip(1) {
            let cols: Vec<&str> = line.split_whitespace().collect();
            if cols.len() > 9 && cols[3] == listen_state {
                out.insert(cols[9].parse().unwrap_or(0));
            }
        }
    }
    out
}

#[test]
fn controller_and_vision_open_no_listening_socket() {
    let prefix = format!("lava-test-{}-sockets", std::process::id());
    let dir = scratch(&prefix);
    let camera = format!("{prefix}/camera");
    let host = Ipv4Addr::new(127, 0, 0, 171);
    let sim = SimProcess::start_with_world(
        host,
        &[
            "--setup",
            "tofu-3",
            "--camera-service",
            &camera,
            "--truth-service",
            "",
        ],
    );
    let controller = ControllerProcess::start(host, &prefix, "");
    let vision = VisionProcess::start(
        &dir,
        &[
            "--camera-service",
            &camera,
            "--service-prefix",
            &prefix,
            "--seconds",
            "60",
        ],
    );
    // Mid-meal: the link is up and vision has decided at least once.
    assert!(lava_system_tests::eventually(
        Duration::from_secs(60),
        || { !vision.decisions().is_empty() }
    ));
    let listening = listening_inodes();
    assert!(
        !listening.is_empty(),
        "the simulator's own listeners must show"
    );
    for (name, pid) in [
        ("lava-controller", controller.pid()),
        ("lava-vision", vision.pid()),
    ] {
        let held = socket_inodes(pid);
        assert!(
            !held.is_empty() || name == "lava-vision",
            "{name} holds no socket at all?"
        );
        let open: Vec<&u64> = held.intersection(&listening).collect();
        assert!(open.is_empty(), "{name} listens on sockets {open:?}");
    }
    // The simulator (the robot's stand-in) is the one that listens.
    let sim_pid_listens = socket_inodes(sim.pid()).intersection(&listening).count();
    assert!(
        sim_pid_listens >= 4,
        "lava-sim listens on {sim_pid_listens} sockets"
    );
}
