//! `lava-cmd-pub`: a test publisher of primitive commands over iceoryx2, standing in for
//! `lava-vision` in system tests.
//!
//! Usage: `lava-cmd-pub --prefix PREFIX`. It publishes a heartbeat every 50 ms, and for each
//! line on standard input `KIND P0 P1 P2` (kind numbers of `lava_msg::CommandKind`; `NaN`
//! parses) one command with the next sequence number, captured now; it then prints
//! `sent SEQ`. It prints `ready` once its publisher exists. Kill it to simulate a vision crash.

use lava_msg::{ports, service, Header, PrimitiveCommand};
use std::io::{BufRead, Write};
use std::sync::mpsc;
use std::time::{Duration, Instant};

fn now_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; CLOCK_MONOTONIC always exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

fn parse(line: &str) -> Option<(u32, [f64; 3])> {
    let mut it = line.split_whitespace();
    let kind = it.next()?.parse().ok()?;
    let mut p = [0.0; 3];
    for slot in &mut p {
        if let Some(x) = it.next() {
            *slot = x.parse().ok()?;
        }
    }
    Some((kind, p))
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let prefix = match args.iter().position(|a| a == "--prefix") {
        Some(i) => args.get(i + 1).cloned().unwrap_or_default(),
        None => String::new(),
    };
    let node = ports::node()?;
    let name = service::scoped(&prefix, service::PRIMITIVE_COMMAND);
    let publisher = ports::publisher::<PrimitiveCommand>(&node, &name)?;
    let (tx, rx) = mpsc::channel::<String>();
    std::thread::spawn(move || {
        for line in std::io::stdin().lock().lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let mut out = std::io::stdout();
    writeln!(out, "ready")?;
    out.flush()?;
    let mut sequence = 0u64;
    let mut next_heartbeat = Instant::now();
    loop {
        let header = |sequence| {
            let t = now_ns();
            Header {
                sequence,
                capture_ns: t,
                publish_ns: t,
            }
        };
        match rx.recv_timeout(Duration::from_millis(10)) {
            Ok(line) => {
                if let Some((kind, params)) = parse(&line) {
                    sequence += 1;
                    let mut cmd = PrimitiveCommand::heartbeat(header(sequence));
                    cmd.kind = kind;
                    cmd.params = params;
                    publisher
                        .send_copy(cmd)
                        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
                    writeln!(out, "sent {sequence}")?;
                    out.flush()?;
                }
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                // stdin closed: keep heart-beating until killed.
                std::thread::sleep(Duration::from_millis(10));
            }
        }
        if Instant::now() >= next_heartbeat {
            sequence += 1;
            let _ = publisher.send_copy(PrimitiveCommand::heartbeat(header(sequence)));
            next_heartbeat += Duration::from_millis(50);
        }
    }
}
