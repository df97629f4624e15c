//! Benchmark: the RTDE round trip against a real `lava-sim` process on loopback — write an
//! input register, wait for the first state package that shows it — against a plain TCP echo
//! on loopback in the same run as baseline. The simulator streams state every 2 ms, so the
//! round trip is bounded below by the wait for the next package (about 1 ms on average).
//! Run with `cargo bench -p lava-system-tests --bench round_trip` (needs the release
//! `lava-sim`: `cargo build --release -p lava-sim`).

use lava_rtde::*;
use lava_system_tests::SimProcess;
use lava_testkit::bench::{percentile, write_report, Measurement};
use std::io::{Read, Write};
use std::net::{Ipv4Addr, TcpListener, TcpStream};
use std::time::{Duration, Instant};

const ROUNDS: usize = 2000;

fn request(s: &mut TcpStream, rx: &mut StreamBuffer, msg: ClientMessage<'_>) -> Vec<u8> {
    let mut buf = [0u8; 1024];
    let n = msg.encode(&mut buf, ProtocolVersion::V2).unwrap_or(0);
    s.write_all(&buf[..n]).unwrap_or(());
    loop {
        if let Ok(Some(f)) = rx.peek() {
            let out = f.payload.to_vec();
            let len = f.len;
            rx.consume(len);
            return out;
        }
        let k = s.read(rx.spare()).unwrap_or(0);
        assert!(k > 0, "simulator closed the connection");
        rx.commit(k);
    }
}

fn rtde_round_trips(host: Ipv4Addr) -> Vec<f64> {
    let mut s = TcpStream::connect((host, 30004)).expect("connect");
    s.set_nodelay(true).ok();
    let mut rx = StreamBuffer::new(64 * 1024, DEFAULT_MAX_PACKAGE);
    request(
        &mut s,
        &mut rx,
        ClientMessage::RequestProtocolVersion { version: 2 },
    );
    let outputs = "timestamp,input_int_register_1";
    let reply = request(
        &mut s,
        &mut rx,
        ClientMessage::SetupOutputs {
            frequency: Some(500.0),
            names: outputs,
        },
    );
    let out_recipe = Recipe::from_reply(
        Some(1),
        outputs,
        std::str::from_utf8(&reply[1..]).unwrap_or(""),
    )
    .expect("outputs");
    let reply = request(
        &mut s,
        &mut rx,
        ClientMessage::SetupInputs {
            names: "input_int_register_1",
        },
    );
    let in_recipe = Recipe::from_reply(
        Some(reply[0]),
        "input_int_register_1",
        std::str::from_utf8(&reply[1..]).unwrap_or(""),
    )
    .expect("inputs");
    request(&mut s, &mut rx, ClientMessage::Start);
    let mut samples = Vec::with_capacity(ROUNDS);
    let mut tx = [0u8; 64];
    for k in 1..=ROUNDS as i32 {
        let n = in_recipe.encode(&[Value::Int32(k)], &mut tx).unwrap_or(0);
        let t0 = Instant::now();
        s.write_all(&tx[..n]).unwrap_or(());
        'wait: loop {
            while let Ok(Some(f)) = rx.peek() {
                let len = f.len;
                let seen = match ServerMessage::decode(f.kind, f.payload, ProtocolVersion::V2) {
                    Ok(ServerMessage::Data { payload, .. }) => {
                        out_recipe.read(payload, 1).ok() == Some(Value::Int32(k))
                    }
                    _ => false,
                };
                rx.consume(len);
                if seen {
                    samples.push(t0.elapsed().as_secs_f64() * 1e6);
                    break 'wait;
                }
            }
            let got = s.read(rx.spare()).unwrap_or(0);
            assert!(got > 0, "simulator closed the connection");
            rx.commit(got);
        }
    }
    samples
}

fn echo_round_trips(host: Ipv4Addr) -> Vec<f64> {
    let listener = TcpListener::bind((host, 0)).expect("bind echo");
    let addr = listener.local_addr().expect("addr");
    std::thread::spawn(move || {
        if let Ok((mut c, _)) = listener.accept() {
            c.set_nodelay(true).ok();
            let mut b = [0u8; 256];
            while let Ok(n) = c.read(&mut b) {
                if n == 0 || c.write_all(&b[..n]).is_err() {
                    break;
                }
            }
        }
    });
    let mut s = TcpStream::connect(addr).expect("connect echo");
    s.set_nodelay(true).ok();
    let msg = [0u8; 8];
    let mut back = [0u8; 8];
    (0..ROUNDS)
        .map(|_| {
            let t0 = Instant::now();
            s.write_all(&msg).unwrap_or(());
            s.read_exact(&mut back).unwrap_or(());
            t0.elapsed().as_secs_f64() * 1e6
        })
        .collect()
}

fn main() -> std::io::Result<()> {
    let host = Ipv4Addr::new(127, 0, 0, 151);
    let sim = SimProcess::start(host, &[]);
    std::thread::sleep(Duration::from_millis(200));
    let mut rtde = rtde_round_trips(host);
    drop(sim);
    let mut echo = echo_round_trips(host);
    let mut report = Vec::new();
    for p in [50.0, 99.0] {
        let (r, e) = (percentile(&mut rtde, p), percentile(&mut echo, p));
        report.push(
            Measurement::new(format!("RTDE register round trip p{p}"), r, "us")
                .against(e)
                .note(format!("{ROUNDS} rounds; baseline: TCP echo on loopback; the sim streams every 2000 us")),
        );
    }
    report.push(Measurement::new(
        "RTDE register round trip max",
        percentile(&mut rtde, 100.0),
        "us",
    ));
    write_report("round_trip", &report)?;
    Ok(())
}
